"""The EKF: support switch algebra, a noisy MuJoCo swing against ground truth, the robot log."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition, SensorFrame
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.estimation.ekf import EkfNoise, ImuEncoderEkf
from acromonk_bt.estimation.ekf_filterpy import FilterpyEkf
from acromonk_bt.estimation.imu import ImuPassThrough
from acromonk_bt.model import IMU_FRAME, RobotModel, Support, motor_sign, switch_support, wrap_angle
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.sim.sensors import ChannelNoise, SensorConfig


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel(damping=True)


def _wrapped_rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean([wrap_angle(v) ** 2 for v in a - b])))


def test_support_switch_maps_state_and_covariance(robot):
    sim = SimBackend()
    frame = sim.reset(InitialCondition(fixed_point=FixedPoint.B))
    ekf = ImuEncoderEkf(robot)
    x = ekf.reset(frame, Support.HOOK_1)
    P = ekf.covariance
    # the same frame again, now read hanging from hook_2: no time passes, no correction
    invalid = SensorFrame(frame.time_s, math.nan, math.nan, 0.0, valid=False)
    switched = ekf.update(invalid, Support.HOOK_2, 0.0)
    np.testing.assert_allclose(switched, switch_support(x, Support.HOOK_1)[0], atol=1e-12)
    # variance of q1' = q1 + q2 is the sum of both (independent at reset)
    assert ekf.covariance[0, 0] == pytest.approx(P[0, 0] + P[1, 1])
    back = ekf.update(invalid, Support.HOOK_1, 0.0)
    np.testing.assert_allclose(back, x, atol=1e-12)
    np.testing.assert_allclose(ekf.covariance, P, atol=1e-15)


def test_pass_through_and_ekf_agree_on_a_still_robot(robot):
    """Hanging at B without noise: the EKF's first estimate is the sensors' own."""
    sim = SimBackend(SimConfig(sensors=SensorConfig()))
    frame = sim.reset(InitialCondition(fixed_point=FixedPoint.B))
    truth = sim.pinned_state(Support.HOOK_1)
    x = ImuEncoderEkf(robot).reset(frame, Support.HOOK_1)
    np.testing.assert_allclose(x, truth, atol=1e-6)


NOISY = SensorConfig(
    elbow_pos_rad=ChannelNoise(std=0.001),
    elbow_vel_rad_s=ChannelNoise(std=0.05),
    imu_gyro_rad_s=ChannelNoise(std=0.03),
    imu_accel_m_s2=ChannelNoise(std=0.1),
    imu_attitude_rad=ChannelNoise(std=0.01),
)


@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_ekf_tracks_a_noisy_swing_in_mujoco(robot, support):
    """BF under TVLQR in MuJoCo with noisy sensors, the EKF in the loop: RMS against truth.

    The rate error is mostly not noise: the scene's hook rocks in its groove, which the
    pinned model (and the pass-through) cannot see; the filter must at least not be worse.
    """
    sim = SimBackend(SimConfig(sensors=NOISY, seed=3))
    plan = load_plan("BF", support)
    controller = make_controller("tvlqr", robot, support)
    controller.reset(plan)
    t0_s = 0.15  # start on the plan just after the release: a free swing, no bar contact
    x0 = tuple(float(v) for v in plan.state(t0_s))
    frame = sim.reset(InitialCondition(fixed_point=None, x=x0, support=support))
    ekf = ImuEncoderEkf(robot)
    raw = ImuPassThrough(robot)
    x = ekf.reset(frame, support)
    est, passed, truth = [], [], []
    for _ in range(int((0.9 * plan.duration_s - t0_s) / sim.control_period_s)):  # no catch
        u = controller.torque(t0_s + frame.time_s, x)
        sim.apply(motor_sign(support) * u)
        sim.step()
        frame = sim.read()
        x = ekf.update(frame, support, u)
        est.append(x)
        passed.append(raw.estimate(frame, support))
        truth.append(sim.pinned_state(support))
    est, passed, truth = np.array(est), np.array(passed), np.array(truth)
    assert np.ptp(truth[:, 0]) > 0.8, "the robot did not swing"
    rms_q1 = _wrapped_rms(est[:, 0], truth[:, 0])
    rms_dq1 = float(np.sqrt(np.mean((est[:, 2] - truth[:, 2]) ** 2)))
    raw_q1 = _wrapped_rms(passed[:, 0], truth[:, 0])
    raw_dq1 = float(np.sqrt(np.mean((passed[:, 2] - truth[:, 2]) ** 2)))
    assert rms_q1 <= 0.02
    assert rms_dq1 <= 0.15
    assert rms_q1 < 0.5 * raw_q1, "the filter must average out the attitude noise"
    assert rms_dq1 <= 1.05 * raw_dq1


def _log_frames(log: np.ndarray, robot: RobotModel) -> list[SensorFrame]:
    """SensorFrames from the authors' columns: raw_imu_pos/vel are link_2's angle and rate."""
    pinned = robot.pinned(Support.HOOK_1)
    pin.forwardKinematics(pinned.model, pinned.data, np.zeros(2))
    fid = pinned.model.getFrameId(IMU_FRAME)
    r0 = pin.updateFramePlacement(pinned.model, pinned.data, fid).rotation.copy()
    axis_in_imu = r0.T @ np.array([1.0, 0.0, 0.0])
    frames = []
    for row in log:
        roll, rate = row["raw_imu_pos"], row["raw_imu_vel"]
        if math.isnan(roll):  # the scripts did not store the IMU during catch and release
            attitude, gyro = (math.nan,) * 4, (math.nan,) * 3
        else:
            quat = pin.Quaternion(pin.utils.rotate("x", roll) @ r0)
            attitude = (quat.w, quat.x, quat.y, quat.z)
            gyro = tuple((rate * axis_in_imu).tolist())
        frames.append(
            SensorFrame(
                float(row["meas_time"]),
                float(row["elbow_meas_pos"]),
                float(row["elbow_meas_vel"]),
                float(row["elbow_meas_tau"]),
                imu_gyro_rad_s=gyro,
                imu_attitude_wxyz=attitude,
            )
        )
    return frames


def test_ekf_on_the_authors_robot_log(upstream_dir, robot, capsys):
    """BF_pd_5x: the EKF's q1 against the logged shoulder_meas_pos (the raw-IMU estimate)."""
    log = np.genfromtxt(upstream_dir / "hardware" / "BF_pd_5x.csv", delimiter=",", names=True)
    flag = log["state_machine_flag"]
    # the support changes where a catch (2) ends and the next release (0) begins
    switches = np.r_[False, (flag[1:] == 0) & (flag[:-1] == 2)]
    supports = [Support.HOOK_1 if n % 2 == 0 else Support.HOOK_2 for n in np.cumsum(switches)]
    frames = _log_frames(log, robot)
    has_imu = ~np.isnan(log["raw_imu_pos"])
    start = int(np.argmax(has_imu))  # the filter starts at the first IMU sample
    ekf = ImuEncoderEkf(robot)
    q1 = [ekf.reset(frames[start], supports[start])[0]]
    for i in range(start + 1, len(frames)):
        u = motor_sign(supports[i]) * float(log["elbow_meas_tau"][i - 1])
        q1.append(ekf.update(frames[i], supports[i], u)[0])
    q1 = np.array(q1)
    logged = log["shoulder_meas_pos"][start:]
    imu = has_imu[start:]
    rms_imu = _wrapped_rms(q1[imu], logged[imu])
    rms_all = _wrapped_rms(q1, logged)
    with capsys.disabled():
        print(
            f"\nBF_pd_5x: RMS(EKF q1 - shoulder_meas_pos) = {rms_imu:.4f} rad where the IMU was "
            f"logged (swings), {rms_all:.4f} rad over all {len(q1)} rows"
        )
    # where the IMU is there the filter follows it within its assumed attitude noise
    assert rms_imu <= EkfNoise().imu_angle_rad
    assert rms_imu > 1e-4, "the filter should smooth, not copy, the IMU"


