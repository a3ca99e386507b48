"""The joint losses and rotor inertia the URDF does not carry, each with where it comes from.

The URDF gives masses, lengths and the authors' two viscous dampings; the qdd100's rotor
inertia seen at the output (armature) and its Coulomb friction are not in it. They live in
one file, ``models/identified.yaml``, read by ``load_identified``; ``acromonk sysid --write``
produces such a file. ``JointParameters.urdf()`` is what the scene simulates when it is given
none: the URDF's dampings, no armature, no Coulomb friction; the mesh scene
(``sim.scene.SceneConfig.mesh_scene``) simulates the shipped file (``shipped_joints``).
"""

from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, fields
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from acromonk_bt.atomic import atomic_write
from acromonk_bt.errors import UsageError
from acromonk_bt.resources import resource_path

URDF_HOOK_BAR_DAMPING_NMS_RAD = 0.044  # the authors' MJCF, as the URDF carries it
URDF_ELBOW_DAMPING_NMS_RAD = 0.06


@dataclass(frozen=True)
class JointParameters:
    """Losses and rotor inertia of the two joints (hook on bar, elbow motor).

    Viscous terms act as ``-b dq``; the elbow's Coulomb friction as ``-f sign(dq2)``; the
    armature adds to the elbow's diagonal of the mass matrix (the rotor's inertia times the
    gear ratio squared, as MuJoCo's ``armature``); the motor delivers ``elbow_torque_scale``
    times the torque it reports and is commanded.
    """

    hook_bar_viscous_nms_rad: float = URDF_HOOK_BAR_DAMPING_NMS_RAD
    elbow_viscous_nms_rad: float = URDF_ELBOW_DAMPING_NMS_RAD
    elbow_armature_kg_m2: float = 0.0
    elbow_coulomb_nm: float = 0.0
    # Output torque per N m the motor reports (its torque-constant error): 1 is exact.
    elbow_torque_scale: float = 1.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise UsageError("joint parameters", f"{f.name} = {value!r}", "a finite value >= 0")
        if self.elbow_torque_scale <= 0.0:
            raise UsageError("joint parameters", "elbow_torque_scale must be > 0")

    @classmethod
    def urdf(cls) -> JointParameters:
        """The URDF's viscous dampings alone: what the scene simulates by default."""
        return cls()

    def as_dict(self) -> dict[str, float]:
        return {f.name: float(getattr(self, f.name)) for f in fields(self)}


@dataclass(frozen=True)
class SensorParameters:
    """How the robot's logged state differs from its true one.

    The elbow encoder's zero: logged q2 = true q2 + ``elbow_encoder_offset_rad``; the
    logged q1 is the IMU's absolute angle of link 2 less the logged q2, so it is the true
    q1 less the offset (the rates are unchanged).
    """

    elbow_encoder_offset_rad: float = 0.0

    def __post_init__(self) -> None:
        value = self.elbow_encoder_offset_rad
        if not (isinstance(value, (int, float)) and math.isfinite(value) and abs(value) < 0.5):
            raise UsageError(
                "sensor parameters", f"elbow_encoder_offset_rad = {value!r}", "|x| < 0.5"
            )

    def logged(self, x_true: np.ndarray) -> np.ndarray:
        """The state the robot would log, from true states (..., 4) or poses (..., 2)."""
        shift = np.array([-1.0, 1.0]) * self.elbow_encoder_offset_rad
        x = np.array(x_true, dtype=float)
        x[..., :2] += shift
        return x

    def true(self, x_logged: np.ndarray) -> np.ndarray:
        """The true state behind logged states (..., 4) or poses (..., 2)."""
        shift = np.array([1.0, -1.0]) * self.elbow_encoder_offset_rad
        x = np.array(x_logged, dtype=float)
        x[..., :2] += shift
        return x

    def as_dict(self) -> dict[str, float]:
        return {f.name: float(getattr(self, f.name)) for f in fields(self)}


