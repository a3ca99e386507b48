"""Missions built in code rather than read from a tree file: node specs with the registry's
defaults filled in, for evaluations that fly a few nodes from a chosen state."""

from __future__ import annotations

from typing import Any

from acromonk_bt.backend import InitialCondition
from acromonk_bt.behaviors.loader import Mission, NodeSpec
from acromonk_bt.behaviors.registry import NODE_TYPES
from acromonk_bt.ladder import Ladder


def node(type_name: str, where: str, *children: NodeSpec, **values: Any) -> NodeSpec:
    """The checked spec of one node; ``where`` names the code that built it in messages."""
    node_type = NODE_TYPES[type_name]
    params = node_type.with_defaults(values)
    return NodeSpec(type_name, node_type.default_name(params), params, children, where)


def code_mission(
    name: str,
    description: str,
    ladder: Ladder,
    start: InitialCondition,
    max_time_s: float,
    root: NodeSpec,
) -> Mission:
    """A mission without a file: no parameters, no blackboard keys of its own."""
    return Mission(
        path=None,  # type: ignore[arg-type]  # built in code, not read from a file
        name=name,
        description=description,
        ladder=ladder,
        start=start,
        max_time_s=max_time_s,
        params={},
        blackboard={},
        root=root,
    )
