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

    def _time_s(self) -> float:
        return self.bb.get(keys.TIME_S)

    def _x(self) -> np.ndarray:
        return self.bb.get(keys.X)

    def _support(self) -> Support:
        return self.bb.get(keys.SUPPORT)

    def _command(
        self, torque_nm: float, desired_x: np.ndarray = keys.NAN_X, desired_u_nm: float = math.nan
    ) -> None:
        """Request ``torque_nm`` (pinned u of the current support) for this tick."""
        self.bb.set(keys.TORQUE_NM, float(torque_nm))
        self.bb.set(keys.DESIRED_X, desired_x)
        self.bb.set(keys.DESIRED_U_NM, desired_u_nm)
        self.bb.set(keys.PHASE, self.name)

    def terminate(self, new_status: Status) -> None:
        """Leave the torque request at zero, whether finished or preempted."""
        if self.commands_elbow:
            self._command(0.0)
