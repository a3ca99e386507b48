"""Perturbations of a backend, each a small wrapper over one forwarding base.

A wrapper is itself a ``Backend``, so perturbations stack (``DelayedReadings(Impulse(sim))``)
and the runner never knows. Torque noise and lag are the motor's own (``ActuatorConfig``):
they act inside the physics step, finer than a wrapper at the control rate could.
"""

from __future__ import annotations

from collections import deque

from acromonk_bt.backend import Backend, InitialCondition, SensorFrame
from acromonk_bt.model import Support
from acromonk_bt.sim.backend import SimBackend

IMPULSE_DURATION_S = 0.01
# The body an impulse pushes: the swing arm, the one not hanging from the support hook.
_SWING_BODY = {Support.HOOK_1: "link_2", Support.HOOK_2: "hook_1"}


class BackendWrapper:
    """A backend that forwards every call to ``backend``; a wrapper overrides what it changes."""

    def __init__(self, backend: Backend) -> None:
        self.backend = backend
        self.control_period_s = backend.control_period_s
        # what the runner reads off a backend: the wrapped one's, unchanged
        self.actuation_delay_s = float(getattr(backend, "actuation_delay_s", 0.0))
        self.hook_geometry = getattr(backend, "hook_geometry", None)

    @property
    def unwrapped(self) -> Backend:
        """The backend under every wrapper."""
        inner = self.backend
        return inner.unwrapped if isinstance(inner, BackendWrapper) else inner

    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        return self.backend.reset(initial, seed)

    def read(self) -> SensorFrame:
        return self.backend.read()

    def apply(self, torque_nm: float) -> None:
        self.backend.apply(torque_nm)

    def step(self) -> None:
        self.backend.step()

    def close(self) -> None:
        self.backend.close()


class DelayedReadings(BackendWrapper):
    """Readings that arrive ``delay_ticks`` control ticks late (measurement delay)."""

    def __init__(self, backend: Backend, delay_ticks: int) -> None:
        super().__init__(backend)
        if delay_ticks < 0:
            raise ValueError(f"delay of {delay_ticks} ticks: must be >= 0")
        self.delay_ticks = delay_ticks
        self._frames: deque[SensorFrame] = deque()

    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        frame = self.backend.reset(initial, seed)
        self._frames = deque([frame] * (self.delay_ticks + 1))
        return frame

    def read(self) -> SensorFrame:
        """The reading of ``delay_ticks`` ago, stamped with the current time."""
        if self.delay_ticks == 0:
            return self._frames[0]
        return self._frames[0]._replace(time_s=self._frames[-1].time_s)

    def step(self) -> None:
        self.backend.step()
        self._frames.append(self.backend.read())
        self._frames.popleft()


class Impulse(BackendWrapper):
    """One push on the swing arm: world (y, z) force ``force_yz_n`` for ``duration_s`` from
    simulation time ``at_s``. The swing arm is the one not hanging from the support the
    simulation holds when the push begins (on a mission the arms take turns). The backend
    under the wrappers must be a ``SimBackend``."""

    def __init__(
        self,
        backend: Backend,
        at_s: float,
        force_yz_n: tuple[float, float],
        duration_s: float = IMPULSE_DURATION_S,
    ) -> None:
        super().__init__(backend)
        if not isinstance(self.unwrapped, SimBackend):
            raise TypeError("an impulse pushes a simulated robot: wrap a SimBackend")
        self.sim: SimBackend = self.unwrapped
        self.at_s = at_s
        self.force_yz_n = force_yz_n
        self.duration_s = duration_s
        self._body = -1

    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        frame = self.backend.reset(initial, seed)
        self._body = -1
        return frame

    def step(self) -> None:
        on = self.at_s <= self.sim.time_s < self.at_s + self.duration_s
        if on and self._body < 0:
            swing_arm = _SWING_BODY[self.sim.ground_truth().support]
            self._body = self.sim.model.body(swing_arm).id
        if self._body >= 0:
            self.sim.data.xfrc_applied[self._body, 1:3] = self.force_yz_n if on else (0.0, 0.0)
        self.backend.step()


class SettleOnClose(BackendWrapper):
    """``close`` first lets the robot hang ``settle_s`` at zero torque, so that the ground
    truth afterwards says where it came to rest, not where a catch was mid-bounce."""

    def __init__(self, backend: Backend, settle_s: float) -> None:
        super().__init__(backend)
        self.settle_ticks = round(settle_s / backend.control_period_s)
        self._open = False

    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        frame = self.backend.reset(initial, seed)
        self._open = True
        return frame

    def close(self) -> None:
        if self._open:
            self._open = False
            for _ in range(self.settle_ticks):
                self.backend.apply(0.0)
                self.backend.step()
        self.backend.close()
