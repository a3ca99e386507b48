"""PD tracking of the elbow along a planned swing, with the plan's torque as feedforward.

``tau = Kp (q2* - q2) + Kd (dq2* - dq2) + u*`` (paper Sec. IV-A). The paper's eq. (3) prints
the error as ``q - q*``, which with positive gains pushes the elbow away from the plan; this
is the stabilizing form.

Sampled at period T with the torque held, PD on an elbow of mobility b = (M^-1)_22 is stable
only for Kp T / 2 < Kd < 2 / (T b) (Jury test of the sampled double integrator); beyond it
the elbow chatters at the torque limit. ``kd_limit_nms_rad`` gives the bound for a model.

A torque that takes effect ``actuation_delay_s`` after the reading it was computed from
(the hardware loop sends it at the next tick: one control period) breaks that loop: with
the paper's Kp, no Kd keeps the sampled elbow stable (the delay adds a pole at 0 and the
phase lag of ``Kp`` alone at ``sqrt(Kp b)`` is ~40 deg). The controller then acts on the
state predicted for the time its torque takes effect (``Controller.compensate_delay``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from acromonk_bt.control.base import DEFAULT_TORQUE_LIMIT_NM, Controller
from acromonk_bt.control.schedule import DEFAULT_SCHEDULE_PERIOD_S, Schedule, sampled_plan
from acromonk_bt.model import PinnedModel
from acromonk_bt.trajectory import Trajectory

KD_MARGIN = 0.75  # keep Kd T b_max <= 2 * 0.75: a 4/3 gain margin on the derivative loop


@dataclass(frozen=True)
class PDGains:
    """Elbow gains; the paper's values were tuned at 300 Hz on the robot."""

    kp_nm_rad: float = 100.0
    kd_nms_rad: float = 2.0

    def __post_init__(self) -> None:
        for name in ("kp_nm_rad", "kd_nms_rad"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"PD gain {name} = {value}: must be finite and >= 0")


@functools.lru_cache(maxsize=8)  # per support model: every PD controller of a mission asks
def max_elbow_mobility(model: PinnedModel, n_samples: int = 361) -> float:
    """max over q2 of (M^-1)_22, 1/(kg m^2): M of a planar two-link chain depends on q2 only."""
    return max(
        float(np.linalg.inv(model.mass_matrix(np.array([0.0, q2])))[1, 1])
        for q2 in np.linspace(-math.pi, math.pi, n_samples)
    )


def floating_elbow_mobility(urdf_path: Path, n_samples: int = 361) -> float:
    """max over q2 of (M^-1) at the elbow with the support hook free to slide in the plane.

    A hook in its groove is a contact with clearance and compliance, not a pin: at the
    rates a sampled elbow loop chatters at, the hook slides on the bar, and the elbow sees
    this (higher) mobility. 800 /(kg m^2) for the measured robot, either support (pinned:
    171 from hook_1, 473 from hook_2); the scene's MuJoCo mass matrix gives the same.
    """
    root = pin.JointModelComposite(2)
    root.addJoint(pin.JointModelPY())
    root.addJoint(pin.JointModelPZ())
    model = pin.buildModelFromUrdf(str(urdf_path), root)
    data = model.createData()
    worst = 0.0
    for q2 in np.linspace(-math.pi, math.pi, n_samples):
        mass = pin.crba(model, data, np.array([0.0, 0.0, 0.0, q2]))
        mass = np.triu(mass) + np.triu(mass, 1).T
        worst = max(worst, float(np.linalg.inv(mass)[-1, -1]))
    return worst


def kd_limit_nms_rad(model: PinnedModel, period_s: float, margin: float = KD_MARGIN) -> float:
    """The largest Kd with Kd T b_max <= 2 margin at control period ``period_s``."""
    return 2.0 * margin / (period_s * max_elbow_mobility(model))


class PDController(Controller):
    """Elbow PD along the plan; the shoulder is left to the swing's passive dynamics."""

    def __init__(
        self,
        gains: PDGains | None = None,
        torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM,
        schedule_period_s: float = DEFAULT_SCHEDULE_PERIOD_S,
    ) -> None:
        super().__init__(torque_limit_nm)
        self.gains = gains if gains is not None else PDGains()
        self.schedule_period_s = schedule_period_s
        self._schedule: Schedule | None = None

    def _prepare(self, trajectory: Trajectory | None) -> None:
        times, states, inputs = sampled_plan(trajectory, self.schedule_period_s)
        self._schedule = Schedule(times, np.column_stack([states[:, 1], states[:, 3], inputs]))

    def _compute(self, t_s: float, x: np.ndarray) -> float:
        q2_ref, dq2_ref, u_ref = self._schedule.at(t_s)
        g = self.gains
        return g.kp_nm_rad * (q2_ref - x[1]) + g.kd_nms_rad * (dq2_ref - x[3]) + u_ref
