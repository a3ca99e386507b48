"""The tick loop, identical for every backend: read -> estimate -> blackboard -> tree.tick ->
safety clamp -> apply -> step, at the backend's control rate.

A run ends on the tree's SUCCESS or FAILURE, the mission timeout, a motor fault or Ctrl-C,
and always leaves the torque at zero and the backend closed. Every tick is kept in
preallocated arrays (``TickLog``) for metrics and recording.
"""

from __future__ import annotations

import gc
import logging
import math
import operator
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import Protocol

import numpy as np
import py_trees
from py_trees.common import Status

from acromonk_bt.backend import Backend, BackendStop, SensorFrame
from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.loader import Mission
from acromonk_bt.behaviors.ticking import tick_tree
from acromonk_bt.estimation import Estimator
from acromonk_bt.ladder import Ladder
from acromonk_bt.metrics import JointErrors, Metrics, compute_metrics, joint_errors
from acromonk_bt.model import RobotModel, Support, motor_sign

log = logging.getLogger(__name__)

# TickLog.node_status codes, one int8 per node and tick
STATUS_CODE = {Status.INVALID: 0, Status.RUNNING: 1, Status.SUCCESS: 2, Status.FAILURE: 3}
# an Enum member hashes in Python (~0.4 us a node): ``TickLog.append`` looks the codes up
# only when some node's status changed since the last tick
_status_code = STATUS_CODE.__getitem__
_node_status = operator.attrgetter("status")


class Outcome(str, Enum):
    """How a run ended."""

    SUCCESS = "success"
    FAILURE = "failure"
    TIMEOUT = "timeout"
    FAULT = "fault"
    INTERRUPTED = "interrupted"


class TickLog:
    """Per-tick data of one run in arrays sized once for the mission's longest duration.

    Torques and elbow readings are in the pinned model's convention of the tick's support
    (``u_req_nm`` as the tree requested, ``u_cmd_nm`` as sent after the clamp,
    ``elbow_torque_nm`` measured). ``node_status[k, i]`` is ``STATUS_CODE`` of ``nodes[i]``
    after tick ``k``.
    """

    def __init__(self, capacity: int, nodes: Sequence[py_trees.behaviour.Behaviour] = ()) -> None:
        self.capacity = capacity
        self.n = 0
        self.nodes = tuple(nodes)
        # a tick's floats are one row of ``_floats`` (one assignment in ``append``) and its
        # node codes one slice of ``_codes``; the named arrays are views of them
        self._floats = np.zeros((capacity, 14))
        self.time_s = self._floats[:, 0]
        self.x = self._floats[:, 1:5]
        self.x_des = self._floats[:, 5:9]
        self.u_des_nm = self._floats[:, 9]
        self.u_req_nm = self._floats[:, 10]
        self.u_cmd_nm = self._floats[:, 11]
        self.elbow_torque_nm = self._floats[:, 12]
        self.elbow_vel_rad_s = self._floats[:, 13]
        self.x_des[:] = math.nan
        self.u_des_nm[:] = math.nan
        self._codes = bytearray(capacity * len(self.nodes))
        self._last_statuses: tuple[Status, ...] = ()
        self._last_codes = b""
        self.node_status = np.frombuffer(self._codes, dtype=np.int8).reshape(
            capacity, len(self.nodes)
        )
        self.support = np.zeros(capacity, dtype=np.int8)  # 1: hook_1, 2: hook_2
        self.bar = np.zeros(capacity, dtype=np.int16)
        self.swing = np.full(capacity, -1, dtype=np.int32)  # index into the swing records
        self.recoveries = np.zeros(capacity, dtype=np.int16)

    def append(
        self,
        frame: SensorFrame,
        x: np.ndarray,
        support: Support,
        bb: Mapping[str, object],
        u_cmd_nm: float,
    ) -> None:
        """Keep tick ``n``; ``bb`` is the blackboard's storage (key -> value)."""
        k = self.n
        if k >= self.capacity:
            return
        sign = motor_sign(support)
        self._floats[k] = (  # in the order of the views in __init__
            frame.time_s,
            *x.tolist(),
            *bb[keys.DESIRED_X].tolist(),
            bb[keys.DESIRED_U_NM],
            bb[keys.TORQUE_NM],
            u_cmd_nm,
            sign * frame.elbow_torque_nm,
            sign * frame.elbow_vel_rad_s,
        )
        self.support[k] = 1 if support is Support.HOOK_1 else 2
        self.bar[k] = bb[keys.BAR]
        self.swing[k] = bb[keys.ACTIVE_SWING]
        self.recoveries[k] = bb[keys.RECOVERIES]
        width = len(self.nodes)
        statuses = tuple(map(_node_status, self.nodes))
        if statuses != self._last_statuses:  # most ticks change no node's status
            self._last_statuses = statuses
            self._last_codes = bytes(map(_status_code, statuses))
        self._codes[k * width : (k + 1) * width] = self._last_codes
        self.n = k + 1

    def support_at(self, k: int) -> Support:
        """The support hook of tick ``k`` (``support`` holds it as 1 / 2)."""
        return Support.HOOK_1 if self.support[k] == 1 else Support.HOOK_2

    def metrics(self, mask: np.ndarray | None = None) -> Metrics:
        """Table IV metrics over the ticks in ``mask`` (all ticks by default)."""
        n = self.n
        return compute_metrics(
            self.time_s[:n],
            self.x[:n, 1],
            self.elbow_vel_rad_s[:n],
            self.elbow_torque_nm[:n],
            self.x_des[:n, 1],
            self.x_des[:n, 3],
            self.u_des_nm[:n],
            None if mask is None else mask[:n],
        )

    def joint_errors(self) -> JointErrors:
        """The paper's Table IV "Average RMS Error" of the run: both joints against the plan,
        the measured torque against the command (as ``acromonk metrics`` on a robot log)."""
        n = self.n
        return joint_errors(self.x[:n], self.x_des[:n], self.elbow_torque_nm[:n], self.u_cmd_nm[:n])


