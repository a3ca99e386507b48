"""`acromonk bench`: trials as pure functions, perturbations that act, results kept on Ctrl-C."""

from __future__ import annotations

import csv
import importlib.util
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace

import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.cli import main
from acromonk_bt.eval import campaign
from acromonk_bt.eval.campaign import read_results, run_campaign
from acromonk_bt.eval.report import markdown, plot_success, summarize
from acromonk_bt.eval.scenarios import Scenario, default_scenarios
from acromonk_bt.eval.trial import (
    RESULT_COLUMNS,
    SWING_DURATION_KEY,
    Trial,
    _scaled_urdf,
    _sim_config,
    plant_damping,
    run_trial,
    trials_of,
)
from acromonk_bt.hooks import load_mesh_hooks
from acromonk_bt.identified import JointParameters, load_identified
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import MESH_SEAT_TOLERANCE_M
from acromonk_bt.sim.wrappers import DelayedReadings, Impulse

SCENARIOS = {s.name: s for s in default_scenarios()}
HAS_RAY = importlib.util.find_spec("ray") is not None


def short(name: str, max_time_s: float = 0.6) -> Scenario:
    return replace(SCENARIOS[name], max_time_s=max_time_s)


def test_the_campaign_has_every_scenario_of_the_issue():
    families = {s.family for s in SCENARIOS.values()}
    assert {
        "nominal",
        "initial_noise",
        "sensor_noise",
        "added_mass",
        "box",
        "model_arm_1_mass",
        "model_arm_2_mass",
        "model_damping",
        "torque_noise",
        "torque_lag",
        "delay",
        "impulse",
        "spacing",
    } <= families
    spacings = [s.spacing_m for s in SCENARIOS.values() if s.family == "spacing"]
    assert min(spacings) == 0.22 and max(spacings) == 0.58
    assert max(s.delay_s for s in SCENARIOS.values()) == pytest.approx(0.04)


def test_trials_share_seeds_across_controllers_and_deterministic_ones_run_once():
    trials = trials_of([SCENARIOS["nominal_bf"], SCENARIOS["sensor_noise"]], ["pd", "tvlqr"], 3)
    assert len(trials) == 2 + 6
    noisy = [(t.controller, t.seed) for t in trials if t.scenario.name == "sensor_noise"]
    assert sorted(noisy) == [(c, k) for c in ("pd", "tvlqr") for k in range(3)]


def test_a_trial_is_a_pure_function_of_scenario_controller_and_seed():
    trial = Trial(short("sensor_noise"), "pd", 7)
    a, b = run_trial(trial), run_trial(trial)
    other = run_trial(replace(trial, seed=8))
    same = [k for k in RESULT_COLUMNS if k != "wall_s"]
    assert {k: a[k] for k in same} == {k: b[k] for k in same}
    assert a["energy_j"] != other["energy_j"]  # another seed, other sensor noise
    assert set(a) == set(RESULT_COLUMNS) and a["outcome"] == "timeout"


def test_a_trial_that_raises_is_a_row_not_a_crash():
    bad = Trial(replace(short("nominal_bf"), spacing_m=0.9), "pd", 0)  # out of reach
    row = run_trial(bad)
    assert row["outcome"] == "error" and not row["success"] and "0.9" in row["message"]


def _hanging(delay_ticks=0, impulse_at_s=None, force=(0.0, 0.0)):
    sim = SimBackend(SimConfig())
    backend = DelayedReadings(
        sim if impulse_at_s is None else Impulse(sim, impulse_at_s, force), delay_ticks
    )
    backend.reset(InitialCondition(fixed_point=FixedPoint.Z))
    return sim, backend


def test_measurement_delay_returns_the_reading_of_k_ticks_ago():
    sim, backend = _hanging(delay_ticks=6)
    truth = []
    for _ in range(20):
        backend.apply(1.0)
        backend.step()
        truth.append(sim.read().elbow_pos_rad)
    late = backend.read()
    assert late.elbow_pos_rad == truth[-7] and late.time_s == pytest.approx(sim.time_s)


