"""The user's cache folder for files a run can always remake (TVLQR gains, parsed plans):
``$XDG_CACHE_HOME/acromonk_bt/<kind>``, ``~/.cache`` by default; never beside the shipped
files, which may be read-only."""

from __future__ import annotations

import os
from pathlib import Path


def user_cache_dir(kind: str) -> Path:
    """``$XDG_CACHE_HOME/acromonk_bt/<kind>`` (not created here)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "acromonk_bt" / kind
