"""`acromonk trajopt`: bad input fails in one line with exit code 2 and touches no file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from acromonk_bt.cli import main
from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support
from acromonk_bt.planning.config import default_config_path, load_config
from acromonk_bt.resources import resource_path
from acromonk_bt.trajectory import Trajectory

INFEASIBLE = """\
behavior: BF
x0: [-0.631562, -1.872709, -0.633643, 1.456502]
xf: [0.6806784082777885, 1.9198621771937625, -3.0, -2.5]
time_weight: 50.0
initial_guess_durations_s: [2.0]
torque_limit_nm: 0.1
"""


def _existing_plan(out: Path) -> dict[Path, bytes]:
    out.mkdir()
    files = {out / "BF.hook_1.csv": b"a good plan\n", out / "BF.hook_1.yaml": b"meta: 1\n"}
    for path, content in files.items():
        path.write_bytes(content)
    return files


def _untouched(out: Path, files: dict[Path, bytes]) -> bool:
    return sorted(out.iterdir()) == sorted(files) and all(
        p.read_bytes() == c for p, c in files.items()
    )


def test_infeasible_torque_limit_keeps_the_good_files(tmp_path: Path, capsys):
    config = tmp_path / "bf.yaml"
    config.write_text(INFEASIBLE)
    out = tmp_path / "out"
    files = _existing_plan(out)
    code = main(
        ["trajopt", "BF", "--support", "hook_1", "--config", str(config), "--out", str(out)]
    )
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "BF hook_1: IPOPT status Infeasible" in err
    assert "files left untouched" in err
    assert _untouched(out, files)


def test_a_missing_initial_guess_plan_is_a_usage_error(tmp_path: Path, capsys):
    """The guess is looked up in --out, then in the shipped trajectories/: here in neither."""
    config = tmp_path / "ZF.yaml"
    text = default_config_path("ZF").read_text().replace("ZF.hook_1.yaml", "NOPE.hook_1.yaml")
    config.write_text(text)
    out = tmp_path / "out"
    code = main(
        ["trajopt", "ZF", "--support", "hook_2", "--config", str(config), "--out", str(out)]
    )
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "NOPE.hook_1.yaml: no such plan sidecar" in err and not out.exists()


def test_an_initial_guess_plan_linked_out_of_its_folder_is_refused(tmp_path: Path, capsys):
    """A guess under --out that a symlink leads elsewhere is refused in one line, unread
    (the config refuses '..' and absolute paths; the link is only seen at the lookup)."""
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "ZF.hook_1.yaml").write_text("knots: {}\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "linked").symlink_to(elsewhere, target_is_directory=True)
    config = tmp_path / "ZF.yaml"
    text = default_config_path("ZF").read_text().replace("ZF.hook_1.yaml", "linked/ZF.hook_1.yaml")
    config.write_text(text)
    code = main(
        ["trajopt", "ZF", "--support", "hook_2", "--config", str(config), "--out", str(out)]
    )
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1, err
    assert "initial_guess_plan_by_support.hook_2 = 'linked/ZF.hook_1.yaml'" in err
    assert "a link out of" in err and sorted(out.iterdir()) == [out / "linked"]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("behavior: BF\nx0: [0, 0\n", "not valid YAML"),
        (INFEASIBLE + "u_lim: 3\n", "unknown key 'u_lim'"),
        (INFEASIBLE.replace("torque_limit_nm: 0.1", "torque_limit_nm: -3"), "torque_limit_nm"),
        (INFEASIBLE.replace("behavior: BF", "behavior: FB"), "configures FB, not BF"),
    ],
)
def test_malformed_config_names_the_key(tmp_path: Path, capsys, text: str, expected: str):
    config = tmp_path / "bad.yaml"
    config.write_text(text)
    out = tmp_path / "out"
    files = _existing_plan(out)
    assert main(["trajopt", "BF", "--config", str(config), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and expected in err and str(config) in err
    assert _untouched(out, files)


def test_usage_errors(tmp_path: Path, capsys):
    bf = str(default_config_path("BF"))
    assert main(["trajopt", "all", "--config", bf, "--out", str(tmp_path)]) == 2
    assert "one configuration cannot plan all" in capsys.readouterr().err
    assert main(["trajopt", "BF", "--ladder-spacing", "0.9", "--out", str(tmp_path)]) == 2
    assert "spans at most" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["trajopt", "XY"])
    assert info.value.code == 2
    assert list(tmp_path.iterdir()) == []


def test_unwritable_output_is_a_usage_error(tmp_path: Path, capsys):
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("")
    assert main(["trajopt", "BF", "--support", "hook_1", "--out", str(blocker)]) == 2
    assert "cannot write the plan" in capsys.readouterr().err
    assert blocker.read_text() == "" and [p.name for p in tmp_path.iterdir()] == [blocker.name]


def test_trajopt_all_knows_every_shipped_ladder_mission():
    """``trajopt all`` re-makes the per-gap plans of these too (OUT/<gap_plans>/)."""
    from acromonk_bt.commands.trajopt_cmd import shipped_gap_missions

    found = {tree.name: folder for tree, folder in shipped_gap_missions()}
    assert found == {
        "irregular_ladder.yaml": "irregular_ladder",
        "range_ladder.yaml": "range_ladder",
        "paper_ladder.yaml": "paper_ladder",
    }


def test_trajopt_all_re_makes_a_mission_s_own_config_into_its_folder(tmp_path: Path):
    """forward_5x_flow keeps its BF plans with their config (trajectories/forward_5x_flow/
    BF.yaml): ``all`` plans them from that config, one per arm, into OUT/forward_5x_flow/;
    nothing else is: sidecars and per-gap plans have other names, and authors/ keeps the
    authors' settings without plans."""
    import argparse

    from acromonk_bt.commands.trajopt_cmd import _shipped_config_jobs

    configs = [load_config(default_config_path(b)) for b in ("ZB", "ZF", "BF", "FB")]
    jobs = _shipped_config_jobs(argparse.Namespace(out=tmp_path), configs, list(Support))
    flow = load_config(resource_path("trajectories", "forward_5x_flow", "BF.yaml"))
    assert [(name, support, out) for _, support, name, _, out in jobs] == [
        ("BF", Support.HOOK_1, tmp_path / "forward_5x_flow"),
        ("BF", Support.HOOK_2, tmp_path / "forward_5x_flow"),
    ]
    assert [job[0] for job in jobs] == [flow.for_support(s) for s in Support]


