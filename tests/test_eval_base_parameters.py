"""The inverse-dynamics regression (``eval/base_parameters.py``): its regressor is the
pinned model's inverse dynamics, its least squares recovers known parameters from noisy
simulated swings, and on the robot's logs it predicts held-out torques better than the URDF."""

from __future__ import annotations

import json
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from acromonk_bt.cli import main
from acromonk_bt.eval import base_parameters as bp
from acromonk_bt.identified import ArmInertials, load_identified
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import default_urdf
from acromonk_bt.sim.scene import Scene, SceneConfig

LOGS_FIT = ("BF_pd_5x", "ZB_pd_1x", "FB_pd_1x_")
LOGS_HELD = ("BF_tvlqr_1x", "ZF_pd_1x")


@pytest.fixture(scope="module")
def regressor() -> bp.Regressor:
    return bp.Regressor(RobotModel(damping=True))


@pytest.fixture(scope="module")
def lopsided_urdf(tmp_path_factory) -> Path:
    """The robot with hook_2 mounted 20 mm nearer the elbow and 5 mm off the line: the
    re-rooted chain's frames then differ from hook_1's (the measured robot is symmetric)."""
    text = default_urdf().read_text(encoding="utf-8")
    mount = '<origin xyz="-0.0221 0.31401 -0.02" rpy="0 0 0"/>'
    assert text.count(mount) == 1
    path = tmp_path_factory.mktemp("urdf") / "lopsided.urdf"
    path.write_text(text.replace(mount, '<origin xyz="-0.0221 0.29401 -0.025" rpy="0 0 0"/>'))
    return path


@pytest.mark.parametrize("support", list(Support))
@pytest.mark.parametrize("robot", ["measured", "lopsided"])
def test_the_regressor_is_the_pinned_model_s_inverse_dynamics(support, robot, lopsided_urdf):
    """Y theta_URDF = PinnedModel.inverse_dynamics (RNEA with the URDF's dampings) to 1e-9
    N m on random states, from either hook, also for a robot whose hooks differ: the
    regression and the models share conventions."""
    model = RobotModel(lopsided_urdf if robot == "lopsided" else None, damping=True)
    regressor = bp.Regressor(model)
    rng = np.random.default_rng(3)
    q, dq, ddq = (
        rng.uniform(-3, 3, (30, 2)),
        rng.uniform(-6, 6, (30, 2)),
        rng.uniform(-30, 30, (30, 2)),
    )
    theta = regressor.urdf_theta()
    pinned = model.pinned(support)
    expected = np.array([pinned.inverse_dynamics(*row) for row in zip(q, dq, ddq, strict=True)])
    assert np.max(np.abs(regressor.rows(support, q, dq, ddq) @ theta - expected)) < 1e-9
    energy = np.array([pinned.total_energy(np.r_[a, b]) for a, b in zip(q, dq, strict=True)])
    assert np.max(np.abs(regressor.energy(support, q, dq) @ theta - energy)) < 1e-9


def _truth(regressor: bp.Regressor) -> np.ndarray:
    """The URDF's arms changed by 5-20 % (arm 2's mass kept: the fit's convention), and
    losses and an armature of the robot's size."""
    theta = regressor.urdf_theta() * np.r_[1.0, 0.9, 1.0, 0.95, 1.0, 1.1, 1.0, 1.15, 0, 0, 0, 0]
    theta[8:] = [0.005, 0.03, 0.02, 0.1]
    return theta


