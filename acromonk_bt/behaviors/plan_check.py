"""A plan CSV named by a mission, checked at validate: readable UTF-8 text of bounded size,
the columns of ``Trajectory.to_csv``, finite samples, strictly increasing time, a sane
duration and state, and torques within the mission's motor limit. Any failure is one line
naming the mission's line that named the plan."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from acromonk_bt.behaviors.limits import (
    MAX_ANGLE_RAD,
    MAX_PLAN_BYTES,
    MAX_PLAN_DURATION_S,
    MAX_PLAN_RATE_RAD_S,
)
from acromonk_bt.behaviors.yaml_reader import read_bytes
from acromonk_bt.errors import UsageError
from acromonk_bt.trajectory import Trajectory


def check_plan_file(path: Path, at: object, motor_limit_nm: float) -> None:
    """Refuse ``path`` (named at ``at``) unless it is a plan a swing may fly."""

    def refuse(problem: str, hint: str | None = None) -> UsageError:
        return UsageError(str(at), f"plan '{path}': {problem}", hint)

    try:
        data = read_bytes(path, MAX_PLAN_BYTES, "plan CSV")
    except UsageError as exc:
        raise refuse(exc.problem, exc.hint) from None
    if b"\0" in data:
        raise refuse("binary, not a CSV text file", "make it with `acromonk trajopt`")
    try:
        data.decode("utf-8")
    except UnicodeDecodeError:
        raise refuse("not UTF-8 text", "make it with `acromonk trajopt`") from None
    try:
        with warnings.catch_warnings():  # numpy warns on a header without rows
            warnings.simplefilter("ignore")
            plan = Trajectory.from_csv(path)
    except UsageError as exc:
        raise refuse(exc.problem, exc.hint) from None
    except (ValueError, IndexError, OSError) as exc:  # numpy's reader on malformed rows
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise refuse(f"not a numeric CSV ({reason})", "make it with `acromonk trajopt`") from None
    if plan.duration_s > MAX_PLAN_DURATION_S:
        raise refuse(f"lasts {plan.duration_s:g} s, more than {MAX_PLAN_DURATION_S:g} s")
    angle_rad = float(np.max(np.abs(plan.x[:, :2])))
    if angle_rad > MAX_ANGLE_RAD:
        raise refuse(f"a joint angle of {angle_rad:g} rad, beyond the joints' +-pi")
    rate_rad_s = float(np.max(np.abs(plan.x[:, 2:])))
    if rate_rad_s > MAX_PLAN_RATE_RAD_S:
        raise refuse(
            f"a joint rate of {rate_rad_s:g} rad/s, beyond the joints' {MAX_PLAN_RATE_RAD_S:g}"
        )
    peak_nm = float(np.max(np.abs(plan.u_nm)))
    if peak_nm > motor_limit_nm:
        raise refuse(
            f"its torque peaks at {peak_nm:g} N m, beyond the mission's motor limit of "
            f"{motor_limit_nm:g} N m",
            "re-plan it within the limit (acromonk trajopt), or raise motor_limit_nm",
        )
