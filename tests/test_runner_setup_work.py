"""Everything a swing or a recovery needs is built before the clock runs (issue 17: no tick
does more than a tick's work for a reason of ours).

recovery_demo flies through its ZF recovery in the scene with the virtual robot's one
period of actuation delay (the hardware loop's code path: each controller's delay model).
While it flies, no plan is read or resampled, no gain schedule solved or loaded, no
controller, schedule or delay model made: each was made in ``Runner.setup``.
"""

from __future__ import annotations

import collections
import os

import pytest

from acromonk_bt.behaviors import actions
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.control import delay, gain_store, schedule, tvlqr
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.model import RobotModel
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Runner
from acromonk_bt.trajectory import Trajectory

PERIOD_S = 1.0 / 300.0  # configs/virtual.yaml's control period, the hardware loop's delay

# (owner, attribute, what it builds)
BUILDERS = (
    (actions, "load_plan", "a shipped plan read"),
    (Trajectory, "from_csv", "a plan CSV read"),
    (schedule, "sampled_plan", "a plan resampled"),
    (schedule.Schedule, "__init__", "a schedule built"),
    (tvlqr, "compute_gains", "TVLQR gains solved"),
    (tvlqr, "cached_gains", "TVLQR gains looked up"),
    (gain_store, "load_schedule", "a gain schedule read from disk"),
    (actions, "make_controller", "a controller made"),
    (delay.ActuationDelay, "__init__", "a delay model made"),
)


def _counting(calls, phase, what, original):
    def wrapper(*args, **kwargs):
        calls[(phase[0], what)] += 1
        return original(*args, **kwargs)

    return wrapper


def test_a_recovery_builds_nothing_while_the_mission_flies(monkeypatch):
    os.environ.setdefault("MUJOCO_GL", "disable")
    from acromonk_bt.sim.backend import ActuatorConfig, SimBackend, SimConfig
    from acromonk_bt.sim.scene import SceneConfig

    calls: collections.Counter = collections.Counter()
    phase = ["setup"]
    for owner, name, what in BUILDERS:
        original = owner.__dict__[name]
        if isinstance(original, classmethod):
            wrapped = classmethod(_counting(calls, phase, what, original.__func__))
        else:
            wrapped = _counting(calls, phase, what, original)
        monkeypatch.setattr(owner, name, wrapped)
    mission = load_mission(resource_path("trees", "recovery_demo.yaml"))
    backend = SimBackend(
        SimConfig(
            scene=SceneConfig(ladder=mission.ladder), actuator=ActuatorConfig(latency_s=PERIOD_S)
        )
    )
    reset = backend.reset

    def reset_and_fly(*args, **kwargs):
        phase[0] = "flying"  # the runner resets the backend once setup is done
        return reset(*args, **kwargs)

    monkeypatch.setattr(backend, "reset", reset_and_fly)
    runner = Runner(mission, backend, ImuEncoderEkf(RobotModel(damping=True)), RobotModel())
    result = runner.run(seed=0)
    assert result.success, result.message
    assert result.recoveries >= 1  # the recovery's first ticks were flown
    built = {what for (when, what), n in calls.items() if when == "setup" and n}
    # setup made them all (the test sees the builders the mission uses)
    assert {"a shipped plan read", "a controller made", "a delay model made"} <= built
    assert {"TVLQR gains looked up", "a schedule built"} <= built
    flying = {what: n for (when, what), n in calls.items() if when == "flying"}
    assert flying == {}, f"built while flying: {flying}"


if __name__ == "__main__":  # pragma: no cover
    pytest.main([__file__, "-q"])
