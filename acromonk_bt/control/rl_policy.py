"""The PPO BF policy at run time: an MLP forward pass in numpy from a small ``.npz``
(written by ``acromonk rl export``), behind the controller contract."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from acromonk_bt.control.base import DEFAULT_TORQUE_LIMIT_NM, Controller
from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support
from acromonk_bt.resources import resource_path
from acromonk_bt.trajectory import Trajectory

FORMAT_VERSION = 1
DEFAULT_POLICY_RATE_HZ = 80.0  # the robot ran the paper's policy at 80 Hz (Sec. IV-C)
PAPER_EPISODE_S = 2.0  # paper Sec. III-C2: the episodes' length (where a policy file is silent)
_ACTIVATIONS = {"tanh": np.tanh, "relu": lambda z: np.maximum(z, 0.0)}


def shipped_policy(support: Support = Support.HOOK_1) -> Path:
    """The trained BF policy that ships with the package for swings hanging from
    ``support``: its own (``bf_<support>.npz``), else hook_1's."""
    own = resource_path("policies", f"bf_{Support(support).value}.npz")
    return own if own.is_file() else resource_path("policies", "bf_hook_1.npz")


@dataclass(frozen=True)
class NumpyPolicy:
    """A deterministic MLP policy: observation (4,) -> action in [-1, 1] (times
    ``torque_limit_nm``). ``meta`` keeps what the policy was trained for."""

    weights: tuple[np.ndarray, ...]  # (out, in) per layer
    biases: tuple[np.ndarray, ...]
    activation: str
    meta: dict[str, Any]

    @property
    def layer_sizes(self) -> tuple[int, ...]:
        return (self.weights[0].shape[1], *(w.shape[0] for w in self.weights))

    @property
    def torque_limit_nm(self) -> float:
        return float(self.meta["torque_limit_nm"])

    def action(self, observation: np.ndarray) -> float:
        """The mean action (SB3's deterministic one), clipped to [-1, 1]."""
        z = np.asarray(observation, dtype=np.float64)
        act = _ACTIVATIONS[self.activation]
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            z = w @ z + b
            if i < len(self.weights) - 1:
                z = act(z)
        return float(np.clip(z[0], -1.0, 1.0))

    def save(self, path: Path) -> None:
        """Write atomically (temp file, then rename)."""
        arrays = {f"w{i}": w for i, w in enumerate(self.weights)}
        arrays |= {f"b{i}": b for i, b in enumerate(self.biases)}
        meta = {**self.meta, "format_version": FORMAT_VERSION, "activation": self.activation}
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        with tmp.open("wb") as f:
            np.savez(f, meta=np.array(json.dumps(meta)), **arrays)
        tmp.replace(path)

    @classmethod
    def load(cls, path: Path) -> NumpyPolicy:
        """Read a policy ``.npz``; a one-line UsageError names what is wrong with it."""
        try:
            with np.load(path, allow_pickle=False) as data:
                meta = json.loads(str(data["meta"]))
                n = sum(1 for k in data.files if k.startswith("w"))
                weights = tuple(np.asarray(data[f"w{i}"], dtype=np.float64) for i in range(n))
                biases = tuple(np.asarray(data[f"b{i}"], dtype=np.float64) for i in range(n))
        except (OSError, KeyError, ValueError) as error:
            raise UsageError(
                str(path), f"not a policy file ({error})", "write one with acromonk rl export"
            ) from None
        if (
            meta.get("format_version") != FORMAT_VERSION
            or meta.get("activation") not in _ACTIVATIONS
        ):
            raise UsageError(
                str(path), "unknown policy format", "re-export with acromonk rl export"
            )
        sizes = [4, *(b.shape[0] for b in biases)]
        if (
            n == 0
            or sizes[-1] != 1
            or any(w.shape != (sizes[i + 1], sizes[i]) for i, w in enumerate(weights))
        ):
            raise UsageError(
                str(path), f"layer shapes {[w.shape for w in weights]} do not chain 4 -> 1"
            )
        return cls(weights, biases, str(meta["activation"]), meta)


