"""Simulation ground truth sampled once per tick for the recording (never for control):
the true pose, the true pinned state of the tick's support, and hook-bar contact points."""

from __future__ import annotations

import math

import numpy as np

from acromonk_bt.model import ELBOW_JOINT, Support
from acromonk_bt.sim.backend import SimBackend
from acromonk_bt.sim.scene import HOOKS

MAX_CONTACTS = 16  # per tick; a hook pressed into its groove touches up to ~8 capsules


class SimTruth:
    """Per-tick ground truth of a ``SimBackend`` in preallocated arrays.

    Reads the backend's MuJoCo ``data`` as the last step left it (the instant of the tick's
    sensor frame), without running anything. Rows past ``n`` are unset.
    """

    def __init__(self, backend: SimBackend) -> None:
        self.backend = backend
        self.capacity = 0
        self.n = 0

    def allocate(self, capacity: int) -> None:
        """Size the arrays for a run of at most ``capacity`` ticks."""
        scene = self.backend.scene
        self.capacity, self.n = capacity, 0
        self.qpos = np.zeros((capacity, 4))  # [y, z, pitch, elbow] at hook_1's groove
        self.x = np.zeros((capacity, 4))  # pinned state of the tick's support
        self.contacts_yz = np.full((capacity, MAX_CONTACTS, 2), math.nan)
        adr, robot = scene.qpos_adr, set().union(*scene.hook_geoms.values())
        self._qpos_adr = [adr[k] for k in ("y", "z", "pitch", ELBOW_JOINT)]
        self._robot_geoms = robot | {scene.model.geom(f"{h.value}_arm").id for h in HOOKS}
        self._bar_geoms = set(scene.bar_geoms)

    def sample(self, support_code: int) -> None:
        """Append the truth of this instant; ``support_code`` 1/2 is the tick's support."""
        k = self.n
        if k >= self.capacity:
            return
        data = self.backend.data
        self.qpos[k] = data.qpos[self._qpos_adr]
        support = Support.HOOK_1 if support_code == 1 else Support.HOOK_2
        self.x[k] = self.backend.pinned_state(support)
        found = 0
        for i in range(data.ncon):
            contact = data.contact[i]
            g1, g2 = int(contact.geom1), int(contact.geom2)
            robot_bar = (g1 in self._robot_geoms and g2 in self._bar_geoms) or (
                g2 in self._robot_geoms and g1 in self._bar_geoms
            )
            if robot_bar and found < MAX_CONTACTS:
                self.contacts_yz[k, found] = contact.pos[1:3]
                found += 1
        self.n = k + 1
