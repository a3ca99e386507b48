"""Decorators that run on mission time (the backend clock), not on the wall clock."""

from __future__ import annotations

from typing import Any, ClassVar

import py_trees
from py_trees.common import Access, Status

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.params import DURATION, Param


class MissionTimeout(py_trees.decorators.Decorator):
    """FAILURE (and the child stopped) when the child is still RUNNING after ``duration_s``
    of backend time; py_trees' own Timeout uses the wall clock, which a simulation outruns."""

    DOC: ClassVar[str] = "FAILURE when the child is still running after duration_s of mission time."
    PARAMETERS: ClassVar[tuple[Param, ...]] = (
        Param("duration_s", "number", "time limit, s", **DURATION),
    )

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return f"timeout {params['duration_s']} s"

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, duration_s: float) -> None:
        super().__init__(name=name, child=child)
        self.duration_s = duration_s
        self.bb = self.attach_blackboard_client(name=name)
        self.bb.register_key(key=keys.TIME_S, access=Access.READ)
        self._deadline_s = 0.0

    def initialise(self) -> None:
        self._deadline_s = self.bb.get(keys.TIME_S) + self.duration_s

    def update(self) -> Status:
        if self.decorated.status == Status.RUNNING and self.bb.get(keys.TIME_S) > self._deadline_s:
            self.feedback_message = f"timed out after {self.duration_s} s"
            self.decorated.stop(Status.INVALID)
            return Status.FAILURE
        return self.decorated.status
