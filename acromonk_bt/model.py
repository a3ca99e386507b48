"""The AcroMonk as a rigid-body model: Pinocchio dynamics pinned at either hook.

State ``x = [q1, q2, dq1, dq2]``: ``q1`` is the support arm's angle from the downward
vertical at the support bar, ``q2`` the elbow's angle of the swing arm relative to the
support arm, both anticlockwise positive seen from +x (paper Fig. 4). Input ``u`` is the
torque on ``q2``. Planar points are ``(y, z)`` in metres: y forward along the ladder, z up,
the support bar's centre at the origin.

The URDF describes the robot hanging from ``hook_1``. The model hanging from ``hook_2`` is
the same chain re-rooted in code, so both come from the one file.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

import numpy as np
import pinocchio as pin

from acromonk_bt.errors import UsageError
from acromonk_bt.identified import ArmInertials, JointParameters
from acromonk_bt.resources import default_urdf

SHOULDER_JOINT = "shoulder"
ELBOW_JOINT = "elbow"
IMU_FRAME = "imu"
_PLANE = slice(1, 3)  # world (y, z): the plane the robot moves in
_FLIP_X = pin.SE3(pin.utils.rotate("x", math.pi), np.zeros(3))


class Support(str, Enum):
    """Which hook holds the support bar."""

    HOOK_1 = "hook_1"
    HOOK_2 = "hook_2"

    @property
    def other(self) -> Support:
        """The hook that swings while this one supports."""
        return Support.HOOK_2 if self is Support.HOOK_1 else Support.HOOK_1


def wrap_angle(angle_rad: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def motor_sign(support: Support) -> float:
    """Sign from the motor's convention to the pinned model's q2 and u.

    The qdd100's encoder measures arm 2 (link_2) relative to arm 1 (hook_1). Hanging from
    hook_1 that is q2; hanging from hook_2 the elbow angle is arm 1 relative to arm 2, so
    ``q2 = -motor angle`` and ``u = -motor torque``. This is the one place that says so.
    """
    return 1.0 if support is Support.HOOK_1 else -1.0


def switch_support(x: np.ndarray, support: Support) -> tuple[np.ndarray, Support]:
    """Express state ``x`` (hanging from ``support``) with the other hook as support.

    The re-rooted chain's frame is the swing arm's frame turned by pi about x, so
    ``q1' = wrap(q1 + q2 + pi)``, ``q2' = -q2``, ``dq1' = dq1 + dq2``, ``dq2' = -dq2``.
    Applying it twice gives ``x`` back.
    """
    q1, q2, dq1, dq2 = (float(v) for v in x)
    switched = np.array([wrap_angle(q1 + q2 + math.pi), -q2, dq1 + dq2, -dq2])
    return switched, support.other


@dataclass(frozen=True)
class ArmParameters:
    """One arm as the planar dynamics sees it, lumped over its links."""

    name: str
    mass_kg: float
    com_from_hook_m: float
    com_from_elbow_m: float
    inertia_about_com_kg_m2: float  # about the rotation axis x
    hook_to_elbow_m: float


def _rot2(angle_rad: float) -> np.ndarray:
    """Rotation by ``angle_rad`` about x, acting on planar (y, z) vectors."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s], [s, c]])


