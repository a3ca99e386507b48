"""The `acromonk` entry point: help, version, model info, and one-line usage errors."""

from __future__ import annotations

import argparse
import subprocess
import sys

import pytest

from acromonk_bt import __version__
from acromonk_bt.cli import COMMANDS, build_parser, main
from acromonk_bt.resources import symmetric_urdf


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "acromonk_bt.cli", *args],
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_help_and_version():
    assert "model" in run_cli("--help").stdout
    version = run_cli("--version")
    assert version.returncode == 0
    assert __version__ in version.stdout


def test_model_info_prints_the_measured_robot(capsys):
    assert main(["model", "info"]) == 0
    out = capsys.readouterr().out
    assert "1.0419" in out  # arm 1 mass, kg
    assert "0.631065" in out  # arm 2 (link_2 + hook_2 + imu), kg
    assert "0.2344" in out  # arm 1 COM from its hook, m
    assert "16" in out and "40" in out  # elbow limits


def test_model_info_symmetric(capsys):
    assert main(["model", "info", "--model", str(symmetric_urdf())]) == 0
    out = capsys.readouterr().out
    assert "0.63 " in out and "0.31000" in out and "0.1600" in out


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        (None, "no such URDF file"),
        ("<robot><link name='bar'></robot>", "not well-formed XML"),
        ("<sdf/>", "root element is <sdf>"),
    ],
)
def test_bad_urdf_gives_one_line_and_exit_2(tmp_path, content, expected):
    path = tmp_path / "robot.urdf"
    if content is not None:
        path.write_text(content)
    result = run_cli("model", "info", "--model", str(path))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert str(path) in lines[0] and expected in lines[0]
    assert "Traceback" not in result.stderr


def test_unknown_command_is_a_usage_error():
    result = run_cli("fly")
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1


def test_help_imports_no_numerics():
    """``acromonk --help`` lists every command without importing any command's module, so
    none of the heavy libraries (issue 17: the parser took 2 s importing them)."""
    code = (
        "import sys\n"
        "from acromonk_bt.cli import main\n"
        "try:\n"
        "    main(['--help'])\n"
        "except SystemExit:\n"
        "    pass\n"
        "heavy = ('numpy', 'scipy', 'casadi', 'mujoco', 'pinocchio', 'py_trees', 'matplotlib',\n"
        "         'rerun', 'moteus', 'filterpy', 'yaml', 'acromonk_bt.commands.run_cmd')\n"
        "print('imported:', *[m for m in heavy if m in sys.modules])\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.strip().splitlines()
    assert "rl" in result.stdout and "trajopt" in result.stdout
    assert lines[-1] == "imported:", lines[-1]


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_registers_itself_with_its_listed_help(command):
    """The command's module adds the parser named in COMMANDS, with that help line."""
    parser = build_parser(command)
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    listed = {a.dest: a.help for a in sub._choices_actions}
    assert listed[command] == COMMANDS[command].help
    assert sub.choices[command].add_help, "registered, not a placeholder"


@pytest.mark.parametrize(
    ("command", "value", "expected"),
    [
        (("run", "--no-record"), "-1", "seeds are non-negative"),
        (("run", "--no-record"), "1.5", "not an integer"),
        (("bench",), "-3", "seeds are non-negative"),
        (("sysid", "log.csv"), "-1", "seeds are non-negative"),
    ],
)
def test_a_bad_seed_is_one_line_and_exit_2(command, value, expected):
    # numpy's generators take only non-negative integers: a negative seed used to reach
    # default_rng and end in a traceback after the mission had been loaded
    result = run_cli(*command, f"--seed={value}")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], result.stderr


@pytest.mark.parametrize("flag", [[], ["--base-parameters"]])
def test_base_parameters_is_one_robot_for_the_scene_controllers_and_ekf(flag):
    """``acromonk run --base-parameters``: the controllers' model, the EKF's and the
    simulated scene all carry models/identified.yaml's 'inertial' option (arms, armature,
    losses); without the flag the URDF's robot and the default scene, as before."""
    from acromonk_bt.commands import run_cmd
    from acromonk_bt.commands.common import load_checked_mission
    from acromonk_bt.identified import base_parameters_option

    args = build_parser("run").parse_args(["run", *flag])
    mission, model = load_checked_mission(args.tree, args)
    backend = run_cmd._make_backend(args, mission.ladder, model)
    ekf = run_cmd._make_estimator("ekf", model)
    scene = backend.scene.config
    if not flag:
        assert model.inertial is model.joints is scene.inertial is scene.joints is None
        assert ekf.robot.damping_nms_rad.tolist() == model.urdf_damping_nms_rad.tolist()
        return
    arms, joints = base_parameters_option()
    assert model.inertial == scene.inertial == ekf.robot.inertial == arms
    assert model.joints == scene.joints == ekf.robot.joints == joints
    assert model.damping_nms_rad.tolist() == [0.0, 0.0]  # the controllers' model: undamped
    assert ekf.robot.damping_nms_rad.tolist() == [
        joints.hook_bar_viscous_nms_rad,
        joints.elbow_viscous_nms_rad,
    ]
    assert model.pinned().model.armature[1] == joints.elbow_armature_kg_m2
    assert model.pinned().torque_scale == joints.elbow_torque_scale


def test_an_identified_file_without_the_option_is_one_line(tmp_path):
    from acromonk_bt.errors import UsageError
    from acromonk_bt.identified import base_parameters_option

    path = tmp_path / "identified.yaml"
    path.write_text("joints: {}\n")
    with pytest.raises(UsageError, match="no 'inertial' option"):
        base_parameters_option(path)
