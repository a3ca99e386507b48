"""`acromonk sysid`: joint parameters identified by replaying the robot's torques."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from acromonk_bt.cli import main
from acromonk_bt.eval.logs import read_log
from acromonk_bt.eval.sysid import (
    NO_INERTIAL_CORRECTION,
    FitOptions,
    PlanarDynamics,
    Replay,
    identify,
    interval_torques,
    parameter_matrix,
    replay_of_swing,
    simulate,
    simulate_in_scene,
    trajectory_error,
    window_errors,
)
from acromonk_bt.identified import JointParameters, load_identified
from acromonk_bt.model import RobotModel, Support

FITTED_PARAMETERS = JointParameters(
    hook_bar_viscous_nms_rad=0.03,
    elbow_viscous_nms_rad=0.08,
    elbow_armature_kg_m2=0.006,
    elbow_coulomb_nm=0.05,
    elbow_torque_scale=1.1,
)


@pytest.fixture(scope="module")
def dynamics() -> PlanarDynamics:
    return PlanarDynamics.of(RobotModel().pinned(Support.HOOK_1))


def test_the_closed_form_is_the_pinocchio_model(dynamics):
    """With the URDF's damping and no armature the closed form is Pinocchio's ABA."""
    pinned = RobotModel(damping=True).pinned(Support.HOOK_1)
    p = parameter_matrix([JointParameters.urdf()])
    for x in np.random.default_rng(1).uniform(-3.0, 3.0, (20, 4)):
        ddq = np.array(dynamics.acceleration(x[:, None], 0.7, p))[:, 0]
        assert ddq == pytest.approx(pinned.forward_dynamics(x, 0.7)[2:], rel=1e-9, abs=1e-9)


def test_the_inertial_corrections_are_a_turned_and_scaled_first_moment(dynamics):
    """No correction is the 5-parameter model; turning link 2's first moment by d is the
    model evaluated at q2 + d except for link 2's (unchanged) inertia, so a state at
    dq = 0 sees link 2's gravity of q2 + d; a scale multiplies that gravity."""
    joints = JointParameters.urdf()
    x = np.array([[0.3], [-1.2], [0.0], [0.0]])
    five = np.array(dynamics.acceleration(x, 0.4, parameter_matrix([joints])))
    none = dict(NO_INERTIAL_CORRECTION)
    assert np.array(dynamics.acceleration(x, 0.4, parameter_matrix([joints], none))) == (
        pytest.approx(five, abs=1e-12)
    )
    turned = dict(none, link2_moment_turn_rad=0.1, link2_moment_scale=0.9)
    ddq = np.array(dynamics.acceleration(x, 0.4, parameter_matrix([joints], turned)))[:, 0]
    q = x[:2, 0]
    shifted = q + np.array([0.0, 0.1])
    g1_own = dynamics.gravity(q)[0] - dynamics.gravity(q)[1]
    g2 = 0.9 * dynamics.gravity(shifted)[1]
    h = 0.9 * (dynamics.a * np.cos(shifted[1]) + dynamics.b * np.sin(shifted[1]))
    m = np.array([[dynamics.m0 + 2 * h, dynamics.m1 + h], [dynamics.m1 + h, dynamics.m1]])
    rhs = np.array([-g1_own - g2, 0.4 - g2])  # URDF damping terms vanish at dq = 0
    assert ddq == pytest.approx(np.linalg.solve(m, rhs), rel=1e-9)


def test_the_replay_integrates_the_pinned_model(dynamics):
    """1 s of a swing under a sine torque: the RK4 replay and SciPy's solve_ivp on the
    Pinocchio model agree to 1e-5 rad (integration error only)."""
    t = np.arange(0.0, 1.0, 1.0 / 300.0)
    torque = 0.8 * np.sin(2.0 * np.pi * 1.3 * t)
    x0 = np.array([-0.56, -1.93, -0.45, 1.4])
    replay = Replay("sine", t, np.tile(x0, (t.size, 1)), torque)
    ours = simulate(replay, parameter_matrix([JointParameters.urdf()]), dynamics)[0]
    pinned = RobotModel(damping=True).pinned(Support.HOOK_1)

    def f(time_s, x):
        k = min(int(np.searchsorted(t, time_s, side="right")) - 1, t.size - 1)
        return pinned.forward_dynamics(x, torque[k])

    reference = solve_ivp(f, (0.0, t[-1]), x0, t_eval=t, rtol=1e-10, atol=1e-10, max_step=1e-3)
    assert np.max(np.abs(ours[:, :2] - reference.y[:2].T)) < 1e-5