@dataclass(frozen=True)
class ArmInertials:
    """Each arm's planar inertial parameters about the x axis, identified from the robot's
    swings (``eval/base_parameters.py``): mass, first moment m c (y, z) and inertia J
    about the reference point, arm 1 (hook_1's link) in hook_1's frame, arm 2 (link_2,
    hook_2, IMU) in the elbow's, as the URDF's hook_1 chain has them. What the URDF says
    off the swing plane is kept (``model.arm_inertias``)."""

    arm1_mass_kg: float
    arm1_moment_y_kg_m: float
    arm1_moment_z_kg_m: float
    arm1_inertia_kg_m2: float
    arm2_mass_kg: float
    arm2_moment_y_kg_m: float
    arm2_moment_z_kg_m: float
    arm2_inertia_kg_m2: float

    def __post_init__(self) -> None:
        for arm in (self.arm(1), self.arm(2)):
            m, hy, hz, j = arm
            if not (np.all(np.isfinite(arm)) and m > 0.0 and j * m - hy * hy - hz * hz >= 0.0):
                raise UsageError(
                    "inertial parameters",
                    f"arm ({m!r}, {hy!r}, {hz!r}, {j!r})",
                    "mass > 0 and J m >= |m c|^2 (an inertia about the centre of mass >= 0)",
                )

    def arm(self, index: int) -> np.ndarray:
        """(m, m c_y, m c_z, J) of arm 1 or 2."""
        names = [f.name for f in fields(self)][4 * (index - 1) : 4 * index]
        return np.array([getattr(self, name) for name in names], dtype=float)

    def as_dict(self) -> dict[str, float]:
        return {f.name: float(getattr(self, f.name)) for f in fields(self)}


@dataclass(frozen=True)
class Identified:
    """Joint parameters read from a file, with each one's source (fitted from which logs,
    datasheet, measured) and the file they came from; and the sensors' (none: exact)."""

    joints: JointParameters
    sources: dict[str, str]
    path: Path
    sensors: SensorParameters = SensorParameters()
    sensor_sources: dict[str, str] | None = None
    # An option, read by nothing by default: the inertials and joints identified together by
    # linear regression (``acromonk sysid --base-parameters``), with their sources.
    inertial: ArmInertials | None = None
    inertial_joints: JointParameters | None = None
    inertial_sources: dict[str, str] | None = None


def default_identified_path() -> Path:
    """The shipped identified-parameter file."""
    return resource_path("models", "identified.yaml")


@lru_cache(maxsize=1)
def shipped_joints() -> JointParameters:
    """The shipped file's joint parameters: what the mesh scene simulates."""
    return load_identified().joints


