"""Every malformed tree file gives one line naming file:line and the problem, and exit code 2."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.cli import main
from acromonk_bt.commands.common import parse_param
from acromonk_bt.errors import UsageError

BAD = Path(__file__).parent / "data" / "trees" / "bad"
BAD_FILES = sorted(BAD.glob("*.yaml"))
_HEADER = re.compile(r"^# expect: (\d+): (.*)$")


def expectation(path: Path) -> tuple[int, list[str]]:
    """(line, substrings) from the file's '# expect: LINE: text | text' header."""
    first = path.read_text(encoding="utf-8").splitlines()[:1]
    match = _HEADER.match(first[0]) if first else None
    if match is None:  # a file too broken to carry a header (empty)
        return 1, ["empty file"]
    return int(match.group(1)), [part.strip() for part in match.group(2).split("|")]


def test_there_are_at_least_twenty_malformed_files():
    assert len(BAD_FILES) >= 20


@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: p.stem)
def test_malformed_file_gives_one_line_with_file_line_and_hint(path, capsys):
    line, fragments = expectation(path)
    code = main(["tree", "validate", str(path)])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    message = lines[0]
    assert "Traceback" not in message
    assert message.startswith(f"acromonk: error: {path}:{line}: "), message
    for fragment in fragments:
        assert fragment in message, message


@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: p.stem)
def test_malformed_file_raises_usage_error_from_the_api(path):
    with pytest.raises(UsageError):
        load_mission(path)


def test_missing_file_is_a_usage_error(tmp_path, capsys):
    assert main(["tree", "show", str(tmp_path / "nowhere.yaml")]) == 2
    assert "no such tree file" in capsys.readouterr().err


def test_run_rejects_a_parameter_the_mission_does_not_declare(tmp_path, capsys):
    tree = tmp_path / "idle.yaml"
    tree.write_text("root:\n  idle: {duration_s: 0.1}\n", encoding="utf-8")
    assert main(["run", "--tree", str(tree), "--controller", "tvlqr"]) == 2
    err = capsys.readouterr().err
    assert "has no parameter 'controller'" in err and len(err.splitlines()) == 1


def test_run_rejects_a_recovery_controller_for_a_mission_without_recoveries(tmp_path, capsys):
    tree = tmp_path / "idle.yaml"
    tree.write_text("params: {controller: pd}\nroot:\n  idle: {duration_s: 0.1}\n")
    assert main(["run", "--tree", str(tree), "--recovery-controller", "pd"]) == 2
    err = capsys.readouterr().err
    assert "has no parameter 'recovery_controller'" in err and "controller" in err
    assert len(err.splitlines()) == 1


@pytest.mark.parametrize("ladder", ["0,abc", "0", "0,0.34,0.30"])
def test_run_rejects_a_bad_ladder_option(ladder, capsys):
    assert main(["run", "--ladder", ladder]) == 2
    assert len(capsys.readouterr().err.splitlines()) == 1


@pytest.mark.parametrize(
    ("param", "expected"),
    [
        ("pause_s", "--param pause_s: needs NAME=VALUE"),
        ("=1.0", "--param =1.0: needs NAME=VALUE"),
        ("pause_s=[1]", "is not a number or a name"),
        ("paus_s=1.0", "has no parameter 'paus_s'"),
        ("pause_s=abc", "'duration_s' = 'abc' is not a number"),
    ],
)
def test_run_rejects_a_bad_param_option(param, expected, capsys):
    assert main(["run", "--tree", "trees/forward_5x.yaml", "--param", param]) == 2
    err = capsys.readouterr().err
    assert expected in err and len(err.splitlines()) == 1


def test_a_param_option_sets_the_mission_s_parameter(tmp_path):
    tree = tmp_path / "idle.yaml"
    tree.write_text("params: {rest_s: 0.1}\nroot:\n  idle: {duration_s: $rest_s}\n")
    assert parse_param("rest_s=2.5") == ("rest_s", 2.5)  # a number, not the text "2.5"
    mission = load_mission(tree, params=dict([parse_param("rest_s=2.5")]))
    assert mission.params["rest_s"] == 2.5
    assert mission.root.params["duration_s"] == 2.5
