"""Which folders a mission may read from: its own, the shipped trees/ and trajectories/,
and the folders the user names (``--allow-dir``). Symlinks are followed before the check,
so a link out of an allowed folder is refused like the path it points to."""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from acromonk_bt.errors import UsageError
from acromonk_bt.resources import resource_path


def _real(path: Path) -> Path:
    return Path(os.path.realpath(path))


@dataclass(frozen=True)
class AllowedFolders:
    """The folders, resolved, that ``include:``, ``trajectory:`` and ``gap_plans:`` may name."""

    folders: tuple[Path, ...]

    @classmethod
    def for_mission(cls, mission: Path, extra: Iterable[Path] = ()) -> AllowedFolders:
        """The mission's folder, trees/, trajectories/ and ``extra`` (which must exist)."""
        extra = tuple(extra)
        for folder in extra:
            if not Path(folder).is_dir():
                raise UsageError(f"--allow-dir {folder}", "no such folder", "check the path")
        shipped = (resource_path("trees"), resource_path("trajectories"))
        folders = (Path(mission).absolute().parent, *shipped, *extra)
        return cls(tuple(dict.fromkeys(_real(f) for f in folders)))

    def confine(self, path: Path, at: object, what: str) -> Path:
        """``path`` resolved, if it lies in an allowed folder; else a UsageError at ``at``."""
        real = _real(path)
        if any(real.is_relative_to(folder) for folder in self.folders):
            return real
        raise UsageError(
            str(at),
            f"{what} '{path}' is outside the folders a mission may read",
            "keep it beside the mission or under trees/ or trajectories/, or name its folder "
            "with --allow-dir",
        )
