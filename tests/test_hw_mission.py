"""A mission over the real protocol path: runner -> HwBackend -> CAN -> virtual moteus -> MuJoCo.

Slow (real time): the first swing of ``forward_5x`` with the EKF in the loop.
"""

from __future__ import annotations

import csv
import subprocess
import sys
import uuid
from pathlib import Path

import numpy as np
import pytest
import yaml

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.hw import FaultPlan, SafetyStop, open_backend
from acromonk_bt.hw.config import parse_hw_config
from acromonk_bt.model import RobotModel, wrap_angle
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Outcome, Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig

VIRTUAL_YAML = Path(__file__).resolve().parents[1] / "configs" / "virtual.yaml"


class TruthAtEachFrame:
    """The EKF, keeping the plant's ground truth beside each estimate.

    The runner updates the estimator right after a reply; the virtual moteus moves its plant
    only when the next frame arrives, so the plant then is where the reply described it.
    """

    def __init__(self, plant: SimBackend) -> None:
        self.ekf = ImuEncoderEkf(RobotModel(damping=True))
        self.plant = plant
        self.pairs: list[tuple[np.ndarray, np.ndarray]] = []

    def _keep(self, x: np.ndarray, support) -> np.ndarray:
        self.pairs.append((x, self.plant.pinned_state(support)))
        return x

    def reset(self, frame, support):
        return self._keep(self.ekf.reset(frame, support), support)

    def update(self, frame, support, torque_nm):
        return self._keep(self.ekf.update(frame, support, torque_nm), support)


def _lenient_virtual_config(**motor: float):
    """The virtual moteus with the MuJoCo plant on a fresh channel; the stack, not the host's
    real-time behaviour, is under test here: monitors as lenient as the config allows."""
    return parse_hw_config(
        {
            "bus": {"interface": "virtual", "channel": f"mission-{uuid.uuid4().hex[:8]}"},
            "imu": {"source": "virtual"},
            "motor": {"watchdog_timeout_s": 2.0, **motor},
            "control": {"rate_hz": 300.0, "deadline_margin_s": 1.0},
            "virtual": {"plant": "mujoco"},
        }
    )


@pytest.mark.slow
def test_first_swing_of_forward_5x_over_the_virtual_moteus(tmp_path):
    mission = load_mission(resource_path("trees", "forward_5x.yaml"))
    model = RobotModel()
    config = _lenient_virtual_config()
    plant = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder)))
    log_path = tmp_path / "hw_log.csv"
    backend = open_backend(
        config, model=model, ladder=mission.ladder, log_path=log_path, plant=plant
    )
    estimator = TruthAtEachFrame(plant)
    result = Runner(mission, backend, estimator, model, max_time_s=2.5).run(seed=0)
    assert result.outcome is not Outcome.INTERRUPTED
    with log_path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows[-1]["event"] == "closed"
    ticks = [int(r["tick"]) for r in rows[:-1]]
    assert ticks == list(range(len(ticks))) and len(ticks) >= result.ticks - 1
    estimate = np.array([x for x, _ in estimator.pairs])
    truth = np.array([t for _, t in estimator.pairs])
    assert np.ptp(truth[:, 0]) > 0.5, "the robot did not swing"
    rms_q1 = float(np.sqrt(np.mean([wrap_angle(v) ** 2 for v in estimate[:, 0] - truth[:, 0]])))
    assert rms_q1 <= 0.02


@pytest.mark.slow
def test_a_motor_fault_in_a_mission_stops_the_motor_and_ends_the_run(tmp_path):
    """The runner's own clean-up (apply(0), close) runs; the run ends on the one-line reason."""
    mission = load_mission(resource_path("trees", "forward_5x.yaml"))
    model = RobotModel()
    config = _lenient_virtual_config(velocity_limit_rad_s=40.0)
    log_path = tmp_path / "hw_log.csv"
    backend = open_backend(
        config,
        model=model,
        ladder=mission.ladder,
        log_path=log_path,
        faults=FaultPlan(fault_from=100, fault_code=39),
    )
    runner = Runner(mission, backend, ImuEncoderEkf(RobotModel(damping=True)), model)
    result = runner.run(seed=0)
    assert result.outcome is Outcome.FAULT
    assert isinstance(result.stop, SafetyStop)
    assert result.stop.reason == "motor 1 reports fault 39 (outside position limit)"
    assert result.message == "motor stopped: " + result.stop.reason
    with log_path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    # command 100 counts the pre-start stops too: the fault came mid-mission, logged in full
    ticks = [int(r["tick"]) for r in rows[:-1]]
    assert rows[-1]["event"] == result.stop.reason and ticks == list(range(len(ticks)))
    assert len(ticks) > 10


@pytest.mark.slow
def test_the_virtual_robot_keeps_its_deadline_beside_two_cpu_burners(tmp_path):
    """configs/virtual.yaml as shipped (its plant in its own process): forward_5x for 6 s
    while two CPU-bound processes spin beside it. No tick starts past the 20 ms margin
    (benchmarks/bench_virtual_load.py flies whole missions, seeds 0-9, idle and loaded)."""
    raw = yaml.safe_load(VIRTUAL_YAML.read_text())
    raw["bus"]["channel"] = f"mission-{uuid.uuid4().hex[:8]}"
    config = parse_hw_config(raw, where=str(VIRTUAL_YAML))
    mission = load_mission(resource_path("trees", "forward_5x.yaml"))
    model = RobotModel()
    log_path = tmp_path / "hw_log.csv"
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        backend = open_backend(config, model=model, ladder=mission.ladder, log_path=log_path)
        estimator = ImuEncoderEkf(RobotModel(damping=True))
        result = Runner(mission, backend, estimator, model, max_time_s=6.0).run(seed=0)
    finally:
        for burner in burners:
            burner.kill()
            burner.wait()
    assert result.stop is None or not result.stop.reason.startswith("deadline"), result.message
    with log_path.open(newline="") as f:
        late_s = [float(r["late_s"]) for r in csv.DictReader(f) if r["late_s"]]
    assert len(late_s) > 1000  # 3.3 s of ticks at least
    assert max(late_s) < config.control.deadline_margin_s
