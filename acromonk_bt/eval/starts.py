"""Start states drawn around a release: the robot never starts with a hook inside a bar.

A release leaves the swing hook just off the bar behind (the plans' x0 keep 0.1-0.8 mm of
shell clearance). sigma_BR0's 0.03 rad in q1 moves the hook ~15 mm, so a plain normal draw
puts it up to 15 mm inside that bar in about half the trials, and MuJoCo then throws it out
with a first-step force of tens to thousands of newtons (benchmarks/start_contacts.py): a
kick the robot, whose hook has left the bar when its release is detected, never gets.
Such a draw is drawn again.
"""

from __future__ import annotations

import numpy as np

from acromonk_bt.backend import InitialCondition
from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support
from acromonk_bt.sim.backend import SimBackend

# Deepest contact a start may have: MuJoCo's soft contact of a hook resting beside a bar
MAX_START_DEPTH_M = 0.0005
MAX_DRAWS = 100


def released_start(
    backend: SimBackend,
    mean: np.ndarray,
    std: np.ndarray,
    rng: np.random.Generator,
    support_bar: int,
    where: str,
    support: Support = Support.HOOK_1,
) -> np.ndarray:
    """``mean`` + N(0, ``std``), drawn again while any contact of the pinned state on
    ``support_bar`` (hanging from ``support``) is deeper than ``MAX_START_DEPTH_M``; the
    backend is left reset there. The first draw is the plain one: a clear start is kept."""
    for _ in range(MAX_DRAWS):
        x0 = np.asarray(mean, dtype=float) + rng.normal(0.0, std)
        start = InitialCondition(
            fixed_point=None, x=tuple(x0), support_bar=support_bar, support=support
        )
        backend.reset(start)
        data = backend.data
        if all(data.contact[i].dist > -MAX_START_DEPTH_M for i in range(data.ncon)):
            return x0
    raise UsageError(where, f"no start off the bars in {MAX_DRAWS} draws")