@dataclass
class RunResult:
    """What a run did: outcome, bookkeeping, per-swing records and the tick log."""

    outcome: Outcome
    message: str
    start_bar: int
    final_bar: int
    recoveries: int
    swings: list[keys.SwingRecord]
    log: TickLog
    duration_s: float
    ticks: int
    swing_metrics: list[Metrics] = field(default_factory=list)
    catches: list[keys.CatchRecord] = field(default_factory=list)
    totals: Metrics | None = None
    stop: BackendStop | None = None  # set when the backend stopped the motor by itself

    @property
    def success(self) -> bool:
        return self.outcome is Outcome.SUCCESS

    @property
    def bars_advanced(self) -> int:
        return self.final_bar - self.start_bar

    def report(self) -> dict:
        """The ``acromonk run --json`` document (README: "Run reports")."""
        return {
            "success": self.success,
            "bars_advanced": self.bars_advanced,
            "recoveries": self.recoveries,
            "totals": self.totals.as_dict() if self.totals else None,
            "swings": [
                {
                    "behavior": record.behavior,
                    "controller": record.controller,
                    "success": record.success,
                    **metrics.as_dict(),
                }
                for record, metrics in zip(self.swings, self.swing_metrics, strict=True)
            ],
            "catches": [self._catch_report(record) for record in self.catches],
        }

    def _catch_report(self, record: keys.CatchRecord) -> dict:
        """A catch's seat phase: seated or not, its pushes, its time and its elbow work (the
        ticks from the end of the paper's push to the end of the catch, and of the pushes)."""
        n = self.log.n
        time_s = self.log.time_s[:n]
        end_s = record.end_time_s if math.isfinite(record.end_time_s) else math.inf

        def energy_j(spans: list[tuple[float, float]]) -> float:
            mask = np.zeros(n, dtype=bool)
            for a_s, b_s in spans:
                mask |= (time_s >= a_s) & (time_s < b_s)
            return self.log.metrics(mask).energy_j if mask.any() else 0.0

        return {
            "kind": record.kind,
            "seated": record.seated,
            "offset_m": None if math.isnan(record.offset_m) else record.offset_m,
            "pushes": len(record.pushes),
            "seat_s": min(end_s, float(time_s[-1]) if n else 0.0) - record.seat_start_s,
            "push_s": sum(b_s - a_s for a_s, b_s in record.pushes),
            "seat_energy_j": energy_j([(record.seat_start_s, end_s)]),
            "push_energy_j": energy_j(record.pushes),
        }


