"""A node type's parameters (``Param``) and the node type itself (``NodeType``).

Each node class declares its own ``DOC``, ``PARAMETERS`` and ``default_name`` next to its
code (actions.py, conditions.py, decorators.py); registry.py lists the node types. The
loader validates a node against ``NodeType.schema()`` (JSON Schema) and its
``NodeType.check`` before calling ``NodeType.build``; ``acromonk tree nodes`` prints them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import py_trees

from acromonk_bt.behaviors.limits import MAX_DURATION_S, MAX_NAME_CHARS, MAX_STRING_CHARS

if TYPE_CHECKING:
    from acromonk_bt.behaviors.validation import NodeCheck

REQUIRED = object()  # marks a parameter without default

# Bounds shared by parameters of several nodes.
DURATION = {"exclusive_minimum": 0.0, "maximum": MAX_DURATION_S}  # a timeout, s
PAUSE = {"minimum": 0.0, "maximum": MAX_DURATION_S}  # any other duration, s
ANGLE = {"minimum": 0.0, "maximum": 3.2}  # an elbow turn or tolerance, rad
RATE = {"maximum": 1000.0}  # a joint rate, rad/s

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
