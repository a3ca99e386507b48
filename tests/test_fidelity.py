"""The robot's own tests of the simulator (issue 15), against the authors' robot logs.

Each target the scene does not reach yet is a strict xfail at the measured figure (see
docs/fidelity.md): it fails loudly, and must be turned into a plain test, the day it holds.
"""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.eval.logs import read_log
from acromonk_bt.eval.release import release_state
from acromonk_bt.eval.scenarios import SIGMA_BR0
from acromonk_bt.eval.sysid import (
    PlanarDynamics,
    parameter_matrix,
    replay_of_swing,
    simulate,
    trajectory_error,
)
from acromonk_bt.identified import load_identified
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.sim.backend import SimBackend, SimConfig

REST_TOLERANCE_RAD = 0.01  # issue 15: resting poses within 0.01 rad of the logged ones
REPLAY_FITTED_RAD, REPLAY_HELD_OUT_RAD = 0.10, 0.15  # issue 15: RMS over the first swing
# The shipped fit's split: one log of each kind held out where a sibling is fitted.
FIT_LOGS = ("BF_pd_5x", "ZB_pd_1x", "FB_pd_1x_")
HELD_OUT = {"BF_tvlqr_1x": REPLAY_HELD_OUT_RAD, "ZF_pd_1x": REPLAY_HELD_OUT_RAD}
# The robot's BR release states at the switch, 16 releases (issue 15's count of the
# authors' logs; the four in ../shared average (-0.600, -1.933, -0.494, 1.394)).
ROBOT_BR_MEAN = np.array([-0.586, -1.947, -0.502, 1.430])


def _rest(fixed_point: FixedPoint) -> np.ndarray:
    """The scene's pose after 2 s at zero torque with both hooks on their bars."""
    backend = SimBackend(SimConfig())
    backend.reset(InitialCondition(fixed_point, support_bar=1, support=Support.HOOK_1))
    for _ in range(round(2.0 / backend.control_period_s)):
        backend.apply(0.0)
        backend.step()
    return backend.pinned_state(Support.HOOK_1)


@pytest.mark.xfail(
    strict=True,
    reason="measured (mesh hooks): B (-0.509, -1.995) against the robot's (-0.533, -1.975), "
    "F (0.637, 1.995) against (0.568, 2.035); a +0.03 rad elbow-encoder zero in the logs "
    "would explain most of it (docs/fidelity.md)",
)
def test_resting_poses_are_the_robot_s(upstream_dir):
    """In B (both hooks on bars, the swing hook behind) and F (ahead), at rest: the pose is
    the closed chain's kinematics, set by the arms and where each bar seats in its groove."""
    logged = {
        FixedPoint.B: read_log(upstream_dir / "hardware" / "BF_pd_5x.csv").x[0, :2],
        FixedPoint.F: read_log(upstream_dir / "hardware" / "FB_pd_1x_.csv").x[0, :2],
    }
    for fixed_point, robot in logged.items():
        assert _rest(fixed_point)[:2] == pytest.approx(robot, abs=REST_TOLERANCE_RAD)


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured with the shipped models/identified.yaml: see docs/fidelity.md (RMS "
    "0.11-0.58 rad; the targets are 0.10 fitted, 0.15 held out)",
)
def test_the_identified_model_replays_every_first_swing(upstream_dir):
    identified = load_identified()
    assert "on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;" in identified.sources["elbow_armature_kg_m2"]
    dynamics = PlanarDynamics.of(RobotModel().pinned(Support.HOOK_1))
    p = parameter_matrix([identified.joints])
    for name, target in (*((n, REPLAY_FITTED_RAD) for n in FIT_LOGS), *HELD_OUT.items()):
        replay = replay_of_swing(read_log(upstream_dir / "hardware" / f"{name}.csv"))
        rms = trajectory_error(replay, simulate(replay, p, dynamics))[0][0]
        assert rms <= target, name


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured: (-0.524, -1.963, -0.487, 1.741), +2.1 / -0.5 / +0.2 / +2.8 sigma_BR0 "
    "from the robot's mean: the release ends too early and too fast",
)
def test_br_from_rest_leaves_the_robot_s_state():
    """BR from rest in B, as the mission flies it: within 1 sigma_BR0 per component."""
    state = release_state(RobotModel(), 0.34, 0.34, Support.HOOK_1, seeds=range(3))
    assert np.all(np.abs(state - ROBOT_BR_MEAN) <= np.array(SIGMA_BR0))
