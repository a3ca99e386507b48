"""TVLQR gain schedules kept on disk between runs, so that a mission starts in well under a
second instead of integrating a Riccati equation per plan (~60 ms each) at every start.

Files live in the user's cache (``$XDG_CACHE_HOME/acromonk_bt/tvlqr``, ``~/.cache`` by
default), never beside the shipped plans, one ``<key>.npz`` per schedule. The key hashes
everything the gains depend on: the pinned model's inertias, joint placements and damping,
the plan's content, the weights, the grid period and the solver's settings. A file is
written atomically and checked when read (its own copy of the key, shapes, finite values,
the grid); anything that fails is ignored (and recomputed), never trusted.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from acromonk_bt.model import PinnedModel
from acromonk_bt.user_cache import load_cached, save_cached, user_cache_dir

_ARRAYS = ("times_s", "k", "s", "x_ref", "u_ref")


def cache_dir() -> Path:
    """Where the schedules are kept: ``$XDG_CACHE_HOME/acromonk_bt/tvlqr``."""
    return user_cache_dir("tvlqr")


def model_digest(model: PinnedModel) -> str:
    """Hash of the pinned dynamics: joint types and placements, inertias, damping, the
    elbow's armature and torque scale."""
    h = hashlib.sha256(model.support.value.encode())
    pin_model = model.model
    for i in range(1, pin_model.njoints):
        inertia = pin_model.inertias[i]
        h.update(pin_model.joints[i].shortname().encode())
        for values in (
            pin_model.jointPlacements[i].homogeneous,
            np.array([inertia.mass]),
            inertia.lever,
            inertia.inertia,
        ):
            h.update(np.ascontiguousarray(values, dtype=float).tobytes())
    h.update(np.ascontiguousarray(model.damping_nms_rad, dtype=float).tobytes())
    # the identified joints' armature and torque scale (none in the URDF's robot, whose
    # keys stay as they were)
    if np.any(pin_model.armature != 0.0) or model.torque_scale != 1.0:
        h.update(np.ascontiguousarray(pin_model.armature, dtype=float).tobytes())
        h.update(np.array([model.torque_scale]).tobytes())
    return h.hexdigest()


def schedule_key(*parts: str) -> str:
    """The file key of a schedule from the digests and settings it depends on."""
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


def load_schedule(key: str) -> dict[str, np.ndarray] | None:
    """The arrays stored under ``key``, or None when absent or not a valid schedule."""
    return load_cached("tvlqr", key, _read, "TVLQR")


def save_schedule(key: str, arrays: dict[str, np.ndarray]) -> None:
    """Store ``arrays`` under ``key`` (atomically); a cache that cannot be written is only
    logged: the run goes on with the gains it computed."""
    save_cached("tvlqr", key, {name: arrays[name] for name in _ARRAYS}, "TVLQR")


def _read(stored: np.lib.npyio.NpzFile) -> dict[str, np.ndarray]:
    arrays = {name: np.array(stored[name], dtype=float) for name in _ARRAYS}
    _check(arrays)
    return arrays


def _check(arrays: dict[str, np.ndarray]) -> None:
    times, s = arrays["times_s"], arrays["s"]
    m = times.size
    shapes = {"k": (m, 4), "s": (m, 4, 4), "x_ref": (m, 4), "u_ref": (m,)}
    for name, shape in shapes.items():
        if arrays[name].shape != shape:
            raise ValueError(f"{name} has shape {arrays[name].shape}, expected {shape}")
    if m < 2 or times[0] != 0.0 or not np.all(np.diff(times) > 0.0):
        raise ValueError("the time grid does not start at 0 and increase")
    if not all(np.isfinite(arrays[name]).all() for name in _ARRAYS):
        raise ValueError("non-finite values")
    if not np.allclose(s, np.transpose(s, (0, 2, 1)), rtol=1e-9, atol=1e-12):
        raise ValueError("the cost-to-go is not symmetric")
