"""Every node type a YAML tree may use: its parameters (type, default, doc) and its builder.

The loader validates a node against ``NodeType.schema()`` (JSON Schema) and its
``NodeType.check`` before calling ``NodeType.build``; ``acromonk tree nodes`` prints this
table.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import py_trees
from py_trees.common import ParallelPolicy

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.actions import (
    RELEASE_PROFILES,
    SWINGS,
    Catch,
    Idle,
    Release,
    Swing,
    SwitchSupport,
)
from acromonk_bt.behaviors.conditions import (
    FIXED_POINTS,
    HANG_TOLERANCE_RAD,
    NEIGHBOUR_BARS,
    OPERATORS,
    AtFixedPoint,
    Check,
    Settled,
    SwingHookHolds,
)
from acromonk_bt.behaviors.decorators import MissionTimeout
from acromonk_bt.behaviors.limits import (
    MAX_CHECK_VALUE,
    MAX_COUNT,
    MAX_DURATION_S,
    MAX_NAME_CHARS,
    MAX_STRING_CHARS,
)
from acromonk_bt.behaviors.validation import NodeCheck, check_comparison, check_swing
from acromonk_bt.control.base import DEFAULT_TORQUE_LIMIT_NM

REQUIRED = object()  # marks a parameter without default

_JSON_TYPES = {
    "number": {"type": "number"},
    "integer": {"type": "integer"},
    "boolean": {"type": "boolean"},
    "string": {"type": "string"},
    "path": {"type": "string", "minLength": 1},
}


@dataclass(frozen=True)
class Param:
    """One parameter of a node type."""

    name: str
    type: str  # number | integer | boolean | string | path
    doc: str
    default: Any = REQUIRED
    choices: tuple[str, ...] | None = None
    minimum: float | None = None
    exclusive_minimum: float | None = None
    maximum: float | None = None
    nullable: bool = False
    torque: bool = False  # |value| within the mission's motor_limit_nm (checked by the loader)

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def schema(self) -> dict[str, Any]:
        """JSON Schema of the value."""
        schema: dict[str, Any] = dict(_JSON_TYPES[self.type])
        if self.choices is not None:
            schema["enum"] = list(self.choices)
        if self.minimum is not None:
            schema["minimum"] = self.minimum
        if self.exclusive_minimum is not None:
            schema["exclusiveMinimum"] = self.exclusive_minimum
        if self.maximum is not None:
            schema["maximum"] = self.maximum
        if self.type in ("string", "path"):
            schema["maxLength"] = MAX_STRING_CHARS
        if self.nullable:  # bounds and lengths apply to numbers and strings only
            schema["type"] = [schema["type"], "null"]
            if "enum" in schema:
                schema["enum"].append(None)
        return schema

    def type_text(self) -> str:
        text = " | ".join(self.choices) if self.choices else self.type
        return text + (" | null" if self.nullable else "")


Builder = Callable[[str, dict[str, Any], list[py_trees.behaviour.Behaviour]], Any]


@dataclass(frozen=True)
class NodeType:
    """A ``type:`` a YAML node may have. ``kind`` is leaf, composite (``children:``) or
    decorator (``child:``)."""

    name: str
    kind: str
    doc: str
    params: tuple[Param, ...]
    build: Builder
    default_name: Callable[[dict[str, Any]], str]
    check: NodeCheck | None = None  # what the schema cannot express (validation.py)

    def param(self, name: str) -> Param | None:
        return next((p for p in self.params if p.name == name), None)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of the node's mapping (parameters plus ``name`` and its children)."""
        properties: dict[str, Any] = {
            "name": {"type": "string", "minLength": 1, "maxLength": MAX_NAME_CHARS}
        }
        properties.update({p.name: p.schema() for p in self.params})
        required = [p.name for p in self.params if p.required]
        if self.kind == "composite":
            properties["children"] = {"type": "array", "minItems": 1}
            required.append("children")
        elif self.kind == "decorator":
            properties["child"] = {"type": "object"}
            required.append("child")
        return {
            "type": "object",
            "properties": properties,
            "required": required,
            "additionalProperties": False,
        }

    def with_defaults(self, values: dict[str, Any]) -> dict[str, Any]:
        """The parameters with defaults filled in (structural keys dropped)."""
        return {p.name: values.get(p.name, p.default) for p in self.params}


def _leaf(cls: type, **fixed: Any) -> Builder:
    return lambda name, params, children: cls(name, **fixed, **params)


def _decorator(cls: type, **renamed: str) -> Builder:
    def build(name: str, params: dict[str, Any], children: list[Any]) -> Any:
        kwargs = {renamed.get(k, k): v for k, v in params.items()}
        return cls(name=name, child=children[0], **kwargs)

    return build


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
_DURATION = {"exclusive_minimum": 0.0, "maximum": MAX_DURATION_S}  # a timeout, s
_PAUSE = {"minimum": 0.0, "maximum": MAX_DURATION_S}  # any other duration, s
_ANGLE = {"minimum": 0.0, "maximum": 3.2}  # an elbow turn or tolerance, rad
_RATE = {"maximum": 1000.0}  # a joint rate, rad/s


