"""The state BR leaves the robot in, measured in the contact scene as a mission flies it.

A BF plan must start where the release ends: from rest in B (the swing hook on the bar
``gap_behind_m`` behind), the tree's own nodes (at_fixed_point B, idle, release BR) run on
the MuJoCo backend through the EKF, and the ground-truth pinned state at the tick the
release succeeds (where the swing takes over) is averaged over seeds.
"""

from __future__ import annotations

import numpy as np

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors.loader import Mission
from acromonk_bt.errors import UsageError
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.eval.missions import code_mission, node
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig

_WHERE = "release state"


def release_mission(ladder: Ladder, support: Support, pause_s: float) -> Mission:
    """From rest in B on bar 1: wait ``pause_s`` (the missions' ``pause_s``), then BR."""
    steps = (
        node("at_fixed_point", _WHERE, point="B"),
        node("idle", _WHERE, duration_s=pause_s),
        node("release", _WHERE, kind="BR"),
    )
    return code_mission(
        name="release BR",
        description="BR from rest in B",
        ladder=ladder,
        start=InitialCondition(FixedPoint.B, support_bar=1, support=Support(support)),
        max_time_s=pause_s + 5.0,
        root=node("sequence", _WHERE, *steps, memory=True),
    )


def release_state(
    model: RobotModel,
    gap_behind_m: float,
    gap_ahead_m: float,
    support: Support,
    pause_s: float = 1.0,
    seeds: range = range(5),
) -> np.ndarray:
    """Mean ground-truth pinned state [q1, q2, dq1, dq2] when BR succeeds, over ``seeds``.

    Raises ``UsageError`` when BR fails to lift the hook for some seed.
    """
    ladder = Ladder((0.0, gap_behind_m, gap_behind_m + gap_ahead_m), where=_WHERE)
    mission = release_mission(ladder, support, pause_s)
    states = []
    for seed in seeds:
        backend = SimBackend(SimConfig(scene=SceneConfig(ladder=ladder), seed=seed))
        estimator = ImuEncoderEkf(RobotModel(model.urdf_path, damping=True))
        result = Runner(mission, backend, estimator, model).run(seed=seed)
        if not result.success:
            raise UsageError(
                _WHERE,
                f"BR from B with a {gap_behind_m:.3f} m gap behind failed (seed {seed}): "
                f"{result.message}",
                "the release needs a gap the hook can leave",
            )
        states.append(backend.pinned_state(Support(support)))
    return np.mean(states, axis=0)
