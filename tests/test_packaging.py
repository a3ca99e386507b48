"""The wheel carries models/, trajectories/ and trees/: an installed `acromonk` works anywhere."""

from __future__ import annotations

import os
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(out),
            str(REPO),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    return next(out.glob("acromonk_bt-*.whl"))


def test_wheel_carries_the_robot_plans_and_trees(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    assert "acromonk_bt/_data/models/urdf/acromonk.urdf" in names
    assert "acromonk_bt/_data/models/urdf/acromonk_symmetric.urdf" in names
    for folder in ("trajectories", "trees", "policies", "configs"):
        shipped = {n for n in names if n.startswith(f"acromonk_bt/_data/{folder}/")}
        in_repo = {p for p in (REPO / folder).rglob("*") if p.is_file()}
        assert len(shipped) == len(in_repo), folder
    entry_points = next(n for n in names if n.endswith("entry_points.txt"))
    assert "acromonk = acromonk_bt.cli:main" in zipfile.ZipFile(wheel).read(entry_points).decode()


@pytest.mark.slow
def test_fresh_venv_install_runs_from_anywhere(wheel, tmp_path):
    """`pip install` the wheel (and its dependencies) into a new venv; run it from /tmp."""
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True).create(env_dir)
    python = env_dir / "bin" / "python"
    subprocess.run(
        [python, "-m", "pip", "install", "--quiet", str(wheel)], check=True, timeout=1500
    )
    acromonk = env_dir / "bin" / "acromonk"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    assert subprocess.run([acromonk, "--help"], cwd="/tmp", env=env, timeout=120).returncode == 0
    info = subprocess.run(
        [acromonk, "model", "info"],
        cwd="/tmp",
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert info.returncode == 0, info.stderr
    assert "_data/models/urdf/acromonk.urdf" in info.stdout
    assert "1.0419" in info.stdout