def _release_param(field: str, doc: str, **bounds: Any) -> Param:
    br, fr = (getattr(RELEASE_PROFILES[k], field) for k in ("BR", "FR"))
    return Param(
        field, "number", f"{doc} (default BR {br}, FR {fr})", None, nullable=True, **bounds
    )


def _node_types() -> dict[str, NodeType]:
    types = [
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
            (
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
            ),
            _parallel,
            lambda p: "parallel",
        ),
        NodeType(
            "repeat",
            "decorator",
            "Re-run the child until it has succeeded num_success times; FAILURE on a failure.",
            (Param("num_success", "integer", "successes needed", minimum=1, maximum=MAX_COUNT),),
            _decorator(py_trees.decorators.Repeat),
            lambda p: f"repeat x{p['num_success']}",
        ),
        NodeType(
            "retry",
            "decorator",
            "Re-run a failing child, up to num_failures failures; SUCCESS on a success.",
            (Param("num_failures", "integer", "failures allowed", minimum=1, maximum=MAX_COUNT),),
            _decorator(py_trees.decorators.Retry),
            lambda p: f"retry x{p['num_failures']}",
        ),
        NodeType(
            "timeout",
            "decorator",
            "FAILURE when the child is still running after duration_s of mission time.",
            (Param("duration_s", "number", "time limit, s", **_DURATION),),
            _decorator(MissionTimeout),
            lambda p: f"timeout {p['duration_s']} s",
        ),
    ]
    for name, cls, doc in (
        ("inverter", py_trees.decorators.Inverter, "SUCCESS <-> FAILURE."),
        ("success_is_failure", py_trees.decorators.SuccessIsFailure, "SUCCESS -> FAILURE."),
        ("failure_is_success", py_trees.decorators.FailureIsSuccess, "FAILURE -> SUCCESS."),
        (
            "failure_is_running",
            py_trees.decorators.FailureIsRunning,
            "FAILURE -> RUNNING: wait until a condition holds.",
        ),
        ("success_is_running", py_trees.decorators.SuccessIsRunning, "SUCCESS -> RUNNING."),
        ("running_is_failure", py_trees.decorators.RunningIsFailure, "RUNNING -> FAILURE."),
        ("running_is_success", py_trees.decorators.RunningIsSuccess, "RUNNING -> SUCCESS."),
    ):
        types.append(NodeType(name, "decorator", doc, (), _decorator(cls), lambda p, n=name: n))
    types += [
        NodeType(
            "release",
            "leaf",
            "Lift the swing hook off its bar: BR (bar behind, before BF) or FR (bar ahead, "
            "before FB). Kick torque for kick_s, then torque_nm; SUCCESS once dq2 exceeds "
            "the threshold (and the elbow has turned elbow_travel_rad, if set) after "
            "min_duration_s and the kick; FAILURE after timeout_s.",
            (
                Param("kind", "string", "BR or FR", choices=("BR", "FR")),
                _release_param("torque_nm", "sustained elbow torque, N m", torque=True),
                _release_param("min_duration_s", "least time at the torque, s", **_PAUSE),
                _release_param(
                    "velocity_threshold_rad_s", "dq2 that means released, rad/s", **_RATE
                ),
                _release_param("timeout_s", "give up after, s", **_DURATION),
                _release_param("kick_torque_nm", "initial torque, N m", torque=True),
                _release_param("kick_s", "initial torque's longest duration, s", **_PAUSE),
                _release_param(
                    "kick_travel_rad",
                    "elbow turn in the kick's direction that ends it, rad",
                    **_ANGLE,
                ),
                _release_param(
                    "elbow_travel_rad",
                    "elbow turn past its start angle that means released, rad",
                    **_ANGLE,
                ),
            ),
            lambda name, p, ch: Release(name, **p),
            lambda p: p["kind"],
        ),
        NodeType(
            "swing",
            "leaf",
            "Track the plan of a swing with a controller; SUCCESS at the plan's end.",
            (
                Param("behavior", "string", "which swing", choices=SWINGS),
                Param("controller", "string", "controller name (pd, tvlqr, ...)", "pd"),
                Param(
                    "trajectory",
                    "path",
                    "plan CSV; '{support}' is replaced by hook_1/hook_2 "
                    "(default trajectories/<behavior>.<support>.csv)",
                    None,
                    nullable=True,
                ),
                Param(
                    "plan",
                    "string",
                    "own: each support flies its own plan; hook_1: hook_1's plan for both",
                    "own",
                    ("own", "hook_1"),
                ),
                Param(
                    "torque_limit_nm",
                    "number",
                    "controller saturation, N m (default: the lower of 3 and motor_limit_nm)",
                    DEFAULT_TORQUE_LIMIT_NM,
                    exclusive_minimum=0.0,
                    torque=True,
                ),
                Param("recovery", "boolean", "count this swing as a recovery", False),
                Param(
                    "hold_s",
                    "number",
                    "after the plan, hold its final elbow angle (PD) up to this long, s",
                    0.0,
                    **_PAUSE,
                ),
                Param(
                    "touch_m",
                    "number",
                    "with hold_s > 0: end when the hook shell is this close to the target bar",
                    0.002,
                    minimum=0.0,
                    maximum=0.1,
                ),
                Param(
                    "hold_tolerance_rad",
                    "number",
                    "touching before the plan's end: hold until q2 is this close to its end",
                    0.02,
                    **_ANGLE,
                ),
                Param(
                    "gap_plans",
                    "string",
                    "folder of per-gap plans <behavior>.<behind>-<ahead>mm.<support>.csv, "
                    "absolute or under trajectories/ (empty: the plans for 0.34 m)",
                    "",
                ),
            ),
            lambda name, p, ch: Swing(name, **p),
            lambda p: f"{p['behavior']} ({p['controller']})",
            check_swing,
        ),
        NodeType(
            "catch",
            "leaf",
            "Idle idle_s, then push the hook into the groove with torque_nm for duration_s "
            "(FC: negative, BC: positive).",
            (
                Param("kind", "string", "FC or BC", choices=("FC", "BC")),
                Param("idle_s", "number", "pause before pushing, s", 0.1, **_PAUSE),
                Param(
                    "torque_nm",
                    "number",
                    "push magnitude, N m (default: the lower of 0.8 and motor_limit_nm)",
                    0.8,
                    minimum=0.0,
                    torque=True,
                ),
                Param("duration_s", "number", "push duration, s", 0.1, **_PAUSE),
            ),
            lambda name, p, ch: Catch(name, **p),
            lambda p: p["kind"],
        ),
        NodeType(
            "idle",
            "leaf",
            "Zero torque for duration_s, then SUCCESS.",
            (Param("duration_s", "number", "pause, s", **_PAUSE),),
            lambda name, p, ch: Idle(name, **p),
            lambda p: f"idle {p['duration_s']} s",
        ),
        NodeType(
            "switch_support",
            "leaf",
            "The swing hook, now on the bar ahead (F) or behind (B), becomes the support.",
            (Param("to", "string", "F or B", choices=("F", "B")),),
            lambda name, p, ch: SwitchSupport(name, **p),
            lambda p: f"switch support to {p['to']}",
        ),
        NodeType(
            "at_fixed_point",
            "leaf",
            "Condition on the estimated state: at Z (hanging), B or F (hook on that bar).",
            (
                Param("point", "string", "Z, B or F", choices=FIXED_POINTS),
                Param(
                    "tolerance_m",
                    "number",
                    "hook-to-bar distance, m",
                    0.04,
                    minimum=0.0,
                    maximum=1.0,
                ),
                Param("elbow_tolerance_rad", "number", "Z: |q2| at most, rad", 0.5, **_ANGLE),
            ),
            lambda name, p, ch: AtFixedPoint(name, **p),
            lambda p: f"at {p['point']}?",
        ),
        NodeType(
            "swing_hook_holds",
            "leaf",
            "Condition on the estimated state: the robot hangs from its swing hook on the bar "
            "ahead / behind and the support hook has let go (docs/trees.md, 'Which hook holds').",
            (
                Param("bar", "string", "ahead or behind", choices=tuple(NEIGHBOUR_BARS)),
                Param(
                    "tolerance_m",
                    "number",
                    "both hooks on bars within, m",
                    0.04,
                    minimum=0.0,
                    maximum=0.2,
                ),
                Param(
                    "hang_tolerance_rad",
                    "number",
                    "centre of mass below the holding hook within, rad",
                    HANG_TOLERANCE_RAD,
                    exclusive_minimum=0.0,
                    maximum=math.pi,
                ),
            ),
            lambda name, p, ch: SwingHookHolds(name, **p),
            lambda p: f"swing hook holds the bar {p['bar']}?",
        ),
        NodeType(
            "settled",
            "leaf",
            "Condition: both joint rates below rate_rad_s for hold_s.",
            (
                Param(
                    "rate_rad_s",
                    "number",
                    "rest threshold, rad/s",
                    0.2,
                    exclusive_minimum=0.0,
                    **_RATE,
                ),
                Param("hold_s", "number", "how long they must stay below, s", 0.0, **_PAUSE),
            ),
            lambda name, p, ch: Settled(name, **p),
            lambda p: "settled?",
        ),
        NodeType(
            "check",
            "leaf",
            "Condition: blackboard key <op> value (e.g. /mission/bar >= 5).",
            (
                Param("key", "string", "namespaced key such as /mission/bar"),
                Param("op", "string", "comparison", "==", tuple(OPERATORS)),
                Param(
                    "value",
                    "number",
                    "right-hand side",
                    minimum=-MAX_CHECK_VALUE,
                    maximum=MAX_CHECK_VALUE,
                ),
            ),
            lambda name, p, ch: Check(name, **p),
            lambda p: f"{p['key']} {p['op']} {p['value']}?",
            check_comparison,
        ),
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
    ]
    return {t.name: t for t in types}


NODE_TYPES: dict[str, NodeType] = _node_types()


def node_type_names() -> Sequence[str]:
    return sorted(NODE_TYPES)


# Keys a mission's ``blackboard:`` section may not set: the runner owns them.
RESERVED_KEYS = frozenset(keys.RUNNER_KEYS)
