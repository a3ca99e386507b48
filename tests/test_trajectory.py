"""Trajectory: cubic Hermite state, linear input, clamping, CSV round trip, authors' format."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from acromonk_bt.errors import UsageError
from acromonk_bt.resources import resource_path
from acromonk_bt.trajectory import CSV_COLUMNS, InvalidTrajectoryError, Trajectory


def _cubic(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A cubic in each state column, and its exact derivative."""
    c = np.array([[0.3, -1.0, 2.0, 0.5], [1.0, 0.2, -0.7, 3.0], [-0.5, 0.4, 0.1, -2.0]])
    x = np.column_stack([c[0, i] * t**3 + c[1, i] * t**2 + c[2, i] * t + 0.1 * i for i in range(4)])
    dx = np.column_stack([3 * c[0, i] * t**2 + 2 * c[1, i] * t + c[2, i] for i in range(4)])
    return x, dx


def _plan(n: int = 9, duration_s: float = 1.6) -> Trajectory:
    t = np.sort(np.random.default_rng(0).uniform(0.0, duration_s, n))
    t[0], t[-1] = 0.0, duration_s
    x, dx = _cubic(t)
    return Trajectory(t, x, np.sin(3.0 * t), dx)


def test_hermite_state_is_exact_for_cubics():
    plan = _plan()
    for t in np.random.default_rng(1).uniform(0.0, plan.duration_s, 50):
        x, dx = _cubic(np.array([t]))
        np.testing.assert_allclose(plan.state(t), x[0], atol=1e-12)
        np.testing.assert_allclose(plan.state_derivative(t), dx[0], atol=1e-11)


def test_samples_input_and_clamping():
    plan = _plan()
    for k, t in enumerate(plan.time_s):
        np.testing.assert_allclose(plan.state(t), plan.x[k], atol=1e-12)
        assert plan.input(t) == pytest.approx(plan.u_nm[k], abs=1e-12)
    t0, t1 = plan.time_s[2], plan.time_s[3]
    mid = 0.25 * t0 + 0.75 * t1
    assert plan.input(mid) == pytest.approx(0.25 * plan.u_nm[2] + 0.75 * plan.u_nm[3])
    np.testing.assert_array_equal(plan.state(-1.0), plan.x0)
    np.testing.assert_array_equal(plan.state(plan.duration_s + 1.0), plan.xf)
    assert plan.input(-1.0) == plan.u_nm[0] and plan.input(99.0) == plan.u_nm[-1]
    np.testing.assert_array_equal(plan.state_derivative(99.0), np.zeros(4))


def test_default_slopes_and_time_shift():
    t = np.linspace(5.0, 6.0, 101)  # starts at 5 s: shifted to 0
    x = np.column_stack([np.sin(t), np.cos(t), np.cos(t), -np.sin(t)])
    plan = Trajectory(t, x, np.zeros_like(t))
    assert plan.time_s[0] == 0.0 and plan.duration_s == pytest.approx(1.0)
    np.testing.assert_array_equal(plan.xdot[:, :2], x[:, 2:])  # positions: the dq columns
    np.testing.assert_allclose(plan.xdot[1:-1, 2], -np.sin(t[1:-1]), atol=1e-4)
    expected = [np.sin(5.505), np.cos(5.505), np.cos(5.505), -np.sin(5.505)]
    np.testing.assert_allclose(plan.state(0.505), expected, atol=1e-6)


@pytest.mark.parametrize(
    ("time_s", "x", "u", "match"),
    [
        ([0.0], np.zeros((1, 4)), [0.0], "at least 2"),
        ([0.0, 1.0], np.zeros((2, 3)), [0.0, 0.0], "4 columns"),
        ([0.0, 1.0], np.zeros((2, 4)), [0.0], "2 times"),
        ([0.0, 1.0, 1.0], np.zeros((3, 4)), [0.0] * 3, "does not increase at sample 2"),
        ([0.0, 1.0], [[0.0, np.nan, 0, 0], [0, 0, 0, 0]], [0.0, 0.0], "state contains NaN"),
    ],
)
def test_invalid_trajectories(time_s, x, u, match):
    with pytest.raises(InvalidTrajectoryError, match=match):
        Trajectory(np.asarray(time_s), np.asarray(x), np.asarray(u))


def test_resampled_at_1khz():
    plan = _plan()
    samples = plan.resampled(1000.0)
    assert len(samples.time_s) == round(plan.duration_s * 1000) + 1
    assert samples.time_s[-1] == pytest.approx(plan.duration_s)
    for t, x in zip(samples.time_s[::37], samples.x[::37], strict=True):
        np.testing.assert_allclose(x, plan.state(t), atol=1e-12)


def test_csv_round_trip(tmp_path: Path):
    plan = _plan().resampled(200.0)
    path = tmp_path / "sub" / "BF.hook_1.csv"
    plan.to_csv(path)
    assert path.read_text().splitlines()[0] == ",".join(CSV_COLUMNS)
    assert [p.name for p in path.parent.iterdir()] == ["BF.hook_1.csv"]  # no temp file left
    back = Trajectory.from_csv(path)
    np.testing.assert_array_equal(back.time_s, plan.time_s)
    np.testing.assert_array_equal(back.x, plan.x)
    np.testing.assert_array_equal(back.u_nm, plan.u_nm)


