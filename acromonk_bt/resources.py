"""Where the shipped models, trajectories and trees live, in a checkout and in a wheel."""

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent
# A wheel carries them under acromonk_bt/_data/; a checkout has them beside the package.
_ROOTS = (_PACKAGE_DIR / "_data", _PACKAGE_DIR.parent)


def resource_path(*parts: str) -> Path:
    """Return the path of a shipped resource such as ``resource_path("models", "urdf")``."""
    for root in _ROOTS:
        candidate = root.joinpath(*parts)
        if candidate.exists():
            return candidate
    return _ROOTS[-1].joinpath(*parts)


def default_urdf() -> Path:
    """The measured robot, the default for every tool."""
    return resource_path("models", "urdf", "acromonk.urdf")


def symmetric_urdf() -> Path:
    """The paper's symmetric schematic model."""
    return resource_path("models", "urdf", "acromonk_symmetric.urdf")
