"""Behaviour-tree nodes for brachiation, and the YAML mission format that composes them."""

from acromonk_bt.behaviors.loader import Mission, NodeSpec, build_tree, load_mission
from acromonk_bt.behaviors.registry import NODE_TYPES

__all__ = ["NODE_TYPES", "Mission", "NodeSpec", "build_tree", "load_mission"]
