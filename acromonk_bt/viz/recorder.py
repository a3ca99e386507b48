"""A run as a rerun recording: the tree with each node's status, the robot in the plane,
joint and torque series against the plan, on the ``tick`` and ``sim_time`` timelines.

The runner calls ``on_tick`` after each ``TickLog.append``; it only samples the optional
simulation truth. A worker thread sends the ticks logged so far every ``flush_period_s``
with ``send_columns`` (one column batch per entity), and ``finish`` sends the rest, so
the control loop never waits for encoding or I/O.

Entities (the 2-D view draws world (y, z) as (y, -z): rerun's 2-D y axis points down):

==============================  ==============================================================
``/world/ladder``               bars (static)
``/world/robot/{arm,hook}_N``   the robot as estimated (support bar + pinned state)
``/world/truth/...``            the simulated robot and its bar contacts (sim only)
``/world/plan/hook_path``       the swing hook's planned path during each swing
``/tree``                       graph of the nodes, coloured by status each tick
``/tree/active_path``           text line each time the running path changes
``/blackboard/...``             mission bookkeeping (bar, recoveries, active swing, support)
``/joints/{q1,...}/...``        measured (estimated) and desired joint states
``/joints/torque/...``          requested, commanded (after the clamp), measured, desired
``/joints/energy``              total mechanical energy of the estimate, J
``/joints/estimator_error/...`` estimate minus simulated truth (sim only)
==============================  ==============================================================
"""

from __future__ import annotations

import logging
import threading
from typing import TYPE_CHECKING

import numpy as np
import py_trees
import rerun as rr

from acromonk_bt.model import RobotModel, Support, wrap_angle
from acromonk_bt.runner import STATUS_CODE, RunResult, TickLog
from acromonk_bt.viz.geometry import RobotDrawing
from acromonk_bt.viz.truth import SimTruth

if TYPE_CHECKING:
    from acromonk_bt.runner import Runner

log = logging.getLogger(__name__)

STATE_NAMES = ("q1", "q2", "dq1", "dq2")
# RGB per TickLog status code: INVALID, RUNNING, SUCCESS, FAILURE
STATUS_RGB = np.array([[150, 150, 150], [60, 120, 230], [40, 170, 70], [220, 50, 50]], np.uint8)
assert sorted(STATUS_CODE.values()) == list(range(len(STATUS_RGB)))
_BLACKBOARD = (
    ("/blackboard/mission/bar", "bar"),
    ("/blackboard/mission/recoveries", "recoveries"),
    ("/blackboard/swing/active", "swing"),
    ("/blackboard/state/support", "support"),
)
_TORQUES = (
    ("requested", "u_req_nm", (230, 160, 30)),
    ("commanded", "u_cmd_nm", (60, 120, 230)),
    ("measured", "elbow_torque_nm", (40, 170, 70)),
    ("desired", "u_des_nm", (120, 120, 120)),
)
_ARM_RGB = {"robot": ((60, 120, 230), (40, 170, 70)), "truth": ((200, 200, 200), (200, 200, 200))}
_MEASURED_RGB, _DESIRED_RGB = (60, 120, 230), (120, 120, 120)


def _view(yz: np.ndarray) -> np.ndarray:
    """World (y, z) to rerun 2-D (y, -z)."""
    out = np.array(yz, dtype=np.float32)
    out[..., 1] *= -1.0
    return out


