"""A corpus of hostile and malformed missions (tests/data/hostile/): each is refused by
`acromonk tree validate` in one line naming the file (and line), exit code 2, no traceback.

Each file's first line is '# expect: [FILE:]LINE: text' (FILE relative to the corpus
folder when the error is in a file it includes); files that cannot carry it (empty,
binary) are listed in EXPECTED.yaml.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from acromonk_bt.behaviors.limits import MAX_FILE_BYTES
from acromonk_bt.cli import main
from acromonk_bt.resources import resource_path

HOSTILE = Path(__file__).parent / "data" / "hostile"
CORPUS = sorted(p for p in HOSTILE.glob("*.yaml") if p.name != "EXPECTED.yaml")
MANIFEST = yaml.safe_load((HOSTILE / "EXPECTED.yaml").read_text(encoding="utf-8"))
_HEADER = re.compile(r"^# expect: (?:(?P<file>[^:]+):)?(?P<line>\d+): (?P<text>.*)$")
# A hang guard, not a speed target (benchmarks/bench_loader.py measures the refusals):
# the slowest case, a 1 MB file, takes well under 1 s; a hang or an expansion takes minutes.
HANG_S = 20.0


def expectation(path: Path) -> tuple[Path, int, str]:
    """(file the error names, its line, a substring of the message)."""
    first = path.read_bytes().split(b"\n", 1)[0].decode("utf-8", "replace").lstrip("\ufeff")
    match = _HEADER.match(first)
    if match is None:
        match = _HEADER.match("# expect: " + MANIFEST[path.name])
    assert match is not None, path
    file = (HOSTILE / match["file"]).resolve() if match["file"] else path
    return file, int(match["line"]), match["text"]


def test_the_corpus_has_at_least_eighty_files_each_with_one_expectation():
    assert len(CORPUS) >= 80
    headerless = {
        p.name
        for p in CORPUS
        if not p.read_bytes().lstrip(b"\xef\xbb\xbf").startswith(b"# expect: ")
    }
    assert headerless == set(MANIFEST)


def refusal(argv: list[str], capsys) -> str:
    """The one stderr line of an in-process `acromonk ARGV` that must exit 2."""
    start = time.perf_counter()
    code = main(argv)
    elapsed_s = time.perf_counter() - start
    captured = capsys.readouterr()
    assert code == 2, captured
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err[:2000]
    assert "Traceback" not in lines[0]
    assert elapsed_s < HANG_S
    return lines[0]


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_hostile_file_is_refused_in_one_line_naming_file_and_line(path, capsys):
    file, line, text = expectation(path)
    message = refusal(["tree", "validate", str(path)], capsys)
    assert message.startswith(f"acromonk: error: {file}:{line}: "), message
    assert text in message, message


@pytest.mark.parametrize(
    "name", ["tag_python_object_apply", "billion_laughs", "nesting_3000_flow", "plan_binary"]
)
def test_the_command_exits_2_with_one_line_and_no_traceback(name):
    """As a user runs it: a fresh process, its exit code and its whole stderr."""
    path = HOSTILE / f"{name}.yaml"
    result = subprocess.run(
        [sys.executable, "-m", "acromonk_bt.cli", "tree", "validate", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=Path(__file__).parent.parent,
        env={**os.environ, "PYTHONWARNINGS": "ignore"},
    )
    assert result.returncode == 2
    assert result.stdout == ""
    assert len(result.stderr.splitlines()) == 1, result.stderr[:2000]
    assert "Traceback" not in result.stderr and str(path) in result.stderr


@pytest.mark.parametrize("name", ["catch_torque_1e9", "trajectory_etc_passwd", "rl_on_zb"])
def test_run_refuses_before_building_anything(name, tmp_path, capsys, monkeypatch):
    """`acromonk run` shares the validation: exit 2, and no backend, no run folder."""
    import acromonk_bt.commands.run_cmd as run_cmd

    def no_backend(*args, **kwargs):
        raise AssertionError("a backend was built for a refused mission")

    monkeypatch.setattr(run_cmd, "_make_backend", no_backend)
    runs = tmp_path / "runs"
    message = refusal(
        ["run", "--tree", str(HOSTILE / f"{name}.yaml"), "--runs-dir", str(runs)], capsys
    )
    assert str(HOSTILE / f"{name}.yaml") in message
    assert not runs.exists()


@pytest.mark.parametrize("size", [MAX_FILE_BYTES + 1, 10_000_000])
def test_a_file_over_the_size_limit_is_refused_before_it_is_parsed(tmp_path, capsys, size):
    path = tmp_path / "big.yaml"
    path.write_bytes(b"root: {idle: {duration_s: 1}}\n" + b"# padding\n" * (size // 10))
    message = refusal(["tree", "validate", str(path)], capsys)
    assert message.startswith(f"acromonk: error: {path}: ") and "at most 1000000" in message


def test_a_file_just_under_the_limit_is_read_and_refused_at_its_line(tmp_path, capsys):
    """Many small nodes: the node limit stops the reader early."""
    body = "".join(f"      - idle: {{duration_s: {i % 7}}}\n" for i in range(33_000))
    text = "root:\n  sequence:\n    memory: true\n    children:\n" + body
    path = tmp_path / "almost_1mb.yaml"
    path.write_text(text[: MAX_FILE_BYTES - 100].rsplit("\n", 1)[0] + "\n", encoding="utf-8")
    message = refusal(["tree", "validate", str(path)], capsys)
    assert "more than 5000 YAML nodes" in message


def test_a_symlink_out_of_the_mission_folder_is_refused(tmp_path, capsys):
    (tmp_path / "plans").mkdir()
    for support in ("hook_1", "hook_2"):
        (tmp_path / "plans" / f"BF.{support}.csv").symlink_to("/etc/passwd")
    tree = tmp_path / "mission.yaml"
    tree.write_text(
        "ladder: {n_bars: 4, spacing_m: 0.34}\n"
        "root: {swing: {behavior: BF, trajectory: 'plans/BF.{support}.csv'}}\n",
        encoding="utf-8",
    )
    message = refusal(["tree", "validate", str(tree)], capsys)
    assert message.startswith(f"acromonk: error: {tree}:2: ") and "outside the folders" in message
    assert "root:" not in message  # nothing of the target's contents


def test_allow_dir_admits_plans_from_a_named_folder(tmp_path, capsys):
    plans = tmp_path / "plans"
    plans.mkdir()
    for support in ("hook_1", "hook_2"):
        csv = (resource_path("trajectories") / f"BF.{support}.csv").read_text(encoding="utf-8")
        (plans / f"BF.{support}.csv").write_text(csv, encoding="utf-8")
    missions = tmp_path / "missions"
    missions.mkdir()
    tree = missions / "mission.yaml"
    tree.write_text(
        "ladder: {n_bars: 4, spacing_m: 0.34}\nstart: {fixed_point: B, support_bar: 1}\n"
        f"root: {{swing: {{behavior: BF, trajectory: '{plans}/BF.{{support}}.csv'}}}}\n",
        encoding="utf-8",
    )
    assert "outside the folders" in refusal(["tree", "validate", str(tree)], capsys)
    assert main(["tree", "validate", str(tree), "--allow-dir", str(plans)]) == 0
    assert capsys.readouterr().out.startswith(f"{tree}: ok (")


def test_a_bom_before_a_valid_mission_is_accepted(tmp_path, capsys):
    tree = tmp_path / "bom.yaml"
    tree.write_bytes(b"\xef\xbb\xbfroot: {idle: {duration_s: 1}}\n")
    assert main(["tree", "validate", str(tree)]) == 0


@pytest.mark.parametrize(
    ("flag", "value", "problem"),
    [
        ("--controller", "rl", "controller 'rl' cannot fly a FB swing"),
        ("--recovery-controller", "pid", "unknown controller 'pid'"),
    ],
)
def test_validate_takes_run_s_overrides_and_blames_the_command_line(flag, value, problem, capsys):
    tree = resource_path("trees", "backward_3x.yaml")
    message = refusal(["tree", "validate", str(tree), flag, value], capsys)
    assert message.startswith(f"acromonk: error: {tree} (") and "from the command line" in message
    assert problem in message
