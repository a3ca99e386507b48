"""`acromonk bench --mission`: the robustness scenarios flown on a multi-bar mission, each
perturbation with its meaning there, the ones without one refused."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors.keys import SwingRecord
from acromonk_bt.cli import main
from acromonk_bt.errors import UsageError
from acromonk_bt.eval.campaign import read_results
from acromonk_bt.eval.report import markdown, summarize
from acromonk_bt.eval.scenarios import (
    IMPULSE_WINDOW_S,
    SIGMA_BR0,
    default_scenarios,
    on_mission,
    on_missions,
)
from acromonk_bt.eval.trial import RESULT_COLUMNS, SwingStartNoise, Trial, _perturbed, run_trial
from acromonk_bt.model import Support
from acromonk_bt.runner import TickLog
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.wrappers import Impulse

SCENARIOS = {s.name: s for s in default_scenarios()}


def test_a_scenario_on_a_mission_keeps_its_perturbation_under_the_missions_timeout():
    for name in ("sensor_noise", "torque_noise_0p1", "delay_20", "model_damping_10"):
        moved = on_mission(SCENARIOS[name], "forward_5x_flow")
        assert moved.mission == "forward_5x_flow" and moved.max_time_s is None
        assert replace(moved, mission="single_bf", max_time_s=8.0) == SCENARIOS[name]


def test_nominal_becomes_one_scenario_and_sigma_br0_moves_to_every_bf_start():
    flown, left_out = on_missions(
        [SCENARIOS["nominal_bf"], SCENARIOS["nominal_5x"], SCENARIOS["initial_noise_br0"]],
        "forward_5x",
        named=True,
    )
    assert [s.name for s in flown] == ["nominal", "initial_noise_br0"] and not left_out
    noise = flown[1]
    assert noise.swing_start_sigma == SIGMA_BR0 and noise.initial_sigma is None
    assert noise.stochastic and noise.mission == "forward_5x"


def test_a_push_on_a_mission_may_land_anywhere_in_its_flight():
    """On the 1.9 s BF plans forward_5x_flow flies 10.19-10.74 s unperturbed, forward_5x
    11.40-11.48 s (seeds 0-9, pd and tvlqr): the window ends inside the shortest flight
    (with the 4.4 s plans' 22 s and 30 s most pushes came after the end), and the single
    swing's (0.3-2 s, BR and the first half of BF) is kept."""
    assert SCENARIOS["impulse_0p1"].impulse_window_s == IMPULSE_WINDOW_S == (0.3, 2.0)
    for mission, end_s in (("forward_5x_flow", 10.19), ("forward_5x", 11.40)):
        start_s, stop_s = on_mission(SCENARIOS["impulse_0p1"], mission).impulse_window_s
        assert start_s == 0.3 and 0.9 * end_s < stop_s < end_s


def test_the_single_swing_draws_its_push_as_before():
    """The window moved from trial.py into the scenario: the same draw from the same stream,
    so the single-swing impulse rows stay what they were."""
    s = SCENARIOS["impulse_0p1"]
    backend = _perturbed(s, SimBackend(SimConfig()), np.random.default_rng(5))
    while not isinstance(backend, Impulse):
        backend = backend.backend
    assert backend.at_s == float(np.random.default_rng(5).uniform(0.3, 2.0))


def test_scenarios_without_a_meaning_on_a_mission_are_refused_with_their_reason():
    with pytest.raises(UsageError, match=r"initial_noise_fr0.*flies no FB"):
        on_mission(SCENARIOS["initial_noise_fr0"], "forward_5x_flow")
    with pytest.raises(UsageError, match=r"box.*lands on five"):
        on_missions([SCENARIOS["box"]], "forward_5x", named=True)
    with pytest.raises(UsageError, match=r"--mission single_bf.*forward_5x, forward_5x_flow"):
        on_mission(SCENARIOS["sensor_noise"], "single_bf")
    flown, left_out = on_missions(list(SCENARIOS.values()), "forward_5x", named=False)
    assert {s.name for s in flown}.isdisjoint({"box", "initial_noise_fr0"})
    assert [text.split()[0] for text in left_out] == ["initial_noise_fr0", "box"]


def test_bench_cli_refuses_a_bad_mission_or_scenario_in_one_line(tmp_path, capsys):
    out = ["--out", str(tmp_path)]
    assert main(["bench", "--mission", "forward_9x", *out]) == 2
    assert main(["bench", "--mission", "forward_5x_flow", "--scenarios", "box", *out]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and "--mission forward_9x" in err[0] and "--scenarios box" in err[1]
    assert not list(tmp_path.iterdir())  # nothing written
    assert main(["bench", "--mission", "forward_5x", "--list"]) == 0
    listed = capsys.readouterr().out
    assert "0.3-11 s, the whole flight" in listed and "not flown on forward_5x: " in listed


def _tick_on(log: TickLog, swing: int, support: Support) -> None:
    log.swing[log.n] = swing
    log.support[log.n] = 1 if support is Support.HOOK_1 else 2
    log.n += 1


@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_swing_start_noise_kicks_the_plant_once_at_each_bf_start(support):
    """The drawn noise lands on the pinned state about the tick's support, whose groove
    stays put; the BF's later ticks, the ticks between swings and an FB are left alone."""
    sim = SimBackend(SimConfig())
    sim.reset(InitialCondition(fixed_point=FixedPoint.Z, support=support))
    records = [
        SwingRecord("BF", "pd", support.value, False, 0.0),
        SwingRecord("FB", "pd", support.value, False, 1.0),
        SwingRecord("BF", "pd", support.value, False, 2.0),
    ]
    runner = SimpleNamespace(bb=SimpleNamespace(get=lambda key: records))
    sigma = (0.03, 0.03, 0.08, 0.11)
    noise = SwingStartNoise(sim, sigma, np.random.default_rng(3))
    log = TickLog(16)
    noise.start(runner, log)
    x_before = sim.pinned_state(support)
    groove_before = sim.scene.groove_yz(sim.data, support)
    _tick_on(log, 0, support)
    noise.on_tick(log)
    expected = x_before + np.random.default_rng(3).normal(0.0, sigma)
    np.testing.assert_allclose(sim.pinned_state(support), expected, atol=1e-9)
    np.testing.assert_allclose(sim.scene.groove_yz(sim.data, support), groove_before, atol=1e-9)
    for swing in (0, -1, 1, -1):  # the same BF, between swings, an FB: no kick
        _tick_on(log, swing, support)
        noise.on_tick(log)
    assert noise.kicks == 1
    np.testing.assert_allclose(sim.pinned_state(support), expected, atol=1e-9)
    _tick_on(log, 2, support)
    noise.on_tick(log)
    assert noise.kicks == 2


def test_an_impulse_pushes_the_arm_that_does_not_hang_from_the_support():
    """Hanging from hook_2 the swing arm is hook_1's: the push's force is put on it."""
    sim = SimBackend(SimConfig())
    backend = Impulse(sim, 0.0, (4.0, 0.0))
    backend.reset(InitialCondition(fixed_point=FixedPoint.Z, support=Support.HOOK_2))
    backend.apply(0.0)
    backend.step()
    pushed = sim.data.xfrc_applied[:, 1:3]
    assert pushed[sim.model.body("hook_1").id].tolist() == [4.0, 0.0]
    assert not pushed[sim.model.body("link_2").id].any()


@pytest.mark.parametrize("name", ["initial_noise_br0", "impulse_0p2"])
def test_a_short_mission_trial_of_each_new_path_is_a_row_with_its_mission(name):
    """1.5 s of forward_5x_flow: BR and the first BF's start (the kick), or a push; the row
    names the mission and the trial ran to its timeout, not into an error."""
    s = replace(on_mission(SCENARIOS[name], "forward_5x_flow"), max_time_s=1.5)
    row = run_trial(Trial(s, "pd", 0))
    assert row["mission"] == "forward_5x_flow" and row["outcome"] == "timeout", row["message"]
    assert row["max_torque_nm"] <= 3.5


def test_bench_cli_with_a_mission_writes_it_in_rows_and_report(tmp_path):
    """One unperturbed forward_5x_flow (23 s simulated): the rows and the report say which
    mission flew, and it lands five times."""
    args = ["bench", "--mission", "forward_5x_flow", "--scenarios", "nominal"]
    assert main([*args, "--controllers", "pd", "--executor", "serial", "--out", str(tmp_path)]) == 0
    (run_dir,) = tmp_path.iterdir()
    (row,) = read_results(run_dir / "results.csv")
    assert row["mission"] == "forward_5x_flow" and row["scenario"] == "nominal"
    assert row["success"] and row["bars_advanced"] == 5
    report = (run_dir / "report.md").read_text(encoding="utf-8")
    assert "Mission: `trees/forward_5x_flow.yaml`" in report


def test_a_scenario_moved_onto_a_mission_is_not_compared_with_the_papers_single_swing():
    """initial_noise_br0 on forward_5x is no single swing: the report leaves out the paper's
    1.645 J and Table IV, which it shows for the campaign's own initial_noise_br0."""
    own = SCENARIOS["initial_noise_br0"]
    moved = on_mission(own, "forward_5x")
    row = {**dict.fromkeys(RESULT_COLUMNS, 1.0), "scenario": own.name, "controller": "pd"}
    row.update(success=True, outcome="success")
    for s, shown in ((own, True), (moved, False)):
        text = markdown(summarize([row], [s], ["pd"]), [s], ["# x"])
        assert ("(1.645)" in text) is shown and ("## Table IV" in text) is shown
