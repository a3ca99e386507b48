"""The robot's hardware: the qdd100 over CAN (moteus), the pi3hat IMU, and the safety layer.

``open_backend(config)`` gives the runner a ``Backend``; on a python-can virtual bus it
also starts a simulated moteus whose plant, in a process of its own, stands in for the robot.
"""

from __future__ import annotations

from pathlib import Path

from acromonk_bt.backend import Backend
from acromonk_bt.hw.backend import HwBackend
from acromonk_bt.hw.config import HwConfig, default_ladder, load_hw_config
from acromonk_bt.hw.motor import MotorConvention
from acromonk_bt.hw.plant_clock import LockstepPlant, PlantDriver, PlantProcess, PlantSpec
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
    "open_virtual",
]


def plant_priority(loop_priority: int) -> int:
    """The virtual plant's SCHED_FIFO priority: one below the loop's, so that the plant's
    physics never holds off a tick (a robot costs its controller nothing) and still runs
    ahead of the machine's other work; 0 (normal scheduling) when the loop's is 0 or 1."""
    return loop_priority - 1 if loop_priority > 1 else 0


def plant_spec(
    config: HwConfig, model: RobotModel | None = None, ladder: Ladder | None = None
) -> PlantSpec:
    """The virtual device's plant named in ``config.virtual.plant``, on ``ladder``, with the
    sensor noise the config gives for the robot."""
    assert config.virtual is not None
    return PlantSpec(
        kind=config.virtual.plant,
        ladder=ladder if ladder is not None else default_ladder(config),
        control_rate_hz=config.control.rate_hz,
        urdf_path=model.urdf_path if model is not None else None,
        elbow_vel_noise_rad_s=config.motor.velocity_noise_rad_s,
        gyro_noise_rad_s=config.imu.gyro_noise_rad_s,
        realtime_priority=plant_priority(config.control.realtime_priority),
    )


def open_backend(
    config: HwConfig,
    *,
    model: RobotModel | None = None,
    ladder: Ladder | None = None,
    log_path: str | Path | None = None,
    faults: FaultPlan | None = None,
    plant: Backend | None = None,
) -> HwBackend:
    """The hardware backend for ``config`` and ``ladder`` (default: the config's spacing);
    on a virtual bus with its simulated moteus (``open_virtual``)."""
    if not config.is_virtual:
        return HwBackend(config, model=model, ladder=ladder, log_path=log_path)
    backend, _ = open_virtual(
        config, model=model, ladder=ladder, log_path=log_path, faults=faults, plant=plant
    )
    return backend


def open_virtual(
    config: HwConfig,
    *,
    model: RobotModel | None = None,
    ladder: Ladder | None = None,
    log_path: str | Path | None = None,
    faults: FaultPlan | None = None,
    plant: Backend | None = None,
) -> tuple[HwBackend, VirtualMoteus]:
    """The backend on a virtual bus and the simulated moteus that answers it.

    The device's plant (``config.virtual.plant``) runs on its own real-time clock in its own
    process; a ``plant`` object given instead runs in this process in lockstep with the
    commands (for tests that inspect it). Closing the backend closes the device.
    """
    if not config.is_virtual:
        raise ValueError(f"{config.where}: not a virtual bus")
    driver: PlantDriver
    if plant is not None:
        driver = LockstepPlant(plant)
    else:
        driver = PlantProcess(plant_spec(config, model, ladder))
    try:
        device = VirtualMoteus(
            config.bus.channel,
            driver,
            motor_id=config.motor.id,
            convention=MotorConvention(config.motor.direction),
            faults=faults,
        )
    except Exception:
        driver.close()
        raise
    try:
        device.start()
        backend = HwBackend(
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
    return backend, device
