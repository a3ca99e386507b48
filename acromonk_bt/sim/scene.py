"""The MuJoCo scene: the robot from its URDF, floating in the vertical plane, with passive
hooks made of capsules, a ladder of bars, a floor, and optional obstacles and added masses.

Nothing about the robot's mass, inertia, lengths or damping is written here: the URDF is
imported into an ``MjSpec`` and only hooks, bars and contact settings are added. By default
the hooks are the hand-made capsule chain and the joints the URDF's dampings;
``SceneConfig.mesh_scene`` builds the hooks fitted to the authors' meshes
(``models/hooks.yaml``) with the identified joints (``models/identified.yaml``). The pinned
shoulder joint of the URDF becomes a planar root (slides along y and z and a pitch hinge at
hook_1's groove), so grasp and release come out of contact alone.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from acromonk_bt.errors import UsageError
from acromonk_bt.hooks import (
    ARM_ATTACH_D_M,
    HookCapsule,
    HookGeometry,
    MeshHooks,
    load_mesh_hooks,
)
from acromonk_bt.identified import ArmInertials, JointParameters, shipped_joints
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import (
    ELBOW_JOINT,
    IMU_FRAME,
    SHOULDER_JOINT,
    RobotModel,
    Support,
    switch_support,
)

HOOKS = (Support.HOOK_1, Support.HOOK_2)
ROBOT_GROUP, WORLD_GROUP, LOOSE_GROUP = 1, 2, 3  # contype/conaffinity roles, see _collide


# The mesh hooks' seat tolerance: the 12 mm bar rests on the lips of the mesh's 11.3 mm
# groove, 1.2 mm down the arm from its centre hanging, up to 3.2 mm when a wide B pulls it
# onto one lip; a hook resting on a lip beside its bar is 11 mm or more off.
MESH_SEAT_TOLERANCE_M = 0.005


@dataclass(frozen=True)
class ContactParameters:
    """How hooks and arms touch bars, floor and obstacles."""

    # PLA on wood: published static coefficients for PLA against wood and other polymers
    # lie around 0.3-0.5; the prototype's working window was 0.3-0.6 (0.2 loses the support
    # hook during BR, 0.7 never releases), so 0.4 is its safe middle.
    friction: float = 0.4
    # The groove is the hook's bearing. The authors identified its whole rotational loss on
    # the robot as viscous 0.044 N m s/rad (applied separately, see hook_bar_damping); a
    # PLA-wood 0.4 there would add ~0.08 N m of Coulomb torque on top (0.4 * 17 N * 12 mm),
    # counting the loss twice and making the seated groove stick-slip in its clearance, so
    # the arc between tip and shaft wall is nearly frictionless. The tip and the shaft-side
    # wall and incline, which decide release and catch, keep ``friction``. (0 exactly makes
    # MuJoCo's condim-3 contact unstable.)
    groove_friction: float = 0.02
    # Contact stiffness: MuJoCo's default (0.02 s) lets a 3 m/s arrival sink 14 mm and the
    # catch fails; 0.005 s keeps penetration at 1-5 mm; much stiffer chatters at 1 kHz.
    solref_timeconst_s: float = 0.005
    solref_dampratio: float = 1.0
    # Rotational loss of a hook seated on its bar, viscous as the authors identified it
    # (paper Sec. IV-C). None: the URDF shoulder joint's damping (0.044 N m s/rad).
    hook_bar_damping_nms_rad: float | None = None
    # A hook counts as seated when its groove centre is this close to a bar's centre (the
    # mesh hooks need MESH_SEAT_TOLERANCE_M).
    seat_tolerance_m: float = 0.003

    def __post_init__(self) -> None:
        if not 0.0 < self.friction < 2.0:
            raise UsageError("scene", f"friction {self.friction} is out of range", "use 0.3..0.6")
        if not 0.0 < self.groove_friction <= self.friction:
            raise UsageError(
                "scene",
                f"groove friction {self.groove_friction} is out of range",
                "use a small positive value, at most the friction",
            )
        if self.solref_timeconst_s <= 0.0 or self.seat_tolerance_m <= 0.0:
            raise UsageError("scene", "contact time constant and seat tolerance must be > 0")


@dataclass(frozen=True)
class Obstacle:
    """A box in the plane of motion: fixed, or (``mass_kg`` given) loose on the floor.

    The paper's disturbance is a 13 x 8 x 28 cm cardboard box of 160 g under the target bar:
    ``Obstacle(centre_y_m=0.34, size_m=(0.13, 0.08, 0.28), mass_kg=0.16)``.
    """

    centre_y_m: float
    size_m: tuple[float, float, float]  # full extents along x, y, z
    mass_kg: float | None = None
    bottom_z_m: float | None = None  # None: standing on the floor


@dataclass(frozen=True)
class AddedMass:
    """A point-like mass fixed on one arm, ``distance_m`` from that arm's hook groove along
    the arm (the paper's 200 g payload test)."""

    arm: Support
    mass_kg: float
    distance_m: float


@dataclass(frozen=True)
class GearboxPlay:
    """The elbow's rotor as a body of its own, coupled to link 2 through the gearbox's play
    and compliance (a study option, docs/fidelity.md Test 4): the motor drives the rotor,
    which carries the elbow's armature and the encoder, and the rotor turns the link
    through a spring with a dead band (a fixed tendon rotor - elbow, both output-side
    angles). Without it the rotor is rigidly the link (armature on the elbow joint)."""

    play_rad: float  # full width of the dead band (the encoder's free turn)
    stiffness_nm_rad: float  # beyond the play
    damping_nms_rad: float = 0.0  # on the rotor's motion relative to the link

    def __post_init__(self) -> None:
        if self.play_rad < 0.0 or self.stiffness_nm_rad <= 0.0 or self.damping_nms_rad < 0.0:
            raise UsageError(
                "scene",
                f"gearbox play {self.play_rad} rad, stiffness {self.stiffness_nm_rad} N m/rad, "
                f"damping {self.damping_nms_rad} N m s/rad",
                "use play >= 0, stiffness > 0, damping >= 0",
            )


ROTOR_JOINT = "rotor"


@dataclass(frozen=True)
class SceneConfig:
    """Everything that makes one scene; the robot itself comes from ``urdf_path``."""

    ladder: Ladder = field(default_factory=Ladder.uniform)
    # The hand-made capsule chain; MeshHooks (``mesh_scene``): the capsules fitted to the
    # robot's meshes.
    hook: MeshHooks | HookGeometry = field(default_factory=HookGeometry)
    contact: ContactParameters = field(default_factory=ContactParameters)
    urdf_path: Path | None = None  # None: the measured robot
    timestep_s: float = 0.001  # the prototype's 1 ms; implicitfast is stable there
    floor_below_bars_m: float | None = 0.75  # the authors' MJCF puts the floor 0.75 m down
    obstacles: tuple[Obstacle, ...] = ()
    added_masses: tuple[AddedMass, ...] = ()
    arm_radius_m: float = 0.006  # arms as thin capsules: they may touch bars, not each other
    bar_length_m: float = 0.2
    # Joint losses, the elbow's armature and torque scale (``acromonk_bt.identified``).
    # None: the URDF's dampings, no armature, no Coulomb friction, exact torque. A contact
    # hook_bar_damping_nms_rad, when given, still decides the seated hook's damping.
    joints: JointParameters | None = None
    # None: the rotor is rigidly the link; else its play and compliance (a study option).
    gearbox: GearboxPlay | None = None
    # None: the URDF's inertials; else the arms' identified ones (an option, read from
    # ``models/identified.yaml``'s ``inertial`` section; the controllers' RobotModel takes
    # the same as ``RobotModel(inertial=...)``).
    inertial: ArmInertials | None = None

    def __post_init__(self) -> None:
        if not 0.0 < self.timestep_s <= 0.002:
            raise UsageError(
                "scene", f"timestep {self.timestep_s} s", "use at most 0.002 s (1 ms default)"
            )
        for mass in self.added_masses:
            if mass.mass_kg <= 0.0:
                raise UsageError("scene", f"added mass {mass.mass_kg} kg is not positive")
        if self.gearbox is not None and self.joints is None:
            raise UsageError(
                "scene", "gearbox play needs the identified joints", "give joints= as well"
            )

    @classmethod
    def mesh_scene(cls, **changes: object) -> SceneConfig:
        """The scene closest to the robot's measurements (an option, not the default: the
        shipped plans and FR do not work in it, docs/fidelity.md): the hooks fitted to the
        authors' meshes, the identified joints, the seat tolerance those hooks need.
        ``changes``: any other field (ladder, obstacles, ...), or these ones overridden."""
        fields_ = {
            "hook": load_mesh_hooks(),
            "joints": shipped_joints(),
            "contact": ContactParameters(seat_tolerance_m=MESH_SEAT_TOLERANCE_M),
        }
        return cls(**{**fields_, **changes})


def _seat_d_m(capsules: list[HookCapsule], bar_radius_m: float) -> float:
    """How far down the arm (canonical d) from the groove centre a bar's centre rests when
    the hook hangs on it: 0 if the bar fits the groove, else where it first touches no
    capsule's inside (bisection to 1 um)."""
    a = np.array([c.a_df for c in capsules])
    b = np.array([c.b_df for c in capsules])
    r = np.array([c.radius_m for c in capsules])

    def sinks(d_m: float) -> bool:
        p = np.array([d_m, 0.0])
        ab = b - a
        t = np.clip(np.sum((p - a) * ab, axis=1) / np.maximum(np.sum(ab * ab, axis=1), 1e-18), 0, 1)
        gap = np.linalg.norm(a + t[:, None] * ab - p, axis=1) - r - bar_radius_m
        return bool(np.any(gap < 0.0))

    if not sinks(0.0):
        return 0.0
    low, high = 0.0, 0.01
    while high - low > 1e-6:
        low, high = ((low + high) / 2, high) if sinks((low + high) / 2) else (low, (low + high) / 2)
    return high


def _canonical_to_body(hook: Support) -> np.ndarray:
    """Map (d, f) in the canonical hook frame to the hook body's local (y, z).

    hook_1's body frame is canonical; hook_2's (the frame of link_2) points its arm the
    other way, i.e. it is the canonical frame turned by pi about x.
    """
    return np.eye(2) if hook is Support.HOOK_1 else -np.eye(2)


# The Newton solver stops once a step improves the cost by less than the tolerance. At
# MuJoCo's default 1e-8 it stops short of the solution on most steps of this scene, and
# rounding at the 1e-16 level (4.1.0's new SIMD kernels) moves where it stops and, on some
# steps, whether it takes one more iteration: 4.0.1 and 4.1.0 are 5e-10 rad apart after
# 1.4 s, 1e-5 rad after the first step they iterate differently, 1e-4 rad within 10 s. At
# 1e-10 every step ends at the exact Newton solution (gradient ~1e-15, usually one
# warm-started iteration) and the two releases agree to 1e-15 rad over 10 s
# (docs/mujoco-versions.md).
SOLVER_TOLERANCE = 1e-10
# Contact geometry the scene relies on, on every geom that collides (MuJoCo's defaults today).
SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)  # impedance 0.9 at contact, 0.95 at 1 mm depth


