"""Plan files: ``<behaviour>.<support>.csv`` (1 kHz samples) and its sidecar ``.yaml``.

Only successful solves are written. Both files are written to temporary names first and
then renamed one after the other, so an error while writing leaves the old pair in place.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path
from typing import Any

import casadi as cs
import numpy as np
import yaml

from acromonk_bt import __version__
from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support
from acromonk_bt.planning.collocation import CollocationSolution
from acromonk_bt.planning.verify import SAMPLE_RATE_HZ, PlanCheck
from acromonk_bt.trajectory import Trajectory

_FILE_MODE = 0o644  # shipped data: readable by everyone, like the rest of the checkout


def plan_paths(out_dir: str | Path, name: str, support: Support) -> tuple[Path, Path]:
    """(csv, sidecar yaml) of plan ``name`` (a behaviour, or a per-gap plan's stem such as
    ``BF.300-450mm``) for ``support`` in ``out_dir``."""
    stem = f"{name}.{Support(support).value}"
    out = Path(out_dir)
    return out / f"{stem}.csv", out / f"{stem}.yaml"


def sidecar(
    solution: CollocationSolution, check: PlanCheck, urdf_path: Path, guess: str
) -> dict[str, Any]:
    """What a reader needs to trust and reproduce the plan: settings, verdict, knots, checks."""
    return {
        "behavior": solution.config.behavior,
        "support": solution.support.value,
        "ipopt_status": solution.status,
        "cost": solution.cost,
        "cost_rule": (
            "W*T + trapezoid of x'Qx + R u^2 + E u dq2 over the knots (as Drake evaluates it)"
        ),
        "duration_s": solution.duration_s,
        "time_step_s": float(solution.time_s[1]),
        "iterations": solution.iterations,
        "solve_time_s": solution.solve_time_s,
        "max_collocation_defect": solution.max_defect,
        "initial_guess": guess,
        "sample_rate_hz": SAMPLE_RATE_HZ,
        "checks": check.to_dict(),
        "urdf": urdf_path.name,
        "urdf_sha256": hashlib.sha256(urdf_path.read_bytes()).hexdigest(),
        "package_version": __version__,
        "casadi_version": cs.__version__,
        "config": solution.config.to_dict(),
        "knots": {
            "time_s": solution.time_s.tolist(),
            "x": solution.x.tolist(),
            "u_nm": solution.u_nm.tolist(),
            "xdot": solution.xdot.tolist(),
        },
    }


def write_plan(
    solution: CollocationSolution,
    meta: dict[str, Any],
    out_dir: str | Path,
    name: str | None = None,
) -> tuple[Path, Path]:
    """Write the 1 kHz CSV and the sidecar of a successful solve (temp files, then renames);
    ``name`` defaults to the behaviour."""
    if not solution.success:
        raise ValueError(f"refusing to write a failed solve ({solution.status})")
    name = name if name is not None else solution.config.behavior
    csv_path, yaml_path = plan_paths(out_dir, name, solution.support)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_yaml = tempfile.mkstemp(prefix=f".{yaml_path.name}.", dir=yaml_path.parent)
    tmp_csv = csv_path.with_name(f".{csv_path.name}.{Path(tmp_yaml).name[-8:]}")
    try:
        with os.fdopen(fd, "w") as stream:
            yaml.safe_dump(meta, stream, sort_keys=False, default_flow_style=None, width=100)
        solution.trajectory().resampled(SAMPLE_RATE_HZ).to_csv(tmp_csv)
        for tmp in (tmp_csv, Path(tmp_yaml)):
            os.chmod(tmp, _FILE_MODE)
        os.replace(tmp_csv, csv_path)
        os.replace(tmp_yaml, yaml_path)
    except BaseException:
        Path(tmp_yaml).unlink(missing_ok=True)
        tmp_csv.unlink(missing_ok=True)
        raise
    return csv_path, yaml_path


def read_sidecar(path: str | Path) -> dict[str, Any]:
    """The sidecar YAML of a plan, as written by ``write_plan``."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(str(path), "no such plan sidecar", "run `acromonk trajopt` to make it")
    return yaml.safe_load(path.read_text())


def knot_splines(meta: dict[str, Any]) -> Trajectory:
    """The collocation splines (knots and their slopes) recorded in a sidecar."""
    knots = meta["knots"]
    return Trajectory(
        np.asarray(knots["time_s"]),
        np.asarray(knots["x"]),
        np.asarray(knots["u_nm"]),
        np.asarray(knots["xdot"]),
    )