def test_an_impulse_turns_the_hanging_robot_the_way_it_pushes():
    """A 10 ms, 0.04 N s push on the swing arm below the bar: forward (+y) turns the robot
    anticlockwise (dq1 up), backward clockwise, against the same run without a push."""
    rates = {}
    for force_n in (0.0, 4.0, -4.0):
        sim, backend = _hanging(impulse_at_s=0.0, force=(force_n, 0.0))
        for _ in range(6):  # 20 ms: the push and a little after
            backend.apply(0.0)
            backend.step()
        rates[force_n] = sim.pinned_state(Support.HOOK_1)[2]
    assert rates[4.0] - rates[0.0] > 0.05
    assert rates[-4.0] - rates[0.0] < -0.05


def test_a_model_error_scales_one_arms_mass():
    nominal = RobotModel()
    heavier = RobotModel(_scaled_urdf("arm_2_mass", 1.25))
    arm_2 = 0.631065  # link_2 + hook_2 + imu, URDF header
    assert heavier.total_mass_kg - nominal.total_mass_kg == pytest.approx(0.25 * arm_2, rel=1e-3)


def test_report_counts_successes_and_plots_sweeps(tmp_path):
    scenarios = [SCENARIOS["nominal_bf"], SCENARIOS["delay_10"], SCENARIOS["delay_20"]]
    base = dict.fromkeys(RESULT_COLUMNS, 1.0)
    rows = [
        {
            **base,
            "scenario": "nominal_bf",
            "controller": "pd",
            "success": True,
            "outcome": "success",
        },
        {**base, "scenario": "delay_10", "controller": "pd", "success": True, "outcome": "success"},
        {
            **base,
            "scenario": "delay_20",
            "controller": "pd",
            "success": False,
            "outcome": "failure",
        },
    ]
    cells = summarize(rows, scenarios, ["pd"])
    assert [c.success_rate for c in cells] == [1.0, 1.0, 0.0]
    text = markdown(cells, scenarios, ["# test"])
    assert "| nominal_bf |  | pd | 1 | 1/1 (100 %) | 5/5 | 1.000 (1.645)" in text
    assert [p.name for p in plot_success(cells, scenarios, tmp_path)] == ["success_delay.png"]


def test_table_iv_puts_the_robot_beside_the_simulation_per_controller():
    """The Table IV section: the paper's values beside the campaign's, per controller, for
    the 5x run (nominal_5x) and the single swing (the sigma_BR0 trials)."""
    scenarios = [SCENARIOS["nominal_5x"], SCENARIOS["initial_noise_br0"]]
    base = dict.fromkeys(RESULT_COLUMNS, 0.5)
    rows = [
        {**base, "scenario": "nominal_5x", "controller": c, "success": True, "outcome": "success"}
        for c in ("pd", "tvlqr")
    ]
    rows += [
        {
            **base,
            "scenario": "initial_noise_br0",
            "controller": "pd",
            "seed": k,
            "success": k > 0,
            "outcome": "success",
            "max_torque_nm": 1.0 + k,
        }
        for k in range(3)
    ]
    text = markdown(summarize(rows, scenarios, ["pd", "tvlqr"]), scenarios, ["# test"])
    table = text[text.index("## Table IV") :]
    assert "| metric | column | pd robot | pd sim | tvlqr robot | tvlqr sim |" in table
    assert (
        "| average RMS error, pos rad | 5x brachiation | 0.119 | 0.500 | 0.163 | 0.500 |" in table
    )
    assert "| energy J | single swing | 1.645 | 0.500 | 1.556 | not run |" in table
    assert "| success | single swing | 100 % | 2/3 | 100 % | not run |" in table
    assert "| max abs torque N m (mean; max) | single swing | - | 2.000; 3.000 |" in table
    # the robot's single-swing 1.944 s is its swing's (the plan's), not a whole trial's
    assert "| duration s (the whole trial) | single swing | - | 0.500 |" in table
    assert "| swing duration s (mean per swing node) | single swing | 1.944 | 0.500 |" in table


