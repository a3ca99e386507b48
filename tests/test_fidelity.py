"""The robot's own tests of the simulator (issue 15), against the authors' robot logs, in
the default scene and in the mesh scene (``SceneConfig.mesh_scene``: the hooks fitted to the
authors' meshes, the identified joints).

Each target the scene does not reach yet is a strict xfail at the measured figure (see
docs/fidelity.md): it fails loudly, and must be turned into a plain test, the day it holds.
"""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors.limits import HARDWARE_MOTOR_LIMIT_NM
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.eval.authors_bf import authors_pd_gains, authors_tvlqr_weights, fly_authors_bf
from acromonk_bt.eval.logs import read_log
from acromonk_bt.eval.release import (
    fly_logged_fr,
    logged_back_releases,
    release_mission,
    release_state,
    simulated_back_release,
)
from acromonk_bt.eval.scenarios import SIGMA_BR0
from acromonk_bt.eval.sysid import (
    PlanarDynamics,
    parameter_matrix,
    replay_of_swing,
    simulate,
    trajectory_error,
)
from acromonk_bt.identified import load_identified
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import resource_path
from acromonk_bt.sim.backend import ActuatorConfig, SimBackend, SimConfig
from acromonk_bt.sim.scene import GearboxPlay, SceneConfig

REST_TOLERANCE_RAD = 0.01  # issue 15: resting poses within 0.01 rad of the logged ones
REPLAY_FITTED_RAD, REPLAY_HELD_OUT_RAD = 0.10, 0.15  # issue 15: RMS over the first swing
# The shipped fit's split: one log of each kind held out where a sibling is fitted.
FIT_LOGS = ("BF_pd_5x", "ZB_pd_1x", "FB_pd_1x_")
HELD_OUT = {"BF_tvlqr_1x": REPLAY_HELD_OUT_RAD, "ZF_pd_1x": REPLAY_HELD_OUT_RAD}
# The robot's BR release states at the switch, 16 releases (issue 15's count of the
# authors' logs; the four in ../shared average (-0.600, -1.933, -0.494, 1.394)).
ROBOT_BR_MEAN = np.array([-0.586, -1.947, -0.502, 1.430])


def _rest(fixed_point: FixedPoint, scene: SceneConfig | None = None) -> np.ndarray:
    """The scene's pose after 2 s at zero torque with both hooks on their bars."""
    backend = SimBackend(SimConfig(scene=scene if scene is not None else SceneConfig()))
    backend.reset(InitialCondition(fixed_point, support_bar=1, support=Support.HOOK_1))
    for _ in range(round(2.0 / backend.control_period_s)):
        backend.apply(0.0)
        backend.step()
    return backend.pinned_state(Support.HOOK_1)