@pytest.mark.slow
def test_differential_evolution_recovers_the_parameters_a_log_was_made_with(dynamics):
    """A 1.5 s swing made with known parameters: the fit brings the replay error from
    > 0.05 rad to < 5 mrad, finds the armature and torque scale within 5 % and the viscous
    terms within 10 %. (The Coulomb term is weakly seen over 1.5 s of fast motion: the
    measured fit finds 0.03 for 0.05 N m, so it is not asserted.)"""
    t = np.arange(0.0, 1.5, 1.0 / 300.0)
    torque = 1.2 * np.sin(2.0 * np.pi * 1.1 * t) + 0.4 * np.sin(2.0 * np.pi * 2.9 * t)
    x0 = np.array([-0.5, -1.9, -0.4, 1.4])
    made = simulate(
        Replay("made", t, np.tile(x0, (t.size, 1)), torque),
        parameter_matrix([FITTED_PARAMETERS]),
        dynamics,
    )[0]
    log = Replay("made", t, made, torque)
    result = identify([log], [], JointParameters.urdf(), FitOptions(population=6, generations=40))
    assert result.errors_before[0].rms_pos_rad > 0.05
    assert result.errors_after[0].rms_pos_rad < 0.005
    assert result.after.elbow_armature_kg_m2 == pytest.approx(0.006, rel=0.05)
    assert result.after.elbow_torque_scale == pytest.approx(1.1, rel=0.05)
    assert result.after.elbow_viscous_nms_rad == pytest.approx(0.08, rel=0.1)
    assert result.after.hook_bar_viscous_nms_rad == pytest.approx(0.03, rel=0.1)


@pytest.mark.slow
def test_differential_evolution_recovers_inertial_corrections(dynamics):
    """A 1.5 s swing made with link 2's first moment 8 % low and the support arm's gravity
    moment 5 % low: the fit with ``inertial=True`` brings the replay within 10 mrad and finds
    the support arm's scale within 2 %, link 2's within 5 % (measured: 0.948 and 0.898 after
    100 generations; 40 leave the replay at 25 mrad: link 2's moment trades against the
    armature and torque scale over one swing, as on the robot's logs, docs/fidelity.md)."""
    t = np.arange(0.0, 1.5, 1.0 / 300.0)
    torque = 1.2 * np.sin(2.0 * np.pi * 1.1 * t) + 0.4 * np.sin(2.0 * np.pi * 2.9 * t)
    x0 = np.array([-0.5, -1.9, -0.4, 1.4])
    made_with = dict(NO_INERTIAL_CORRECTION, link2_moment_scale=0.92, link1_moment_scale=0.95)
    made = simulate(
        Replay("made", t, np.tile(x0, (t.size, 1)), torque),
        parameter_matrix([FITTED_PARAMETERS], made_with),
        dynamics,
    )[0]
    result = identify(
        [Replay("made", t, made, torque)],
        [],
        FITTED_PARAMETERS,
        FitOptions(population=6, generations=100),
        inertial=True,
    )
    assert result.errors_after[0].rms_pos_rad < 0.01
    assert result.inertial_after["link2_moment_scale"] == pytest.approx(0.92, rel=0.05)
    assert result.inertial_after["link1_moment_scale"] == pytest.approx(0.95, rel=0.02)