def test_a_trial_row_times_its_swing_nodes_apart_from_the_whole_trial():
    """The single swing's row: the trial (release, swing, hold, catch) lasts longer than its
    one swing node, and the swing node lasts about its plan (1.87-1.88 s) plus the hold
    until the touch (at most the BF node's 0.4 s)."""
    row = run_trial(Trial(SCENARIOS["initial_noise_br0"], "pd", 0))
    assert row["success"], row["message"]
    assert 1.8 <= row[SWING_DURATION_KEY] <= 1.88 + 0.4
    assert row["duration_s"] > row[SWING_DURATION_KEY]


def test_the_5x_scenario_flies_forward_5x_to_its_end():
    """nominal_5x under forward_5x's own timeout: five catches, the support seated on bar 6
    (the bench's former 30 s limit cut the 31 s mission after four), within the motor's
    3.5 N m; Table IV's tracking errors are in the row."""
    row = run_trial(Trial(SCENARIOS["nominal_5x"], "pd", 0))
    assert row["success"], row["message"]
    assert row["bars_advanced"] == 5 and row["max_torque_nm"] <= 3.5
    assert 0.0 < row["paper_rms_pos_rad"] < 0.5  # tracked: errors of a plan followed, not NaN


def test_bench_cli_writes_results_report_and_plots(tmp_path, capsys):
    args = ["bench", "--trials", "2", "--scenarios", "sensor_noise", "--controllers", "pd"]
    assert main([*args, "--jobs", "2", "--out", str(tmp_path)]) == 0
    (run_dir,) = tmp_path.iterdir()
    rows = read_results(run_dir / "results.csv")
    assert sorted(r["seed"] for r in rows) == [0, 1]
    report = (run_dir / "report.md").read_text(encoding="utf-8")
    assert "2 of 2 trials ran" in report and "| sensor_noise | 0.025 | pd | 2 |" in report
    assert main(["bench", "--scenarios", "nope"]) == 2
    assert main(["bench", "--controllers", "lqr"]) == 2
    assert "unknown controller" in capsys.readouterr().err


