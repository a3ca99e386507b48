"""``SimBackend``: the MuJoCo scene behind the same ``Backend`` protocol as the robot.

The runner sees only ``SensorFrame``s. ``ground_truth()`` (full state, which hook rests on
which bar, contact forces) is for tests and evaluation, never for controllers.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from acromonk_bt.backend import FixedPoint, InitialCondition, SensorFrame
from acromonk_bt.errors import UsageError
from acromonk_bt.hooks import MeshHooks
from acromonk_bt.model import ELBOW_JOINT, Support
from acromonk_bt.sim.scene import HOOKS, Scene, SceneConfig
from acromonk_bt.sim.sensors import SensorConfig, SensorSuite, realistic_sensors


@dataclass(frozen=True)
class ActuatorConfig:
    """The elbow motor between ``apply`` and the joint. Saturation is the URDF's effort limit
    (the qdd100's 16 N m peak); controllers limit themselves lower."""

    time_constant_s: float = 0.0  # first-order torque response; 0: immediate
    latency_s: float = 0.0  # command transport delay, rounded to physics steps
    torque_noise_std_nm: float = 0.0  # white noise on the applied torque, per control tick

    def __post_init__(self) -> None:
        if self.time_constant_s < 0.0 or self.latency_s < 0.0 or self.torque_noise_std_nm < 0.0:
            raise UsageError("actuator", "lag, latency and torque noise must be >= 0")


@dataclass(frozen=True)
class SimConfig:
    """A simulated run: scene, control rate, actuator and sensors.

    Physics runs at the largest step <= ``scene.timestep_s`` that divides the control
    period (300 Hz control, 1 ms bound: 4 steps of 0.833 ms).
    """

    scene: SceneConfig = field(default_factory=SceneConfig)
    control_rate_hz: float = 300.0  # the paper's PD loop
    actuator: ActuatorConfig = field(default_factory=ActuatorConfig)
    # noisy by default (realistic_sensors), so that seeds matter; SensorConfig() is ideal
    sensors: SensorConfig = field(default_factory=realistic_sensors)
    seed: int = 0

    def __post_init__(self) -> None:
        if not 1.0 <= self.control_rate_hz <= 1.0 / self.scene.timestep_s:
            raise UsageError(
                "sim",
                f"control rate {self.control_rate_hz} Hz",
                f"use 1..{1.0 / self.scene.timestep_s:.0f} Hz (at most the physics rate)",
            )


@dataclass(frozen=True)
class GroundTruth:
    """What only a simulation knows. Planar vectors are world (y, z) in metres.

    Attributes:
        time_s: simulation time.
        qpos: [y, z, pitch, elbow] of the planar root at hook_1's groove (m, m, rad, rad).
        qvel: their rates.
        support: the hook the robot hangs from (the one that last held a bar alone).
        x: pinned state [q1, q2, dq1, dq2] hanging from ``support``.
        seated_bar: per hook, the bar resting in its groove, or None.
        touching_bars: per hook, the bars its hook or arm geoms touch.
        bar_force_n: per hook, magnitude of the total contact force from bars, N.
        groove_yz_m: per hook, its groove centre.
        torque_nm: torque the actuator applies to the elbow now (motor convention).
    """

    time_s: float
    qpos: np.ndarray
    qvel: np.ndarray
    support: Support
    x: np.ndarray
    seated_bar: dict[Support, int | None]
    touching_bars: dict[Support, tuple[int, ...]]
    bar_force_n: dict[Support, float]
    groove_yz_m: dict[Support, np.ndarray]
    torque_nm: float

    def holds(self, hook: Support, bar: int) -> bool:
        """``hook`` still holds ``bar``: seated on it, or touching it (on a lip of its
        groove after a kick or a catch): the support rule of the release, impact and
        authors' plan benches."""
        return self.seated_bar[hook] == bar or bar in self.touching_bars[hook]


class SimBackend:
    """The robot on a ladder in MuJoCo, driven at the control rate; deterministic per seed.

    Between control ticks the physics integrates ``substeps`` steps. A hook seated on a
    bar gets the viscous hook-on-bar damping (the URDF's 0.044 N m s/rad) as an applied
    joint torque: sliding friction alone would damp the swing like Coulomb friction, the
    robot's loss is closer to viscous.
    """

    def __init__(self, config: SimConfig | None = None) -> None:
        self.config = config if config is not None else SimConfig()
        cfg = self.config
        self.control_period_s = 1.0 / cfg.control_rate_hz
        self.substeps = math.ceil(self.control_period_s / cfg.scene.timestep_s - 1e-9)
        physics_dt = self.control_period_s / self.substeps
        self.scene = Scene(replace(cfg.scene, timestep_s=physics_dt), cfg.actuator.time_constant_s)
        self.model = self.scene.model
        self.data = self.scene.new_data()
        self._scratch = self.scene.new_data()
        self._latency_steps = round(cfg.actuator.latency_s / physics_dt)
        # from a reading to the torque computed from it taking effect (controllers predict)
        self.actuation_delay_s = self._latency_steps * physics_dt
        self.hook_geometry = cfg.scene.hook  # the swing nodes' shell describes these hooks
        self._commands: deque[float] = deque()
        self._torque_noise_nm = cfg.actuator.torque_noise_std_nm
        self._sensors = SensorSuite(
            self.model,
            cfg.sensors,
            self.scene.qpos_adr[self.scene.encoder_joint],
            self.scene.dof_adr[self.scene.encoder_joint],
            self.scene.actuator,
            owns_rng=self._torque_noise_nm == 0.0,  # else the torque noise draws in between
        )
        self._rng = np.random.default_rng(cfg.seed)
        self._torque_nm = 0.0
        self._support = Support.HOOK_1
        # what a control period touches, looked up once (MjData's arrays stay where they are),
        # as memoryviews: one double read or written through one costs half of numpy's indexing
        self._ctrl, self._qvel = memoryview(self.data.ctrl), memoryview(self.data.qvel)
        self._qfrc_applied = memoryview(self.data.qfrc_applied)
        self._actuator = self.scene.actuator
        self._hook_bar_damping = self.scene.hook_bar_damping_nms_rad
        self._pitch_dof, self._elbow_dof = (
            self.scene.dof_adr["pitch"],
            self.scene.dof_adr[ELBOW_JOINT],
        )
        self._frame: SensorFrame | None = None
        self._closed = False

    # Backend protocol ---------------------------------------------------------------------
    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        """Place the robot at ``initial``, at rest unless ``initial.x`` says otherwise."""
        self._rng = np.random.default_rng(self.config.seed if seed is None else seed)
        mujoco.mj_resetData(self.model, self.data)
        support = Support(initial.support)
        bar = initial.support_bar
        ladder = self.scene.ladder
        if not 0 <= bar < ladder.n_bars:
            raise UsageError(
                "initial condition",
                f"support bar {bar} is not on the ladder",
                f"use 0..{ladder.n_bars - 1}",
            )
        x = self._initial_state(initial, support)
        if isinstance(self.scene.config.hook, MeshHooks):  # the bar rests on the groove's lips
            other = None  # a fixed point with both hooks on bars: seat the other hook too
            if initial.x is None and initial.fixed_point is not FixedPoint.Z:
                other = ladder.bar_yz(bar + (-1 if initial.fixed_point is FixedPoint.B else 1))
            self.scene.seat_pinned_state(self.data, x, support, ladder.bar_yz(bar), other)
        else:
            self.scene.set_pinned_state(self.data, x, support, ladder.bar_yz(bar))
        self._support = support
        self._torque_nm = 0.0
        self._commands = deque([0.0] * self._latency_steps)
        self._sensors.reset()
        self._update_contacts()
        self._frame = self._sensors.read(self.data, self._rng)
        self._closed = False
        return self._frame

    def read(self) -> SensorFrame:
        """The reading taken at the end of the last ``step`` (or ``reset``)."""
        if self._frame is None:
            raise RuntimeError("call reset() before read()")
        return self._frame

    def apply(self, torque_nm: float) -> None:
        """Command the elbow torque (motor convention: link_2 relative to hook_1)."""
        if not math.isfinite(torque_nm):
            raise ValueError(f"torque {torque_nm} N m is not finite")
        self._torque_nm = float(torque_nm)

    def step(self) -> None:
        """Integrate one control period, then sample the sensors."""
        if self._frame is None or self._closed:
            raise RuntimeError("call reset() before step()")
        m, d = self.model, self.data
        command = self._torque_nm
        if self._torque_noise_nm > 0.0:
            command += float(self._rng.normal(0.0, self._torque_noise_nm))
        if self._latency_steps == 0:
            self._ctrl[self._actuator] = command
            mujoco.mj_step(m, d, self.substeps)
        else:
            for _ in range(self.substeps):
                self._commands.append(command)
                self._ctrl[self._actuator] = self._commands.popleft()
                mujoco.mj_step(m, d)
        self._update_contacts()
        self._frame = self._sensors.read(d, self._rng)

    def close(self) -> None:
        """Zero the torque command and stop stepping until the next ``reset``; ground truth
        stays inspectable. Safe to call twice."""
        self._torque_nm = 0.0
        self.data.ctrl[:] = 0.0
        self._closed = True

    # simulation only ----------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def ground_truth(self) -> GroundTruth:
        """The full simulated state; for tests and evaluation only.

        Contacts and forces are evaluated on a scratch copy of the current state, so that
        looking does not change the simulation (MuJoCo's solver warm-starts from ``data``).
        """
        m, d, scene = self.model, self._scratch, self.scene
        for name in ("qpos", "qvel", "act", "ctrl", "qfrc_applied"):
            getattr(d, name)[:] = getattr(self.data, name)
        d.time = self.data.time
        mujoco.mj_forward(m, d)
        touching: dict[Support, set[int]] = {hook: set() for hook in HOOKS}
        force = {hook: np.zeros(3) for hook in HOOKS}
        bar_of_geom = {g: i for i, g in enumerate(scene.bar_geoms)}
        wrench = np.zeros(6)
        for i in range(d.ncon):
            contact = d.contact[i]
            g1, g2 = int(contact.geom1), int(contact.geom2)
            for hook in HOOKS:
                for mine, other in ((g1, g2), (g2, g1)):
                    if mine in scene.hook_geoms[hook] and other in bar_of_geom:
                        touching[hook].add(bar_of_geom[other])
                        mujoco.mj_contactForce(m, d, i, wrench)
                        frame = contact.frame.reshape(3, 3)
                        force[hook] += frame.T @ wrench[:3]
        qpos = d.qpos[[scene.qpos_adr[k] for k in ("y", "z", "pitch", ELBOW_JOINT)]].copy()
        qvel = d.qvel[[scene.dof_adr[k] for k in ("y", "z", "pitch", ELBOW_JOINT)]].copy()
        return GroundTruth(
            time_s=float(d.time),
            qpos=qpos,
            qvel=qvel,
            support=self._support,
            x=scene.pinned_state(d, self._support),
            seated_bar=dict(zip(HOOKS, scene.seated_bars(d), strict=True)),
            touching_bars={hook: tuple(sorted(bars)) for hook, bars in touching.items()},
            bar_force_n={hook: float(np.linalg.norm(f)) for hook, f in force.items()},
            groove_yz_m={hook: scene.groove_yz(d, hook) for hook in HOOKS},
            torque_nm=float(d.actuator_force[scene.actuator]),
        )

    def pinned_state(self, support: Support) -> np.ndarray:
        """Ground-truth x hanging from ``support`` (whether or not it holds a bar)."""
        return self.scene.pinned_state(self.data, support)

    # internals ----------------------------------------------------------------------------
    def _initial_state(self, initial: InitialCondition, support: Support) -> np.ndarray:
        if initial.x is not None:
            return np.asarray(initial.x, dtype=float)
        if initial.fixed_point is FixedPoint.Z:
            return np.zeros(4)
        ladder = self.scene.ladder
        other = initial.support_bar + (-1 if initial.fixed_point is FixedPoint.B else 1)
        if not 0 <= other < ladder.n_bars:
            raise UsageError(
                "initial condition",
                f"{initial.fixed_point.value} on bar {initial.support_bar} needs bar {other}",
                f"use a support bar in 1..{ladder.n_bars - 1}"
                if initial.fixed_point is FixedPoint.B
                else f"use a support bar in 0..{ladder.n_bars - 2}",
            )
        target = ladder.bar_yz(other) - ladder.bar_yz(initial.support_bar)
        q = self.scene.robot.pinned(support).inverse_kinematics(target, elbow_up=True)
        return np.concatenate([q, np.zeros(2)])

    def _update_contacts(self) -> None:
        """Which hook is seated; set the bar damping for the next period and the support.

        The damping torque on a seated hook is ``-c * omega_hook`` (the bar does not move),
        computed from the velocities now and held for one control period: hook_1's absolute
        rate is the pitch rate, hook_2's is pitch + elbow. Only these two joints ever get an
        applied torque.
        """
        bar_1, bar_2 = self.scene.seated_bars(self.data)
        seated_1, seated_2 = bar_1 is not None, bar_2 is not None
        pitch, elbow = self._pitch_dof, self._elbow_dof
        pitch_nm = elbow_nm = 0.0
        if seated_1 or seated_2:
            c, pitch_rate = self._hook_bar_damping, self._qvel[pitch]
            if seated_1:
                pitch_nm -= c * pitch_rate
            if seated_2:
                torque = -c * (pitch_rate + self._qvel[elbow])
                pitch_nm += torque
                elbow_nm += torque
        self._qfrc_applied[pitch], self._qfrc_applied[elbow] = pitch_nm, elbow_nm
        if seated_1 != seated_2:  # one hook alone holds a bar: it is the support
            # HOOKS' members: an Enum member looked up on its class costs ~1k instructions
            self._support = HOOKS[0] if seated_1 else HOOKS[1]