@pytest.mark.parametrize(
    ("content", "match"),
    [
        (None, "no such trajectory file"),
        ("", "empty file"),
        ("time_s,q1,q2,dq1,dq2\n0,0,0,0,0\n", "missing column"),
        ("time_s,q1,q2,dq1,dq2,u_nm\n0,0,0,0,0,x\n", "not numeric"),
        ("time_s,q1,q2,dq1,dq2,u_nm\n0,0,0,0,0,0\n0,0,0,0,0,0\n", "does not increase"),
    ],
)
def test_bad_csv_files_name_the_file(tmp_path: Path, content, match):
    path = tmp_path / "plan.csv"
    if content is not None:
        path.write_text(content)
    with pytest.raises(UsageError, match=match) as info:
        Trajectory.from_csv(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_upstream_format_uses_the_acceleration_columns(tmp_path: Path):
    t = np.linspace(0.0, 1.0, 11)
    x, dx = _cubic(t)
    ddq = np.column_stack([6 * 0.3 * t + 2 * 1.0, 6 * -1.0 * t + 2 * 0.2])
    columns = {
        "time": t, "shoulder_pos": x[:, 0], "shoulder_vel": dx[:, 0], "shoulder_acc": ddq[:, 0],
        "shoulder_jerk": 0 * t, "elbow_pos": x[:, 1], "elbow_vel": dx[:, 1],
        "elbow_acc": ddq[:, 1], "elbow_jerk": 0 * t, "elbow_torque": np.cos(t),
    }  # fmt: skip
    path = tmp_path / "BF_traj.csv"
    np.savetxt(path, np.column_stack(list(columns.values())), delimiter=",",
               header=",".join(columns), comments="")  # fmt: skip
    plan = Trajectory.from_upstream_csv(path)
    np.testing.assert_allclose(plan.x[:, :2], x[:, :2])
    np.testing.assert_allclose(plan.x[:, 2:], dx[:, :2])
    np.testing.assert_allclose(plan.xdot[:, 2:], ddq)
    # positions are cubic with exact slopes: the spline reproduces them between samples
    assert plan.state(0.55)[0] == pytest.approx(_cubic(np.array([0.55]))[0][0, 0], abs=1e-12)


def test_authors_bf_file(upstream_dir: Path):
    plan = Trajectory.from_upstream_csv(upstream_dir / "trajectories" / "BF_traj.csv")
    assert plan.duration_s == pytest.approx(1.910, abs=1e-3)
    np.testing.assert_allclose(plan.x0, [-0.631562, -1.872709, -0.633643, 1.456502], atol=1e-6)
    np.testing.assert_allclose(plan.xf, [0.6806784, 1.9198622, -3.0, -2.5], atol=1e-6)


def test_states_and_inputs_at_many_times_are_state_and_input_at_each():
    """The array form (start-up sampling) is the scalar spline, to the last bit: at knots,
    between them, and held outside [0, T]."""
    t = np.linspace(0.0, 1.2, 13)
    x = np.column_stack([np.sin(t), np.cos(2 * t), np.cos(t), -2 * np.sin(2 * t)])
    plan = Trajectory(t, x, np.sin(3 * t))
    times = np.concatenate([t, np.random.default_rng(1).uniform(-0.3, 1.5, 200), [0.0, 1.2]])
    states, inputs = plan.states_and_inputs(times)
    for i, time_s in enumerate(times.tolist()):
        np.testing.assert_array_equal(states[i], plan.state(time_s))
        assert inputs[i] == plan.input(time_s)


def test_shipped_plans_read_from_the_cache_are_the_parsed_numbers(tmp_path, monkeypatch):
    """Every shipped plan: the first read parses and keeps the table, the second loads it;
    both are np.loadtxt's numbers bit for bit."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    plans = sorted(resource_path("trajectories", "ZF.hook_1.csv").parent.glob("*.csv"))
    assert len(plans) >= 6
    for path in plans:
        parsed = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        first = Trajectory.from_csv(path)
        second = Trajectory.from_csv(path)
        for plan in (first, second):
            np.testing.assert_array_equal(plan.x, parsed[:, 1:5])
            np.testing.assert_array_equal(plan.u_nm, parsed[:, 5])
            np.testing.assert_array_equal(plan.time_s, parsed[:, 0] - parsed[0, 0])
    assert len(list((tmp_path / "acromonk_bt" / "plans").glob("*.npz"))) == len(plans)


def test_the_plan_cache_follows_the_file_and_survives_bad_files(tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    path = tmp_path / "plan.csv"
    plan = _plan()
    plan.to_csv(path)
    Trajectory.from_csv(path)
    (cached,) = (tmp_path / "cache" / "acromonk_bt" / "plans").glob("*.npz")
    cached.write_bytes(b"not a zip file")  # a damaged cache file: ignored and rewritten
    np.testing.assert_array_equal(Trajectory.from_csv(path).x, plan.x)
    assert "ignoring the plan cache file" in caplog.text
    np.testing.assert_array_equal(Trajectory.from_csv(path).x, plan.x)
    other = Trajectory(plan.time_s, plan.x + 1.0, plan.u_nm)  # an edited file: its own entry
    other.to_csv(path)
    np.testing.assert_array_equal(Trajectory.from_csv(path).x, other.x)
    blocked = tmp_path / "a file"
    blocked.write_text("")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked))  # a cache that cannot be written
    np.testing.assert_array_equal(Trajectory.from_csv(path).x, other.x)
    assert "cannot write the plan cache" in caplog.text