class PinnedModel:
    """Dynamics and kinematics of the robot hanging from one hook, with ``x = [q1, q2, dq1, dq2]``.

    ``model`` is the Pinocchio model (fixed), ``data`` its workspace (mutable, owned here).
    Damping (hook on bar, elbow) enters as ``-D dq`` when ``damping_nms_rad`` is non-zero; the
    elbow's joint torque is ``torque_scale`` times the motor's ``u`` (what it is commanded and
    reports; 1 for the URDF's robot).
    """

    def __init__(
        self,
        model: pin.Model,
        support: Support,
        damping_nms_rad: np.ndarray,
        torque_scale: float = 1.0,
    ) -> None:
        self.model = model
        self.data = model.createData()
        self.support = support
        self.swing_hook = support.other.value
        self.damping_nms_rad = np.asarray(damping_nms_rad, dtype=float).copy()
        self.torque_scale = float(torque_scale)
        self._frame_id = {name: model.getFrameId(name) for name in ("hook_1", "hook_2", IMU_FRAME)}
        q0 = np.zeros(2)
        self._elbow_yz = self.joint_position(2, q0)
        self._swing_arm_yz = self.frame_position(self.swing_hook, q0) - self._elbow_yz
        self.total_mass_kg = float(sum(model.inertias[i].mass for i in range(1, model.njoints)))

    # dynamics -----------------------------------------------------------------------------
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q), 2x2, kg m^2."""
        return pin.crba(self.model, self.data, np.asarray(q, dtype=float)).copy()

    def coriolis_matrix(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """C(q, dq), 2x2, such that ``C dq`` is the Coriolis and centrifugal torque."""
        return pin.computeCoriolisMatrix(
            self.model, self.data, np.asarray(q, dtype=float), np.asarray(dq, dtype=float)
        ).copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """g(q) = dV/dq, N m; the paper's tau_g is ``-g``."""
        return pin.computeGeneralizedGravity(
            self.model, self.data, np.asarray(q, dtype=float)
        ).copy()

    def _joint_torque(self, dq: np.ndarray, u: float) -> np.ndarray:
        return np.array([0.0, self.torque_scale * float(u)]) - self.damping_nms_rad * dq

    def forward_dynamics(self, x: np.ndarray, u: float) -> np.ndarray:
        """f(x, u) = dx/dt, shape (4,)."""
        x = np.asarray(x, dtype=float)
        q, dq = x[:2], x[2:]
        ddq = pin.aba(self.model, self.data, q, dq, self._joint_torque(dq, u))
        return np.concatenate([dq, ddq])

    f = forward_dynamics

    def inverse_dynamics(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """Joint torques [shoulder, elbow] that produce ``ddq``; a plan needs the first ~0
        (the elbow's is the joint's: ``torque_scale`` times the motor's)."""
        dq = np.asarray(dq, dtype=float)
        tau = pin.rnea(
            self.model, self.data, np.asarray(q, dtype=float), dq, np.asarray(ddq, dtype=float)
        )
        return tau + self.damping_nms_rad * dq

    def linearize(self, x: np.ndarray, u: float) -> tuple[np.ndarray, np.ndarray]:
        """A = df/dx (4x4) and B = df/du (4x1) from Pinocchio's analytic ABA derivatives."""
        x = np.asarray(x, dtype=float)
        q, dq = x[:2], x[2:]
        pin.computeABADerivatives(self.model, self.data, q, dq, self._joint_torque(dq, u))
        minv = self.data.Minv.copy()
        minv = np.triu(minv) + np.triu(minv, 1).T  # Pinocchio fills the upper triangle only
        A = np.zeros((4, 4))
        A[:2, 2:] = np.eye(2)
        A[2:, :2] = self.data.ddq_dq
        A[2:, 2:] = self.data.ddq_dv - minv @ np.diag(self.damping_nms_rad)
        B = np.zeros((4, 1))
        B[2:, 0] = minv[:, 1] * self.torque_scale
        return A, B

    # kinematics ---------------------------------------------------------------------------
    def joint_position(self, joint_id: int, q: np.ndarray) -> np.ndarray:
        """Planar (y, z) position of a joint's origin, m."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return self.data.oMi[joint_id].translation[_PLANE].copy()

    def frame_position(self, frame: str, q: np.ndarray) -> np.ndarray:
        """Planar (y, z) position of ``hook_1``, ``hook_2`` or ``imu``, m."""
        fid = self._frame_id[frame]
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return pin.updateFramePlacement(self.model, self.data, fid).translation[_PLANE].copy()

    def com_position(self, q: np.ndarray) -> np.ndarray:
        """Planar (y, z) position of the whole robot's centre of mass, m."""
        return pin.centerOfMass(self.model, self.data, np.asarray(q, dtype=float))[_PLANE].copy()

    def frame_jacobian(self, frame: str, q: np.ndarray) -> np.ndarray:
        """d(y, z)/dq of a frame's origin, 2x2."""
        fid = self._frame_id[frame]
        jac = pin.computeFrameJacobian(
            self.model, self.data, np.asarray(q, dtype=float), fid, pin.LOCAL_WORLD_ALIGNED
        )
        return jac[_PLANE, :].copy()

    def frame_velocity(self, frame: str, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """Planar (y, z) velocity of a frame's origin, m/s."""
        return self.frame_jacobian(frame, q) @ np.asarray(dq, dtype=float)

    def frame_angle(self, frame: str, q: np.ndarray) -> float:
        """Rotation of a frame about x relative to its orientation at q = 0, rad."""
        fid = self._frame_id[frame]
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        now = pin.updateFramePlacement(self.model, self.data, fid).rotation
        pin.forwardKinematics(self.model, self.data, np.zeros(2))
        zero = pin.updateFramePlacement(self.model, self.data, fid).rotation
        rel = now @ zero.T
        return math.atan2(rel[2, 1], rel[1, 1])

    @property
    def reach_m(self) -> float:
        """Largest support-to-swing-hook distance (arm outstretched)."""
        return float(np.linalg.norm(self._elbow_yz) + np.linalg.norm(self._swing_arm_yz))

    def inverse_kinematics(self, target_yz: np.ndarray, elbow_up: bool = True) -> np.ndarray:
        """q = [q1, q2] that puts the swing hook on ``target_yz``; exact, closed form.

        ``elbow_up`` picks the branch with q2 > 0 for targets ahead (q2 * target_y > 0),
        which is how the swings reach a bar. Raises ``ValueError`` for unreachable targets.
        """
        target = np.asarray(target_yz, dtype=float)
        a, b = self._elbow_yz, self._swing_arm_yz
        la, lb, d = np.linalg.norm(a), np.linalg.norm(b), np.linalg.norm(target)
        cos_rel = (d**2 - la**2 - lb**2) / (2.0 * la * lb)
        if not -1.0 <= cos_rel <= 1.0:
            raise ValueError(
                f"target ({target[0]:.4f}, {target[1]:.4f}) m is {d:.4f} m from the support "
                f"hook; the swing hook reaches {abs(la - lb):.4f}..{la + lb:.4f} m"
            )
        offset = math.atan2(b[1], b[0]) - math.atan2(a[1], a[0])
        rel = math.acos(cos_rel)
        sign = 1.0 if elbow_up == (target[0] >= 0.0) else -1.0
        q2 = wrap_angle(sign * rel - offset)
        reach = a + _rot2(q2) @ b
        q1 = wrap_angle(math.atan2(target[1], target[0]) - math.atan2(reach[1], reach[0]))
        return np.array([q1, q2])

    def inverse_kinematics_velocity(self, q: np.ndarray, velocity_yz: np.ndarray) -> np.ndarray:
        """dq that gives the swing hook the planar velocity ``velocity_yz`` at ``q``."""
        jac = self.frame_jacobian(self.swing_hook, q)
        if abs(np.linalg.det(jac)) < 1e-6:
            raise ValueError(f"the arm is outstretched at q = {np.round(q, 4)}: no velocity IK")
        return np.linalg.solve(jac, np.asarray(velocity_yz, dtype=float))

    # energy -------------------------------------------------------------------------------
    def kinetic_energy(self, x: np.ndarray) -> float:
        """T = 1/2 dq^T M dq, J."""
        x = np.asarray(x, dtype=float)
        return float(pin.computeKineticEnergy(self.model, self.data, x[:2], x[2:]))

    def potential_energy(self, q: np.ndarray) -> float:
        """V = m g z_com, J, zero at the support bar's height."""
        return float(pin.computePotentialEnergy(self.model, self.data, np.asarray(q, dtype=float)))

    def total_energy(self, x: np.ndarray) -> float:
        """T + V, J."""
        return self.kinetic_energy(x) + self.potential_energy(np.asarray(x)[:2])


def _check_urdf(path: Path) -> None:
    """Refuse a missing, malformed or non-AcroMonk URDF with a one-line message."""
    if not path.is_file():
        raise UsageError(str(path), "no such URDF file", "pass --model PATH to an AcroMonk URDF")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        line = exc.position[0]
        raise UsageError(
            f"{path}:{line}", f"not well-formed XML ({exc.msg})", "fix the XML syntax"
        ) from None
    if root.tag != "robot":
        raise UsageError(str(path), f"root element is <{root.tag}>, not <robot>", "is it a URDF?")
    joints = {j.get("name"): j for j in root.iter("joint")}
    links = {lk.get("name") for lk in root.iter("link")}
    for name in (SHOULDER_JOINT, ELBOW_JOINT):
        if name not in joints or joints[name].get("type") != "revolute":
            raise UsageError(
                str(path),
                f"no revolute joint '{name}'",
                "an AcroMonk URDF has revolute joints 'shoulder' and 'elbow'",
            )
    for name in ("hook_1", "hook_2", IMU_FRAME):
        if name not in links:
            raise UsageError(str(path), f"no link '{name}'", "the hook and IMU frames are links")


def reroot_placements(model_1: pin.Model) -> tuple[pin.SE3, pin.SE3]:
    """``(j2_M_A, j1_M_B)``: the frames of the chain hanging from hook_2 in those of
    ``model_1`` (hanging from hook_1). A, the new root: at hook_2, oriented as link_2 turned
    by pi about x; B, the new elbow frame: at the elbow, oriented as hook_1 turned by pi
    about x. Each arm's inertia in the re-rooted model is its inertia in ``model_1`` acted
    on by the inverse (``eval/base_parameters.py`` maps the arms' parameters so)."""
    frame = {f.name: f for f in model_1.frames}
    j2_M_A = pin.SE3(_FLIP_X.rotation, frame["hook_2"].placement.translation)
    j1_M_j2 = model_1.jointPlacements[model_1.getJointId(ELBOW_JOINT)]
    return j2_M_A, pin.SE3(_FLIP_X.rotation, j1_M_j2.translation)


def _reroot_at_hook_2(model_1: pin.Model) -> pin.Model:
    """The chain of ``model_1`` (hanging from hook_1) hanging from hook_2 instead, in the
    frames of ``reroot_placements``. The shoulder's placement in the world is the one of
    the URDF, so q1 = 0 hangs downwards for either support.
    """
    elbow_id = model_1.getJointId(ELBOW_JOINT)
    shoulder_id = model_1.getJointId(SHOULDER_JOINT)
    frame = {f.name: f for f in model_1.frames}
    j2_M_A, j1_M_B = reroot_placements(model_1)
    j1_M_j2 = model_1.jointPlacements[elbow_id]
    A_M_B = j2_M_A.inverse() * j1_M_j2.inverse() * j1_M_B

    rerooted = pin.Model()
    rerooted.name = model_1.name + "_hook_2"
    root = rerooted.addJoint(
        0, pin.JointModelRX(), model_1.jointPlacements[shoulder_id], SHOULDER_JOINT
    )
    rerooted.appendBodyToJoint(
        root, j2_M_A.inverse().act(model_1.inertias[elbow_id]), pin.SE3.Identity()
    )
    elbow = rerooted.addJoint(root, pin.JointModelRX(), A_M_B, ELBOW_JOINT)
    rerooted.appendBodyToJoint(
        elbow, j1_M_B.inverse().act(model_1.inertias[shoulder_id]), pin.SE3.Identity()
    )
    for name, parent, placement in (
        ("hook_2", root, j2_M_A.inverse() * frame["hook_2"].placement),
        (IMU_FRAME, root, j2_M_A.inverse() * frame[IMU_FRAME].placement),
        ("hook_1", elbow, j1_M_B.inverse() * frame["hook_1"].placement),
    ):
        rerooted.addFrame(pin.Frame(name, parent, placement, pin.FrameType.OP_FRAME))
    rerooted.effortLimit = model_1.effortLimit.copy()
    rerooted.velocityLimit = model_1.velocityLimit.copy()
    rerooted.lowerPositionLimit = model_1.lowerPositionLimit.copy()
    rerooted.upperPositionLimit = model_1.upperPositionLimit.copy()
    rerooted.damping = model_1.damping.copy()
    rerooted.armature = model_1.armature.copy()  # the elbow's rotor turns with it either way
    return rerooted


def arm_inertias(model_1: pin.Model, arms: ArmInertials) -> tuple[pin.Inertia, pin.Inertia]:
    """Arm 1's (in hook_1's frame) and arm 2's (in the elbow's) inertia with the swing
    plane's parameters from ``arms``: mass, the centre of mass's (y, z), the inertia about x.
    Off the plane the URDF's lumped arm is kept: its centre of mass's x, and its inertia
    about the centre of mass, whose increase about x is shared equally by y and z (mass
    added in the swing plane), so that the tensor stays physical."""
    out = []
    for body, arm in ((1, arms.arm(1)), (2, arms.arm(2))):
        urdf = model_1.inertias[body]
        m, hy, hz, j = arm
        com = np.array([urdf.lever[0], hy / m, hz / m])
        inertia = urdf.inertia.copy()
        change = (j - m * (com[1] ** 2 + com[2] ** 2)) - inertia[0, 0]
        inertia[0, 0] += change
        if change > 0.0:  # less about x needs no more about y and z
            inertia[1, 1] += 0.5 * change
            inertia[2, 2] += 0.5 * change
        if np.min(np.linalg.eigvalsh(inertia)) <= 0.0:
            raise UsageError("inertial parameters", f"arm {body}'s inertia is not positive")
        out.append(pin.Inertia(float(m), com, inertia))
    return out[0], out[1]


class RobotModel:
    """The AcroMonk loaded from one URDF, with pinned dynamics for either support hook.

    Args:
        urdf_path: the robot; defaults to the measured ``models/urdf/acromonk.urdf``.
        damping: apply the URDF's joint damping (hook on bar, elbow); off by default.
        inertial: the arms' identified planar inertials instead of the URDF's (an option,
            ``identified.ArmInertials``; the scene reads the same through
            ``SceneConfig.inertial``).
        joints: identified joint parameters (``identified.JointParameters``; the scene
            reads the same through ``SceneConfig.joints``): the elbow's armature and torque
            scale (the plans and controllers command the torque the motor reports, of which
            the joint gets that fraction), and with ``damping`` their two viscous losses
            instead of the URDF's. Their Coulomb friction (0.01 N m in the option) is the
            plant's alone.
    """

    def __init__(
        self,
        urdf_path: str | Path | None = None,
        damping: bool = False,
        inertial: ArmInertials | None = None,
        joints: JointParameters | None = None,
    ) -> None:
        self.urdf_path = Path(urdf_path) if urdf_path is not None else default_urdf()
        _check_urdf(self.urdf_path)
        try:
            model_1 = pin.buildModelFromUrdf(str(self.urdf_path))
        except (ValueError, RuntimeError) as exc:
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise UsageError(str(self.urdf_path), f"Pinocchio cannot load it: {first}") from None
        if model_1.nq != 2:
            raise UsageError(
                str(self.urdf_path), f"{model_1.nq} joints, expected 2", "shoulder and elbow only"
            )
        self.name = model_1.name
        self.inertial = inertial
        if inertial is not None:
            model_1.inertias[1], model_1.inertias[2] = arm_inertias(model_1, inertial)
        self.joints = joints
        self.urdf_damping_nms_rad = model_1.damping.copy()
        scale = 1.0
        if joints is not None:
            model_1.damping[:] = (joints.hook_bar_viscous_nms_rad, joints.elbow_viscous_nms_rad)
            model_1.armature[1] = joints.elbow_armature_kg_m2
            scale = joints.elbow_torque_scale
        self.damping_nms_rad = model_1.damping.copy() if damping else np.zeros(2)
        model_2 = _reroot_at_hook_2(model_1)
        self._pinned = {
            Support.HOOK_1: PinnedModel(model_1, Support.HOOK_1, self.damping_nms_rad, scale),
            Support.HOOK_2: PinnedModel(model_2, Support.HOOK_2, self.damping_nms_rad, scale),
        }
        self.elbow_effort_limit_nm = float(model_1.effortLimit[1])
        self.elbow_velocity_limit_rad_s = float(model_1.velocityLimit[1])

    def damped(self) -> RobotModel:
        """The same robot with its joints' viscous losses (the EKF's prediction model)."""
        return RobotModel(self.urdf_path, damping=True, inertial=self.inertial, joints=self.joints)

    def pinned(self, support: Support = Support.HOOK_1) -> PinnedModel:
        """The dynamics hanging from ``support``."""
        return self._pinned[Support(support)]

    def f(self, x: np.ndarray, u: float, support: Support = Support.HOOK_1) -> np.ndarray:
        """dx/dt hanging from ``support``; see ``PinnedModel.forward_dynamics``."""
        return self._pinned[Support(support)].forward_dynamics(x, u)

    @property
    def reach_m(self) -> float:
        """Largest hook-to-hook distance: no ladder spacing beyond it can be spanned."""
        return self._pinned[Support.HOOK_1].reach_m

    @property
    def total_mass_kg(self) -> float:
        return self._pinned[Support.HOOK_1].total_mass_kg

    def arms(self) -> tuple[ArmParameters, ArmParameters]:
        """Lumped parameters of arm 1 (hook_1, the motor side) and arm 2 (link_2 side)."""
        result = []
        for support in (Support.HOOK_1, Support.HOOK_2):
            pinned = self._pinned[support]
            inertia = pinned.model.inertias[1]  # the support arm, in its hook frame
            elbow = pinned.model.jointPlacements[2].translation
            com = inertia.lever
            result.append(
                ArmParameters(
                    name="arm 1 (hook_1, motor)"
                    if support is Support.HOOK_1
                    else "arm 2 (link_2 + hook_2 + imu)",
                    mass_kg=float(inertia.mass),
                    com_from_hook_m=float(np.linalg.norm(com[_PLANE])),
                    com_from_elbow_m=float(np.linalg.norm((com - elbow)[_PLANE])),
                    inertia_about_com_kg_m2=float(inertia.inertia[0, 0]),
                    hook_to_elbow_m=float(np.linalg.norm(elbow[_PLANE])),
                )
            )
        return result[0], result[1]
