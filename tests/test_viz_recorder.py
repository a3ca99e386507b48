"""Recordings read back: every tick of the tree, the robot and the joints, with the values
the runner logged; the simulation's truth where there is one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
import rerun as rr
from rerun.chunk import RrdReader
from runner_support import PinnedBackend

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.runner import Outcome, Runner, RunResult
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.viz.figure_worker import JointsData
from acromonk_bt.viz.figures import joints_figure, save_figure
from acromonk_bt.viz.geometry import RobotDrawing
from acromonk_bt.viz.recorder import STATUS_RGB, Recorder
from acromonk_bt.viz.truth import SimTruth

RELEASE_AND_SWING = (
    "start: {fixed_point: B, support_bar: 1, support: hook_1}\n"
    "root:\n  sequence:\n    name: release then swing\n    memory: true\n    children:\n"
    "      - release: {kind: BR}\n      - swing: {behavior: BF, controller: pd}\n"
)


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def record(path: Path, runner_factory, **recorder_options) -> tuple[RunResult, dict]:
    """Run with a recorder saving to ``path``; the chunks read back, per entity."""
    stream = rr.RecordingStream("acromonk_bt_test")
    stream.save(path)
    runner, truth = runner_factory()
    result = runner_with(runner, Recorder(stream, truth=truth, **recorder_options)).run()
    stream.disconnect()
    return result, read_back(path)


def runner_with(runner: Runner, recorder: Recorder) -> Runner:
    runner.recorder = recorder
    return runner


def read_back(path: Path) -> dict[str, list[pa.RecordBatch]]:
    """Non-static record batches of each entity, in tick order."""
    batches: dict[str, list[pa.RecordBatch]] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        if not chunk.is_static:
            batches.setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    for entity in batches.values():
        entity.sort(key=lambda b: b.column("tick")[0].as_py())
    return batches


def column(batches: list[pa.RecordBatch], name: str) -> list:
    return [v for b in batches for v in b.column(name).to_pylist()]


def scalars(batches: list[pa.RecordBatch]) -> np.ndarray:
    return np.array([v[0] for v in column(batches, "Scalars:scalars")], dtype=float)


@pytest.fixture(scope="module")
def pinned_run(model, tmp_path_factory) -> tuple[RunResult, dict]:
    tmp = tmp_path_factory.mktemp("rec")
    tree = tmp / "mission.yaml"
    tree.write_text(RELEASE_AND_SWING, encoding="utf-8")
    mission = load_mission(tree)

    def factory():
        backend = PinnedBackend(model, mission.ladder)
        return Runner(mission, backend, ImuPassThrough(model), model), None

    # a short flush period: the worker sends many batches while the loop runs
    return record(tmp / "run.rrd", factory, flush_period_s=0.01)


def test_every_tick_of_tree_robot_and_joints_is_recorded(pinned_run):
    result, batches = pinned_run
    assert result.outcome is Outcome.SUCCESS and len(result.swings) == 1
    n = result.ticks
    assert n > 300  # BR then a whole BF plan at 300 Hz
    for entity in (
        "/tree",
        "/world/robot/arm_1",
        "/world/robot/arm_2",
        "/world/robot/hook_1",
        "/world/robot/hook_2",
        "/joints/q1/measured",
        "/joints/dq2/desired",
        "/joints/torque/commanded",
        "/joints/energy",
        "/blackboard/mission/bar",
    ):
        assert entity in batches, entity
        assert column(batches[entity], "tick") == list(range(n)), entity
    assert "/world/truth/arm_1" not in batches  # no simulation, no truth
    times = np.concatenate(
        [b.column("sim_time").cast(pa.int64()) for b in batches["/joints/q1/measured"]]
    )
    np.testing.assert_allclose(times * 1e-9, result.log.time_s[:n], atol=1e-9)


def test_recorded_values_are_the_tick_log(pinned_run):
    result, batches = pinned_run
    L, n = result.log, result.ticks
    for i, name in enumerate(("q1", "q2", "dq1", "dq2")):
        np.testing.assert_array_equal(scalars(batches[f"/joints/{name}/measured"]), L.x[:n, i])
        np.testing.assert_array_equal(scalars(batches[f"/joints/{name}/desired"]), L.x_des[:n, i])
    np.testing.assert_array_equal(
        scalars(batches["/joints/torque/measured"]), L.elbow_torque_nm[:n]
    )
    # energy of the estimate (the pinned backend hangs from hook_1 throughout): at rest in B
    # the potential of that pose, and every tick the total energy of its state
    energy = scalars(batches["/joints/energy"])
    pinned = RobotModel().pinned(Support.HOOK_1)
    assert energy[0] == pytest.approx(pinned.potential_energy(L.x[0, :2]), abs=1e-6)
    np.testing.assert_allclose(energy, [pinned.total_energy(x) for x in L.x[:n]], atol=1e-9)
    # the tree's colours are the logged statuses, node by node
    colors = column(batches["/tree"], "GraphNodes:colors")
    rgba = np.array(colors[-1], dtype=np.uint32)
    rgb = np.stack([(rgba >> 24) & 255, (rgba >> 16) & 255, (rgba >> 8) & 255], axis=1)
    np.testing.assert_array_equal(rgb, STATUS_RGB[L.node_status[n - 1]])


def test_active_path_and_planned_hook_path(pinned_run):
    result, batches = pinned_run
    L = result.log
    texts = [t[0] for t in column(batches["/tree/active_path"], "TextLog:text")]
    assert texts[0] == "release then swing > BR"
    assert texts[1] == "release then swing > BF (pd)"
    swing_ticks = np.flatnonzero(L.swing[: result.ticks] == 0)
    ticks = column(batches["/tree/active_path"], "tick")
    assert ticks[1] == swing_ticks[0]
    # the plan's hook path is drawn from the swing's first tick: one point per swing tick,
    # each the swing hook where the plan puts it
    plan = batches["/world/plan/hook_path"]
    assert column(plan, "tick")[0] == swing_ticks[0]
    path = np.array(column(plan, "LineStrips2D:strips")[0][0])
    assert len(path) == len(swing_ticks)
    drawing = RobotDrawing(RobotModel(), 0.012)
    bar = np.array([[0.34, 0.0]])  # support bar 1 of the uniform 0.34 m ladder
    k = swing_ticks[-1]
    hook_2 = drawing.joints(np.array([1]), L.x_des[k][None], bar)["hook_2"][0]
    np.testing.assert_allclose(path[-1], [hook_2[0], -hook_2[1]], atol=1e-6)
    # at its end the plan puts the groove just above the bar ahead (F on bar 2, y = 0.68 m):
    # BF's xf leaves it 29 mm above the bar centre for the catch (trajectories/BF.yaml)
    assert np.hypot(hook_2[0] - 0.68, hook_2[1]) < 0.04
    assert hook_2[1] > 0.0


@pytest.fixture(scope="module")
def sim_run(model, tmp_path_factory) -> tuple[RunResult, dict]:
    tmp = tmp_path_factory.mktemp("sim")
    tree = tmp / "mission.yaml"
    tree.write_text(
        "ladder: {n_bars: 4, spacing_m: 0.34}\n"
        "start: {fixed_point: B, support_bar: 1, support: hook_1}\n"
        "root: {sequence: {memory: true, children: [{release: {kind: BR}}, "
        "{idle: {duration_s: 0.1}}]}}\n",
        encoding="utf-8",
    )
    mission = load_mission(tree)

    def factory():
        backend = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder)))
        runner = Runner(mission, backend, ImuPassThrough(model), model)
        return runner, SimTruth(backend)

    return record(tmp / "sim.rrd", factory)


def test_sim_truth_robot_contacts_and_estimator_error(sim_run):
    result, batches = sim_run
    n = result.ticks
    assert result.outcome is Outcome.SUCCESS
    for entity in ("/world/truth/arm_1", "/world/truth/hook_2", "/world/truth/contacts"):
        assert column(batches[entity], "tick") == list(range(n)), entity
    contacts = [np.array(c) for c in column(batches["/world/truth/contacts"], "Points2D:positions")]
    # in B both hooks settle onto their bars (y 0 and 0.34 m) within a few ticks; after BR
    # only the support hook touches, on bar 1; contacts are on the bars' surfaces
    early = np.concatenate([c for c in contacts[:10] if len(c)])
    bars = {0.0, 0.34}
    assert {min(bars, key=lambda b, y=y: abs(b - y)) for y in early[:, 0]} == bars
    assert np.all(np.abs(contacts[-1][:, 0] - 0.34) < 0.03)
    for c in contacts:
        if len(c):
            distance = np.min([np.hypot(c[:, 0] - b, c[:, 1]) for b in bars], axis=0)
            assert np.all(np.abs(distance - 0.012) < 0.002)  # bar radius 12 mm
    # drawn estimate vs drawn truth: the swing hook agrees within a few mm at rest in B
    est = np.array(column(batches["/world/robot/arm_2"], "LineStrips2D:strips")[0][0])
    true = np.array(column(batches["/world/truth/arm_2"], "LineStrips2D:strips")[0][0])
    assert np.abs(est - true).max() < 0.005
    error_q2 = scalars(batches["/joints/estimator_error/q2"])
    assert len(error_q2) == n and np.abs(error_q2).max() < 0.02  # encoder: near exact


def test_joints_figure_marks_the_swing(pinned_run, tmp_path):
    result, _ = pinned_run
    fig = joints_figure(JointsData.of(result), "release then swing")
    axes = fig.get_axes()
    assert len(axes) == 3
    record = result.swings[0]
    t0 = result.log.time_s[0]
    for ax in axes:
        (span,) = ax.patches  # the one swing, shaded
        y0, y1 = span.get_x(), span.get_x() + span.get_width()
        assert (y0, y1) == pytest.approx((record.start_time_s - t0, record.end_time_s - t0))
    assert [t.get_text() for t in axes[0].texts] == ["BF"]
    # measured and desired for q1 and q2 (then the swing's start line)
    labels = [line.get_label() for line in axes[0].lines]
    assert labels[:4] == ["q1", "q1 desired", "q2", "q2 desired"]
    desired_q2 = axes[0].lines[3].get_ydata()
    np.testing.assert_array_equal(desired_q2, result.log.x_des[: result.ticks, 1])
    path = tmp_path / "joints.png"
    save_figure(fig, path)
    assert path.stat().st_size > 20_000 and list(tmp_path.glob(".*")) == []


def test_an_interrupted_run_is_recorded_to_its_last_tick(model, tmp_path):
    tree = tmp_path / "mission.yaml"
    tree.write_text(RELEASE_AND_SWING, encoding="utf-8")
    mission = load_mission(tree)

    def factory():
        backend = PinnedBackend(model, mission.ladder, interrupt_at_tick=100)
        return Runner(mission, backend, ImuPassThrough(model), model), None

    result, batches = record(tmp_path / "run.rrd", factory)
    assert result.outcome is Outcome.INTERRUPTED and result.ticks == 100
    assert column(batches["/joints/q1/measured"], "tick") == list(range(100))
    (outcome,) = column(batches["/tree/outcome"], "TextLog:text")
    assert outcome == ["interrupted: interrupted (Ctrl-C)"]