def test_replays_start_at_the_logged_state_at_the_release_switch(upstream_dir):
    log = read_log(upstream_dir / "hardware" / "BF_pd_5x.csv")
    replay = replay_of_swing(log)
    switch = int(np.flatnonzero(log.swing == 0)[0]) - 1  # the last BR sample
    assert replay.x0 == pytest.approx(log.x[switch], abs=0.0)
    assert replay.time_s[0] == 0.0 and replay.time_s[-1] == pytest.approx(1.95, abs=0.01)
    # the kick's 2.3 N m, measured at the switch, acted before it: the gap to the first swing
    # sample gets that sample's measured torque (0 N m: the swing's first command)
    assert log.torque_nm[switch] > 2.0 and replay.torque_nm[0] == log.torque_nm[switch + 1] == 0.0
    assert replay.torque_nm[:-1] == pytest.approx(
        log.torque_nm[switch + 1 : switch + replay.time_s.size], abs=0.0
    )
    # the older FB log runs its FR kick with an all-zero plan: the replay starts after it
    fb = replay_of_swing(read_log(upstream_dir / "hardware" / "FB_pd_1x_.csv"))
    assert fb.x0[1] == pytest.approx(2.2, abs=0.05) and abs(fb.x0[3]) > 4.0
    # a swing from rest (ZB) starts at its first sample
    zb_log = read_log(upstream_dir / "hardware" / "ZB_pd_1x.csv")
    assert replay_of_swing(zb_log).x0 == pytest.approx(zb_log.x[0], abs=0.0)


def test_each_interval_gets_the_torque_measured_at_its_end():
    assert interval_torques(np.array([2.5, 0.0, 0.4, -1.0])) == pytest.approx(
        [0.0, 0.4, -1.0, -1.0]
    )


def test_the_scene_takes_the_parameters_and_agrees_with_the_pinned_replay(upstream_dir, dynamics):
    """The first 0.4 s of the 5x log in the contact scene and in the pinned model, with the
    same armature, friction and torque scale: within 0.02 rad (the seated hook's clearance
    and contact softness are the difference)."""
    replay = replay_of_swing(read_log(upstream_dir / "hardware" / "BF_pd_5x.csv"))
    keep = replay.time_s <= 0.4
    short = Replay("short", replay.time_s[keep], replay.x[keep], replay.torque_nm[keep])
    scene = simulate_in_scene(short, FITTED_PARAMETERS)
    pinned = simulate(short, parameter_matrix([FITTED_PARAMETERS]), dynamics)[0]
    assert np.max(np.abs(scene[:, :2] - pinned[:, :2])) < 0.02
    urdf = simulate(short, parameter_matrix([JointParameters.urdf()]), dynamics)[0]
    # and the parameters matter there: the URDF's replay is further away than that
    assert np.max(np.abs(urdf[:, :2] - pinned[:, :2])) > 0.02


