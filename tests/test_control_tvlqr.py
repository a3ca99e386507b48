"""TVLQR: the Riccati solution checked against the algebraic one and its own ODE, the gain
cache, closed-loop decay versus open loop, and the closest-point lookup."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from control_support import X_BR0, feasible_plan
from scipy.integrate import solve_ivp

from acromonk_bt.control import gain_store, tvlqr
from acromonk_bt.control.feedforward import FeedforwardController
from acromonk_bt.control.rollout import rollout
from acromonk_bt.control.schedule import DEFAULT_SCHEDULE_PERIOD_S, sampled_plan
from acromonk_bt.control.tvlqr import TVLQRController, TVLQRWeights, compute_gains
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.trajectory import Trajectory


@pytest.fixture(scope="module")
def robot():
    return RobotModel()


@pytest.fixture(scope="module", params=list(Support), ids=lambda s: s.value)
def model(robot, request):
    return robot.pinned(request.param)


@pytest.fixture(scope="module")
def plan(model):
    return feasible_plan(model, X_BR0, duration_s=1.0)


@pytest.fixture(scope="module")
def gains(model, plan):
    return compute_gains(model, plan)


def test_long_horizon_at_the_hanging_rest_converges_to_the_algebraic_riccati(robot):
    # hook_1 only: hanging from hook_2 the slowest closed-loop mode decays at 0.045/s, which
    # would need a ~200 s horizon; the same code serves both supports.
    model = robot.pinned(Support.HOOK_1)
    weights = TVLQRWeights(q_diag=(1.0, 1.0, 1.0, 1.0), qf_diag=(0.0, 0.0, 0.0, 0.0), r=1.0)
    rest = Trajectory([0.0, 30.0], np.zeros((2, 4)), np.zeros(2))
    g = compute_gains(model, rest, weights, period_s=1.0)
    a, b = model.linearize(np.zeros(4), 0.0)
    p = scipy.linalg.solve_continuous_are(a, b, np.eye(4), np.eye(1))
    # the slowest closed-loop mode decays at ~0.14/s, so 30 s leave ~1e-4 of the transient
    np.testing.assert_allclose(g.s[0], p, atol=1e-3 * np.abs(p).max())
    np.testing.assert_allclose(g.k[0], (b.T @ p)[0], atol=1e-3 * np.abs(b.T @ p).max())


def test_gains_end_at_qf_and_stay_symmetric_positive_definite(model, plan, gains):
    w = TVLQRWeights()
    np.testing.assert_allclose(gains.s[-1], np.diag(w.qf_diag), atol=1e-9)
    _, b_end = model.linearize(plan.xf, plan.u_nm[-1])
    np.testing.assert_allclose(gains.k[-1], (b_end.T @ np.diag(w.qf_diag))[0] / w.r, atol=1e-9)
    np.testing.assert_allclose(gains.s, np.transpose(gains.s, (0, 2, 1)), atol=1e-9)
    assert np.linalg.eigvalsh(gains.s[:-1]).min() > 0.0


def test_cost_to_go_satisfies_the_riccati_equation_along_the_plan(model, plan, gains):
    w = TVLQRWeights()
    q, r = np.diag(w.q_diag), w.r
    h = gains.times_s[1] - gains.times_s[0]
    for i in (100, 400, 750):
        a, b = model.linearize(gains.x_ref[i], gains.u_ref[i])
        s = gains.s[i]
        rhs = -(q - s @ b @ b.T @ s / r + s @ a + a.T @ s)
        central = (gains.s[i + 1] - gains.s[i - 1]) / (2.0 * h)
        np.testing.assert_allclose(central, rhs, atol=2e-3 * np.abs(rhs).max())


def _scipy_gains(model, plan, rtol, atol):
    """K on the gains' grid from SciPy's adaptive RK45 on the Riccati form, linearizing with
    Pinocchio: the solver compute_gains used before its fixed-step Hamiltonian sweep."""
    w = TVLQRWeights()
    q, r_inv = np.diag(w.q_diag), 1.0 / w.r

    def riccati(t_s, s_flat):
        a, b = model.linearize(plan.state(t_s), plan.input(t_s))
        s = s_flat.reshape(4, 4)
        sb = s @ b
        ds = -(q - r_inv * (sb @ sb.T) + s @ a + a.T @ s)
        return (0.5 * (ds + ds.T)).ravel()

    end = plan.duration_s
    solution = solve_ivp(
        riccati, (end, 0.0), np.diag(w.qf_diag).ravel(), dense_output=True, rtol=rtol, atol=atol
    )
    times, x_ref, u_ref = sampled_plan(plan, DEFAULT_SCHEDULE_PERIOD_S)
    s = solution.sol(times).T.reshape(-1, 4, 4)
    b = np.array([model.linearize(x, u)[1][:, 0] for x, u in zip(x_ref, u_ref, strict=True)])
    return r_inv * np.einsum("mi,mij->mj", b, s)


def test_gains_match_a_tight_adaptive_solve_and_the_solver_they_replaced(model, plan, gains):
    # K relative to its largest entry: the sweep's 1 ms RK4 steps are 2e-8 (hook_1) and
    # 9e-8 (hook_2) from a tight adaptive solve, SciPy's RK45 at the old rtol 1e-6 5e-7 and
    # 9e-7 (on forward_5x's 4 s ZF plan, hook_1: 4e-7 and 1e-5); ten times that is allowed
    reference = _scipy_gains(model, plan, rtol=1e-11, atol=1e-13)
    scale = np.abs(reference).max()
    np.testing.assert_allclose(gains.k, reference, atol=1e-6 * scale)
    before = _scipy_gains(model, plan, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(gains.k, before, atol=1e-5 * scale)


def test_gains_are_cached_per_model_plan_content_and_weights(model, plan, monkeypatch, tmp_path):
    calls = []
    real = tvlqr.compute_gains
    monkeypatch.setattr(tvlqr, "compute_gains", lambda *a: calls.append(1) or real(*a))
    monkeypatch.setattr(tvlqr, "_GAIN_CACHE", type(tvlqr._GAIN_CACHE)())
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))  # nothing on disk yet
    first = TVLQRController(model)
    first.reset(plan)
    first.reset(plan)
    TVLQRController(model).reset(plan)
    plan.to_csv(tmp_path / "plan.csv")
    reloaded = Trajectory(plan.time_s, plan.x, plan.u_nm, plan.xdot)
    TVLQRController(model).reset(reloaded)
    assert len(calls) == 1
    TVLQRController(model, TVLQRWeights(r=1.0)).reset(plan)
    assert len(calls) == 2


def test_gains_on_disk_are_reused_and_a_bad_file_is_recomputed(
    model, plan, monkeypatch, tmp_path, caplog
):
    """A second run (empty memory cache) loads the schedule the first one wrote, bit for
    bit, in the user's cache dir; a truncated, foreign or corrupted file is ignored with a
    warning, recomputed and replaced; another model (damped) has its own file."""
    calls = []
    real = tvlqr.compute_gains
    monkeypatch.setattr(tvlqr, "compute_gains", lambda *a: calls.append(1) or real(*a))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    folder = tmp_path / "acromonk_bt" / "tvlqr"

    def fresh_run() -> TVLQRController:
        monkeypatch.setattr(tvlqr, "_GAIN_CACHE", type(tvlqr._GAIN_CACHE)())
        controller = TVLQRController(model)
        controller.reset(plan)
        return controller

    first = fresh_run()
    (path,) = folder.glob("*.npz")
    second = fresh_run()
    assert len(calls) == 1
    for name in ("times_s", "k", "s", "x_ref", "u_ref"):
        np.testing.assert_array_equal(getattr(second.gains, name), getattr(first.gains, name))
    good = path.read_bytes()
    with np.load(path) as stored:
        arrays = {name: stored[name] for name in stored.files}
    nan_k = {**arrays, "k": np.full_like(arrays["k"], np.nan)}
    for bad in (good[: len(good) // 2], b"not a zip file", None, nan_k):
        if isinstance(bad, dict):
            np.savez(path, **bad)
        elif bad is None:
            np.savez(path, **{**arrays, "key": np.array("another key")})
        else:
            path.write_bytes(bad)
        caplog.clear()
        with caplog.at_level("WARNING", logger="acromonk_bt.user_cache"):
            again = fresh_run()
        assert "ignoring the TVLQR cache file" in caplog.text
        np.testing.assert_array_equal(again.gains.k, first.gains.k)
        rewritten = gain_store.load_schedule(path.stem)  # recomputed and written again
        assert rewritten is not None
        np.testing.assert_array_equal(rewritten["k"], first.gains.k)
    assert len(calls) == 5
    damped = RobotModel(damping=True).pinned(model.support)
    monkeypatch.setattr(tvlqr, "_GAIN_CACHE", type(tvlqr._GAIN_CACHE)())
    TVLQRController(damped).reset(plan)
    assert len(list(folder.glob("*.npz"))) == 2 and len(calls) == 6


@pytest.mark.parametrize("offset", [[0.1, 0, 0, 0], [0, 0.1, 0, 0]], ids=["q1", "q2"])
def test_error_from_an_initial_offset_decays_faster_than_open_loop(model, plan, offset):
    x0 = plan.x0 + np.array(offset)
    runs = {
        "tvlqr": rollout(TVLQRController(model), model, plan, x0),
        "open loop": rollout(FeedforwardController(), model, plan, x0),
    }
    ref = np.array([plan.state(t) for t in runs["tvlqr"].time_s])
    error = {k: np.linalg.norm((r.x - ref)[:, :2], axis=1) for k, r in runs.items()}
    second_half = runs["tvlqr"].time_s >= 0.5
    assert error["tvlqr"][-1] < 0.1
    # the paper's Q barely weights q1 (0.01), so a shoulder offset is corrected slowly
    # but still far better than not at all; an elbow offset is gone within 0.3 s
    assert error["tvlqr"][second_half].mean() < 0.7 * error["open loop"][second_half].mean()
    if offset[1]:
        assert error["tvlqr"][runs["tvlqr"].time_s >= 0.3].max() < 0.02


def test_closest_point_lookup_follows_a_swing_that_started_late(model, plan):
    late_s = 0.15
    x0 = plan.state(late_s)
    rms = {}
    for window in (None, 0.1):
        controller = TVLQRController(model, closest_point_window_s=window)
        run = rollout(controller, model, plan, x0, duration_s=plan.duration_s - late_s)
        ref = np.array([plan.state(t + late_s) for t in run.time_s])
        rms[window] = np.sqrt(np.mean((run.x - ref)[:, :2] ** 2))
        if window is not None:
            assert controller.time_shift_s == pytest.approx(late_s, abs=0.01)
            # the next swing on the same plan starts unshifted, with the same gains object
            gains_before = controller.gains
            controller.reset(plan)
            assert controller.time_shift_s == 0.0 and controller.gains is gains_before
    # clock-indexed, it chases a plan 0.15 s ahead of it; matched, it rides the plan
    assert rms[0.1] < 0.1 * rms[None]


def test_bad_weights_are_refused():
    with pytest.raises(ValueError, match="q_diag"):
        TVLQRWeights(q_diag=(1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="r = 0"):
        TVLQRWeights(r=0.0)
    with pytest.raises(ValueError, match="closest_point_window_s"):
        TVLQRController(RobotModel().pinned(), closest_point_window_s=-0.1)


def test_the_gain_cache_tells_the_identified_joints_from_the_urdf_s():
    """A schedule cached for the URDF's robot is never read for the base-parameters option,
    nor for the option's arms without its joints: the elbow's armature and torque scale are
    in the model's digest (the URDF robot's digest is unchanged by them: it has neither)."""
    from dataclasses import replace

    from acromonk_bt.control.gain_store import model_digest
    from acromonk_bt.identified import base_parameters_option

    arms, joints = base_parameters_option()
    digests = {
        model_digest(robot.pinned(Support.HOOK_1))
        for robot in (
            RobotModel(),
            RobotModel(inertial=arms),
            RobotModel(inertial=arms, joints=joints),
            RobotModel(inertial=arms, joints=replace(joints, elbow_torque_scale=1.0)),
            RobotModel(inertial=arms, joints=replace(joints, elbow_armature_kg_m2=0.0)),
        )
    }
    assert len(digests) == 5