class RLPolicy(Controller):
    """The policy's torque, updated at ``rate_hz`` and held between updates.

    ``torque_scale`` multiplies the policy's torque (the paper used 0.92 for the robot's
    other arm). If the training episodes ended at ||q - q_F|| < Δq (the paper's setting),
    the torque is zero from there until the next ``reset``: the policy never saw what
    follows and the catch takes over.
    """

    requires_trajectory = False

    def __init__(
        self,
        policy: NumpyPolicy,
        rate_hz: float = DEFAULT_POLICY_RATE_HZ,
        torque_scale: float = 1.0,
        torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM,
    ) -> None:
        super().__init__(torque_limit_nm)
        if not (math.isfinite(rate_hz) and rate_hz > 0.0):
            raise UsageError("rl policy", f"rate {rate_hz} Hz", "use a positive rate, e.g. 80")
        if not (math.isfinite(torque_scale) and 0.0 < torque_scale <= 2.0):
            raise UsageError("rl policy", f"torque scale {torque_scale}", "use 0 < scale <= 2")
        self.policy = policy
        self.period_s = 1.0 / rate_hz
        self.torque_scale = torque_scale
        self.q_target_rad = np.asarray(policy.meta["q_target_rad"], dtype=float)
        self.target_tolerance_rad = float(policy.meta["target_tolerance_rad"])
        self.stops_at_target = bool(policy.meta.get("end_at_target", True))
        # how long a swing the policy was trained to fly (its episodes' length)
        self.horizon_s = float(policy.meta.get("episode_s", PAPER_EPISODE_S))
        self._next_update_s = 0.0
        self._held_nm = 0.0
        self.reached = False

    @property
    def finished(self) -> bool:
        return self.reached and self.stops_at_target

    def _on_reset(self, trajectory: Trajectory | None) -> None:
        self._next_update_s = -math.inf
        self._held_nm = 0.0
        self.reached = False

    def _compute(self, t_s: float, x: np.ndarray) -> float:
        if np.linalg.norm(x[:2] - self.q_target_rad) < self.target_tolerance_rad:
            self.reached = True
        if self.reached and self.stops_at_target:
            return 0.0
        if t_s >= self._next_update_s - 1e-9:
            action = self.policy.action(x)
            self._held_nm = self.torque_scale * action * self.policy.torque_limit_nm
            # one period after the last scheduled update: the rate does not drift with the tick
            scheduled = self._next_update_s + self.period_s
            self._next_update_s = scheduled if scheduled > t_s else t_s + self.period_s
        return self._held_nm


# A policy flown on the arm it was not trained on (the shipped files are one per arm) drives
# the other arm with this times its torque (the paper: 0.92). Neither works for the hook_1
# TVLQR clone on hook_2 (acromonk rl evaluate policies/bf_hook_1.npz --support hook_2
# --torque-scale S --trials 20: 0 landings with 1.0 and with 0.92): the arms' plans differ.
HOOK_2_TORQUE_SCALE = 1.0


def make_rl_policy(
    support: Support,
    torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM,
    path: Path | None = None,
    rate_hz: float = DEFAULT_POLICY_RATE_HZ,
    torque_scale: float | None = None,
) -> RLPolicy:
    """The shipped policy for swings hanging from ``support`` (or ``path``'s); the torque
    scale defaults to 1 on the support it was trained for, ``HOOK_2_TORQUE_SCALE`` else."""
    policy = NumpyPolicy.load(path if path is not None else shipped_policy(support))
    if torque_scale is None:
        trained_for = Support(policy.meta.get("support", Support.HOOK_1.value))
        torque_scale = 1.0 if support is trained_for else HOOK_2_TORQUE_SCALE
    return RLPolicy(policy, rate_hz, torque_scale, torque_limit_nm)