def load_identified(path: str | Path | None = None) -> Identified:
    """Read an identified-parameter file (the shipped one by default).

    Each key of ``JointParameters`` is a mapping ``{value: <number>, source: <text>}``;
    a missing key keeps the URDF's value, with that as its source.
    """
    path = Path(path) if path is not None else default_identified_path()
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise UsageError(str(path), f"cannot read ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise UsageError(str(path), f"not YAML ({exc.__class__.__name__})") from None
    hint = "write one with 'acromonk sysid --write PATH'"
    if not isinstance(document, dict) or not isinstance(document.get("joints"), dict):
        raise UsageError(str(path), "no 'joints' mapping", hint)
    known = {f.name for f in fields(JointParameters)}
    entries = document["joints"]
    unknown = sorted(set(entries) - known)
    if unknown:
        raise UsageError(str(path), f"unknown key joints.{unknown[0]}", f"one of {sorted(known)}")
    values, sources = {}, {}
    for name in sorted(known):
        if name not in entries:
            sources[name] = "URDF (authors' MJCF) default"
            continue
        entry = entries[name]
        if not isinstance(entry, dict) or set(entry) != {"value", "source"}:
            raise UsageError(str(path), f"joints.{name} must be {{value: ..., source: ...}}", hint)
        value = entry["value"]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise UsageError(str(path), f"joints.{name}.value {value!r} is not a number")
        values[name], sources[name] = float(value), str(entry["source"])
    try:
        joints = JointParameters(**values)
    except UsageError as exc:
        raise UsageError(str(path), exc.problem, exc.hint) from None
    sensors, sensor_sources = _section(path, document, "sensors", SensorParameters, hint)
    inertial = inertial_joints = inertial_sources = None
    if "inertial" in document:
        entries = document["inertial"]
        if not isinstance(entries, dict) or set(entries) != {"arms", "joints"}:
            raise UsageError(str(path), "'inertial' must have 'arms' and 'joints'", hint)
        inertial, arm_sources = _section(path, entries, "arms", ArmInertials, hint)
        inertial_joints, joint_sources = _section(path, entries, "joints", JointParameters, hint)
        inertial_sources = {**arm_sources, **joint_sources}
    return Identified(
        joints,
        sources,
        path,
        sensors,
        sensor_sources,
        inertial,
        inertial_joints,
        inertial_sources,
    )


def base_parameters_option(
    path: str | Path | None = None,
) -> tuple[ArmInertials, JointParameters]:
    """The file's ``inertial`` option (the shipped file's by default): the arms the
    regression identified and the joints the replays refitted on them, which the scene, the
    planner, the controllers and the EKF read together (``--base-parameters``)."""
    identified = load_identified(path)
    if identified.inertial is None or identified.inertial_joints is None:
        raise UsageError(
            str(identified.path),
            "no 'inertial' option (arms and joints)",
            "write one with 'acromonk sysid --base-parameters LOGS --write PATH'",
        )
    return identified.inertial, identified.inertial_joints


def _section(path: Path, document: dict, key: str, kind: type, hint: str):
    """An optional ``{name: {value, source}}`` section as ``kind`` and its sources."""
    entries = document.get(key, {})
    if not isinstance(entries, dict):
        raise UsageError(str(path), f"'{key}' must be a mapping", hint)
    known = {f.name for f in fields(kind)}
    unknown = sorted(set(entries) - known)
    if unknown:
        raise UsageError(str(path), f"unknown key {key}.{unknown[0]}", f"one of {sorted(known)}")
    values, sources = {}, {}
    for name, entry in entries.items():
        if not isinstance(entry, dict) or set(entry) != {"value", "source"}:
            raise UsageError(str(path), f"{key}.{name} must be {{value: ..., source: ...}}", hint)
        if isinstance(entry["value"], bool) or not isinstance(entry["value"], (int, float)):
            raise UsageError(str(path), f"{key}.{name}.value {entry['value']!r} is not a number")
        values[name], sources[name] = float(entry["value"]), str(entry["source"])
    missing = sorted(f.name for f in fields(kind) if f.name not in values and f.default is MISSING)
    if missing:
        raise UsageError(str(path), f"missing key {key}.{missing[0]}", hint)
    try:
        return kind(**values), sources
    except UsageError as exc:
        raise UsageError(str(path), exc.problem, exc.hint) from None


def write_identified(
    path: str | Path,
    joints: JointParameters,
    sources: dict[str, str],
    sensors: SensorParameters | None = None,
    sensor_sources: dict[str, str] | None = None,
    inertial: tuple[ArmInertials, JointParameters, dict[str, str]] | None = None,
) -> None:
    """Store ``joints`` (and ``sensors``, and the ``inertial`` option: arms, their joints,
    the sources) with a source per value, atomically (read back by ``load_identified``)."""
    document: dict = {
        "joints": {
            name: {"value": value, "source": sources[name]}
            for name, value in joints.as_dict().items()
        }
    }
    if sensors is not None:
        document["sensors"] = {
            name: {"value": value, "source": (sensor_sources or {}).get(name, "")}
            for name, value in sensors.as_dict().items()
        }
    if inertial is not None:
        arms, arm_joints, arm_sources = inertial
        document["inertial"] = {
            key: {name: {"value": value, "source": arm_sources[name]} for name, value in d.items()}
            for key, d in (("arms", arms.as_dict()), ("joints", arm_joints.as_dict()))
        }
    with atomic_write(Path(path)) as handle:
        handle.write(
            "# Joint parameters: armature, viscous and Coulomb friction (SI units); sensors\n"
        )
        yaml.safe_dump(document, handle, sort_keys=False, width=100)
