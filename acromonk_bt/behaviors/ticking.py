"""One tick of a py_trees tree without py_trees' generators: ``tick_tree(root)``.

py_trees ticks a tree through nested generators: each node a tick visits is yielded up
through every composite above it, and each visit formats a debug message and builds
``list(Status)``. On forward_5x (49 nodes, ~13 visited a tick) that is a third of the
control tick's Python. ``tick_tree`` makes the same calls in the same order
(``initialise``, ``update``, ``stop``/``terminate``, the composites' ``current_child``
bookkeeping) as ``root.tick_once()`` for the nodes that keep py_trees' own ``tick`` of
Behaviour, Decorator, Sequence or Selector (py_trees 2.x); a node that overrides ``tick``
(Parallel, OneShot, EternalGuard, ...) is ticked by its own generator, and with py_trees'
debug logging on the whole tree is. tests/test_behaviors_ticking.py checks the two tick
by tick on random trees.
"""

from __future__ import annotations

from collections.abc import Callable
from itertools import islice

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Status
from py_trees.composites import Selector, Sequence
from py_trees.decorators import Decorator

_RUNNING, _SUCCESS, _FAILURE, _INVALID = (
    Status.RUNNING,
    Status.SUCCESS,
    Status.FAILURE,
    Status.INVALID,
)
_STATUSES = tuple(Status)


def tick_tree(root: Behaviour) -> None:
    """Tick ``root`` once, as ``root.tick_once()`` does."""
    if py_trees.logging.level < py_trees.logging.Level.INFO:
        root.tick_once()  # its debug messages are py_trees' to print
        return
    _tick(root)


def _tick(node: Behaviour) -> None:
    handler = _HANDLERS.get(type(node).tick)
    if handler is None:
        for _ in node.tick():
            pass
    else:
        handler(node)


def _finish(node: Behaviour, new_status: Status) -> None:
    """The end of py_trees' Behaviour.tick and Decorator.tick."""
    if new_status not in _STATUSES:
        node.logger.error(
            "A behaviour returned an invalid status, setting to INVALID "
            f"[{new_status}][{node.name}]"
        )
        new_status = _INVALID
    if new_status is not _RUNNING:
        node.stop(new_status)
    node.status = new_status


def _behaviour(node: Behaviour) -> None:
    if node.status is not _RUNNING:
        node.initialise()
    _finish(node, node.update())


def _decorator(node: Decorator) -> None:
    if node.status is not _RUNNING:
        node.initialise()
    _tick(node.decorated)
    _finish(node, node.update())


def _sequence(node: Sequence) -> None:
    children = node.children
    index = 0
    if node.status is not _RUNNING:
        node.current_child = children[0] if children else None
        for child in children:
            if child.status is not _INVALID:
                child.stop(_INVALID)
        node.initialise()
    elif node.memory and node.current_child is not None:
        index = children.index(node.current_child)
    else:
        node.current_child = children[0] if children else None
    if not children:
        node.current_child = None
        node.stop(_SUCCESS)
        return
    for child in islice(children, index, None):
        _tick(child)
        status = child.status
        if status is not _SUCCESS:
            if not node.memory:  # invalidate the rest of the sequence
                for later in islice(children, index + 1, None):
                    if later.status is not _INVALID:
                        later.stop(_INVALID)
            if status is not _RUNNING:
                node.stop(status)
            else:
                node.status = status
            return
        if index + 1 < len(children):
            node.current_child = children[index + 1]
            index += 1
    node.stop(_SUCCESS)


def _selector(node: Selector) -> None:
    children = node.children
    if node.status is not _RUNNING:
        node.current_child = children[0] if children else None
        node.initialise()
    if not children:
        node.current_child = None
        node.stop(_FAILURE)
        return
    if node.memory:
        assert node.current_child is not None  # as py_trees asserts
        index = children.index(node.current_child)
        for child in islice(children, None, index):
            if child.status is not _INVALID:
                child.stop(_INVALID)
    else:
        index = 0
    previous = node.current_child
    for child in islice(children, index, None):
        _tick(child)
        status = child.status
        if status is _RUNNING or status is _SUCCESS:
            node.current_child = child
            if previous is None or previous != child:  # interrupted: lower priorities stop
                passed = False
                for other in children:
                    if passed and other.status is not _INVALID:
                        other.stop(_INVALID)
                    if other == child:
                        passed = True
            if status is _SUCCESS:
                node.stop(status)
            else:
                node.status = status
            return
    node.stop(_FAILURE)
    node.current_child = children[-1]


_HANDLERS: dict[Callable, Callable[..., None]] = {
    Behaviour.tick: _behaviour,
    Decorator.tick: _decorator,
    Sequence.tick: _sequence,
    Selector.tick: _selector,
}
