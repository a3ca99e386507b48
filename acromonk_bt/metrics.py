"""The paper's Table IV metrics of a run or of one swing, from per-tick arrays.

Energy is the signed mechanical work of the elbow motor, ``sum tau_k dq2_k (t_k+1 - t_k)``,
as the authors computed it from their logs (8.939 J for BF_pd_5x.csv), not the integral
of |tau dq2|. Tracking errors are those of the elbow (q2, dq2, tau) against the plan, over
the ticks that have a plan. Pure functions of arrays, below the runner: the runner's totals and
``eval/``'s log metrics are computed by the same code.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

# Every metric once: its key (in reports, JSON and CSV), the label people read, its unit.
METRIC_TABLE = (
    ("max_torque_nm", "max |tau|", "N m"),
    ("rms_pos_rad", "RMS pos error", "rad"),
    ("rms_vel_rad_s", "RMS vel error", "rad/s"),
    ("rms_torque_nm", "RMS tau error", "N m"),
    ("energy_j", "energy", "J"),
    ("duration_s", "duration", "s"),
)
METRIC_KEYS = tuple(key for key, _, _ in METRIC_TABLE)
_LABEL_UNIT = {key: (label, unit) for key, label, unit in METRIC_TABLE}


def metric_label(key: str) -> str:
    """The label of metric ``key``, without its unit."""
    return _LABEL_UNIT[key][0]


def metric_unit(key: str) -> str:
    """The unit of metric ``key`` (SI, as its key says)."""
    return _LABEL_UNIT[key][1]


def metric_heading(key: str) -> str:
    """A column heading: label and unit, e.g. ``energy J``."""
    label, unit = _LABEL_UNIT[key]
    return f"{label} {unit}"


def format_metric(value: float | None, digits: int = 3) -> str:
    """A metric for people: fixed ``digits``; "-" when there is none (None or NaN: no tick
    had a plan to track). Infinities print as such: a diverged value must show."""
    return "-" if value is None or math.isnan(value) else f"{value:.{digits}f}"


@dataclass(frozen=True)
class Metrics:
    """Max |tau| (N m), RMS elbow tracking errors, signed elbow work (J), duration (s).

    RMS values are NaN when no tick had a plan to track (``as_dict`` gives None then).
    """

    max_torque_nm: float
    rms_pos_rad: float
    rms_vel_rad_s: float
    rms_torque_nm: float
    energy_j: float
    duration_s: float

    def as_dict(self) -> dict[str, float | None]:
        return {k: (None if math.isnan(v) else float(v)) for k, v in asdict(self).items()}


def _rms(error: np.ndarray) -> float:
    error = error[np.isfinite(error)]
    return float(np.sqrt(np.mean(error * error))) if error.size else math.nan


def compute_metrics(
    time_s: np.ndarray,
    q2_rad: np.ndarray,
    dq2_rad_s: np.ndarray,
    torque_nm: np.ndarray,
    q2_des_rad: np.ndarray,
    dq2_des_rad_s: np.ndarray,
    u_des_nm: np.ndarray,
    mask: np.ndarray | None = None,
) -> Metrics:
    """Metrics over the ticks selected by ``mask`` (boolean, same length; all by default).

    ``torque_nm`` and ``dq2_rad_s`` must share one sign convention (the work does not
    depend on which); the step of tick k is ``t_k+1 - t_k`` (0 for the last tick).
    """
    time_s = np.asarray(time_s, dtype=float)
    n = time_s.size
    selected = np.ones(n, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    if n == 0 or not selected.any():
        return Metrics(0.0, math.nan, math.nan, math.nan, 0.0, 0.0)
    step_s = np.append(np.diff(time_s), 0.0)
    tau = np.asarray(torque_nm, dtype=float)
    dq2 = np.asarray(dq2_rad_s, dtype=float)
    chosen = np.flatnonzero(selected)
    return Metrics(
        max_torque_nm=float(np.max(np.abs(tau[chosen]))),
        rms_pos_rad=_rms(np.asarray(q2_rad)[chosen] - np.asarray(q2_des_rad)[chosen]),
        rms_vel_rad_s=_rms(dq2[chosen] - np.asarray(dq2_des_rad_s)[chosen]),
        rms_torque_nm=_rms(tau[chosen] - np.asarray(u_des_nm)[chosen]),
        energy_j=float(np.sum(tau[chosen] * dq2[chosen] * step_s[chosen])),
        duration_s=float(time_s[chosen[-1]] - time_s[chosen[0]] + step_s[chosen[-1]]),
    )


@dataclass(frozen=True)
class JointErrors:
    """The paper's Table IV "Average RMS Error": position and velocity RMS of each joint
    against the plan, averaged over shoulder and elbow; torque RMS of the measured against
    the commanded torque. Reproduces 0.119 rad, 0.682 rad/s, 0.709 N m on BF_pd_5x.csv."""

    rms_pos_rad: float
    rms_vel_rad_s: float
    rms_torque_nm: float
    rms_pos_by_joint_rad: tuple[float, float]
    rms_vel_by_joint_rad_s: tuple[float, float]

    def as_dict(self) -> dict:
        def clean(v: float) -> float | None:
            return None if math.isnan(v) else float(v)

        return {
            "rms_pos_rad": clean(self.rms_pos_rad),
            "rms_vel_rad_s": clean(self.rms_vel_rad_s),
            "rms_torque_nm": clean(self.rms_torque_nm),
            "rms_pos_by_joint_rad": {
                "shoulder": clean(self.rms_pos_by_joint_rad[0]),
                "elbow": clean(self.rms_pos_by_joint_rad[1]),
            },
            "rms_vel_by_joint_rad_s": {
                "shoulder": clean(self.rms_vel_by_joint_rad_s[0]),
                "elbow": clean(self.rms_vel_by_joint_rad_s[1]),
            },
        }


def joint_errors(
    x: np.ndarray, x_des: np.ndarray, torque_nm: np.ndarray, torque_cmd_nm: np.ndarray
) -> JointErrors:
    """Table IV's tracking errors from (n, 4) states and (n,) torques (NaN entries skipped)."""
    error = np.asarray(x, dtype=float) - np.asarray(x_des, dtype=float)
    pos = (_rms(error[:, 0]), _rms(error[:, 1]))
    vel = (_rms(error[:, 2]), _rms(error[:, 3]))
    return JointErrors(
        rms_pos_rad=float(np.mean(pos)),
        rms_vel_rad_s=float(np.mean(vel)),
        rms_torque_nm=_rms(np.asarray(torque_nm, dtype=float) - np.asarray(torque_cmd_nm)),
        rms_pos_by_joint_rad=pos,
        rms_vel_by_joint_rad_s=vel,
    )
