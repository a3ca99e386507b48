"""The acrobot's inertial parameters, joint losses and armature identified by linear least
squares on inverse dynamics over the robot's swings.

The pinned two-link dynamics is linear in each arm's planar inertial parameters: mass m,
first moment m c (y, z) and inertia J about a reference point, about the x axis. Arm 1
(hook_1's link: motor, electronics) is referred to hook_1's joint frame, arm 2 (link_2 +
hook_2 + IMU) to the elbow's, both as the URDF's hook_1 chain has them. Hanging from hook_1
the shoulder row sees arm 1's (m c, J) and arm 2's (m, m c, J); hanging from hook_2 the
re-rooted chain sees them moved to hook_2 and the elbow (``model.reroot_placements``), a
linear map: with swings from both supports all eight are identifiable, up to one common
scale when the motor's torque scale is free. Besides them: the elbow's armature, the
hook-on-bar and elbow viscous losses, the elbow's Coulomb friction. The shoulder row is
passive (0 = inertial + hook-on-bar loss), the elbow row equals the motor's torque; both
rows are used, weighted by their residuals' spread.

The regressor comes from Pinocchio's joint-torque regressor of each pinned model, so Y
theta is ``PinnedModel.inverse_dynamics`` exactly (checked in the tests to 1e-9). The data
are the swings of the authors' logs (only one hook on a bar): the logged angles with the
elbow encoder's zero removed, the logged rates (gyro and encoder), both low-passed with a
zero-phase Butterworth filter on a uniform grid, the accelerations their derivative; the
torque each interval carries is the one measured at its end (``sysid.interval_torques``),
filtered alike so both sides of the equation see the same filter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.optimize import minimize
from scipy.signal import butter, sosfiltfilt

from acromonk_bt.errors import UsageError
from acromonk_bt.eval.logs import RunLog, read_log
from acromonk_bt.eval.sysid import COULOMB_SMOOTHING_RAD_S, interval_torques, swing_span
from acromonk_bt.identified import SensorParameters
from acromonk_bt.model import RobotModel, Support, reroot_placements

CUTOFF_HZ = 8.0  # every log keeps 99 % of its rates' power below 5.3 Hz (docs/fidelity.md)
FILTER_ORDER = 4
TRIM_S = 0.1  # dropped at each end of a swing: the filter reaches ~0.1 s across the switch
ARM_1 = ("arm1_mass_kg", "arm1_moment_y_kg_m", "arm1_moment_z_kg_m", "arm1_inertia_kg_m2")
ARM_2 = ("arm2_mass_kg", "arm2_moment_y_kg_m", "arm2_moment_z_kg_m", "arm2_inertia_kg_m2")
LOSSES = (
    "elbow_armature_kg_m2",
    "hook_bar_viscous_nms_rad",
    "elbow_viscous_nms_rad",
    "elbow_coulomb_nm",
)
PARAMETERS = ARM_1 + ARM_2 + LOSSES
_PLANAR = [0, 2, 3, 4]  # m, m c_y, m c_z, I_xx of Pinocchio's 10 dynamic parameters


def planar_parameters(inertia: pin.Inertia) -> np.ndarray:
    """(m, m c_y, m c_z, J_xx about the frame's origin) of a Pinocchio inertia."""
    return inertia.toDynamicParameters()[_PLANAR].copy()


def planar_map(placement: pin.SE3) -> np.ndarray:
    """The 4x4 map of ``planar_parameters`` under ``placement.act`` (a rotation about x and
    a translation): m' = m, (m c)' = R (m c) + m p, J' = J + 2 p . R (m c) + m |p|^2."""
    rotation, p = placement.rotation, placement.translation[1:]
    if abs(rotation[0, 0] - 1.0) > 1e-12:
        raise ValueError("planar_map needs a rotation about x")
    r2 = rotation[1:, 1:]
    out = np.zeros((4, 4))
    out[0, 0] = 1.0
    out[1:3, 0], out[1:3, 1:3] = p, r2
    out[3, 0], out[3, 1:3], out[3, 3] = p @ p, 2.0 * p @ r2, 1.0
    return out


class Regressor:
    """Y(q, dq, ddq) with Y theta = [shoulder torque, elbow torque], theta in ``PARAMETERS``
    order, for either support, in the pinned model's convention (``model.py``)."""

    def __init__(self, robot: RobotModel) -> None:
        self.robot = robot
        model_1 = robot.pinned(Support.HOOK_1).model
        j2_M_A, j1_M_B = reroot_placements(model_1)
        # hanging from hook_2, body 1 is arm 2 moved to A and body 2 is arm 1 moved to B
        self._hook_2_maps = (planar_map(j2_M_A.inverse()), planar_map(j1_M_B.inverse()))
        self._data = {s: robot.pinned(s).model.createData() for s in Support}

    def urdf_theta(self, damping: np.ndarray | None = None) -> np.ndarray:
        """theta of the URDF's inertials, no armature, no Coulomb; ``damping`` (hook-on-bar,
        elbow) the viscous losses (the URDF's by default)."""
        model_1 = self.robot.pinned(Support.HOOK_1).model
        damping = self.robot.urdf_damping_nms_rad if damping is None else damping
        return np.concatenate(
            [
                planar_parameters(model_1.inertias[1]),
                planar_parameters(model_1.inertias[2]),
                [0.0, float(damping[0]), float(damping[1]), 0.0],
            ]
        )

    def rows(self, support: Support, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """Y for samples (n, 2) each: (n, 2, len(PARAMETERS))."""
        support = Support(support)
        model, data = self.robot.pinned(support).model, self._data[support]
        n = len(q)
        out = np.zeros((n, 2, len(PARAMETERS)))
        for k in range(n):
            y = pin.computeJointTorqueRegressor(model, data, q[k], dq[k], ddq[k])
            out[k] = self._arms(support, y[:, _PLANAR], y[:, [10 + i for i in _PLANAR]])
        out[:, 1, 8] = ddq[:, 1]
        out[:, 0, 9] = dq[:, 0]
        out[:, 1, 10] = dq[:, 1]
        out[:, 1, 11] = np.tanh(dq[:, 1] / COULOMB_SMOOTHING_RAD_S)
        return out

    def energy(self, support: Support, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """The total-energy regressor (n, len(PARAMETERS)): kinetic + potential energy, J,
        is ``energy @ theta`` (the armature's 1/2 I dq2^2 included; the losses' columns 0)."""
        support = Support(support)
        model, data = self.robot.pinned(support).model, self._data[support]
        out = np.zeros((len(q), len(PARAMETERS)))
        for k in range(len(q)):
            e = pin.computeKineticEnergyRegressor(model, data, q[k], dq[k])
            e = e + pin.computePotentialEnergyRegressor(model, data, q[k])
            out[k] = self._arms(support, e[None, _PLANAR], e[None, [10 + i for i in _PLANAR]])[0]
        out[:, 8] = 0.5 * dq[:, 1] ** 2
        return out

    def _arms(self, support: Support, body_1: np.ndarray, body_2: np.ndarray) -> np.ndarray:
        """Columns (rows, len(PARAMETERS)) of theta from those of the pinned model's two
        bodies' planar parameters (rows, 4) each; the losses' columns left 0."""
        out = np.zeros((body_1.shape[0], len(PARAMETERS)))
        if support is Support.HOOK_1:
            out[:, 0:4], out[:, 4:8] = body_1, body_2
        else:
            from_arm_2, from_arm_1 = self._hook_2_maps
            out[:, 4:8], out[:, 0:4] = body_1 @ from_arm_2, body_2 @ from_arm_1
        return out


@dataclass(frozen=True, eq=False)
class SwingData:
    """One swing's filtered samples on a uniform grid, in the pinned convention of its
    support, true angles (encoder zero removed): q, dq, ddq (n, 2) and the motor's torque
    (n,) on the elbow."""

    log: str
    swing: int
    support: Support
    time_s: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    torque_nm: np.ndarray

    @property
    def name(self) -> str:
        return f"{self.log}#{self.swing + 1}"


def support_of_swing(swing: int) -> Support:
    """The authors' logs alternate the support: swing 0 (and every even one) hangs from
    hook_1, the odd ones from hook_2 (their scripts' odd/even IMU conventions)."""
    return Support.HOOK_1 if swing % 2 == 0 else Support.HOOK_2


def _to_pinned(x_logged: np.ndarray, support: Support, sensors: SensorParameters) -> np.ndarray:
    """The true pinned state of ``support`` from the authors' logged (q1, q2, dq1, dq2).

    Hanging from hook_1 the log is the pinned state as ``SensorParameters`` describes it.
    Hanging from hook_2 the elbow columns are the motor's angle and rate (``motor_sign``:
    q2 = -motor) and q1 is the IMU's own angle, which the encoder's zero does not touch.
    """
    if support is Support.HOOK_1:
        return sensors.true(x_logged)
    out = np.array(x_logged, dtype=float)
    out[..., 1] = -(out[..., 1] - sensors.elbow_encoder_offset_rad)
    out[..., 3] = -out[..., 3]
    return out


def smoothed(
    time_s: np.ndarray, x: np.ndarray, torque_nm: np.ndarray, cutoff_hz: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """On a uniform grid at the median sample period: the states (n, 4) and the torque,
    each interval carrying the torque measured at its end (``interval_torques``),
    low-passed by a zero-phase Butterworth filter at ``cutoff_hz``, and ddq (n, 2) the
    filtered rates' derivative. Returns (grid, x, ddq, torque)."""
    dt = float(np.median(np.diff(time_s)))
    grid = np.arange(time_s[0], time_s[-1], dt)
    raw = np.column_stack([np.interp(grid, time_s, x[:, i]) for i in range(4)])
    held = np.clip(np.searchsorted(time_s, grid, side="right") - 1, 0, time_s.size - 1)
    torque = interval_torques(np.nan_to_num(torque_nm))[held]
    sos = butter(FILTER_ORDER, cutoff_hz, fs=1.0 / dt, output="sos")
    filtered = sosfiltfilt(sos, np.nan_to_num(raw), axis=0)
    ddq = np.gradient(filtered[:, 2:], dt, axis=0)
    return grid, filtered, ddq, sosfiltfilt(sos, torque)


def swings_of(
    log: RunLog,
    sensors: SensorParameters,
    cutoff_hz: float = CUTOFF_HZ,
    trim_s: float = TRIM_S,
) -> list[SwingData]:
    """Every swing of ``log``, filtered over the whole log (one grid) and cut to the swing
    less ``trim_s`` at each end."""
    dt = float(np.median(np.diff(log.time_s)))
    nyquist_hz = 0.5 / dt
    if not 0.0 < cutoff_hz < 0.8 * nyquist_hz:
        raise UsageError(
            str(log.path), f"cut-off {cutoff_hz} Hz", f"give 0 < f < {0.8 * nyquist_hz:.0f} Hz"
        )
    grid, x, ddq, u = smoothed(log.time_s, log.x, log.torque_nm, cutoff_hz)
    out = []
    for swing in range(log.n_swings):
        try:
            span = swing_span(log, swing)
        except UsageError:
            continue
        t0, t1 = log.time_s[span[0]] + trim_s, log.time_s[span[-1]] - trim_s
        keep = (grid >= t0) & (grid <= t1)
        if keep.sum() < 10 or not np.all(np.isfinite(log.x[span])):
            continue
        support = support_of_swing(swing)
        state = _to_pinned(x[keep], support, sensors)
        sign = 1.0 if support is Support.HOOK_1 else -1.0
        accel = ddq[keep] * np.array([1.0, sign])
        out.append(
            SwingData(
                log.path.stem,
                swing,
                support,
                grid[keep],
                state[:, :2],
                state[:, 2:],
                accel,
                sign * u[keep],
            )
        )
    return out


@dataclass(frozen=True)
class Stacked:
    """Rows of all swings: Y (n, 2, P), the torque (n,), and each sample's swing index."""

    y: np.ndarray
    torque_nm: np.ndarray
    swing: np.ndarray


def stack(regressor: Regressor, swings: list[SwingData]) -> Stacked:
    ys, us, index = [], [], []
    for i, s in enumerate(swings):
        ys.append(regressor.rows(s.support, s.q, s.dq, s.ddq))
        us.append(s.torque_nm)
        index.append(np.full(len(s.q), i))
    return Stacked(np.concatenate(ys), np.concatenate(us), np.concatenate(index))


def _system(data: Stacked, weights: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """The weighted least-squares system A theta = b (shoulder rows, then elbow rows)."""
    a = np.concatenate([data.y[:, 0] * weights[0], data.y[:, 1] * weights[1]])
    b = np.concatenate([np.zeros(len(data.torque_nm)), data.torque_nm * weights[1]])
    return a, b


def consistency(theta: np.ndarray) -> np.ndarray:
    """Physical consistency, each >= 0: each arm's mass and planar inertia about its centre
    of mass times its mass (J m - |m c|^2), the armature and the three losses."""
    out = []
    for arm in (theta[0:4], theta[4:8]):
        m, hy, hz, j = arm
        out += [m, j * m - hy * hy - hz * hz]
    return np.array(out + list(theta[8:12]))


_SPLIT = PARAMETERS.index("arm2_mass_kg")  # fixed: the elbow's point-mass ambiguity


def _solve(a: np.ndarray, b: np.ndarray, arm2_mass_kg: float) -> np.ndarray:
    """Least squares with arm 2's mass held at ``arm2_mass_kg`` (a point mass on the elbow's
    axis belongs to either arm alike: no data tell them apart), then, if that is not
    physically consistent, the same objective under ``consistency`` >= 0 (SLSQP)."""
    free = [i for i in range(a.shape[1]) if i != _SPLIT]
    a_free, b_free = a[:, free], b - a[:, _SPLIT] * arm2_mass_kg

    def full(z: np.ndarray) -> np.ndarray:
        return np.insert(z, _SPLIT, arm2_mass_kg)

    z = np.linalg.lstsq(a_free, b_free, rcond=None)[0]
    if np.all(consistency(full(z)) >= 0.0):
        return full(z)
    scale = np.linalg.norm(a_free, axis=0)
    scale[scale == 0.0] = 1.0
    an = a_free / scale

    def cost(w: np.ndarray) -> float:
        r = an @ w - b_free
        return float(r @ r)

    def grad(w: np.ndarray) -> np.ndarray:
        return 2.0 * an.T @ (an @ w - b_free)

    fit_ = minimize(
        cost,
        z * scale,
        jac=grad,
        method="SLSQP",
        constraints=[{"type": "ineq", "fun": lambda w: consistency(full(w / scale))}],
        options={"maxiter": 500, "ftol": 1e-14},
    )
    return full(fit_.x / scale)


@dataclass(frozen=True)
class Fit:
    """The identified theta (the motor's torque scale 1, its report, by construction),
    its standard errors, and what they rest on."""

    theta: np.ndarray
    formal_se: np.ndarray  # sigma^2 (A^T A)^-1, with the residuals' correlation time
    jackknife_se: np.ndarray  # leave one swing out
    condition_number: float  # of A with unit-norm columns
    weights: tuple[float, float]  # 1 / the RMS residual of the shoulder and elbow rows
    swings: tuple[str, ...]
    constrained: bool
    correlation_samples: float  # samples per independent residual (inflates formal_se)


def _correlation_samples(residual: np.ndarray) -> float:
    """1 + 2 sum of the residual's autocorrelation up to its first zero: how many samples
    one independent one is worth."""
    r = residual - residual.mean()
    n = r.size
    spectrum = np.fft.rfft(r, 2 * n)
    acf = np.fft.irfft(spectrum * np.conj(spectrum))[:n]
    acf = acf / acf[0]
    first = int(np.argmax(acf <= 0.0)) if np.any(acf <= 0.0) else n
    return float(1.0 + 2.0 * acf[1:first].sum())


def fit(regressor: Regressor, swings: list[SwingData]) -> Fit:
    """Two passes of weighted least squares (the rows' weights from the first pass's
    residuals), the standard errors formal and by leaving one swing out; arm 2's mass is
    the URDF's (``_solve``)."""
    if not swings:
        raise UsageError("base parameters", "no swing to fit on")
    data = stack(regressor, swings)
    arm2_mass_kg = float(regressor.urdf_theta()[_SPLIT])
    weights = (1.0, 1.0)
    for _ in range(2):
        theta = _solve(*_system(data, weights), arm2_mass_kg)
        r1 = data.y[:, 0] @ theta
        r2 = data.y[:, 1] @ theta - data.torque_nm
        weights = (1.0 / float(np.sqrt(np.mean(r1**2))), 1.0 / float(np.sqrt(np.mean(r2**2))))
    a, b = _system(data, weights)
    theta = _solve(a, b, arm2_mass_kg)
    free = [i for i in range(a.shape[1]) if i != _SPLIT]
    a_free = a[:, free]
    constrained = not np.allclose(
        theta[free], np.linalg.lstsq(a_free, b - a[:, _SPLIT] * arm2_mass_kg, rcond=None)[0]
    )
    residual = a @ theta - b
    n = len(data.torque_nm)
    sigma2 = float(residual @ residual) / (a_free.shape[0] - a_free.shape[1])
    correlated = np.mean([_correlation_samples(residual[:n]), _correlation_samples(residual[n:])])
    formal = np.zeros(len(PARAMETERS))
    formal[free] = np.sqrt(np.diag(np.linalg.inv(a_free.T @ a_free)) * sigma2 * correlated)
    scale = np.linalg.norm(a_free, axis=0)
    condition = float(np.linalg.cond(a_free / scale))
    jackknife = []
    for i in range(len(swings)):
        keep = data.swing != i
        part = Stacked(data.y[keep], data.torque_nm[keep], data.swing[keep])
        jackknife.append(_solve(*_system(part, weights), arm2_mass_kg))
    jackknife = np.array(jackknife)
    k = len(swings)
    jackknife_se = np.sqrt((k - 1) / k * np.sum((jackknife - jackknife.mean(0)) ** 2, axis=0))
    return Fit(
        theta,
        formal,
        jackknife_se,
        condition,
        weights,
        tuple(s.name for s in swings),
        constrained,
        float(correlated),
    )


@dataclass(frozen=True)
class TorqueCheck:
    """One swing's prediction: RMS of the measured minus predicted elbow torque (N m), the
    shoulder row's RMS residual (N m, ideally 0), and the energy balance (J): the change of
    total energy against the motor's work less the losses, over the swing."""

    name: str
    rms_elbow_nm: float
    rms_torque_nm: float  # the measured torque's own RMS, for scale
    rms_shoulder_nm: float
    energy_change_j: float
    work_less_losses_j: float


def check(
    regressor: Regressor, swings: list[SwingData], theta: np.ndarray, torque_scale: float = 1.0
) -> list[TorqueCheck]:
    """Per swing: the elbow torque ``theta`` predicts against the measured one (over
    ``torque_scale``), the shoulder row, and the energy balance."""
    out = []
    for s in swings:
        y = regressor.rows(s.support, s.q, s.dq, s.ddq)
        predicted = y[:, 1] @ theta / torque_scale
        energy = regressor.energy(s.support, s.q[[0, -1]], s.dq[[0, -1]]) @ theta
        losses = (
            theta[9] * s.dq[:, 0] ** 2
            + theta[10] * s.dq[:, 1] ** 2
            + theta[11] * s.dq[:, 1] * np.tanh(s.dq[:, 1] / COULOMB_SMOOTHING_RAD_S)
        )
        power = torque_scale * s.torque_nm * s.dq[:, 1] - losses
        out.append(
            TorqueCheck(
                s.name,
                float(np.sqrt(np.mean((s.torque_nm - predicted) ** 2))),
                float(np.sqrt(np.mean(s.torque_nm**2))),
                float(np.sqrt(np.mean((y[:, 0] @ theta) ** 2))),
                float(energy[1] - energy[0]),
                float(np.trapezoid(power, s.time_s)),
            )
        )
    return out


def read_swings(
    paths: list[Path], sensors: SensorParameters, cutoff_hz: float = CUTOFF_HZ
) -> list[SwingData]:
    """Every swing of every log."""
    return [s for p in paths for s in swings_of(read_log(p), sensors, cutoff_hz)]


def arm_summary(theta: np.ndarray) -> dict[str, float]:
    """Each arm's mass, centre of mass (distance from its reference point, m) and inertia
    about it (kg m^2), and the total mass."""
    out = {}
    for label, arm in (("arm1", theta[0:4]), ("arm2", theta[4:8])):
        m, hy, hz, j = arm
        out[f"{label}_mass_kg"] = float(m)
        out[f"{label}_com_m"] = float(math.hypot(hy, hz) / m) if m > 0 else math.nan
        out[f"{label}_inertia_about_com_kg_m2"] = (
            float(j - (hy * hy + hz * hz) / m) if m > 0 else math.nan
        )
    out["total_mass_kg"] = float(theta[0] + theta[4])
    return out


def elbow_point_mass(regressor: Regressor) -> np.ndarray:
    """The direction theta moves along when a point mass on the elbow's axis passes from
    arm 2 to arm 1 (per kg): no swing sees it (the one null direction of the regressor)."""
    elbow = regressor.robot.pinned(Support.HOOK_1).model.jointPlacements[2].translation[1:]
    out = np.zeros(len(PARAMETERS))
    out[0:4] = [1.0, elbow[0], elbow[1], float(elbow @ elbow)]
    out[_SPLIT] = -1.0
    return out


@dataclass(frozen=True)
class Normalized:
    """The fit at the URDF's total mass (weighed), the motor's torque scale that implies,
    and the standard errors at that scale (the scale's own from the total mass's)."""

    theta: np.ndarray
    torque_scale: float
    torque_scale_formal_se: float
    torque_scale_jackknife_se: float
    formal_se: np.ndarray
    jackknife_se: np.ndarray


def normalize(regressor: Regressor, result: Fit) -> Normalized:
    """Scale ``result`` (torque scale 1) so that the total mass is the URDF's, then move
    the elbow's point mass so that arm 2's mass is the URDF's again (``_solve``'s
    convention). The total mass is identified because the logs hang from both hooks."""
    urdf = regressor.urdf_theta()
    total = result.theta[0] + result.theta[_SPLIT]
    factor = float((urdf[0] + urdf[_SPLIT]) / total)
    theta = result.theta * factor
    theta = theta + (theta[_SPLIT] - urdf[_SPLIT]) * elbow_point_mass(regressor)
    # the total mass's SE is arm 1's mass's: arm 2's is held
    relative = (result.formal_se[0] / total, result.jackknife_se[0] / total)
    return Normalized(
        theta,
        factor,
        factor * relative[0],
        factor * relative[1],
        result.formal_se * factor,
        result.jackknife_se * factor,
    )