def _simulated_swing(regressor: bp.Regressor, theta: np.ndarray, support: Support, seed: int):
    """3 s of a swing-like motion (the elbow driven between -1.9 and +1.8 rad at 0.5 Hz by
    a PD, +-1.5 N m) of the robot ``theta`` describes, RK4 at 600 Hz, sampled at 300 Hz with
    the robot's noise: 2 mrad on angles, 0.03 rad/s on rates, 0.03 N m on the torque,
    which is measured at the end of the interval it acted over (as the motor reports it)."""
    rng = np.random.default_rng(seed)
    pinned = RobotModel(inertial=ArmInertials(*theta[:8])).pinned(support)
    armature = np.diag([0.0, theta[8]])

    def accel(x: np.ndarray, u: float) -> np.ndarray:
        q, dq = x[:2], x[2:]
        losses = np.array(
            [theta[9] * dq[0], theta[10] * dq[1] + theta[11] * math.tanh(dq[1] / 0.05)]
        )
        bias = pinned.inverse_dynamics(q, dq, np.zeros(2))
        return np.linalg.solve(pinned.mass_matrix(q) + armature, [0.0, u] - bias - losses)

    dt, x, rows, phase = 1.0 / 600.0, np.array([-0.5, -1.9, 0.0, 0.0]), [], rng.uniform(0, 1)
    for k in range(1800):
        target = -1.9 * math.cos(math.pi * k * dt + phase)
        u = float(np.clip(4.0 * (target - x[1]) - 0.3 * x[3], -3.0, 3.0))
        if k % 2 == 0:
            rows.append((k * dt, *x, u))

        def f(state: np.ndarray, u: float = u) -> np.ndarray:
            return np.r_[state[2:], accel(state, u)]

        k1 = f(x)
        k2 = f(x + 0.5 * dt * k1)
        k3 = f(x + 0.5 * dt * k2)
        k4 = f(x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    table = np.array(rows)
    time_s, states, u = table[:, 0], table[:, 1:5], table[:, 5]
    states = states + rng.normal(0, [0.002, 0.002, 0.03, 0.03], states.shape)
    measured = np.r_[u[1:], u[-1]] + rng.normal(0, 0.03, u.shape)
    grid, xs, ddq, us = bp.smoothed(time_s, states, measured, bp.CUTOFF_HZ)
    keep = (grid > bp.TRIM_S) & (grid < grid[-1] - bp.TRIM_S)
    return bp.SwingData(
        "sim", seed, support, grid[keep], xs[keep, :2], xs[keep, 2:], ddq[keep], us[keep]
    )


def test_least_squares_recovers_known_parameters_from_noisy_swings(regressor):
    """Two noisy simulated swings from each hook: the arms' gravity moments and inertias
    within 6 % and the total mass within 6 % (it rests on the difference of the two
    supports). Measured over two seed sets: every parameter comes back 0-5 % low (the 8 Hz
    filter's smoothing of a nonlinear equation and the noise in ddq shrink them alike,
    which at a fixed total mass reads as a torque scale a few % high). The armature within
    0.0015 kg m^2 (a third of the qdd100's), the losses within 0.01 N m s/rad and 0.03 N m."""
    theta = _truth(regressor)
    swings = [
        _simulated_swing(regressor, theta, support, seed)
        for seed, support in enumerate([Support.HOOK_1, Support.HOOK_2] * 2)
    ]
    result = bp.fit(regressor, swings)
    found = result.theta
    elbow = regressor.robot.pinned(Support.HOOK_1).model.jointPlacements[2].translation[1:]

    def support_moment(t: np.ndarray) -> float:
        """The support arm's gravity moment hanging from hook_1: arm 1's and arm 2's mass
        at the elbow."""
        return float(np.hypot(t[1] + t[4] * elbow[0], t[2] + t[4] * elbow[1]))

    assert support_moment(found) == pytest.approx(support_moment(theta), rel=0.06)
    assert np.hypot(*found[5:7]) == pytest.approx(np.hypot(*theta[5:7]), rel=0.06)
    assert found[3] == pytest.approx(theta[3], rel=0.06)
    assert found[7] == pytest.approx(theta[7], rel=0.06)
    assert found[0] + found[4] == pytest.approx(theta[0] + theta[4], rel=0.06)
    assert found[8] == pytest.approx(theta[8], abs=0.0015)
    assert found[9:11] == pytest.approx(theta[9:11], abs=0.01)
    assert found[11] == pytest.approx(theta[11], abs=0.03)
    assert not result.constrained
    assert result.condition_number < 100.0  # the one null direction (the elbow's point mass) held


def test_inertial_option_moves_the_models_and_the_scene_alike():
    """RobotModel(inertial=) given the URDF's own arms is the URDF's model; given other arms,
    MuJoCo's scene (its pitch/elbow block of the mass matrix and its gravity, hanging from
    hook_1) is the pinned Pinocchio model's to 1e-9."""
    plain = RobotModel()
    theta = bp.Regressor(plain).urdf_theta()
    same = RobotModel(inertial=ArmInertials(*theta[:8]))
    q = np.array([0.4, -1.2])
    for support in Support:
        assert np.allclose(
            same.pinned(support).mass_matrix(q), plain.pinned(support).mass_matrix(q), atol=1e-12
        )
    arms = ArmInertials(*(theta[:8] * np.r_[1, 0.9, 1, 0.95, 1, 1.1, 1, 1.15]))
    changed = RobotModel(inertial=arms).pinned(Support.HOOK_1)
    scene = Scene(SceneConfig(inertial=arms))
    data = scene.new_data()
    scene.set_pinned_state(data, np.r_[q, 0.0, 0.0], Support.HOOK_1, np.zeros(2))
    full = np.zeros((scene.model.nv, scene.model.nv))
    mujoco.mj_fullM(scene.model, data, full)
    dofs = [scene.dof_adr["pitch"], scene.dof_adr["elbow"]]
    assert np.allclose(full[np.ix_(dofs, dofs)], changed.mass_matrix(q), atol=1e-9)
    assert np.allclose(data.qfrc_bias[dofs], changed.gravity(q), atol=1e-9)  # at rest: g(q)
    assert not np.allclose(changed.mass_matrix(q), plain.pinned().mass_matrix(q), atol=1e-4)


@pytest.fixture(scope="module")
def logged(upstream_dir: Path, regressor):
    sensors = load_identified().sensors
    hardware = upstream_dir / "hardware"
    fit_on = bp.read_swings([hardware / f"{n}.csv" for n in LOGS_FIT], sensors)
    held = bp.read_swings([hardware / f"{n}.csv" for n in LOGS_HELD], sensors)
    return fit_on, held, bp.fit(regressor, fit_on)


def test_the_logs_hang_from_both_hooks_and_identify_a_physical_robot(logged):
    """BF_pd_5x's even swings hang from hook_2; with them the total mass is identified
    (torque scale at the URDF's weighed mass known to +-0.15), unconstrained and physical."""
    fit_on, _, result = logged
    assert {s.support for s in fit_on} == set(Support)
    assert not result.constrained and np.all(bp.consistency(result.theta) >= 0.0)
    assert result.condition_number < 100.0
    scaled = bp.normalize(bp.Regressor(RobotModel(damping=True)), result)
    assert scaled.torque_scale_jackknife_se < 0.15


def test_the_identified_parameters_predict_held_out_torques_better_than_the_urdf(logged, regressor):
    """On the logs the fit did not use, the elbow torque the identified parameters predict
    from the measured motion is off by at most 60 % of the URDF's error (measured 0.11 / 0.08
    against 0.23 / 0.23 N m), and the energy balance closes to within 0.7 J (URDF: 0.8-3.3 J)."""
    _, held, result = logged
    scaled = bp.normalize(regressor, result)
    before = bp.check(regressor, held, regressor.urdf_theta())
    after = bp.check(regressor, held, scaled.theta, scaled.torque_scale)
    for b, a in zip(before, after, strict=True):
        assert a.rms_elbow_nm < 0.6 * b.rms_elbow_nm, a.name
        assert abs(a.energy_change_j - a.work_less_losses_j) < 0.7, a.name
        assert abs(a.energy_change_j - a.work_less_losses_j) < abs(
            b.energy_change_j - b.work_less_losses_j
        )


def test_the_cli_reports_writes_and_plots(upstream_dir, tmp_path, capsys):
    """``acromonk sysid --base-parameters``: JSON with the URDF beside the fit and both
    standard errors, the option written beside the start file's joints, the torque figure."""
    hw = upstream_dir / "hardware"
    out = tmp_path / "identified.yaml"
    args = ["sysid", "--base-parameters", str(hw / "BF_pd_5x.csv")]
    args += ["--hold-out", str(hw / "BF_tvlqr_1x.csv"), "--json"]
    assert main([*args, "--write", str(out), "--plots", str(tmp_path)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert len(result["fitted_swings"]) == 5 and result["held_out_swings"] == ["BF_tvlqr_1x#1"]
    armature = result["parameters"]["elbow_armature_kg_m2"]
    assert armature["urdf"] == 0.0 and armature["formal_se"] > 0 and armature["jackknife_se"] > 0
    stored = load_identified(out)
    assert stored.joints == load_identified().joints  # the default joints are kept
    assert stored.inertial.arm1_moment_y_kg_m == pytest.approx(
        result["parameters"]["arm1_moment_y_kg_m"]["fit"]
    )
    assert stored.inertial_joints.elbow_torque_scale == pytest.approx(result["torque_scale"])
    assert (tmp_path / "base_parameters_torque.png").stat().st_size > 10_000


def test_bad_input_is_a_one_line_error(tmp_path, capsys):
    log = tmp_path / "log.csv"
    log.write_text("meas_time,x\n0,1\n", encoding="utf-8")
    assert main(["sysid", "--base-parameters", str(tmp_path / "absent.csv")]) == 2
    assert main(["sysid", "--base-parameters", str(log)]) == 2
    assert main(["sysid", "--base-parameters", str(log), "--scene"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 3 and "absent.csv" in err and "--scene" in err
