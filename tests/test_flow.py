"""The flowing gait (issue 20): forward_brachiation_flow's release at the landing's contact,
its BR fallback when the old hook holds, and forward_5x_flow end to end."""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from acromonk_bt.behaviors.actions import Catch, Release
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.config import load_config
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import STATUS_CODE, Runner, RunResult
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.trajectory import Trajectory

MOTOR_LIMIT_NM = 3.5
# A flowed landing: the BF ends at the touch, the support switches, and the impact release
# ends once the elbow passes BR's 1.45 rad/s, at least impact_min_s (0.02 s) after the
# contact: measured 0.023-0.057 s from the switch to the next BF (forward_5x_flow, seeds
# 0-9, pd and tvlqr). The fallback takes the release's 0.3 s timeout, the 0.5 s re-seat and
# BR: 0.8 s at least. Between the two, 0.29 s.
FLOW_GAP_S = 0.29


def _two_flowing_bars(tmp_path: Path, end_seated: bool = False, **params: float):
    """Two forward_brachiation_flow from B on bar 1 (hook_1), the subtree's defaults but
    ``params``; with ``end_seated``, the shipped missions' end check after them."""
    extra = "".join(f", {key}: {value}" for key, value in params.items())
    flow = f"{{forward_brachiation_flow: {{controller: pd{extra}}}}}"
    root = f"{{repeat: {{num_success: 2, child: {flow}}}}}"
    if end_seated:
        root = f"{{sequence: {{memory: true, children: [{root}, {{end_seated: {{}}}}]}}}}"
    path = tmp_path / "flow_2x.yaml"
    path.write_text(
        "include: [lib/brachiation.yaml]\n"
        "ladder: {n_bars: 5, spacing_m: 0.34}\n"
        "start: {fixed_point: B, support_bar: 1, support: hook_1}\n"
        f"max_time_s: 30\nroot: {root}\n",
        encoding="utf-8",
    )
    return load_mission(path)


def _fly(mission, seed: int = 0, watch_s: tuple[float, float] | None = None):
    """As `acromonk run` flies it (sensor noise, the EKF); with ``watch_s``, also the ground
    truth's seated bars at every frame in that window."""
    sim = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder), seed=seed))
    runner = Runner(mission, sim, ImuEncoderEkf(RobotModel(damping=True)), RobotModel())
    truth: list[tuple[float, dict[Support, int | None]]] = []
    if watch_s is not None:
        tick = runner.tick

        def watch(frame, u_prev_nm):
            if watch_s[0] <= frame.time_s <= watch_s[1]:
                truth.append((frame.time_s, sim.ground_truth().seated_bar))
            return tick(frame, u_prev_nm)

        runner.tick = watch
    return runner.run(seed=seed), truth


def _ran(result: RunResult, name: str) -> bool:
    """Whether the node called ``name`` ever ended in SUCCESS."""
    log = result.log
    (i,) = [k for k, node in enumerate(log.nodes) if node.name == name]
    return bool((log.node_status[: log.n, i] == STATUS_CODE[Status.SUCCESS]).any())


def _contact_to_bf_s(result: RunResult) -> list[float]:
    """Per landing, from the end of a BF (the touch) to the start of the next."""
    bfs = [s for s in result.swings if s.behavior == "BF"]
    return [b.start_time_s - a.end_time_s for a, b in itertools.pairwise(bfs)]


def test_the_flow_subtree_releases_first_and_falls_back_to_br_then_recovery():
    """The wiring a user reads in docs/trees.md: in forward_5x_flow the impact release is
    tried first, the re-seat and the ordinary BR (then at 3 N m) after it, and a missed
    landing ends in recover_forward; every torque a node declares is within the motor's."""
    root = load_mission(resource_path("trees", "forward_5x_flow.yaml")).build()
    nodes = {node.name: node for node in root.iterate()}
    children = {name: [c.name for c in node.children] for name, node in nodes.items()}
    assert children["reach the bar ahead"] == ["impact release -> BF -> touch", "recover forward"]
    assert children["the landing's release, or the ordinary BR"] == [
        "impact release",
        "the back hook held",
    ]
    assert children["the back hook held"] == [
        "re-seat the back hook",
        "BR, harder if the hook jams",
    ]
    impact = nodes["impact release"]
    assert isinstance(impact, Release) and impact.kind == "BR"
    assert impact.profile.torque_nm == 2.5 and impact.profile.min_duration_s == 0.02
    # and the elbow has turned 0.05 rad: under the virtual robot's one-period delay the
    # landing's own elbow transient passed the rate test with the old hook still on its bar
    assert impact.profile.elbow_travel_rad == 0.05
    torques = [abs(n.profile.torque_nm) for n in nodes.values() if isinstance(n, Release)]
    torques += [abs(n.torque_nm) for n in nodes.values() if isinstance(n, Catch)]
    assert max(torques) <= MOTOR_LIMIT_NM


