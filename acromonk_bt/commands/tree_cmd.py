"""``acromonk tree validate|show|nodes``: check a mission file, draw it, list the node types."""

from __future__ import annotations

import argparse
from pathlib import Path

import py_trees

from acromonk_bt.behaviors.loader import Mission
from acromonk_bt.behaviors.registry import NODE_TYPES
from acromonk_bt.commands.common import add_mission_arguments, load_checked_mission, print_table


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    tree = sub.add_parser("tree", help=help_text)
    tree_sub = tree.add_subparsers(dest="tree_command", metavar="SUBCOMMAND", required=True)
    validate = tree_sub.add_parser(
        "validate",
        help="check a tree file as `acromonk run` would, without running it; exit 2 with the "
        "reason",
    )
    validate.add_argument("file", type=Path, help="tree YAML")
    add_mission_arguments(validate)
    validate.set_defaults(func=run_validate)
    show = tree_sub.add_parser("show", help="print the expanded tree")
    show.add_argument("file", type=Path, help="tree YAML")
    show.add_argument(
        "--format",
        choices=("unicode", "dot"),
        default="unicode",
        help="unicode (terminal, default) or dot (Graphviz)",
    )
    add_mission_arguments(show)
    show.set_defaults(func=run_show)
    nodes = tree_sub.add_parser("nodes", help="every node type with its parameters")
    nodes.set_defaults(func=run_nodes)


def run_validate(args: argparse.Namespace) -> int:
    mission, _ = load_checked_mission(args.file, args)
    n_nodes = sum(1 for _ in mission.root.walk())
    swings = sorted({n.params["behavior"] for n in mission.root.walk() if n.type == "swing"})
    print(
        f"{args.file}: ok ({n_nodes} nodes; swings {', '.join(swings) or 'none'}; "
        f"{mission.ladder.n_bars} bars; start {_start_label(mission)} on bar "
        f"{mission.start.support_bar} with {mission.start.support.value})"
    )
    return 0


def _start_label(mission: Mission) -> str:
    start = mission.start
    return start.fixed_point.value if start.fixed_point is not None else f"x = {list(start.x)}"


def run_show(args: argparse.Namespace) -> int:
    mission, _ = load_checked_mission(args.file, args)
    root = mission.build()
    if args.format == "dot":
        graph = py_trees.display.dot_tree(root)
        graph.set_name(mission.name.replace("-", "_"))
        print(graph.to_string())
    else:
        print(py_trees.display.unicode_tree(root), end="")
    return 0


def run_nodes(args: argparse.Namespace) -> int:
    for kind, title in (
        ("composite", "composites (children: [...])"),
        ("decorator", "decorators (child: {...})"),
        ("leaf", "behaviours and conditions"),
    ):
        print(f"== {title}")
        for node_type in (t for t in NODE_TYPES.values() if t.kind == kind):
            print(f"\n{node_type.name}: {node_type.doc}")
            if node_type.params:
                print_table(
                    ["  parameter", "type", "default", "meaning"],
                    [
                        [
                            f"  {p.name}",
                            p.type_text(),
                            "(required)" if p.required else str(p.default),
                            p.doc,
                        ]
                        for p in node_type.params
                    ],
                )
        print()
    print("Every node also takes 'name:' (the label in logs and 'tree show').")
    return 0
