"""The common shape of every AcroMonk node: declared blackboard keys, mission time, safe exit."""

from __future__ import annotations

import math

import numpy as np
import py_trees
from py_trees.common import Access, Status

from acromonk_bt.behaviors import keys
from acromonk_bt.model import Support


class AcromonkBehaviour(py_trees.behaviour.Behaviour):
    """A behaviour that reads the estimated state and mission time; subclasses add keys.

    Every node reads ``/state/time_s``, ``/state/x`` and ``/state/support``. Nodes that
    command the elbow call ``_command`` and get a zero torque request back on exit.

    The keys are declared on the node's client (py_trees checks and shows the access); the
    per-tick reads and writes of these absolute, unremapped keys then go to the
    blackboard's storage directly, as the client would after its checks, which cost ~5 us
    a call and a tick makes ~20 of them (issue 17). py_trees' activity stream, off unless a
    debugging tool enables it, does not see them.
    """

    commands_elbow = False

    def __init__(self, name: str) -> None:
        super().__init__(name=name)
        self.bb = self.attach_blackboard_client(name=name)
        for key in (keys.TIME_S, keys.X, keys.SUPPORT):
            self.bb.register_key(key=key, access=Access.READ)
        if self.commands_elbow:
            for key in (keys.TORQUE_NM, keys.DESIRED_X, keys.DESIRED_U_NM, keys.PHASE):
                self.bb.register_key(key=key, access=Access.WRITE)
        self._storage = py_trees.blackboard.Blackboard.storage

    def _time_s(self) -> float:
        return self._storage[keys.TIME_S]

    def _x(self) -> np.ndarray:
        return self._storage[keys.X]

    def _support(self) -> Support:
        return self._storage[keys.SUPPORT]

    def _command(
        self, torque_nm: float, desired_x: np.ndarray = keys.NAN_X, desired_u_nm: float = math.nan
    ) -> None:
        """Request ``torque_nm`` (pinned u of the current support) for this tick."""
        storage = self._storage
        storage[keys.TORQUE_NM] = float(torque_nm)
        storage[keys.DESIRED_X] = desired_x
        storage[keys.DESIRED_U_NM] = desired_u_nm
        storage[keys.PHASE] = self.name

    def terminate(self, new_status: Status) -> None:
        """Leave the torque request at zero, whether finished or preempted."""
        if self.commands_elbow:
            self._command(0.0)
