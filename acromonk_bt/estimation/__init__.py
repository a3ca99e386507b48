"""State estimation: SensorFrame -> pinned state x of the current support.

The runner talks to an ``Estimator``; ``ImuPassThrough`` computes x from each frame as the
hardware scripts do; the EKF (a later issue) replaces it behind the same interface.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from acromonk_bt.backend import SensorFrame
from acromonk_bt.estimation.imu import ImuPassThrough
from acromonk_bt.model import Support


class Estimator(Protocol):
    """What the runner needs from a state estimator."""

    def reset(self, frame: SensorFrame, support: Support) -> np.ndarray:
        """Start from the first reading; return x, shape (4,)."""

    def update(self, frame: SensorFrame, support: Support, torque_nm: float) -> np.ndarray:
        """x for ``frame`` hanging from ``support``; ``torque_nm`` is the pinned u applied
        since the previous frame (for estimators that predict)."""


__all__ = ["Estimator", "ImuPassThrough"]
