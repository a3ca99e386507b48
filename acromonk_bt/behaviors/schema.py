"""JSON Schema of a tree file, and the translation of its errors into one-line messages."""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from typing import Any

import jsonschema

from acromonk_bt.behaviors.limits import (
    HARDWARE_MOTOR_LIMIT_NM,
    MAX_ANGLE_RAD,
    MAX_BAR_POSITION_M,
    MAX_BARS,
    MAX_NAME_CHARS,
    MAX_START_RATE_RAD_S,
    MAX_STRING_CHARS,
    MAX_TIME_S,
)
from acromonk_bt.errors import number_written_as_text, shown


def _is_integer(checker: Any, instance: Any) -> bool:
    """An int, not a bool and not a float such as 6.0 (JSON Schema's own 'integer' takes 6.0)."""
    return isinstance(instance, int) and not isinstance(instance, bool)


# Draft 2020-12 with integers that are Python ints: a count of 6.0 is refused.
StrictValidator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine("integer", _is_integer),
)

_NAMESPACED = {"type": "string", "pattern": "^/[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)+$"}
_SCALAR = {
    "type": ["number", "integer", "boolean", "string", "null"],
    "maxLength": MAX_STRING_CHARS,  # applies to strings only
}
_ANGLE = {"type": "number", "minimum": -MAX_ANGLE_RAD, "maximum": MAX_ANGLE_RAD}
_START_RATE = {"type": "number", "minimum": -MAX_START_RATE_RAD_S, "maximum": MAX_START_RATE_RAD_S}
_NAME = {"type": "string", "minLength": 1, "maxLength": MAX_NAME_CHARS}
_TEXT = {"type": "string", "maxLength": MAX_STRING_CHARS}

DOCUMENT_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "acromonk_bt tree file",
    "type": "object",
    "properties": {
        "version": {"const": 1},
        "name": _NAME,
        "description": _TEXT,
        "include": {
            "type": "array",
            "items": {"type": "string", "minLength": 1, "maxLength": MAX_STRING_CHARS},
        },
        "motor_limit_nm": {
            "type": "number",
            "exclusiveMinimum": 0,
            "maximum": HARDWARE_MOTOR_LIMIT_NM,
        },
        "params": {"type": "object", "additionalProperties": _SCALAR},
        "ladder": {
            "type": "object",
            "properties": {
                "n_bars": {"type": "integer", "minimum": 2, "maximum": MAX_BARS},
                "spacing_m": {"type": "number", "exclusiveMinimum": 0, "maximum": 1.0},
                "bars_m": {
                    "type": "array",
                    "items": {
                        "type": "number",
                        "minimum": -MAX_BAR_POSITION_M,
                        "maximum": MAX_BAR_POSITION_M,
                    },
                    "minItems": 2,
                    "maxItems": MAX_BARS,
                },
                "radius_m": {"type": "number", "exclusiveMinimum": 0, "maximum": 0.1},
            },
            "additionalProperties": False,
        },
        "start": {
            "type": "object",
            "properties": {
                "fixed_point": {"enum": ["Z", "B", "F"]},
                "support_bar": {"type": "integer", "minimum": 0, "maximum": MAX_BARS - 1},
                "support": {"enum": ["hook_1", "hook_2"]},
                "x": {
                    "type": "array",
                    "prefixItems": [_ANGLE, _ANGLE, _START_RATE, _START_RATE],
                    "minItems": 4,
                    "maxItems": 4,
                },
            },
            "additionalProperties": False,
        },
        "max_time_s": {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_TIME_S},
        "blackboard": {
            "type": "object",
            "propertyNames": _NAMESPACED,
            "additionalProperties": _SCALAR,
        },
        "subtrees": {
            "type": "object",
            "propertyNames": {"pattern": "^[a-z][a-z0-9_]*$"},
            "additionalProperties": {
                "type": "object",
                "properties": {
                    "doc": _TEXT,
                    "params": {"type": "object", "additionalProperties": _SCALAR},
                    "root": {"type": "object"},
                },
                "required": ["root"],
                "additionalProperties": False,
            },
        },
        "root": {"type": "object"},
    },
    "additionalProperties": False,
}

_DOCUMENT_VALIDATOR = StrictValidator(DOCUMENT_SCHEMA)


def closest(word: str, candidates: Sequence[str]) -> str:
    """A hint naming the candidates closest to ``word`` (or all of them when none is close)."""
    near = (
        difflib.get_close_matches(word, list(candidates), n=3, cutoff=0.5)
        if len(word) < 100
        else []
    )
    if near:
        return "did you mean " + " or ".join(f"'{n}'" for n in near) + "?"
    return "known: " + ", ".join(sorted(candidates))


def first_error(
    validator: jsonschema.protocols.Validator, instance: Any
) -> tuple[list[str | int], str, str | None] | None:
    """The first schema violation as (path to the offending key, problem, hint)."""
    errors = sorted(validator.iter_errors(instance), key=lambda e: (len(e.path), list(e.path)))
    if not errors:
        return None
    error = errors[0]
    path = list(error.path)
    schema = error.schema if isinstance(error.schema, dict) else {}
    if error.validator == "additionalProperties":
        allowed = list(schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))[0]
        hint = closest(extra, allowed) if allowed else None
        return [*path, extra], f"unknown key '{extra}'", hint
    if error.validator == "required":
        missing = sorted(set(error.validator_value) - set(error.instance))[0]
        return path, f"missing required key '{missing}'", None
    if "propertyNames" in error.schema_path:
        bad = str(error.instance)
        return [*path, bad], f"key '{bad}' is not allowed here", _name_hint(error.schema)
    where = ".".join(str(p) for p in path) or "document"
    if error.validator in ("enum", "const"):
        allowed = error.validator_value if error.validator == "enum" else [error.validator_value]
        hint = (
            closest(str(error.instance), [str(a) for a in allowed])
            if isinstance(error.instance, str)
            else f"use one of {', '.join(str(a) for a in allowed)}"
        )
        return path, f"'{where}' = {shown(error.instance)} is not allowed", hint
    if error.validator in ("type", "anyOf"):
        expected = _expected_type(schema)
        return path, f"'{where}' = {shown(error.instance)} is not {expected}", _text_hint(error)
    message = error.message.replace(repr(error.instance), shown(error.instance, 40))
    return path, f"'{where}' = {shown(error.instance)}: {message}", None


def _text_hint(error: jsonschema.ValidationError) -> str | None:
    """YAML 1.1 reads ``1e9`` (no dot) as text: say how to write the number."""
    if "number" in str(error.validator_value):
        return number_written_as_text(error.instance)
    return None


def _expected_type(schema: dict[str, Any]) -> str:
    if "anyOf" in schema:
        return " or ".join(_expected_type(s) for s in schema["anyOf"])
    kind = schema.get("type", "valid")
    if isinstance(kind, list):
        return "a " + " / ".join(kind)
    names = {"object": "a mapping", "array": "a list", "null": "null", "integer": "an integer"}
    return names.get(kind, f"a {kind}")


def _name_hint(rule: dict[str, Any]) -> str:
    if rule.get("pattern") == _NAMESPACED["pattern"]:
        return "blackboard keys are namespaced, e.g. /mission/goal_bar"
    return "subtree names are lower_case_with_underscores"


def validate_document(instance: Any) -> tuple[list[str | int], str, str | None] | None:
    """Check a whole file against ``DOCUMENT_SCHEMA``."""
    return first_error(_DOCUMENT_VALIDATOR, instance)
