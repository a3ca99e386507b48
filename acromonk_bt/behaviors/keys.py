"""Blackboard keys shared by the runner and the behaviour nodes, one name per quantity.

``/state/*`` is written by the runner from the estimator (and by ``SwitchSupport``), read by
the nodes; ``/cmd/*`` is written by the node that owns the elbow this tick; ``/mission/*`` is
the bookkeeping of where the robot is on the ladder; ``/swing/*`` feeds the metrics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

TIME_S = "/state/time_s"  # backend clock of the current reading, s
X = "/state/x"  # estimated pinned state [q1, q2, dq1, dq2] of the current support
SUPPORT = "/state/support"  # Support holding the support bar
VALID = "/state/valid"  # False when the sensor frame was incomplete
TORQUE_NM = "/cmd/torque_nm"  # requested elbow torque, pinned model's u of the current support
DESIRED_X = "/cmd/desired_x"  # nominal state of the active swing (NaN outside swings)
DESIRED_U_NM = "/cmd/desired_u_nm"  # nominal input of the active swing (NaN outside swings)
PHASE = "/cmd/phase"  # label of the node commanding the elbow, for logs
BAR = "/mission/bar"  # index of the bar the support hook is on
START_BAR = "/mission/start_bar"  # index of the support bar when the mission started
RECOVERIES = "/mission/recoveries"  # number of recovery swings started
SWINGS = "/swing/records"  # list of SwingRecord, one per swing started (bounded by swings)
ACTIVE_SWING = "/swing/active"  # index into SWINGS of the running swing, -1 when none
CATCHES = "/catch/records"  # list of CatchRecord, one per catch started (its seat phase)

# The value of X before the first estimate and of DESIRED_X outside swings (read-only).
NAN_X = np.full(4, math.nan)
NAN_X.setflags(write=False)

# What each runner key holds: "number" and "integer" keys are what a check node compares.
KINDS = {
    TIME_S: "number",
    X: "vector",
    SUPPORT: "support",
    VALID: "boolean",
    TORQUE_NM: "number",
    DESIRED_X: "vector",
    DESIRED_U_NM: "number",
    PHASE: "string",
    BAR: "integer",
    START_BAR: "integer",
    RECOVERIES: "integer",
    SWINGS: "list of swing records",
    ACTIVE_SWING: "integer",
    CATCHES: "list of catch records",
}
COMPARABLE_KINDS = ("number", "integer")

# Keys the runner itself initialises before the first tick.
RUNNER_KEYS = tuple(KINDS)


def kind_of(value: Any) -> str:
    """The kind of a mission's own key, from its initial value."""
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "number"
    return "string" if isinstance(value, str) else "null"


@dataclass
class SwingRecord:
    """One swing as the mission saw it; ``caught`` is set by the support switch that follows."""

    behavior: str
    controller: str
    support: str
    recovery: bool
    start_time_s: float
    end_time_s: float = float("nan")
    completed: bool = False
    caught: bool = False

    @property
    def success(self) -> bool:
        """The swing ran to the end of its plan and its hook then held the target bar."""
        return self.completed and self.caught


@dataclass
class CatchRecord:
    """One catch's seat phase as the mission saw it (``behaviors.actions.Catch``): it starts
    when the paper's push ends, and ends when the hook is seated or the catch gives up;
    ``offset_m`` is the seat test's last mean offset, ``pushes`` each seat push's (start,
    end) time, s."""

    kind: str
    seat_start_s: float
    end_time_s: float = float("nan")
    seated: bool = False
    offset_m: float = float("nan")
    pushes: list[tuple[float, float]] = field(default_factory=list)