def test_sysid_cli_fits_validates_writes_and_plots(upstream_dir, tmp_path, capsys):
    hw = upstream_dir / "hardware"
    out = tmp_path / "identified.yaml"
    args = ["sysid", str(hw / "BF_pd_5x.csv"), "--hold-out", str(hw / "BF_tvlqr_1x.csv")]
    budget = ["--population", "3", "--generations", "2", "--json"]
    assert main([*args, *budget, "--write", str(out), "--plots", str(tmp_path)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["fitted_logs"] == ["BF_pd_5x"] and result["held_out_logs"] == ["BF_tvlqr_1x"]
    stored = load_identified(out)
    assert stored.joints == JointParameters(**result["after"])
    assert stored.inertial == load_identified().inertial  # the option is kept
    assert "BF_pd_5x" in stored.sources["elbow_armature_kg_m2"]
    assert (tmp_path / "sysid_BF_tvlqr_1x.png").stat().st_size > 10_000
    fitted = result["errors_after"]["BF_pd_5x"]["rms_pos_rad"]
    assert fitted < result["errors_before"]["BF_pd_5x"]["rms_pos_rad"]


def test_bad_input_is_a_one_line_error(tmp_path, capsys):
    log = tmp_path / "log.csv"
    log.write_text("meas_time,x\n0,1\n", encoding="utf-8")
    assert main(["sysid", str(log)]) == 2
    assert main(["sysid", str(log), "--generations", "0"]) == 2
    assert main(["sysid", str(log), "--inertial", "--write", str(tmp_path / "p.yaml")]) == 2
    assert main(["sysid", str(log), "--arms", "--write", str(tmp_path / "p.yaml")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 4 and "--generations" in err and "--inertial" in err
    assert "--arms" in err
    assert not (tmp_path / "p.yaml").exists()


@pytest.mark.slow
def test_the_shipped_parameters_replay_the_robot_better_than_the_urdf(upstream_dir, dynamics):
    """Every shared log's first swing: the identified parameters' RMS error is below the
    URDF's (the numbers are in docs/fidelity.md)."""
    shipped = load_identified().joints
    for name in ("BF_pd_5x", "BF_tvlqr_1x", "ZB_pd_1x", "ZF_pd_1x", "FB_pd_1x_"):
        replay = replay_of_swing(read_log(upstream_dir / "hardware" / f"{name}.csv"))
        p = parameter_matrix([JointParameters.urdf(), shipped])
        urdf, identified = trajectory_error(replay, simulate(replay, p, dynamics))[0]
        assert identified < urdf, name


def test_the_inertial_options_joints_replay_the_bf_swings_within_test_1(upstream_dir):
    """The option's joints were refitted by the replays on the option's arms (docs/fidelity.md):
    on that model the BF swings meet issue 15's Test 1, fitted (<= 0.10 rad) and held out
    (<= 0.15 rad)."""
    shipped = load_identified()
    option = PlanarDynamics.of(RobotModel(inertial=shipped.inertial).pinned(Support.HOOK_1))
    p = parameter_matrix([shipped.inertial_joints])
    for name, bound_rad in (("BF_pd_5x", 0.10), ("BF_tvlqr_1x", 0.15)):
        replay = replay_of_swing(read_log(upstream_dir / "hardware" / f"{name}.csv"))
        rms_pos_rad = trajectory_error(replay, simulate(replay, p, option))[0][0]
        assert rms_pos_rad <= bound_rad, name


@pytest.fixture(scope="module")
def option():
    """The inertial option's arms (their pinned closed form) and joints."""
    shipped = load_identified()
    arms = PlanarDynamics.of(RobotModel(inertial=shipped.inertial).pinned(Support.HOOK_1))
    return arms, shipped.inertial_joints


def test_the_zf_replay_departs_at_the_elbow_s_whip_and_nowhere_else(upstream_dir, option):
    """ZF_pd_1x's whole-swing RMS (0.51 rad on the option) is one phase: restarted from the
    log every 0.25 s, the 1 s replays that start before the elbow's whip through the bottom
    at 10 rad/s (1.9-2.1 s, up to 20 degrees from inverted at 2.46 s) stay within issue 15's
    held-out 0.15 rad, and the worst window is the one spanning it (measured 0.46 rad at
    1.75 s; docs/fidelity.md, Test 1)."""
    arms, joints = option
    replay = replay_of_swing(read_log(upstream_dir / "hardware" / "ZF_pd_1x.csv"))
    windows = window_errors(replay, joints, arms)
    assert [w.start_s for w in windows][:3] == pytest.approx([0.0, 0.25, 0.5])
    before = [w.rms_pos_rad for w in windows if w.start_s < 1.5]
    assert len(before) == 6 and max(before) <= 0.15
    worst = max(windows, key=lambda w: w.rms_pos_rad)
    assert 1.5 <= worst.start_s <= 2.0 and worst.rms_pos_rad > 0.3


def test_every_second_of_the_bf_replay_meets_test_1_on_the_option(upstream_dir, option):
    """Restarted from the log, each 1 s of BF_pd_5x's first swing replays within 0.10 rad
    on the option (measured 0.047-0.071): no phase of the fitted BF swing departs."""
    arms, joints = option
    replay = replay_of_swing(read_log(upstream_dir / "hardware" / "BF_pd_5x.csv"))
    windows = window_errors(replay, joints, arms)
    assert len(windows) == 4 and max(w.rms_pos_rad for w in windows) <= 0.10