def _pin_options(option: mujoco.MjOption, timestep_s: float) -> None:
    """Set every engine option the scene's physics depends on, none left to a release's
    defaults (docs/mujoco-versions.md lists them and what changed between releases)."""
    option.timestep = timestep_s
    option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST  # stable at 1 ms with damping
    option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    option.tolerance = SOLVER_TOLERANCE
    option.iterations = 100  # never reached: converged runs take 1-5
    option.ls_tolerance, option.ls_iterations = 0.01, 50
    option.cone = mujoco.mjtCone.mjCONE_PYRAMIDAL
    option.impratio = 1.0
    option.jacobian = mujoco.mjtJacobian.mjJAC_DENSE  # 4 dofs
    option.noslip_iterations = 0  # friction as soft as the normal force, no post-pass
    option.ccd_iterations, option.ccd_tolerance = 35, 1e-6  # capsules and planes are analytic
    option.gravity = [0.0, 0.0, -9.81]  # the pinned model's g
    option.wind, option.density, option.viscosity = [0.0, 0.0, 0.0], 0.0, 0.0  # no fluid
    # nothing switched on (no speculative contacts, sleep or overrides), nothing off
    option.enableflags = option.disableflags = option.disableactuator = 0
    # 4.1.0 replaced the per-geom solmix with these two options, defaulting to 4.0's rules;
    # the robot's geoms have priority over the world's, so neither mixes any pair of ours
    if hasattr(option, "fricmix"):
        option.fricmix = mujoco.mjtFricMix.mjFRICMIX_MAX
        option.solmix = mujoco.mjtSolMix.mjSOLMIX_AVERAGE