# How close a re-made plan must come to the shipped one: IPOPT is deterministic and the
# release states are seeded, so the same machine re-makes the same files; another BLAS or
# CPU may move the last digits. 1 ms in T and 1 mrad / 10 mrad/s / 0.01 N m on the 1 kHz
# samples are 20x under what the trackers hold (hold_tolerance_rad 0.02, the EKF's
# ~0.02 rad RMS): a difference that large is another plan, not rounding.
_SAME_DURATION_S = 1e-3
_SAME_STATE = np.array([1e-3, 1e-3, 1e-2, 1e-2])  # q1, q2 rad; dq1, dq2 rad/s
_SAME_TORQUE_NM = 1e-2


def _shipped_plans() -> list[Path]:
    """Every shipped plan's CSV, relative to trajectories/ (the atomic ones and the
    ladder missions' folders; authors/ holds settings only)."""
    root = resource_path("trajectories")
    return sorted(p.relative_to(root) for p in root.rglob("*.csv"))


@pytest.mark.slow
def test_trajopt_all_remakes_every_shipped_plan(tmp_path: Path, capsys):
    """8 atomic plans, forward_5x_flow's 2 BF plans (its own config), then BF and ZF per gap
    pair and arm of each ladder mission
    (irregular_ladder: 3 pairs, 12 plans; range_ladder: 2 pairs, 8; paper_ladder: 3 pairs,
    12), into the folders the missions read; each as the shipped one (duration, states and
    torque on its samples)."""
    assert main(["trajopt", "all", "--out", str(tmp_path)]) == 0
    assert "[42/" in capsys.readouterr().out
    shipped = _shipped_plans()
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*.csv")) == shipped
    assert len(shipped) == 42
    root = resource_path("trajectories")
    differ = set()
    for name in shipped:
        made, ours = Trajectory.from_csv(tmp_path / name), Trajectory.from_csv(root / name)
        x, u = made.states_and_inputs(ours.time_s)
        if (
            abs(made.duration_s - ours.duration_s) > _SAME_DURATION_S
            or np.any(np.abs(x - ours.x) > _SAME_STATE)
            or np.max(np.abs(u - ours.u_nm)) > _SAME_TORQUE_NM
        ):
            differ.add(name)
    assert not differ, f"re-made differently from the shipped plan: {sorted(map(str, differ))}"