class _Recording:
    """An estimator wrapper that keeps every tick's input, estimate and ground truth."""

    def __init__(self, inner, sim: SimBackend) -> None:
        self.inner, self.sim = inner, sim
        self.estimates: list[np.ndarray] = []
        self.truth: list[np.ndarray] = []
        self.supports: list[Support] = []
        self.frames: list[SensorFrame] = []
        self.torques_nm: list[float] = []

    def _keep(self, frame, support, torque_nm, x: np.ndarray) -> np.ndarray:
        self.frames.append(frame)
        self.torques_nm.append(torque_nm)
        self.estimates.append(x)
        self.truth.append(self.sim.pinned_state(support))
        self.supports.append(Support(support))
        return x

    def reset(self, frame, support):
        return self._keep(frame, support, 0.0, self.inner.reset(frame, support))

    def update(self, frame, support, torque_nm):
        return self._keep(frame, support, torque_nm, self.inner.update(frame, support, torque_nm))

    def replay(self, estimator) -> np.ndarray:
        """The same frames, supports and torques through another estimator."""
        out = [estimator.reset(self.frames[0], self.supports[0])]
        for frame, support, torque_nm in zip(
            self.frames[1:], self.supports[1:], self.torques_nm[1:], strict=True
        ):
            out.append(estimator.update(frame, support, torque_nm))
        return np.array(out)