def test_the_landing_releases_the_old_hook_and_the_next_bf_flies_from_there(tmp_path):
    """Default parameters: the second BF starts at the first one's landing, with neither
    the re-seat nor BR; the ground truth has the old support hook (hook_1) off bar 1 within
    0.1 s of the contact while hook_2 seats on bar 2 (measured on the 1.9 s BF plans, seed 0:
    the touch at 2.05 s, hook_1 off by 2.08 s, hook_2 seated by 2.12 s)."""
    mission = _two_flowing_bars(tmp_path)
    result, truth = _fly(mission, watch_s=(1.0, 4.0))
    assert result.success and result.final_bar == 3 and result.recoveries == 0
    (gap_s,) = _contact_to_bf_s(result)
    assert 0.0 < gap_s < FLOW_GAP_S
    assert not _ran(result, "re-seat the back hook") and not _ran(result, "BR")
    touch_s = next(s for s in result.swings if s.behavior == "BF").end_time_s
    after = [seated for t, seated in truth if touch_s + 0.1 <= t <= touch_s + 0.5]
    assert after and all(s[Support.HOOK_1] is None for s in after)
    assert after[-1][Support.HOOK_2] == 2


def test_an_old_hook_that_holds_through_the_landing_gets_the_ordinary_br(tmp_path):
    """With no release torque at the contact (impact_torque_nm 0) the landing at today's BF
    speed (0.52-0.56 m/s, docs/impact.md) does not unhook the old support: the impact
    release times out, the re-seat and BR run, and the mission still reaches bar 3."""
    mission = _two_flowing_bars(tmp_path, impact_torque_nm=0.0)
    result, _ = _fly(mission)
    assert result.success and result.final_bar == 3 and result.recoveries == 0
    (gap_s,) = _contact_to_bf_s(result)
    assert gap_s >= 0.8  # the release's timeout 0.3 s, the re-seat's 0.5 s, then BR
    assert _ran(result, "re-seat the back hook") and _ran(result, "BR")
    assert not _ran(result, "impact release")


def test_the_flow_ends_seated_at_zero_torque_and_the_end_check_sees_it(tmp_path):
    """Two flowing bars, then the shipped end check (end_seated), as forward_5x_flow ends:
    at zero torque the last hook drops into its groove and the check passes from the
    estimate within its window and wait (0.1 s, 0.5 s; measured 0.11-0.12 s after the last
    touch on the 1.9 s plans), with no push home; the ground truth after it has both hooks
    seated, hook_2 on bar 2 and hook_1 on bar 3 (with FC's old 1.5 N m re-seat push the
    last hook lay beside its groove in forward_5x_flow pd seed 7)."""
    result, truth = _fly(_two_flowing_bars(tmp_path, end_seated=True), watch_s=(0.0, 30.0))
    assert result.success and result.final_bar == 3, result.message
    last_touch_s = [s for s in result.swings if s.behavior == "BF"][-1].end_time_s
    assert result.log.time_s[result.log.n - 1] - last_touch_s <= 0.5
    assert result.catches == []  # no catch and no push: end_seated is a condition
    assert truth[-1][1] == {Support.HOOK_1: 3, Support.HOOK_2: 2}


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["pd", "tvlqr"])
def test_forward_5x_flow_flows_every_landing_in_ten_of_ten_seeds(controller):
    """Measured (seeds 0-9, both controllers): 10/10, 10.19-10.74 s (the five 1.9 s BF
    plans, each ending at the hook's contact: touch_m 0, then end_seated at zero torque;
    10.63-10.77 s with the old final FC re-seat push, 22.82-23.20 s on the 4.4 s plans),
    every command within the motor's 3.5 N m. The bound 11.5 s: 1 s over the slowest,
    less than one more swing, so a mission that flies a sixth swing or a long fallback
    fails it."""
    tree = resource_path("trees", "forward_5x_flow.yaml")
    for seed in range(10):
        result, _ = _fly(load_mission(tree, {"controller": controller}), seed=seed)
        assert result.success and result.final_bar == 6 and result.recoveries == 0, seed
        gaps = _contact_to_bf_s(result)
        assert len(gaps) == 4 and max(gaps) < FLOW_GAP_S, (seed, gaps)
        assert result.log.time_s[result.log.n - 1] <= 11.5, seed
        assert np.max(np.abs(result.log.u_cmd_nm[: result.log.n])) <= MOTOR_LIMIT_NM, seed


def test_the_flows_bf_plans_differ_from_the_shared_ones_only_in_the_arrival():
    """trajectories/forward_5x_flow/BF.yaml is trajectories/BF.yaml with a lower arrival
    (the landing hands none of that height on: docs/impact.md), and the plans made from it
    end there, lower on the support arm's arc than the shared plans, within the motor."""
    shared = load_config(resource_path("trajectories", "BF.yaml"))
    flow = load_config(resource_path("trajectories", "forward_5x_flow", "BF.yaml"))
    assert dataclasses.replace(flow, xf=shared.xf) == shared
    assert flow.xf[0] < shared.xf[0] and flow.xf[1:] == shared.xf[1:]
    for support in ("hook_1", "hook_2"):
        plan = Trajectory.from_csv(
            resource_path("trajectories", "forward_5x_flow", f"BF.{support}.csv")
        )
        assert np.allclose(plan.xf, flow.xf, atol=1e-6)
        assert np.max(np.abs(plan.u_nm)) <= shared.torque_limit_nm < MOTOR_LIMIT_NM