def _collide(geom: mujoco.MjsGeom, group: int, friction: float, solref: list[float]) -> None:
    """Robot geoms touch only the world (bars, floor) and loose obstacles, never each other."""
    contype, conaffinity = {ROBOT_GROUP: (1, 0), WORLD_GROUP: (0, 1), LOOSE_GROUP: (1, 1)}[group]
    geom.contype, geom.conaffinity = contype, conaffinity
    geom.condim = 3
    geom.margin = geom.gap = 0.0  # margins add up and make hooks hover
    geom.friction = [friction, 0.005, 0.0001]
    geom.solref = solref
    geom.solimp = SOLIMP
    # the robot's surfaces decide each contact's parameters (MuJoCo would take the larger
    # friction of the pair otherwise)
    geom.priority = 1 if group == ROBOT_GROUP else 0


class Scene:
    """The compiled MuJoCo model of one scene, with names resolved to indices.

    ``model`` is fixed after construction; pass an ``mujoco.MjData`` from ``new_data()`` to
    every method that reads or writes a state. ``actuator_time_constant_s`` > 0 gives the
    elbow torque a first-order lag (MuJoCo's exact filter dynamics).
    """

    def __init__(
        self, config: SceneConfig | None = None, actuator_time_constant_s: float = 0.0
    ) -> None:
        self.config = config if config is not None else SceneConfig()
        if actuator_time_constant_s < 0.0:
            raise UsageError("scene", f"actuator lag {actuator_time_constant_s} s is negative")
        self.actuator_time_constant_s = actuator_time_constant_s
        self.robot = RobotModel(self.config.urdf_path, inertial=self.config.inertial)
        self.ladder = self.config.ladder
        self.ladder.check_span(self.robot.reach_m)
        self.spec, urdf_hook_damping = self._build_spec()
        damping = self.config.contact.hook_bar_damping_nms_rad
        joints = self.config.joints
        if damping is None and joints is not None:
            damping = joints.hook_bar_viscous_nms_rad
        self.hook_bar_damping_nms_rad = urdf_hook_damping if damping is None else damping
        self.model = self.spec.compile()
        m = self.model
        # the encoder sits on the motor's side: the rotor's, when it has play
        self.encoder_joint = ELBOW_JOINT if self.config.gearbox is None else ROTOR_JOINT
        names = ("y", "z", "pitch", ELBOW_JOINT) + (
            (ROTOR_JOINT,) if self.config.gearbox is not None else ()
        )
        self.qpos_adr = {name: int(m.jnt_qposadr[m.joint(name).id]) for name in names}
        self.dof_adr = {name: int(m.jnt_dofadr[m.joint(name).id]) for name in names}
        self.groove_site = {hook: m.site(f"{hook.value}_groove").id for hook in HOOKS}
        self._groove_sites = tuple(self.groove_site[hook] for hook in HOOKS)
        # where both grooves' (y, z) sit in site_xpos flattened; seated_bars reads them
        # through a memoryview of the last MjData it was given (half of numpy's indexing)
        self._grooves_yz_index = tuple(3 * site + k for site in self._groove_sites for k in (1, 2))
        self._site_xpos_data: mujoco.MjData | None = None
        self._site_xpos = memoryview(b"")
        self.imu_site = m.site(IMU_FRAME).id
        self.hook_body = {hook: m.body(hook.value).id for hook in HOOKS}
        self._bar_y = list(self.ladder.bar_positions_m)
        self._bar_z_m = self.ladder.height_m
        self._seat_tolerance_m = self.config.contact.seat_tolerance_m
        self.bar_geoms = tuple(m.geom(f"bar_{i}").id for i in range(self.ladder.n_bars))
        self.hook_geoms = {
            hook: frozenset(
                g for g in range(m.ngeom) if m.geom(g).name.startswith(f"{hook.value}_")
            )
            for hook in HOOKS
        }
        self.actuator = m.actuator(ELBOW_JOINT).id
        self.elbow_effort_limit_nm = self.robot.elbow_effort_limit_nm
        elbow_f_m = float(self._elbow_df(self.spec)[1])
        self.seat_d_m = {
            hook: _seat_d_m(
                self.config.hook.capsules(hook.value, self.ladder.radius_m, elbow_f_m),
                self.ladder.radius_m,
            )
            for hook in HOOKS
        }

    # building -----------------------------------------------------------------------------
    def _build_spec(self) -> tuple[mujoco.MjSpec, float]:
        cfg = self.config
        urdf = self.robot.urdf_path
        spec = mujoco.MjSpec.from_file(str(urdf))
        spec.compiler.fusestatic = False  # keep hook_2 and imu as frames of their own
        spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
        _pin_options(spec.option, cfg.timestep_s)
        spec.modelname = "acromonk_scene"

        shoulder = spec.joint(SHOULDER_JOINT)
        if shoulder is None or spec.joint(ELBOW_JOINT) is None:
            raise UsageError(str(urdf), "MuJoCo did not import joints 'shoulder' and 'elbow'")
        hook_bar_damping = float(shoulder.damping[0])
        if cfg.joints is not None:
            elbow = spec.joint(ELBOW_JOINT)
            # MuJoCo 4 keeps damping as polynomial coefficients, 3.x as one number
            damping = np.atleast_1d(np.asarray(elbow.damping, dtype=float)).copy()
            damping[0] = cfg.joints.elbow_viscous_nms_rad
            elbow.damping = damping if damping.size > 1 else float(damping[0])
            elbow.armature = cfg.joints.elbow_armature_kg_m2
            elbow.frictionloss = cfg.joints.elbow_coulomb_nm
        if cfg.inertial is not None:
            self._set_inertials(spec)
        hook_1 = spec.body(Support.HOOK_1.value)
        spec.delete(shoulder)
        # hook_1's body frame: local y points down the arm, local z forward (URDF rpy -pi/2)
        hook_1.add_joint(name="y", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
        hook_1.add_joint(name="z", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, -1, 0])
        hook_1.add_joint(name="pitch", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[1, 0, 0])

        solref = [cfg.contact.solref_timeconst_s, cfg.contact.solref_dampratio]
        friction = cfg.contact.friction
        elbow_df = self._elbow_df(spec)
        for hook in HOOKS:
            body = spec.body(hook.value)
            to_body = _canonical_to_body(hook)
            capsules = cfg.hook.capsules(hook.value, self.ladder.radius_m, float(elbow_df[1]))
            for i, capsule in enumerate(capsules):
                ya, za = to_body @ np.asarray(capsule.a_df)
                yb, zb = to_body @ np.asarray(capsule.b_df)
                geom = body.add_geom(
                    name=f"{hook.value}_hook_{i}",
                    type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                    fromto=[0, ya, za, 0, yb, zb],
                    size=[capsule.radius_m, 0, 0],
                    rgba=[0.9, 0.9, 0.9, 1],
                )
                surface = cfg.contact.groove_friction if capsule.groove else friction
                _collide(geom, ROBOT_GROUP, surface, solref)
            ya, za = to_body @ np.array([ARM_ATTACH_D_M, elbow_df[1]])
            yb, zb = to_body @ elbow_df
            arm = body.add_geom(
                name=f"{hook.value}_arm",
                type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                fromto=[0, ya, za, 0, yb, zb],
                size=[cfg.arm_radius_m, 0, 0],
                rgba=[0.2, 0.6, 0.9, 1] if hook is Support.HOOK_1 else [0.2, 0.8, 0.3, 1],
            )
            _collide(arm, ROBOT_GROUP, friction, solref)
            body.add_site(name=f"{hook.value}_groove", pos=[0, 0, 0], size=[0.003, 0, 0])
        spec.body(IMU_FRAME).add_site(name=IMU_FRAME, pos=[0, 0, 0], size=[0.005, 0, 0])
        for mass in cfg.added_masses:
            self._add_mass(spec, mass, elbow_df)

        if cfg.gearbox is not None:
            self._add_rotor(spec, cfg.gearbox)
        driven = ELBOW_JOINT if cfg.gearbox is None else ROTOR_JOINT
        actuator = spec.add_actuator(name=ELBOW_JOINT, target=driven)
        actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        limit = self.robot.elbow_effort_limit_nm
        actuator.ctrlrange = [-limit, limit]
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        if cfg.joints is not None:
            actuator.gear = [cfg.joints.elbow_torque_scale, 0, 0, 0, 0, 0]
        if self.actuator_time_constant_s > 0.0:
            actuator.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
            actuator.dynprm = [self.actuator_time_constant_s] + [0.0] * 9

        for kind, name in (
            (mujoco.mjtSensor.mjSENS_GYRO, "imu_gyro"),
            (mujoco.mjtSensor.mjSENS_ACCELEROMETER, "imu_accel"),
            (mujoco.mjtSensor.mjSENS_FRAMEQUAT, "imu_quat"),
        ):
            spec.add_sensor(
                name=name, type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=IMU_FRAME
            )

        self._add_world(spec, friction, solref)
        return spec, hook_bar_damping

    def _set_inertials(self, spec: mujoco.MjSpec) -> None:
        """Each arm's lumped inertia (``RobotModel(inertial=...)``'s) on its first body:
        hook_1 for arm 1, link_2 for arm 2, whose fixed children (hook_2, IMU) then weigh
        nothing."""
        model_1 = self.robot.pinned(Support.HOOK_1).model
        for body, name in ((1, Support.HOOK_1.value), (2, "link_2")):
            inertia = model_1.inertias[body]
            target = spec.body(name)
            target.mass = float(inertia.mass)
            target.ipos = inertia.lever.copy()
            target.iquat = [1.0, 0.0, 0.0, 0.0]
            i = inertia.inertia
            target.fullinertia = [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]
        for name in (Support.HOOK_2.value, IMU_FRAME):
            spec.body(name).mass = 0.0
            spec.body(name).fullinertia = [math.nan] * 6  # unset: the diagonal one below
            spec.body(name).inertia = [0.0, 0.0, 0.0]

    @staticmethod
    def _add_rotor(spec: mujoco.MjSpec, gearbox: GearboxPlay) -> None:
        """A massless rotor body on hook_1 at the elbow's axis, carrying the elbow's armature,
        and the tendon (rotor - elbow) whose spring has the play as its dead band."""
        elbow = spec.joint(ELBOW_JOINT)
        link_2 = spec.body("link_2")
        rotor = spec.body(Support.HOOK_1.value).add_body(
            name="rotor", pos=link_2.pos, quat=link_2.quat
        )
        rotor.mass, rotor.inertia = 1e-6, [1e-9] * 3  # the armature is its inertia
        rotor.ipos = [0.0, 0.0, 0.0]
        rotor.explicitinertial = True
        rotor.add_joint(
            name=ROTOR_JOINT,
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=elbow.axis,
            pos=elbow.pos,
            armature=elbow.armature,
        )
        elbow.armature = 0.0
        tendon = spec.add_tendon(name="gearbox")
        tendon.wrap_joint(ROTOR_JOINT, 1.0)
        tendon.wrap_joint(ELBOW_JOINT, -1.0)
        half = gearbox.play_rad / 2.0
        tendon.springlength = [-half, half]
        tendon.stiffness = [gearbox.stiffness_nm_rad, 0.0, 0.0]
        tendon.damping = [gearbox.damping_nms_rad, 0.0, 0.0]

    @staticmethod
    def _elbow_df(spec: mujoco.MjSpec) -> np.ndarray:
        """The elbow in hook_1's canonical frame, from the URDF's link_2 placement."""
        pos = np.asarray(spec.body("link_2").pos, dtype=float)
        return np.array([pos[1], pos[2]])

    @staticmethod
    def _add_mass(spec: mujoco.MjSpec, mass: AddedMass, elbow_df: np.ndarray) -> None:
        """A welded child body on the arm's line, as a 2 cm solid sphere."""
        to_body = _canonical_to_body(mass.arm)
        direction = elbow_df / np.linalg.norm(elbow_df)
        y, z = to_body @ (direction * mass.distance_m)
        radius = 0.02
        inertia = 0.4 * mass.mass_kg * radius**2
        name = f"added_mass_{mass.arm.value}_{mass.distance_m:.3f}"
        child = spec.body(mass.arm.value).add_body(name=name, pos=[0, y, z])
        child.mass = mass.mass_kg
        child.inertia = [inertia] * 3
        child.ipos = [0.0, 0.0, 0.0]  # MjSpec's unset ipos compiles to ``pos``: COM at 2x pos
        child.explicitinertial = True
        geom = child.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0])
        geom.contype = geom.conaffinity = 0
        geom.rgba = [0.8, 0.2, 0.2, 1]

    def _add_world(self, spec: mujoco.MjSpec, friction: float, solref: list[float]) -> None:
        cfg = self.config
        world = spec.worldbody
        half = cfg.bar_length_m / 2.0
        for i, y in enumerate(self.ladder.bar_positions_m):
            bar = world.add_geom(
                name=f"bar_{i}",
                type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                fromto=[-half, y, self.ladder.height_m, half, y, self.ladder.height_m],
                size=[self.ladder.radius_m, 0, 0],
                rgba=[0.58, 0.43, 0.2, 1],
            )
            _collide(bar, WORLD_GROUP, friction, solref)
        floor_z = None
        if cfg.floor_below_bars_m is not None:
            floor_z = self.ladder.height_m - cfg.floor_below_bars_m
            floor = world.add_geom(
                name="floor",
                type=mujoco.mjtGeom.mjGEOM_PLANE,
                pos=[0, 0, floor_z],
                size=[5, 5, 0.1],
                rgba=[0.87, 0.54, 0.24, 1],
            )
            _collide(floor, WORLD_GROUP, friction, solref)
        for i, box in enumerate(cfg.obstacles):
            bottom = box.bottom_z_m if box.bottom_z_m is not None else floor_z
            if bottom is None:
                raise UsageError(
                    "scene", f"obstacle {i} has no floor to stand on", "give bottom_z_m or a floor"
                )
            centre = [0.0, box.centre_y_m, bottom + box.size_m[2] / 2.0]
            half_size = [s / 2.0 for s in box.size_m]
            if box.mass_kg is None:
                geom = world.add_geom(
                    name=f"obstacle_{i}", type=mujoco.mjtGeom.mjGEOM_BOX, pos=centre, size=half_size
                )
                _collide(geom, WORLD_GROUP, friction, solref)
            else:
                body = world.add_body(name=f"obstacle_{i}", pos=centre)
                body.add_freejoint()
                body.mass = box.mass_kg
                sx, sy, sz = box.size_m
                body.inertia = [
                    box.mass_kg * (sy**2 + sz**2) / 12.0,
                    box.mass_kg * (sx**2 + sz**2) / 12.0,
                    box.mass_kg * (sx**2 + sy**2) / 12.0,
                ]
                body.ipos = [0.0, 0.0, 0.0]  # unset, MjSpec puts the COM at 2x the centre
                body.explicitinertial = True
                geom = body.add_geom(
                    name=f"obstacle_{i}", type=mujoco.mjtGeom.mjGEOM_BOX, size=half_size
                )
                _collide(geom, LOOSE_GROUP, friction, solref)
            geom.rgba = [0.7, 0.55, 0.35, 1]

    # states -------------------------------------------------------------------------------
    def new_data(self) -> mujoco.MjData:
        """A fresh workspace for this scene's model."""
        return mujoco.MjData(self.model)

    def pinned_state(self, data: mujoco.MjData, support: Support) -> np.ndarray:
        """x = [q1, q2, dq1, dq2] of the pinned model hanging from ``support``.

        hook_1's pitch and the elbow are exactly the hook_1-rooted pinned coordinates.
        """
        a, v = self.qpos_adr, self.dof_adr
        x = np.array(
            [
                data.qpos[a["pitch"]],
                data.qpos[a[ELBOW_JOINT]],
                data.qvel[v["pitch"]],
                data.qvel[v[ELBOW_JOINT]],
            ]
        )
        x[0] = math.remainder(x[0], 2.0 * math.pi)
        if support is Support.HOOK_2:
            x, _ = switch_support(x, Support.HOOK_1)
        return x

    def set_pinned_state(
        self, data: mujoco.MjData, x: np.ndarray, support: Support, groove_yz: np.ndarray
    ) -> None:
        """Put ``support``'s groove at ``groove_yz`` (m), moving as ``x`` says, and forward."""
        x = np.asarray(x, dtype=float)
        if support is Support.HOOK_1:
            x1, offset_yz, offset_vel = x, np.zeros(2), np.zeros(2)
        else:
            pinned = self.robot.pinned(Support.HOOK_2)
            offset_yz = pinned.frame_position(Support.HOOK_1.value, x[:2])
            offset_vel = pinned.frame_velocity(Support.HOOK_1.value, x[:2], x[2:])
            x1, _ = switch_support(x, Support.HOOK_2)
        a, v = self.qpos_adr, self.dof_adr
        data.qpos[a["y"]], data.qpos[a["z"]] = np.asarray(groove_yz) + offset_yz
        data.qpos[a["pitch"]], data.qpos[a[ELBOW_JOINT]] = x1[0], x1[1]
        data.qvel[v["y"]], data.qvel[v["z"]] = offset_vel
        data.qvel[v["pitch"]], data.qvel[v[ELBOW_JOINT]] = x1[2], x1[3]
        if ROTOR_JOINT in a:  # the rotor starts in the middle of its play
            data.qpos[a[ROTOR_JOINT]], data.qvel[v[ROTOR_JOINT]] = x1[1], x1[3]
        mujoco.mj_forward(self.model, data)

    def seat_pinned_state(
        self,
        data: mujoco.MjData,
        x: np.ndarray,
        support: Support,
        bar_yz: np.ndarray,
        other_bar_yz: np.ndarray | None = None,
    ) -> np.ndarray:
        """As ``set_pinned_state``, with ``support``'s hook resting on the bar centred at
        ``bar_yz``: its groove ``seat_d_m`` up the arm from the bar's centre, so that the
        bar touches the hook without sinking into it (the mesh's groove, 11.3 mm, is under
        the 12 mm bar: the bar rests on its lips). With ``other_bar_yz`` (a fixed point:
        both hooks on bars) the joint angles are moved so that the other hook rests on that
        bar too. Returns the state set."""
        x = np.array(x, dtype=float)
        pinned = self.robot.pinned(support)
        for _ in range(1 if other_bar_yz is None else 6):
            self._seat(data, x, support, bar_yz)
            if other_bar_yz is None:
                break
            other = support.other
            seat = self.seat_d_m[other] * self._down_arm(data, other)
            target = np.asarray(other_bar_yz) - seat - self.groove_yz(data, support)
            x[:2] = pinned.inverse_kinematics(target, elbow_up=True)
        return x

    def canonical_axes(self, data: mujoco.MjData, hook: Support) -> np.ndarray:
        """World (y, z) of ``hook``'s canonical axes as columns: d (down its arm), f (its tip
        side)."""
        return data.xmat[self.hook_body[hook]].reshape(3, 3)[1:, 1:] @ _canonical_to_body(hook)

    def _down_arm(self, data: mujoco.MjData, hook: Support) -> np.ndarray:
        """World (y, z) of ``hook``'s canonical d axis (down its arm)."""
        return self.canonical_axes(data, hook)[:, 0]

    def _seat(self, data: mujoco.MjData, x: np.ndarray, support: Support, bar_yz) -> None:
        self.set_pinned_state(data, x, support, bar_yz)
        seat = self.seat_d_m[support]
        if seat > 0.0:
            down = self._down_arm(data, support)
            self.set_pinned_state(data, x, support, np.asarray(bar_yz) - seat * down)

    def groove_yz(self, data: mujoco.MjData, hook: Support) -> np.ndarray:
        """World (y, z) of a hook's groove centre, m (valid after a step or forward)."""
        return data.site_xpos[self.groove_site[hook]][1:3].copy()

    def seated_bar(self, data: mujoco.MjData, hook: Support) -> int | None:
        """The bar whose centre is within the seat tolerance of ``hook``'s groove, if any."""
        _, groove_y, groove_z = data.site_xpos[self.groove_site[hook]].tolist()
        return self._bar_in_groove(groove_y, groove_z)

    def seated_bars(self, data: mujoco.MjData) -> tuple[int | None, int | None]:
        """``seated_bar`` of hook_1 and hook_2 in one pass (the backend asks every period)."""
        if data is not self._site_xpos_data:  # MjData's arrays stay where they are
            self._site_xpos = memoryview(data.site_xpos).cast("B").cast("d")  # flat, no copy
            self._site_xpos_data = data
        xpos = self._site_xpos
        i_1, j_1, i_2, j_2 = self._grooves_yz_index
        y_1, z_1, y_2, z_2 = xpos[i_1], xpos[j_1], xpos[i_2], xpos[j_2]
        return self._bar_in_groove(y_1, z_1), self._bar_in_groove(y_2, z_2)

    def _bar_in_groove(self, groove_y: float, groove_z: float) -> int | None:
        """The nearest bar to the groove at (y, z) if within the seat tolerance.

        Plain floats, and only the two bars either side of the groove's y: the bars are
        sorted along y at one height (Ladder), so no other can be nearer. A bar whose height
        or y alone is off the groove's by the tolerance is not within it (a hypotenuse is
        never shorter than a side), so a period computes one distance per seated groove.
        """
        tolerance, dz = self._seat_tolerance_m, self._bar_z_m - groove_z
        if abs(dz) >= tolerance:
            return None
        bars = self._bar_y
        k = bisect.bisect_left(bars, groove_y)  # bars[k - 1] < groove_y <= bars[k]
        behind = k > 0 and groove_y - bars[k - 1] < tolerance
        ahead = k < len(bars) and bars[k] - groove_y < tolerance
        if behind and ahead:  # bars nearer each other than twice the tolerance
            to_behind = math.hypot(bars[k - 1] - groove_y, dz)
            to_ahead = math.hypot(bars[k] - groove_y, dz)
            # a tie goes to the bar behind
            nearest, distance = (k - 1, to_behind) if to_behind <= to_ahead else (k, to_ahead)
        elif behind or ahead:
            nearest = k - 1 if behind else k
            distance = math.hypot(bars[nearest] - groove_y, dz)
        else:
            return None
        return nearest if distance < tolerance else None
