"""The robot's hardware: the qdd100 over CAN (moteus), the pi3hat IMU, and the safety layer.

``open_backend(config)`` gives the runner a ``Backend``; on a python-can virtual bus it
also starts a simulated moteus whose plant stands in for the robot.
"""

from __future__ import annotations

from pathlib import Path

from acromonk_bt.backend import Backend
from acromonk_bt.hw.backend import HwBackend
from acromonk_bt.hw.config import HwConfig, load_hw_config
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


def make_plant(config: HwConfig, model: RobotModel | None = None) -> Backend:
    """The virtual device's plant named in ``config.virtual.plant``."""
    assert config.virtual is not None
    period_s = config.control.period_s
    if config.virtual.plant == "pinned":
        return PinnedPlant(
            RobotModel(model.urdf_path if model else None, damping=True),
            control_period_s=period_s,
            spacing_m=config.start.ladder_spacing_m,
        )
    from acromonk_bt.sim.backend import SimBackend, SimConfig  # MuJoCo: only when asked
    from acromonk_bt.sim.scene import SceneConfig

    scene = SceneConfig(
        ladder=Ladder.uniform(spacing_m=config.start.ladder_spacing_m),
        urdf_path=model.urdf_path if model else None,
    )
    return SimBackend(SimConfig(scene=scene, control_rate_hz=config.control.rate_hz))


def open_backend(
    config: HwConfig,
    *,
    model: RobotModel | None = None,
    log_path: str | Path | None = None,
    faults: FaultPlan | None = None,
    plant: Backend | None = None,
) -> HwBackend:
    """The hardware backend for ``config``; a virtual bus gets its simulated moteus.

    ``plant`` replaces the one ``config.virtual.plant`` names, e.g. a MuJoCo scene built
    for a mission's own ladder.
    """
    if not config.is_virtual:
        return HwBackend(config, model=model, log_path=log_path)
    device = VirtualMoteus(
        config.bus.channel,
        plant if plant is not None else make_plant(config, model),
        motor_id=config.motor.id,
        convention=MotorConvention(config.motor.direction),
        faults=faults,
    ).start()
    try:
        return HwBackend(
            config,
            imu=VirtualImu(device),
            model=model,
            log_path=log_path,
            placer=device.reset,
            on_close=device.close,
        )
    except Exception:
        device.close()
        raise