class TickRecorder(Protocol):
    """Watches a run (``acromonk_bt.viz.recorder.Recorder``): ``on_tick`` follows each
    ``TickLog.append`` and must stay cheap; heavy work belongs in ``finish`` or a thread."""

    def start(self, runner: Runner, log: TickLog) -> None: ...

    def on_tick(self, log: TickLog) -> None: ...

    def finish(self, result: RunResult) -> None: ...


class Runner:
    """Drives ``mission`` on ``backend`` through ``estimator``; one ``run()`` per instance.

    Args:
        mission: the checked tree file.
        backend: sim or hardware, already configured for ``ladder``.
        estimator: turns each SensorFrame into the pinned state.
        model: the robot (kinematics for conditions, dynamics for controllers).
        ladder: the bars (the mission's unless overridden).
        max_time_s: mission timeout; the mission's ``max_time_s`` by default.
        safety_limit_nm: clamp on the pinned torque before it reaches the backend; the
            mission's ``motor_limit_nm`` by default (3.5 N m, the hardware configs' limit),
            the one limit of every backend, and never above it.
        recorder: observes every tick (None: nothing beyond the TickLog).

    py_trees keeps one blackboard per process: a new Runner clears it, so run missions one
    after another, not interleaved.
    """

    def __init__(
        self,
        mission: Mission,
        backend: Backend,
        estimator: Estimator,
        model: RobotModel,
        ladder: Ladder | None = None,
        max_time_s: float | None = None,
        safety_limit_nm: float | None = None,
        recorder: TickRecorder | None = None,
    ) -> None:
        self.mission = mission
        self.backend = backend
        self.estimator = estimator
        self.model = model
        self.ladder = ladder if ladder is not None else mission.ladder
        self.max_time_s = float(max_time_s if max_time_s is not None else mission.max_time_s)
        limit_nm = mission.motor_limit_nm
        self.safety_limit_nm = (
            limit_nm if safety_limit_nm is None else min(safety_limit_nm, limit_nm)
        )
        self.recorder = recorder
        self.period_s = float(backend.control_period_s)
        self.max_ticks = math.ceil(self.max_time_s / self.period_s) + 1
        py_trees.blackboard.Blackboard.clear()
        self.tree = mission.build()
        self.bb = py_trees.blackboard.Client(name="runner")
        for key in (*keys.RUNNER_KEYS, *mission.blackboard):
            self.bb.register_key(key=key, access=py_trees.common.Access.WRITE)
        # the tick reads and writes its declared keys in the storage directly (as
        # behaviors.base.AcromonkBehaviour does): the client's checks cost ~5 us a call
        self._storage = py_trees.blackboard.Blackboard.storage
        self._setup_done = False

    def setup(self) -> None:
        """Load plans and build controllers (file I/O and gain solves), before the clock runs."""
        delay_s = float(getattr(self.backend, "actuation_delay_s", 0.0))
        hook = getattr(self.backend, "hook_geometry", None)
        for node in self.tree.iterate():
            node.setup(
                model=self.model,
                ladder=self.ladder,
                hook=hook,
                control_period_s=self.period_s,
                actuation_delay_s=delay_s,
            )
        self._setup_done = True

    def _initialise_blackboard(self) -> None:
        """The mission's start: its own keys, the support bar, no swings, no torque."""
        start = self.mission.start
        for key, value in self.mission.blackboard.items():
            self.bb.set(key, value)
        self.bb.set(keys.TIME_S, 0.0)
        self.bb.set(keys.X, keys.NAN_X)
        self.bb.set(keys.VALID, False)
        self.bb.set(keys.SUPPORT, Support(start.support))
        self.bb.set(keys.BAR, start.support_bar)
        self.bb.set(keys.START_BAR, start.support_bar)
        self.bb.set(keys.RECOVERIES, 0)
        self.bb.set(keys.SWINGS, [])
        self.bb.set(keys.CATCHES, [])
        self.bb.set(keys.ACTIVE_SWING, -1)
        self._clear_command()

    def _clear_command(self) -> None:
        """No node commanding the elbow this tick means zero torque, never a stale one."""
        storage = self._storage
        storage[keys.TORQUE_NM] = 0.0
        storage[keys.DESIRED_X] = keys.NAN_X
        storage[keys.DESIRED_U_NM] = math.nan
        storage[keys.PHASE] = ""

    def _safe(self, torque_nm: float, frame: SensorFrame) -> float:
        if not frame.valid or not math.isfinite(torque_nm):
            return 0.0
        return min(max(torque_nm, -self.safety_limit_nm), self.safety_limit_nm)

    def tick(self, frame: SensorFrame, u_prev_nm: float) -> tuple[Status, float, Support]:
        """One control tick on ``frame``: the tree's status, the clamped pinned torque, and
        the support it is meant for (after any support switch in this tick)."""
        storage = self._storage
        x = self.estimator.update(frame, storage[keys.SUPPORT], u_prev_nm)
        storage[keys.TIME_S] = frame.time_s
        storage[keys.X] = x
        storage[keys.VALID] = frame.valid
        self._clear_command()
        tick_tree(self.tree)
        return (
            self.tree.status,
            self._safe(storage[keys.TORQUE_NM], frame),
            storage[keys.SUPPORT],
        )

    def run(self, seed: int | None = None) -> RunResult:
        """Reset the backend to the mission's start and tick until the mission ends."""
        if not self._setup_done:
            self.setup()
        log_ = TickLog(self.max_ticks, tuple(self.tree.iterate()))
        recorder = self.recorder
        outcome, message = Outcome.TIMEOUT, f"mission timeout after {self.max_time_s:g} s"
        stop: BackendStop | None = None
        backend = self.backend
        start = self.mission.start
        self._initialise_blackboard()
        if recorder is not None:
            recorder.start(self, log_)
        # what exists now (models, plans, the tree, the libraries) lives for the whole run:
        # out of the collector's generations, a full collection mid-mission walks only what
        # the ticks made (milliseconds otherwise, on the clock); back in when the run ends
        gc.collect()
        gc.freeze()
        try:
            frame = backend.reset(start, seed)
            t0_s = frame.time_s
            self.estimator.reset(frame, Support(start.support))
            u_nm = 0.0
            for _ in range(self.max_ticks):
                if frame.motor_fault:
                    outcome, message = Outcome.FAULT, f"motor fault {frame.motor_fault}"
                    break
                status, u_nm, support = self.tick(frame, u_nm)
                backend.apply(motor_sign(support) * u_nm)
                log_.append(frame, self._storage[keys.X], support, self._storage, u_nm)
                if recorder is not None:
                    recorder.on_tick(log_)
                if status == Status.SUCCESS:
                    outcome, message = Outcome.SUCCESS, "mission complete"
                    break
                if status == Status.FAILURE:
                    outcome, message = Outcome.FAILURE, self._failure_reason()
                    break
                if frame.time_s - t0_s >= self.max_time_s:
                    break
                backend.step()
                frame = backend.read()
        except KeyboardInterrupt:
            outcome, message = Outcome.INTERRUPTED, "interrupted (Ctrl-C)"
        except BackendStop as stop_:
            outcome, message, stop = Outcome.FAULT, f"motor stopped: {stop_.reason}", stop_
        finally:
            try:
                backend.apply(0.0)
                self.tree.stop(Status.INVALID)
            finally:
                backend.close()
                gc.unfreeze()
        result = self._result(outcome, message, log_, stop)
        if recorder is not None:
            recorder.finish(result)
        return result

    def _failure_reason(self) -> str:
        tip = self.tree.tip()
        node = tip if tip is not None else self.tree
        failed = [n for n in self.tree.iterate() if n.status == Status.FAILURE]
        if failed:
            node = failed[0]
            for candidate in failed:
                if not candidate.children:
                    node = candidate
        detail = f": {node.feedback_message}" if node.feedback_message else ""
        return f"tree failed at '{node.name}'{detail}"

    def _result(
        self, outcome: Outcome, message: str, log_: TickLog, stop: BackendStop | None
    ) -> RunResult:
        swings: list[keys.SwingRecord] = list(self.bb.get(keys.SWINGS) or [])
        n = log_.n
        result = RunResult(
            outcome=outcome,
            message=message,
            start_bar=self.mission.start.support_bar,
            final_bar=int(self.bb.get(keys.BAR)),
            recoveries=int(self.bb.get(keys.RECOVERIES)),
            swings=swings,
            log=log_,
            duration_s=float(log_.time_s[n - 1] - log_.time_s[0]) if n else 0.0,
            ticks=n,
            stop=stop,
        )
        result.swing_metrics = [log_.metrics(log_.swing == i) for i in range(len(swings))]
        result.catches = list(self.bb.get(keys.CATCHES) or [])
        result.totals = log_.metrics()
        return result
