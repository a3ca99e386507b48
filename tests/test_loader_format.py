"""The YAML format: includes, parameters, subtrees, blackboard, composites, and the CLI."""

from __future__ import annotations

from pathlib import Path

import py_trees
import pytest

from acromonk_bt.backend import FixedPoint
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.behaviors.registry import NODE_TYPES
from acromonk_bt.cli import main
from acromonk_bt.model import Support
from acromonk_bt.resources import resource_path

GOOD = Path(__file__).parent / "data" / "trees" / "good"
SHIPPED = sorted(resource_path("trees").glob("*.yaml"))


def test_every_node_type_has_a_doc_and_documented_parameters():
    for node_type in NODE_TYPES.values():
        assert node_type.doc
        for param in node_type.params:
            assert param.doc and param.type in ("number", "integer", "boolean", "string", "path")


def test_features_file_expands_subtrees_parameters_and_sections():
    mission = load_mission(GOOD / "mission.yaml")
    assert mission.name == "loader_features"
    assert mission.ladder.bar_positions_m == (0.0, 0.30, 0.64, 1.06)
    assert mission.start.fixed_point is FixedPoint.B and mission.start.support is Support.HOOK_2
    assert mission.max_time_s == 12.5 and mission.blackboard == {"/mission/goal_bar": 3}
    assert set(mission.subtrees) == {"pause", "guarded_release"}
    main_seq = mission.root
    first, second, guarded, selector = main_seq.children
    assert (first.name, first.params["duration_s"]) == ("pause 0.25 s", 0.25)
    assert (second.name, second.params["duration_s"]) == ("short pause", 0.5)
    assert guarded.type == "timeout" and guarded.params["duration_s"] == 2.0
    assert guarded.children[0].params["kind"] == "BR"
    swing = selector.children[1].children[0]
    assert swing.params == {
        "behavior": "BF",
        "controller": "pd",
        "trajectory": None,
        "plan": "own",
        "torque_limit_nm": 3.0,
        "recovery": False,
        "hold_s": 0.0,
        "touch_m": 0.002,
        "hold_tolerance_rad": 0.02,
        "gap_plans": "",
    }


def test_mission_parameters_can_be_overridden():
    mission = load_mission(GOOD / "mission.yaml", params={"controller": "tvlqr", "wait_s": 1.0})
    swings = [n for n in mission.root.walk() if n.type == "swing"]
    assert [s.params["controller"] for s in swings] == ["tvlqr"]
    assert mission.root.children[0].params["duration_s"] == 1.0


def test_built_tree_has_the_declared_memory_and_policy():
    root = load_mission(GOOD / "mission.yaml").build()
    assert isinstance(root, py_trees.composites.Sequence) and root.memory is True
    selector = root.children[3]
    assert isinstance(selector, py_trees.composites.Selector) and selector.memory is False
    parallel = selector.children[1]
    assert isinstance(parallel.policy, py_trees.common.ParallelPolicy.SuccessOnOne)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_missions_validate_and_show(path, capsys):
    assert main(["tree", "validate", str(path)]) == 0
    assert capsys.readouterr().out.startswith(f"{path}: ok (")
    assert main(["tree", "show", str(path)]) == 0
    shown = capsys.readouterr().out
    assert "switch support to" in shown and "{-}" in shown
    assert main(["tree", "show", str(path), "--format", "dot"]) == 0
    dot = capsys.readouterr().out
    assert dot.startswith("digraph") and "->" in dot


def test_forward_5x_is_five_forward_brachiations_with_recovery():
    mission = load_mission(resource_path("trees", "forward_5x.yaml"))
    repeat = mission.root.children[0]
    assert repeat.type == "repeat" and repeat.params["num_success"] == 5
    behaviors = sorted({n.params["behavior"] for n in mission.root.walk() if n.type == "swing"})
    # ZF: the recovery from Z; ZB: its return to B when the swing hook holds the bar ahead
    assert behaviors == ["BF", "ZB", "ZF"]
    assert mission.ladder.n_bars == 7 and mission.start.support_bar == 1


def test_tree_nodes_lists_every_type_and_its_defaults(capsys):
    assert main(["tree", "nodes"]) == 0
    out = capsys.readouterr().out
    for name in NODE_TYPES:
        assert f"\n{name}: " in out
    assert "velocity_threshold_rad_s" in out and "(default BR 1.45" in out
    assert "(required)" in out


def test_motor_limit_defaults_to_the_hardware_limit_and_lowers_torque_defaults(tmp_path):
    tree = tmp_path / "mission.yaml"
    tree.write_text(
        "ladder: {n_bars: 4, spacing_m: 0.34}\n"
        "root: {sequence: {memory: true, children:\n"
        "  [{swing: {behavior: BF}}, {catch: {kind: FC}}]}}\n",
        encoding="utf-8",
    )
    mission = load_mission(tree)
    assert mission.motor_limit_nm == 3.5
    swing, catch = mission.root.children
    assert swing.params["torque_limit_nm"] == 3.0 and catch.params["torque_nm"] == 0.8
    tree.write_text("motor_limit_nm: 0.5\n" + tree.read_text(encoding="utf-8"), encoding="utf-8")
    swing, catch = load_mission(tree).root.children
    assert swing.params["torque_limit_nm"] == 0.5 and catch.params["torque_nm"] == 0.5


def test_a_trajectory_is_made_absolute_beside_the_file_that_names_it(tmp_path):
    plans = tmp_path / "plans"
    plans.mkdir()
    for support in Support:
        source = resource_path("trajectories", f"BF.{support.value}.csv")
        (plans / f"BF.{support.value}.csv").write_bytes(source.read_bytes())
    tree = tmp_path / "mission.yaml"
    tree.write_text(
        "ladder: {n_bars: 4, spacing_m: 0.34}\n"
        "root: {swing: {behavior: BF, trajectory: 'plans/BF.{support}.csv'}}\n",
        encoding="utf-8",
    )
    template = load_mission(tree).root.params["trajectory"]
    assert template == f"{tmp_path}/plans/BF.{{support}}.csv"


def test_a_check_compares_numeric_keys_of_the_runner_and_the_mission(tmp_path):
    tree = tmp_path / "mission.yaml"
    tree.write_text(
        "blackboard: {/mission/goal_s: 1.5}\n"
        "root: {sequence: {memory: false, children: [\n"
        "  {check: {key: /mission/goal_s, op: '<', value: 2}},\n"
        "  {check: {key: /state/time_s, op: '>=', value: 0}},\n"
        "  {check: {key: /mission/recoveries, op: '<=', value: 1}}]}}\n",
        encoding="utf-8",
    )
    assert [c.params["key"] for c in load_mission(tree).root.children] == [
        "/mission/goal_s",
        "/state/time_s",
        "/mission/recoveries",
    ]