@pytest.mark.xfail(
    strict=True,
    reason="measured: B (-0.507, -2.001) against the robot's (-0.533, -1.975), F (0.634, "
    "2.001) against (0.568, 2.035); a +0.03 rad elbow-encoder zero in the logs would explain "
    "most of it (docs/fidelity.md)",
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


def test_the_mesh_scene_s_b_resting_pose_is_the_robot_s(upstream_dir):
    """Test 5 in B (both hooks on bars, the swing hook behind), at rest: the mesh scene's pose
    as the robot would log it (its elbow encoder's zero, models/identified.yaml's
    ``sensors``) within 0.01 rad of both BF logs' first samples. Measured: (-0.534, -1.970)
    against (-0.533, -1.975) and (-0.538, -1.968)."""
    sensors = load_identified().sensors
    scene = sensors.logged(_rest(FixedPoint.B, SceneConfig.mesh_scene())[:2])
    for name in ("BF_pd_5x", "BF_tvlqr_1x"):
        robot = read_log(upstream_dir / "hardware" / f"{name}.csv").x[0, :2]
        assert scene == pytest.approx(robot, abs=REST_TOLERANCE_RAD), name


@pytest.mark.xfail(
    strict=True,
    reason="measured: F (0.612, 2.020) as logged with the encoder offset against the robot's "
    "(0.568, 2.035) in FB_pd_1x_: +0.044 / -0.015 rad; that log's F pose would need an offset "
    "of 0.040 (q2) and 0.069 (q1), not one offset (docs/fidelity.md)",
)
def test_the_mesh_scene_s_f_resting_pose_is_the_robot_s(upstream_dir):
    """Test 5 in F (the swing hook ahead), as in B above."""
    scene = load_identified().sensors.logged(_rest(FixedPoint.F, SceneConfig.mesh_scene())[:2])
    robot = read_log(upstream_dir / "hardware" / "FB_pd_1x_.csv").x[0, :2]
    assert scene == pytest.approx(robot, abs=REST_TOLERANCE_RAD)


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured with the shipped models/identified.yaml: BF_pd_5x 0.089 and BF_tvlqr_1x "
    "0.113 meet their targets, ZB_pd_1x 0.131, FB_pd_1x_ 0.254 (fitted, 0.10) and ZF_pd_1x 0.572 "
    "(held out, 0.15) do not (docs/fidelity.md, Test 1)",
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


def _release_logic(spec):
    """A node as (type, params, children), without display names."""
    return (spec.type, spec.params, [_release_logic(c) for c in spec.children])


def _is_release_step(spec, kind: str) -> bool:
    """A composite or decorator whose leaves are all ``kind`` releases or rests (idle)."""
    if not spec.children:
        return False
    leaves = [c for c in spec.walk() if not c.children]
    return all(
        c.type == "idle" or (c.type == "release" and c.params["kind"] == kind) for c in leaves
    )


def _release_steps(spec, kind: str) -> list:
    """The outermost release steps under ``spec``."""
    if _is_release_step(spec, kind):
        return [spec]
    return [step for c in spec.children for step in _release_steps(c, kind)]


@pytest.mark.parametrize(("kind", "tree"), [("BR", "forward_5x"), ("FR", "backward_3x")])
def test_the_release_state_flies_the_release_as_the_tree_does(kind, tree):
    """release_mission's release (BR once more at 3 N m, FR tried again after a rest) is the
    shipped tree's own: the plans' x0 come from the release the missions fly."""
    root = load_mission(resource_path("trees") / f"{tree}.yaml").root
    shipped = [_release_logic(s) for s in _release_steps(root, kind)]
    mission = release_mission(Ladder((0.0, 0.34, 0.68)), Support.HOOK_1, 1.0, kind)
    flown = mission.root.children[-1]
    assert shipped and all(s == _release_logic(flown) for s in shipped)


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


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured (mesh hooks, identified joints of 9d82123, 5 seeds): (-0.524, -1.965, "
    "-0.402, 1.572), logged as (-0.549, -1.940, ...): +1.2 / +0.2 / +1.2 / +1.3 sigma_BR0 from "
    "the robot's mean, whose q1 includes releases from B poses the IMU reads 0.05-0.08 rad "
    "further back; contact friction and softness leave q1 at +1.2 (docs/fidelity.md)",
)
def test_br_from_rest_in_the_mesh_scene_leaves_the_robot_s_state():
    """Test 2 in the mesh scene: BR from rest in B, as the mission flies it, as the robot
    would log it (its encoder's zero): within 1 sigma_BR0 of the robot's mean per component."""
    state = release_state(
        RobotModel(), 0.34, 0.34, Support.HOOK_1, seeds=range(5), scene=SceneConfig.mesh_scene()
    )
    logged = load_identified().sensors.logged(state)
    assert np.all(np.abs(logged - ROBOT_BR_MEAN) <= np.array(SIGMA_BR0))


def test_the_authors_controllers_are_their_files(upstream_dir):
    """Test 3 flies the authors' PD and TVLQR as their hyperparameter files give them."""
    gains = authors_pd_gains(upstream_dir)
    assert (gains.kp_nm_rad, gains.kd_nms_rad) == (100.0, 2.0)
    weights = authors_tvlqr_weights(upstream_dir)
    assert weights.q_diag == (0.01, 5.0, 0.01, 0.1)
    assert weights.qf_diag == (0.04, 20.0, 0.04, 0.4)
    assert weights.r == 5.0


@pytest.mark.xfail(
    strict=True,
    reason="measured (benchmarks/bench_authors_bf.py, docs/fidelity.md): the swing falls short, "
    "the groove's nearest approach to bar 2 is ~4-5 cm with the joints of 9d82123 (0 of 20 "
    "land with either controller; 5-6 cm and 0 of 100 before)",
)
def test_the_authors_bf_plan_lands_from_the_mesh_scene_s_release(upstream_dir):
    """Test 3, small: two trials per controller (the benchmark flies 100) from the scene's
    release + N(0, sigma_BR0), with sensor noise; all land."""
    landings = fly_authors_bf(
        upstream_dir, seeds=range(2), release_seeds=range(2), scene=SceneConfig.mesh_scene()
    )
    assert all(landing.landed for landing in landings), [
        (landing.controller, landing.message) for landing in landings
    ]


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured (bench_authors_bf.py --trials 100 --base-parameters, docs/fidelity.md, "
    "Test 3): in the mesh hooks with the inertial option PD lands 0/100 (its -3 N m push where "
    "the hook meets the bar's side unseats the support) and TVLQR 51/100 (short and high, or "
    "resting on the lip); hand-made hooks 91 / 89",
)
def test_the_authors_bf_plan_lands_in_the_mesh_hooks_with_the_inertial_option(upstream_dir):
    """Test 3 on the scene closest to the robot's measurements: the option's arms and joints
    in the mesh hooks, the controllers and the EKF on the same arms; two trials per
    controller, landed = seated on bar 2 with the support on bar 1 after the rest."""
    option = load_identified()
    landings = fly_authors_bf(
        upstream_dir,
        seeds=range(2),
        release_seeds=range(2),
        scene=SceneConfig.mesh_scene(inertial=option.inertial, joints=option.inertial_joints),
        robot=RobotModel(inertial=option.inertial),
    )
    assert all(landing.landed for landing in landings), [
        (landing.controller, landing.message, landing.end_offset_m) for landing in landings
    ]


@pytest.mark.parametrize("support", list(Support))
@pytest.mark.xfail(
    strict=True,
    reason="measured (docs/fidelity.md, Test 4): hook_1 frees the front hook in 19 of 20 but its "
    "support groove leaves bar 1 by 10.2-10.8 mm (5.8-7.9 mm off, on a lip, at the hand-over); "
    "hook_2 never frees it (support 11.6-11.7 mm off): the groove wraps +-61 deg of the bar, "
    "the kick needs the bar to press at 80 deg (support) / 75 deg (front)",
)
def test_fr_with_the_logged_profile_keeps_the_support_seated_in_the_mesh_scene(
    upstream_dir, support
):
    """Test 4 in the mesh scene: FR with the robot's logged profile, within 3.5 N m, frees
    the front hook (its groove 20 mm or more from bar 2 when the FB plan starts: the robot's
    hook is then 0.25 rad of elbow past F) with the support groove within the seat tolerance
    of bar 1 throughout, from >= 19 of 20 starts (0.05-1.05 s at rest in F)."""
    scene = SceneConfig.mesh_scene(ladder=Ladder((0.0, 0.34, 0.68)))
    tolerance = scene.contact.seat_tolerance_m
    log = read_log(upstream_dir / "hardware" / "FB_pd_1x_.csv")
    wins = 0
    for k in range(20):
        fr = fly_logged_fr(log, scene, support, 0.05 + k / 19, HARDWARE_MOTOR_LIMIT_NM)
        wins += fr.front_m >= 0.02 and fr.support_worst_m <= tolerance
    assert wins >= 19


# The gearbox play that reproduces the robot's BR onset (docs/fidelity.md, Test 4, the
# gearbox-play study): 10 mrad of dead band, then 1000 N m/rad, 0.2 N m s/rad
BR_PLAY = GearboxPlay(play_rad=0.01, stiffness_nm_rad=1000.0, damping_nms_rad=0.2)


@pytest.mark.parametrize("support", list(Support))
@pytest.mark.xfail(
    strict=True,
    reason="measured (docs/fidelity.md, Test 4, gearbox play): with the play that gives BR "
    "the robot's spike, FR's support groove leaves bar 1 by 15.8-23.0 mm (hook_1) and "
    "48-102 mm (hook_2), against 10-12 mm rigid; no play 0-20 mrad x 100-3000 N m/rad keeps it",
)
def test_fr_with_gearbox_play_keeps_the_support_seated_in_the_mesh_scene(upstream_dir, support):
    """Test 4 with the gearbox play of BR_PLAY: the logged FR profile frees the front hook
    (>= 20 mm off bar 2 at the hand-over) with the support groove within its seat
    tolerance throughout, from >= 19 of 20 starts."""
    scene = SceneConfig.mesh_scene(ladder=Ladder((0.0, 0.34, 0.68)), gearbox=BR_PLAY)
    log = read_log(upstream_dir / "hardware" / "FB_pd_1x_.csv")
    wins = 0
    for k in range(20):
        fr = fly_logged_fr(log, scene, support, 0.05 + k / 19, HARDWARE_MOTOR_LIMIT_NM)
        wins += fr.front_m >= 0.02 and fr.support_worst_m <= scene.contact.seat_tolerance_m
    assert wins >= 19


def test_with_gearbox_play_br_spikes_as_the_robot_s_does():
    """BR from rest at +2.5 N m in the mesh scene with BR_PLAY and the motor's measured
    onset (7 ms dead, 2.5 ms lag, Test 2), as the encoder reads it: the elbow rate spikes
    within 1.7-2.4 rad/s at 12-18 ms (four of the robot's six: 1.88-2.14 at 14-16 ms) and
    dips below +0.2 rad/s before 45 ms (the robot's: -0.47 to +0.02), while
    at 20 ms link 2 (the IMU's arm) has turned less than a third of the encoder's turn
    (the robot's: 4-20 mrad, arm < 1/3). Measured: 1.86 rad/s at 16 ms, dip -0.43; 11.2 /
    0.6 mrad. The rigid mesh scene: 0.46 rad/s, at 26 ms."""
    trace = simulated_back_release(
        SceneConfig.mesh_scene(gearbox=BR_PLAY),
        "play",
        actuator=ActuatorConfig(latency_s=0.007, time_constant_s=0.0025),
        as_encoder_reads=True,
    )
    early = np.flatnonzero(trace.time_s <= 0.03)
    peak = early[np.argmax(trace.x[early, 3])]
    assert 1.7 <= trace.x[peak, 3] <= 2.4
    assert 0.012 <= trace.time_s[peak] <= 0.018
    after = (trace.time_s > trace.time_s[peak]) & (trace.time_s <= 0.045)
    assert trace.x[after, 3].min() < 0.2
    moved = trace.x[int(np.searchsorted(trace.time_s, 0.02))] - trace.x[0]
    assert abs(moved[0] + moved[1]) < moved[1] / 3.0


def _robot_back_releases(upstream_dir):
    return [
        trace
        for name in ("BF_pd_5x", "BF_tvlqr_1x")
        for trace in logged_back_releases(read_log(upstream_dir / "hardware" / f"{name}.csv"), name)
    ]


def test_the_robot_s_back_releases_are_read_from_the_bf_logs(upstream_dir):
    """The six BRs of the shared BF logs (five swings of BF_pd_5x, both supports, and
    BF_tvlqr_1x), each from the torque's onset to the switch: 0.07-0.15 s long, ending with
    the elbow opening at about the threshold (the robot's script switched at 1.3-1.45 rad/s),
    the elbow angle read as hook_1's (negative in B) for either support."""
    traces = _robot_back_releases(upstream_dir)
    assert len(traces) == 6
    assert [t.support.value for t in traces] == ["hook_1", "hook_2"] * 2 + ["hook_1"] * 2
    for trace in traces:
        assert 0.06 <= trace.time_s[trace.switch] <= 0.16, trace.label
        assert 1.25 <= trace.switch_x[3] <= 1.6, trace.label
        assert -2.05 <= trace.x[0, 1] <= -1.95, trace.label


def test_the_robot_s_encoder_moves_before_its_imu_arm_at_the_br_onset(upstream_dir):
    """20 ms into each of the robot's BRs (both hooks still on their bars) the elbow encoder
    has turned 4-20 mrad while the arm carrying the IMU has turned less than a third of it:
    motion inside the motor (gearbox play or compliance), which the logged shoulder angle
    (IMU angle minus encoder) reads as the support arm swinging back. The scene has neither:
    its encoder and arms move together (docs/fidelity.md, Test 2)."""
    for trace in _robot_back_releases(upstream_dir):
        k = int(np.searchsorted(trace.time_s, 0.02))
        moved = trace.x[k] - trace.x[0]
        # the IMU is on link_2: hook_2's support arm (pinned q1), else the swing arm (q1 + q2)
        imu_arm = moved[0] if trace.support is Support.HOOK_2 else moved[0] + moved[1]
        assert 0.004 <= moved[1] <= 0.02, trace.label
        assert abs(imu_arm) < moved[1] / 3.0, trace.label


def test_br_in_the_mesh_scene_switches_without_the_robot_s_early_spike():
    """BR from rest in the mesh scene at +2.5 N m (ideal sensors, 1 kHz): it switches after
    the node's 0.05 s, earlier than the robot's 0.07-0.15 s, and its elbow rate stays under
    0.5 rad/s for the first 30 ms, where four of the robot's six spike to 1.9-2.1 rad/s at
    0.014-0.016 s (the other two to 0.8)
    (measured: switch at 0.065 s; benchmarks/bench_release.py)."""
    trace = simulated_back_release(SceneConfig.mesh_scene(), "mesh scene")
    assert 0.05 <= trace.time_s[trace.switch] < 0.07
    assert trace.x[trace.time_s <= 0.03, 3].max() < 0.5