def test_ctrl_c_keeps_the_finished_trials_and_says_how_many_ran(tmp_path):
    command = [sys.executable, "-m", "acromonk_bt.cli", "bench", "--out", str(tmp_path)]
    # 200 trials, minutes of work: the interrupt always lands mid-campaign (16 trials once
    # finished before it on a quiet machine, and the test then saw exit 0)
    total = 200
    command += ["--trials", str(total // 2), "--scenarios", "sensor_noise"]
    command += ["--controllers", "pd,tvlqr"]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    # the first trial: ~2 s on a quiet machine, over a minute at load 10 on two cores (the
    # start-up's imports included); the bound is for a hang, not a speed target
    deadline = time.monotonic() + 240.0
    results = None
    while time.monotonic() < deadline:
        found = list(tmp_path.glob("*/results.csv"))
        if found and len(found[0].read_text(encoding="utf-8").splitlines()) >= 2:
            results = found[0]
            break
        time.sleep(0.05)
    assert results is not None, "no trial finished within 240 s"
    process.send_signal(signal.SIGINT)
    # the trials in flight (one per worker) finish first: seconds on a quiet machine, near a
    # minute at load 10 on two cores; the bound is for a hang, not a speed target
    out, err = process.communicate(timeout=240)
    assert process.returncode == 130, err
    with results.open(encoding="utf-8") as handle:
        kept = list(csv.DictReader(handle))
    assert 1 <= len(kept) < total
    assert f"interrupted: {len(kept)} of {total} trials ran" in out
    assert f"{len(kept)} of {total} trials ran (interrupted)" in (
        results.parent / "report.md"
    ).read_text(encoding="utf-8")


def test_ctrl_c_in_a_serial_campaign_lets_the_running_trial_finish_then_stops(tmp_path):
    """A real SIGINT to this process during the first trial: that trial's row is kept, no
    other trial starts, and the handler is put back (the next Ctrl-C is Python's again)."""
    trials = [Trial(short("sensor_noise"), "pd", k) for k in range(3)]
    started = []

    def progress(done: int, total: int, elapsed_s: float) -> None:
        started.append(done)

    real_run_trial = campaign.run_trial

    def interrupted_trial(trial):
        if not started:  # during the first trial, as a user's Ctrl-C would land
            os.kill(os.getpid(), signal.SIGINT)
        return real_run_trial(trial)

    before = signal.getsignal(signal.SIGINT)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(campaign, "run_trial", interrupted_trial)
        outcome = run_campaign(trials, tmp_path / "results.csv", "serial", progress=progress)
    assert outcome.interrupted and len(outcome.rows) == 1 and outcome.total == 3
    assert len(read_results(tmp_path / "results.csv")) == 1
    assert signal.getsignal(signal.SIGINT) is before


@pytest.mark.skipif(HAS_RAY, reason="Ray is installed")
def test_ray_executor_without_ray_is_a_clear_usage_error(tmp_path, capsys):
    args = ["bench", "--executor", "ray", "--trials", "1", "--scenarios", "nominal_bf"]
    assert main([*args, "--out", str(tmp_path)]) == 2
    assert "Ray is not installed" in capsys.readouterr().err


@pytest.mark.skipif(not HAS_RAY, reason="Ray is not installed (pip install 'acromonk_bt[cluster]')")
def test_the_same_trials_run_on_a_local_ray_instance(tmp_path):
    trials = [Trial(short("sensor_noise"), "pd", k) for k in range(2)]
    outcome = run_campaign(trials, tmp_path / "results.csv", executor="ray")
    local = [run_trial(t) for t in trials]
    assert sorted(r["energy_j"] for r in outcome.rows) == sorted(r["energy_j"] for r in local)


@pytest.mark.slow
def test_every_scenario_runs_without_errors_for_pd_and_tvlqr(tmp_path):
    trials = trials_of(default_scenarios(), ["pd", "tvlqr"], 1)
    outcome = run_campaign(trials, tmp_path / "results.csv")
    assert len(outcome.rows) == len(trials)
    errors = [(r["scenario"], r["message"]) for r in outcome.rows if r["outcome"] == "error"]
    assert not errors


def test_identified_damping_reaches_the_plant_and_model_errors_scale_it():
    fitted = JointParameters(0.08, 0.07, elbow_armature_kg_m2=0.006)
    scaled = plant_damping(SCENARIOS["model_damping_25"], fitted)
    # a 25 % damping error scales both viscous terms by 1 / 1.25 and nothing else
    assert scaled.hook_bar_viscous_nms_rad == pytest.approx(0.064)
    assert scaled.elbow_viscous_nms_rad == pytest.approx(0.056)
    assert scaled.elbow_armature_kg_m2 == 0.006
    assert plant_damping(SCENARIOS["nominal_bf"], None) == JointParameters(0.044, 0.06)
    trial = Trial(short("nominal_bf", 1.0), "pd", 0)
    urdf, identified = run_trial(trial), run_trial(replace(trial, identified_damping=fitted))
    assert urdf["energy_j"] != pytest.approx(identified["energy_j"], rel=1e-6)


def test_a_mesh_scene_trial_flies_the_mesh_hooks_with_the_identified_joints():
    """``acromonk bench --scene mesh``: the plant is ``SceneConfig.mesh_scene`` with the
    shipped identified joints unless --scene-params gives others."""
    nominal = SCENARIOS["nominal_bf"]
    assert plant_damping(nominal, None, mesh_scene=True) == load_identified().joints
    joints = JointParameters.urdf()
    scene = _sim_config(nominal, Ladder.uniform(), None, joints, 0, mesh_scene=True).scene
    assert scene.hook == load_mesh_hooks() and scene.joints == joints
    assert scene.contact.seat_tolerance_m == MESH_SEAT_TOLERANCE_M
    trial = Trial(short("nominal_bf", 1.0), "pd", 0)
    default, mesh = run_trial(trial), run_trial(replace(trial, mesh_scene=True))
    assert mesh["outcome"] != "error", mesh["message"]
    assert default["energy_j"] != pytest.approx(mesh["energy_j"], rel=1e-6)
