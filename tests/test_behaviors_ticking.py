"""``tick_tree`` against py_trees' own ``tick_once``: the same calls, in the same order, and
the same statuses after every tick, on random trees of every composite and decorator the
mission YAML can use (and some that override ``tick``, which take py_trees' path)."""

from __future__ import annotations

import random

import py_trees
import pytest
from py_trees.common import ParallelPolicy, Status

from acromonk_bt.behaviors.ticking import tick_tree

_LEAF_STATUSES = (Status.RUNNING, Status.SUCCESS, Status.FAILURE)


class _Scripted(py_trees.behaviour.Behaviour):
    """A leaf returning statuses from its own seeded stream and logging every call."""

    def __init__(self, name: str, seed: int, calls: list) -> None:
        super().__init__(name)
        self._rng = random.Random(seed)
        self._calls = calls

    def initialise(self) -> None:
        self._calls.append(("initialise", self.name))

    def update(self) -> Status:
        status = self._rng.choice(_LEAF_STATUSES)
        self._calls.append(("update", self.name, status))
        return status

    def terminate(self, new_status: Status) -> None:
        self._calls.append(("terminate", self.name, new_status))


def _tree(seed: int, calls: list) -> py_trees.behaviour.Behaviour:
    """A random tree (depth <= 4) of Sequence, Selector (memory or not), Parallel and
    decorators over scripted leaves; the same seed builds the same tree."""
    rng = random.Random(seed)
    counter = iter(range(10_000))

    def node(depth: int) -> py_trees.behaviour.Behaviour:
        name = f"n{next(counter)}"
        kind = rng.choice(["leaf", "seq", "sel", "par", "dec"]) if depth < 4 else "leaf"
        if kind == "leaf":
            return _Scripted(name, rng.randrange(1 << 30), calls)
        if kind == "dec":
            child = node(depth + 1)
            make = rng.choice(
                [
                    lambda: py_trees.decorators.Inverter(name, child),
                    lambda: py_trees.decorators.FailureIsRunning(name, child),
                    lambda: py_trees.decorators.FailureIsSuccess(name, child),
                    lambda: py_trees.decorators.SuccessIsRunning(name, child),
                    lambda: py_trees.decorators.Retry(name, child, 2),
                    lambda: py_trees.decorators.Repeat(name, child, 3),
                    lambda: py_trees.decorators.OneShot(
                        name, child, py_trees.common.OneShotPolicy.ON_COMPLETION
                    ),
                ]
            )
            return make()
        children = [node(depth + 1) for _ in range(rng.randint(0, 4))]
        if kind == "par":
            policy = rng.choice([ParallelPolicy.SuccessOnAll(), ParallelPolicy.SuccessOnOne()])
            return py_trees.composites.Parallel(name, policy, children)
        cls = py_trees.composites.Sequence if kind == "seq" else py_trees.composites.Selector
        return cls(name, rng.random() < 0.5, children)

    return node(0)


def _states(root: py_trees.behaviour.Behaviour) -> list:
    return [
        (n.name, n.status, getattr(getattr(n, "current_child", None), "name", None))
        for n in root.iterate()
    ]


@pytest.mark.parametrize("seed", range(60))
def test_tick_tree_makes_py_trees_calls_in_its_order(seed: int) -> None:
    reference_calls: list = []
    fast_calls: list = []
    reference, fast = _tree(seed, reference_calls), _tree(seed, fast_calls)
    for tick in range(40):
        if reference.status in (Status.SUCCESS, Status.FAILURE) and tick % 7 == 0:
            reference.stop(Status.INVALID)  # as a runner restarting a finished tree
            fast.stop(Status.INVALID)
        reference.tick_once()
        tick_tree(fast)
        assert fast_calls == reference_calls, f"tree {seed}, tick {tick}"
        assert _states(fast) == _states(reference), f"tree {seed}, tick {tick}"


def test_tick_tree_falls_back_to_py_trees_with_debug_logging(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls: list = []
    root = _tree(3, calls)
    monkeypatch.setattr(py_trees.logging, "level", py_trees.logging.Level.DEBUG)
    ticked: list = []
    monkeypatch.setattr(root, "tick_once", lambda: ticked.append(root))
    tick_tree(root)
    assert ticked == [root]
