"""The robot's hardware: the qdd100 over CAN (moteus), the pi3hat IMU, and the safety layer.

``open_backend(config)`` gives the runner a ``Backend``; on a python-can virtual bus it
also starts a simulated moteus whose plant stands in for the robot.
"""

from __future__ import annotations

from pathlib import Path

from acromonk_bt.backend import Backend
from acromonk_bt.hw.backend import HwBackend
from acromonk_bt.hw.config import HwConfig, default_ladder, load_hw_config
from acromonk_bt.hw.motor import MotorConvention
from acromonk_bt.hw.plant import PinnedPlant
from acromonk_bt.hw.safety import SafetyStop
from acromonk_bt.hw.virtual_moteus import FaultPlan, VirtualImu, VirtualMoteus
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel

__all__ = [
    "FaultPlan",
    "HwBackend",
    "HwConfig",
    "SafetyStop",
    "VirtualMoteus",
    "load_hw_config",
    "open_backend",
]


def make_plant(
    config: HwConfig, model: RobotModel | None = None, ladder: Ladder | None = None
) -> Backend:
    """The virtual device's plant named in ``config.virtual.plant``, on ``ladder``."""
    assert config.virtual is not None
    ladder = ladder if ladder is not None else default_ladder(config)
    urdf_path = model.urdf_path if model is not None else None
    if config.virtual.plant == "pinned":
        return PinnedPlant(
            RobotModel(urdf_path, damping=True),
            control_period_s=config.control.period_s,
            ladder=ladder,
        )
    from acromonk_bt.sim.backend import SimBackend, SimConfig  # MuJoCo: only when asked
    from acromonk_bt.sim.scene import SceneConfig

    scene = SceneConfig(ladder=ladder, urdf_path=urdf_path)
    return SimBackend(SimConfig(scene=scene, control_rate_hz=config.control.rate_hz))


def open_backend(
    config: HwConfig,
    *,
    model: RobotModel | None = None,
    ladder: Ladder | None = None,
    log_path: str | Path | None = None,
    faults: FaultPlan | None = None,
    plant: Backend | None = None,
) -> HwBackend:
    """The hardware backend for ``config`` and ``ladder`` (default: the config's spacing).

    A virtual bus gets its simulated moteus; ``plant`` replaces the one
    ``config.virtual.plant`` names.
    """
    if not config.is_virtual:
        return HwBackend(config, model=model, ladder=ladder, log_path=log_path)
    device = VirtualMoteus(
        config.bus.channel,
        plant if plant is not None else make_plant(config, model, ladder),
        motor_id=config.motor.id,
        convention=MotorConvention(config.motor.direction),
        faults=faults,
    ).start()
    try:
        return HwBackend(
            config,
            imu=VirtualImu(device),
            model=model,
            ladder=ladder,
            log_path=log_path,
            placer=device.reset,
            on_close=device.close,
        )
    except Exception:
        device.close()
        raise
