"""Shared fixtures: the authors' reference data, when it is beside the checkout."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

_DEFAULT_REFERENCE = Path(__file__).resolve().parents[1].parent / "shared" / "reference"


def reference_root() -> Path:
    """``$ACROMONK_REFERENCE`` or ``../shared/reference`` beside the checkout."""
    return Path(os.environ.get("ACROMONK_REFERENCE", _DEFAULT_REFERENCE))


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    """The reference folder; tests that need it skip with the reason when it is absent."""
    root = reference_root()
    if not (root / "upstream").is_dir():
        pytest.skip(f"authors' reference data not found at {root} (set ACROMONK_REFERENCE)")
    return root


@pytest.fixture(scope="session")
def upstream_dir(reference_dir: Path) -> Path:
    """``reference/upstream``: the authors' models, trajectories and robot logs."""
    return reference_dir / "upstream"


@pytest.fixture(autouse=True)
def _no_home_writes(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch):
    """Keep every tool (rerun, matplotlib, run outputs) out of the home folder and the checkout."""
    base = tmp_path_factory.getbasetemp()
    monkeypatch.setenv("XDG_CONFIG_HOME", str(base / "xdg_config"))
    monkeypatch.setenv("XDG_DATA_HOME", str(base / "xdg_data"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(base / "xdg_cache"))
    monkeypatch.setenv("MPLCONFIGDIR", str(base / "mpl"))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("ACROMONK_RUNS_DIR", str(base / "runs"))  # `acromonk run` outputs
