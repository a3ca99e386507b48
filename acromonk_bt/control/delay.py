"""A controller's torque that takes effect later than the reading it was computed from.

The hardware loop sends each torque with the next tick's frame (one control period late).
Feedback on a state that old loses the phase margin PD and TVLQR were tuned with (PD with
the paper's Kp has no stable Kd left, control/pd.py); acting on the state predicted for the
time the torque takes effect, integrated with the support's model under the torques
already sent, gives back the undelayed loop for an exact model.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from acromonk_bt.control.rollout import rk4_step
from acromonk_bt.model import PinnedModel


class ActuationDelay:
    """The torques sent but not yet in effect, and where they carry the robot.

    Args:
        model: the pinned model of the support the controller serves.
        delay_s: from a reading to the torque computed from it taking effect, > 0.
        period_s: how long each torque is held (the backend's control period).
    """

    def __init__(self, model: PinnedModel, delay_s: float, period_s: float) -> None:
        if not (math.isfinite(delay_s) and delay_s > 0.0):
            raise ValueError(f"actuation delay {delay_s} s: must be finite and > 0")
        if not (math.isfinite(period_s) and period_s > 0.0):
            raise ValueError(f"control period {period_s} s: must be positive")
        self.model = model
        self.delay_s = float(delay_s)
        self.period_s = float(period_s)
        # oldest first: the one in effect now, then the ones still on their way
        in_flight = math.ceil(delay_s / period_s - 1e-9)
        self._in_flight_nm: deque[float] = deque(maxlen=in_flight)
        # the oldest torque's share: what is left of the delay beyond the newer ones' periods
        self._oldest_s = self.delay_s - (in_flight - 1) * self.period_s
        self.reset()

    def reset(self) -> None:
        """A new swing: what the previous node sent is unknown here, taken as no torque
        (one period's error at the swing's first tick)."""
        self._in_flight_nm.extend([0.0] * (self._in_flight_nm.maxlen or 0))

    def sent(self, torque_nm: float) -> None:
        """The torque this tick returned: it takes effect ``delay_s`` from the reading."""
        self._in_flight_nm.append(float(torque_nm))

    def predicted(self, x: np.ndarray) -> np.ndarray:
        """``x`` carried ``delay_s`` ahead under the torques already sent, in order: the
        oldest for what is left of the delay beyond the newer ones' whole periods."""
        dt_s = self._oldest_s
        for u_nm in self._in_flight_nm:
            x = rk4_step(self.model, x, u_nm, dt_s)
            dt_s = self.period_s
        return x