def test_ladder_usage_errors(tmp_path: Path, capsys):
    for args, expected in (
        (["FB", "--ladder", "0,0.3,0.6"], "FB is not re-made for the contact scene"),
        (["BF", "--ladder", "0,0.3,0.6", "--ladder-spacing", "0.3"], "cannot be combined"),
        (["ZF", "--ladder", "0,0.3"], "no bar has a bar on each side"),
        (["ZF", "--ladder", "0,0.3,1.0"], "spans at most"),
        (["ZF", "--ladder", "0,x"], "not a list of numbers"),
    ):
        assert main(["trajopt", *args, "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and expected in err, err
    assert list(tmp_path.iterdir()) == []


def test_ladder_plans_bf_per_gap_pair_from_the_release_state_the_scene_measures(
    tmp_path: Path, capsys
):
    """0.28 m behind, 0.40 m ahead, hook_1: one plan, named by its gaps, starting where BR
    leaves the robot in the contact scene (solved in 4.5 s on this machine)."""
    from acromonk_bt.eval.release import release_state
    from acromonk_bt.model import RobotModel, Support
    from acromonk_bt.planning.store import read_sidecar

    args = ["trajopt", "BF", "--support", "hook_1", "--ladder", "0,0.28,0.68"]
    assert main([*args, "--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "BF.280-400mm.hook_1.csv",
        "BF.280-400mm.hook_1.yaml",
    ]
    meta = read_sidecar(tmp_path / "BF.280-400mm.hook_1.yaml")
    config = meta["config"]
    assert (config["spacing_behind_m"], config["ladder_spacing_m"]) == (0.28, 0.4)
    x0 = release_state(RobotModel(), 0.28, 0.40, Support.HOOK_1)
    assert config["x0"] == pytest.approx(x0.tolist(), abs=1e-9)
    assert "release_state" in meta["x0_measured"]
    assert meta["checks"]["peak_torque_nm"] <= 3.0


def test_a_fast_gap_plan_that_fails_is_tried_again_from_the_other_arm(tmp_path: Path):
    """trajopt --fast: from the shipped plan itself (all), then the arm's shipped 0.34 m
    plan, then the other arm's plan for the same gaps, then the other arm's shipped plan,
    then the straight line at the authors' pace (0.1-0.8 s intervals), then nothing (a
    failure to report)."""
    from acromonk_bt.commands.trajopt_cmd import _from_other_arm

    def tries(first: str) -> list[str | None]:
        config = load_config(default_config_path("BF")).replace(
            initial_guess_plan_by_support={"hook_1": first}, warm_start_from_plan=True
        )
        tried = []
        job = (config, Support.HOOK_1, "BF.450-300mm", {}, tmp_path)
        while (job := _from_other_arm(*job)) is not None:
            tried.append((job[0].initial_guess_plan_by_support or {}).get("hook_1"))
        return tried

    # no hook_2 plan for these gaps in the folder
    assert tries("BF.hook_1.yaml") == ["BF.hook_2.yaml", None]
    (tmp_path / "BF.450-300mm.hook_2.yaml").write_text("")
    assert tries("BF.hook_1.yaml") == ["BF.450-300mm.hook_2.yaml", "BF.hook_2.yaml", None]
    itself = "paper_ladder/BF.450-300mm.hook_1.yaml"
    assert tries(itself) == ["BF.hook_1.yaml", "BF.450-300mm.hook_2.yaml", "BF.hook_2.yaml", None]
    config = load_config(default_config_path("BF"))
    assert _from_other_arm(config, Support.HOOK_1, "BF", {}, tmp_path) is None  # a 0.34 m plan


def test_all_starts_each_shipped_gap_plan_from_itself():
    """trajopt all re-makes a ladder mission's fast per-gap plan from the shipped plan of
    that name (a path under trajectories/, which the config accepts), else from the arm's
    shipped 0.34 m plan; a path that leaves trajectories/ is refused in one line."""
    from acromonk_bt.commands.trajopt_cmd import _first_guess

    shipped = _first_guess("BF", Support.HOOK_1, "BF.450-300mm", "paper_ladder")
    assert shipped == "paper_ladder/BF.450-300mm.hook_1.yaml"
    assert _first_guess("BF", Support.HOOK_1, "BF.450-300mm", None) == "BF.hook_1.yaml"
    assert _first_guess("BF", Support.HOOK_2, "BF.410-300mm", "paper_ladder") == "BF.hook_2.yaml"
    config = load_config(default_config_path("BF"))
    assert config.replace(initial_guess_plan_by_support={"hook_1": shipped})
    for bad in ("../BF.hook_1.yaml", "/tmp/BF.hook_1.yaml", "paper_ladder/BF.csv"):
        with pytest.raises(UsageError, match="is not a sidecar file name"):
            config.replace(initial_guess_plan_by_support={"hook_1": bad})


def test_base_parameters_plans_from_the_release_of_the_identified_robot(monkeypatch):
    """trajopt --base-parameters: the planner's robot carries the option, and a per-gap BF
    starts where BR leaves that robot in its own scene (one seed here), not the default's."""
    from acromonk_bt.cli import build_parser
    from acromonk_bt.commands import trajopt_cmd
    from acromonk_bt.commands.common import robot_model
    from acromonk_bt.eval.release import release_state
    from acromonk_bt.identified import base_parameters_option
    from acromonk_bt.model import RobotModel
    from acromonk_bt.sim.scene import SceneConfig

    args = build_parser("trajopt").parse_args(["trajopt", "BF", "--base-parameters"])
    robot = robot_model(args)
    arms, joints = base_parameters_option()
    assert (robot.inertial, robot.joints) == (arms, joints)
    monkeypatch.setattr(trajopt_cmd, "_RELEASE_SEEDS", range(1))
    x0, _ = trajopt_cmd._release(robot, 1.0, 0.34, 0.34, Support.HOOK_1)
    scene = SceneConfig(inertial=arms, joints=joints)
    expected = release_state(robot, 0.34, 0.34, Support.HOOK_1, 1.0, range(1), scene=scene)
    assert x0.tolist() == expected.tolist()
    default = release_state(RobotModel(), 0.34, 0.34, Support.HOOK_1, 1.0, range(1))
    assert not np.allclose(x0, default, atol=0.05)  # seed 0: dq1 -0.25, the default's -0.78


def test_the_release_a_plan_starts_from_is_measured_on_the_model_s_own_urdf(
    monkeypatch, tmp_path: Path
):
    """trajopt --model X: the scene that measures BF's release state builds robot X (before,
    it silently simulated the measured robot while the planner used X)."""
    from acromonk_bt.commands import trajopt_cmd
    from acromonk_bt.eval import release
    from acromonk_bt.model import RobotModel, default_urdf

    text = default_urdf().read_text(encoding="utf-8")
    urdf = tmp_path / "renamed.urdf"
    urdf.write_text(text)
    seen = []

    def fake_release_state(robot, behind_m, ahead_m, support, pause_s, seeds, scene):
        seen.append(scene.urdf_path)
        return np.zeros(4)

    monkeypatch.setattr(release, "release_state", fake_release_state)
    trajopt_cmd._release(RobotModel(urdf), 1.0, 0.34, 0.34, Support.HOOK_1)
    assert seen == [urdf]
