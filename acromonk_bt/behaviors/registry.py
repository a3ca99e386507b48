"""Every node type a YAML tree may use, one line each (``NODE_TYPES``).

Our nodes declare their own ``DOC``, ``PARAMETERS``, ``default_name`` and, where the schema
cannot say everything, ``CHECK`` beside their code (actions.py, conditions.py,
decorators.py); the composites and decorators of py_trees, which are not ours, are
declared here. ``acromonk tree nodes`` prints this table.
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import ParallelPolicy

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.actions import Catch, Idle, Release, Swing, SwitchSupport
from acromonk_bt.behaviors.conditions import AtFixedPoint, Check, Settled, SwingHookHolds
from acromonk_bt.behaviors.decorators import MissionTimeout
from acromonk_bt.behaviors.limits import MAX_COUNT
from acromonk_bt.behaviors.params import Builder, NodeType, Param


def _leaf(name: str, cls: Any) -> NodeType:
    """The node type of one of our leaf classes, from what the class declares."""
    return NodeType(
        name,
        "leaf",
        cls.DOC,
        cls.PARAMETERS,
        lambda node_name, params, children: cls(node_name, **params),
        cls.default_name,
        getattr(cls, "CHECK", None),
    )


def _wrap(cls: type) -> Builder:
    return lambda name, params, children: cls(name=name, child=children[0], **params)


def _decorator(name: str, cls: Any) -> NodeType:
    """The node type of one of our decorator classes, from what the class declares."""
    return NodeType(name, "decorator", cls.DOC, cls.PARAMETERS, _wrap(cls), cls.default_name)


def _outcome_map(name: str, cls: type, doc: str) -> NodeType:
    """A py_trees decorator that maps the child's status, without parameters."""
    return NodeType(name, "decorator", doc, (), _wrap(cls), lambda params: name)


def _parallel(name: str, params: dict[str, Any], children: list[Any]) -> Any:
    policy_cls = {
        "success_on_all": ParallelPolicy.SuccessOnAll,
        "success_on_one": ParallelPolicy.SuccessOnOne,
    }[params["policy"]]
    policy = (
        policy_cls(synchronise=params["synchronise"])
        if policy_cls is ParallelPolicy.SuccessOnAll
        else policy_cls()
    )
    return py_trees.composites.Parallel(name=name, policy=policy, children=children)


_MEMORY = Param(
    "memory",
    "boolean",
    "true: resume at the running child on the next tick; false: re-tick from the first child",
)
_PARALLEL_PARAMS = (
    Param(
        "policy",
        "string",
        "success_on_all or success_on_one",
        "success_on_all",
        ("success_on_all", "success_on_one"),
    ),
    Param(
        "synchronise",
        "boolean",
        "success_on_all: do not re-tick children that already succeeded",
        True,
    ),
)
_D = py_trees.decorators

_TYPES = (
    NodeType(
        "sequence",
        "composite",
        "Run children in order; FAILURE at the first failing child, SUCCESS after all.",
        (_MEMORY,),
        lambda name, p, ch: py_trees.composites.Sequence(name, p["memory"], ch),
        lambda p: "sequence",
    ),
    NodeType(
        "selector",
        "composite",
        "Try children in order; SUCCESS at the first succeeding child (a fallback).",
        (_MEMORY,),
        lambda name, p, ch: py_trees.composites.Selector(name, p["memory"], ch),
        lambda p: "selector",
    ),
    NodeType(
        "parallel",
        "composite",
        "Tick all children every tick; the policy decides when it succeeds.",
        _PARALLEL_PARAMS,
        _parallel,
        lambda p: "parallel",
    ),
    NodeType(
        "repeat",
        "decorator",
        "Re-run the child until it has succeeded num_success times; FAILURE on a failure.",
        (Param("num_success", "integer", "successes needed", minimum=1, maximum=MAX_COUNT),),
        _wrap(_D.Repeat),
        lambda p: f"repeat x{p['num_success']}",
    ),
    NodeType(
        "retry",
        "decorator",
        "Re-run a failing child, up to num_failures failures; SUCCESS on a success.",
        (Param("num_failures", "integer", "failures allowed", minimum=1, maximum=MAX_COUNT),),
        _wrap(_D.Retry),
        lambda p: f"retry x{p['num_failures']}",
    ),
    _decorator("timeout", MissionTimeout),
    _outcome_map("inverter", _D.Inverter, "SUCCESS <-> FAILURE."),
    _outcome_map("success_is_failure", _D.SuccessIsFailure, "SUCCESS -> FAILURE."),
    _outcome_map("failure_is_success", _D.FailureIsSuccess, "FAILURE -> SUCCESS."),
    _outcome_map(
        "failure_is_running",
        _D.FailureIsRunning,
        "FAILURE -> RUNNING: wait until a condition holds.",
    ),
    _outcome_map("success_is_running", _D.SuccessIsRunning, "SUCCESS -> RUNNING."),
    _outcome_map("running_is_failure", _D.RunningIsFailure, "RUNNING -> FAILURE."),
    _outcome_map("running_is_success", _D.RunningIsSuccess, "RUNNING -> SUCCESS."),
    _leaf("release", Release),
    _leaf("swing", Swing),
    _leaf("catch", Catch),
    _leaf("idle", Idle),
    _leaf("switch_support", SwitchSupport),
    _leaf("at_fixed_point", AtFixedPoint),
    _leaf("swing_hook_holds", SwingHookHolds),
    _leaf("settled", Settled),
    _leaf("check", Check),
    NodeType(
        "success",
        "leaf",
        "Always SUCCESS.",
        (),
        lambda name, p, ch: py_trees.behaviours.Success(name),
        lambda p: "success",
    ),
    NodeType(
        "failure",
        "leaf",
        "Always FAILURE.",
        (),
        lambda name, p, ch: py_trees.behaviours.Failure(name),
        lambda p: "failure",
    ),
)

NODE_TYPES: dict[str, NodeType] = {t.name: t for t in _TYPES}


# Keys a mission's ``blackboard:`` section may not set: the runner owns them.
RESERVED_KEYS = frozenset(keys.RUNNER_KEYS)