def _rms_errors(est: np.ndarray, truth: np.ndarray) -> tuple[float, float]:
    """(q1 RMS, dq1 RMS) against the truth, rad and rad/s."""
    return _wrapped_rms(est[:, 0], truth[:, 0]), float(
        np.sqrt(np.mean((est[:, 2] - truth[:, 2]) ** 2))
    )


def test_ekf_in_the_loop_of_forward_5x(robot, capsys):
    """The runner with the EKF on forward_5x (TVLQR) in MuJoCo with noisy sensors: the
    mission succeeds, and over every tick (swings, releases, catches, support switches) the
    numpy EKF is as accurate as the filterpy reference fed the same frames (the "before" of
    issue 17: q1 3.5 mrad, dq1 0.056 rad/s), and both beat the raw pass-through."""
    mission = load_mission(
        resource_path("trees", "forward_5x.yaml"), params={"controller": "tvlqr"}
    )
    sim = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder), sensors=NOISY, seed=0))
    recording = _Recording(ImuEncoderEkf(robot), sim)
    result = Runner(mission, sim, recording, RobotModel()).run(seed=0)
    assert result.success and result.bars_advanced == 5, result.message
    est, truth = np.array(recording.estimates), np.array(recording.truth)
    assert {Support.HOOK_1, Support.HOOK_2} <= set(recording.supports)
    assert len(est) > 1000
    before = recording.replay(FilterpyEkf(robot))
    raw = recording.replay(ImuPassThrough(robot))
    (q1_after, dq1_after), (q1_before, dq1_before) = (
        _rms_errors(est, truth),
        _rms_errors(before, truth),
    )
    q1_raw, dq1_raw = _rms_errors(raw, truth)
    with capsys.disabled():
        print(
            f"\nforward_5x RMS vs truth: numpy EKF q1 {q1_after * 1e3:.2f} mrad, dq1 "
            f"{dq1_after:.4f} rad/s; filterpy EKF q1 {q1_before * 1e3:.2f} mrad, dq1 "
            f"{dq1_before:.4f} rad/s; pass-through q1 {q1_raw * 1e3:.2f} mrad, dq1 {dq1_raw:.4f}"
        )
    # the same filter: the two differ by round-off only (the closed-form Jacobian agrees
    # with Pinocchio's to 1e-11), not by anything that accumulates over 9000 frames
    np.testing.assert_allclose(est, before, atol=1e-8)
    # the attitude noise is 10 mrad: the filter must average it well below half of that
    assert q1_after <= 0.005
    assert q1_after <= 0.5 * q1_raw
    # the rate error is dominated by the hook rocking in its groove, which the pinned model
    # cannot see; the gyro's 0.03 rad/s plus that rocking, and better than the raw gyro
    assert dq1_after <= 0.08
    assert dq1_after <= 1.05 * dq1_raw