def tree_layout(nodes: tuple[py_trees.behaviour.Behaviour, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Graph positions (n, 2) of ``nodes`` as a tidy top-down tree, and each node's depth."""
    index = {id(node): i for i, node in enumerate(nodes)}
    positions, depth = np.zeros((len(nodes), 2)), np.zeros(len(nodes), dtype=int)
    next_leaf = [0.0]

    def place(node: py_trees.behaviour.Behaviour, level: int) -> float:
        children = [c for c in node.children if id(c) in index]
        if children:
            x = float(np.mean([place(c, level + 1) for c in children]))
        else:
            x, next_leaf[0] = next_leaf[0], next_leaf[0] + 1.0
        i = index[id(node)]
        positions[i], depth[i] = (x * 140.0, level * 90.0), level
        return x

    for node in nodes:
        if node.parent is None or id(node.parent) not in index:
            place(node, 0)
    return positions, depth


class Recorder:
    """Sends one run to ``stream`` (whose sinks the caller set: a file, a viewer, both).

    Args:
        stream: a ``rr.RecordingStream`` of its own (not the global one).
        timeline: name of the backend clock's timeline (``sim_time``; ``time`` on hardware).
        truth: per-tick simulation truth, drawn and compared with the estimate.
        flush_period_s: how often the worker thread sends the ticks logged so far (wall s);
            None: no worker, everything is sent by ``finish`` (a hardware loop's deadline:
            rerun's encoding holds the GIL the loop's threads share for milliseconds).
    """

    def __init__(
        self,
        stream: rr.RecordingStream,
        timeline: str = "sim_time",
        truth: SimTruth | None = None,
        flush_period_s: float | None = 0.25,
    ) -> None:
        self.stream = stream
        self.timeline = timeline
        self.truth = truth
        self.flush_period_s = flush_period_s
        self._log: TickLog | None = None
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()

    # TickRecorder protocol ----------------------------------------------------------------
    def start(self, runner: Runner, log_: TickLog) -> None:
        """Log what does not change (bars, the tree's shape, series styles), start the worker."""
        self._log = log_
        # a private model: the worker's kinematics must not share Pinocchio data with the
        # controllers running in the control loop
        self.model = RobotModel(runner.model.urdf_path)
        ladder = runner.ladder
        self._bars_yz = np.array([ladder.bar_yz(i) for i in range(ladder.n_bars)])
        self._drawing = RobotDrawing(self.model, ladder.radius_m)
        self._sent = 0
        self._prev_status: np.ndarray | None = None
        self._swing, self._swing_start = -1, 0
        if self.truth is not None:
            self.truth.allocate(log_.capacity)
        self._log_static(log_, ladder.radius_m)
        self._stop.clear()
        if self.flush_period_s is not None:
            self._thread = threading.Thread(target=self._worker, name="rerun-recorder", daemon=True)
            self._thread.start()

    def on_tick(self, log_: TickLog) -> None:
        if self.truth is not None:
            self.truth.sample(int(log_.support[log_.n - 1]))

    def finish(self, result: RunResult) -> None:
        """Stop the worker, send the remaining ticks and the outcome, flush the stream."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        self._send_until(self._available())
        if self._swing >= 0:
            self._send_plan(self._swing, self._swing_start, self._sent, clear=False)
        last = max(self._sent - 1, 0)
        level = "INFO" if result.success else "WARN"
        self._send_rows(
            "/tree/outcome",
            [last],
            rr.TextLog.columns(text=[f"{result.outcome.value}: {result.message}"], level=[level]),
        )
        try:
            self.stream.flush()
        except RuntimeError as exc:  # a live viewer gone away; file sinks have their data
            log.warning("recording stream: %s", exc)

    # sending ------------------------------------------------------------------------------
    def _available(self) -> int:
        assert self._log is not None
        n = self._log.n
        return n if self.truth is None else min(n, self.truth.n)

    def _worker(self) -> None:
        while not self._stop.wait(self.flush_period_s):
            self._send_until(self._available())

    def _indexes(self, rows: np.ndarray) -> list[rr.TimeColumn]:
        assert self._log is not None
        return [
            rr.TimeColumn("tick", sequence=rows),
            rr.TimeColumn(self.timeline, duration=self._log.time_s[rows]),
        ]

    def _send_rows(
        self, path: str, rows: list[int] | np.ndarray, columns: rr.ComponentColumnList
    ) -> None:
        rows = np.asarray(rows, dtype=np.int64)
        self.stream.send_columns(path, indexes=self._indexes(rows), columns=columns)

    def _send_until(self, b: int) -> None:
        a = self._sent
        if b <= a:
            return
        L = self._log
        assert L is not None
        rows = np.arange(a, b)
        idx = self._indexes(rows)
        send = self.stream.send_columns
        for i, name in enumerate(STATE_NAMES):
            send(f"/joints/{name}/measured", idx, rr.Scalars.columns(scalars=L.x[a:b, i]))
            send(f"/joints/{name}/desired", idx, rr.Scalars.columns(scalars=L.x_des[a:b, i]))
        for name, attr, _ in _TORQUES:
            send(f"/joints/torque/{name}", idx, rr.Scalars.columns(scalars=getattr(L, attr)[a:b]))
        support, x, bar = L.support[a:b], L.x[a:b], L.bar[a:b]
        send("/joints/energy", idx, rr.Scalars.columns(scalars=self._energy_j(support, x)))
        for path, attr in _BLACKBOARD:
            send(path, idx, rr.Scalars.columns(scalars=getattr(L, attr)[a:b].astype(float)))
        self._send_robot("/world/robot", idx, support, x, self._bars_yz[bar])
        if self.truth is not None:
            self._send_truth(idx, a, b)
        self._send_tree(idx, a, b)
        self._send_swings(a, b)
        self._sent = b

    def _energy_j(self, support: np.ndarray, x: np.ndarray) -> np.ndarray:
        pinned = {1: self.model.pinned(Support.HOOK_1), 2: self.model.pinned(Support.HOOK_2)}
        return np.array(
            [pinned[int(s)].total_energy(row) for s, row in zip(support, x, strict=True)]
        )

    def _send_robot(
        self, path: str, idx: list, support: np.ndarray, x: np.ndarray, origin_yz: np.ndarray
    ) -> None:
        joints = self._drawing.joints(support, x, origin_yz)
        ones = np.ones(len(support), dtype=np.int64)
        for arm, hook in enumerate((Support.HOOK_1, Support.HOOK_2), start=1):
            groove, elbow = joints[hook.value], joints["elbow"]
            strips = _view(np.stack([groove, elbow], axis=1))
            self.stream.send_columns(
                f"{path}/arm_{arm}",
                idx,
                rr.LineStrips2D.columns(strips=list(strips)).partition(ones),
            )
            # the hook's outline is static in its own frame; this moves the frame: the view's
            # z flip turns a world rotation by a into one by -a
            half = -0.5 * self._drawing.hook_angle(hook, groove, elbow)
            zeros = np.zeros_like(half)
            self.stream.send_columns(
                f"{path}/hook_{arm}",
                idx,
                rr.Transform3D.columns(
                    translation=np.column_stack([_view(groove), zeros]),
                    quaternion=np.column_stack([zeros, zeros, np.sin(half), np.cos(half)]),
                ),
            )

    def _send_truth(self, idx: list, a: int, b: int) -> None:
        truth, L = self.truth, self._log
        assert truth is not None and L is not None
        qpos = truth.qpos[a:b]
        x1 = np.column_stack([qpos[:, 2:4], np.zeros((b - a, 2))])
        self._send_robot("/world/truth", idx, np.ones(b - a, dtype=np.int8), x1, qpos[:, :2])
        contacts = truth.contacts_yz[a:b]
        present = ~np.isnan(contacts[..., 0])
        self.stream.send_columns(
            "/world/truth/contacts",
            idx,
            rr.Points2D.columns(positions=_view(contacts[present])).partition(present.sum(axis=1)),
        )
        error = L.x[a:b] - truth.x[a:b]
        error[:, :2] = wrap_angle(error[:, :2])
        for i, name in enumerate(STATE_NAMES):
            self.stream.send_columns(
                f"/joints/estimator_error/{name}", idx, rr.Scalars.columns(scalars=error[:, i])
            )

    def _send_tree(self, idx: list, a: int, b: int) -> None:
        L = self._log
        assert L is not None
        status = L.node_status[a:b]
        n_nodes = status.shape[1]
        if n_nodes == 0:
            return
        self.stream.send_columns(
            "/tree",
            idx,
            rr.GraphNodes.columns(colors=STATUS_RGB[status.reshape(-1)]).partition(
                np.full(b - a, n_nodes, dtype=np.int64)
            ),
        )
        previous = np.full_like(status[:1], -1) if self._prev_status is None else self._prev_status
        changed = np.flatnonzero(np.any(status != np.vstack([previous, status[:-1]]), axis=1))
        rows, texts = [], []
        for r in changed:
            running = np.flatnonzero(status[r] == STATUS_CODE[py_trees.common.Status.RUNNING])
            text = " > ".join(L.nodes[i].name for i in running[np.argsort(self._depth[running])])
            if not texts or text != texts[-1]:
                rows.append(a + int(r))
                texts.append(text or "(idle)")
        if texts and texts[0] == self._last_path:
            rows, texts = rows[1:], texts[1:]
        if texts:
            self._send_rows("/tree/active_path", rows, rr.TextLog.columns(text=texts))
            self._last_path = texts[-1]
        self._prev_status = status[-1:].copy()

    def _send_swings(self, a: int, b: int) -> None:
        """The planned swing-hook path at each swing's first tick, cleared at its end."""
        L = self._log
        assert L is not None
        swing = L.swing[a:b]
        starts = np.flatnonzero(swing != np.concatenate([[self._swing], swing[:-1]]))
        for r in starts:
            row = a + int(r)
            if self._swing >= 0:
                self._send_plan(self._swing, self._swing_start, row, clear=True)
            self._swing, self._swing_start = int(swing[r]), row

    def _send_plan(self, swing: int, r0: int, r1: int, clear: bool) -> None:
        L = self._log
        assert L is not None
        if r1 <= r0:
            return
        support, x_des = L.support[r0:r1], L.x_des[r0:r1]
        joints = self._drawing.joints(support, x_des, self._bars_yz[L.bar[r0:r1]])
        hook = np.where((support == 1)[:, None], joints["hook_2"], joints["hook_1"])
        hook = hook[~np.isnan(hook[:, 0])]
        rows, lengths = ([r0, r1], [1, 0]) if clear else ([r0], [1])
        strips = rr.LineStrips2D.columns(strips=[_view(hook)]).partition(lengths)
        self._send_rows("/world/plan/hook_path", rows, strips)
        log.debug("swing %d: planned hook path of %d points", swing, len(hook))

    # static -------------------------------------------------------------------------------
    def _log_static(self, log_: TickLog, bar_radius_m: float) -> None:
        rec = self.stream
        rec.log(
            "/world/ladder",
            rr.Points2D(_view(self._bars_yz), radii=bar_radius_m, colors=(90, 90, 90)),
            static=True,
        )
        for kind, (rgb_1, rgb_2) in _ARM_RGB.items():
            base = "/world/robot" if kind == "robot" else "/world/truth"
            for arm, rgb in ((1, rgb_1), (2, rgb_2)):
                rec.log(
                    f"{base}/arm_{arm}",
                    rr.LineStrips2D.from_fields(colors=rgb, radii=0.006),
                    static=True,
                )
                outline = _view(self._drawing.outline_df(Support(f"hook_{arm}")))
                rec.log(
                    f"{base}/hook_{arm}",
                    rr.LineStrips2D([outline], colors=rgb, radii=0.004),
                    static=True,
                )
        rec.log(
            "/world/truth/contacts",
            rr.Points2D.from_fields(colors=(220, 50, 50), radii=0.005),
            static=True,
        )
        rec.log(
            "/world/plan/hook_path",
            rr.LineStrips2D.from_fields(colors=(230, 160, 30), radii=0.002),
            static=True,
        )
        for name in STATE_NAMES:
            rec.log(
                f"/joints/{name}/measured",
                rr.SeriesLines(colors=_MEASURED_RGB, names=f"{name} estimated"),
                static=True,
            )
            rec.log(
                f"/joints/{name}/desired",
                rr.SeriesLines(colors=_DESIRED_RGB, names=f"{name} desired"),
                static=True,
            )
        for name, _, rgb in _TORQUES:
            rec.log(f"/joints/torque/{name}", rr.SeriesLines(colors=rgb, names=name), static=True)
        self._last_path = ""
        nodes = log_.nodes
        positions, self._depth = tree_layout(nodes)
        if not nodes:
            return
        ids = [str(i) for i in range(len(nodes))]
        index = {id(node): i for i, node in enumerate(nodes)}
        edges = [
            (ids[index[id(node.parent)]], ids[i])
            for i, node in enumerate(nodes)
            if node.parent is not None and id(node.parent) in index
        ]
        rec.log(
            "/tree",
            rr.GraphNodes(ids, labels=[n.name for n in nodes], positions=positions),
            rr.GraphEdges(edges, graph_type="directed"),
            static=True,
        )
