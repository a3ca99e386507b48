"""SimBackend: the Backend protocol, the actuator, the sensors and determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from acromonk_bt.backend import Backend, FixedPoint, InitialCondition, SensorFrame
from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support
from acromonk_bt.sim.backend import ActuatorConfig, SimBackend, SimConfig
from acromonk_bt.sim.sensors import ChannelNoise, SensorConfig, SensorSuite

HANG = InitialCondition(fixed_point=FixedPoint.Z, support_bar=2)


def _hang_from_elbow_bent(backend: SimBackend) -> None:
    backend.reset(InitialCondition(fixed_point=None, support_bar=2, x=(0.0, 0.5, 0.0, 0.0)))


def test_is_a_backend_with_the_paper_rates() -> None:
    backend: Backend = SimBackend()
    assert backend.control_period_s == pytest.approx(1.0 / 300.0)
    assert isinstance(backend, SimBackend)
    assert backend.substeps == 4
    assert backend.model.opt.timestep == pytest.approx(1.0 / 1200.0)  # >= 1 kHz physics
    frame = backend.reset(HANG)
    assert isinstance(frame, SensorFrame) and frame.time_s == 0.0
    backend.step()
    assert backend.read().time_s == pytest.approx(1.0 / 300.0)
    backend.close()
    backend.close()
    with pytest.raises(RuntimeError):
        backend.step()
    backend.reset(HANG)
    backend.step()


@pytest.mark.parametrize(
    "sensors",
    [SensorConfig(), None, SensorConfig(imu_gyro_rad_s=ChannelNoise(std=0.03, rate_hz=100.0))],
    ids=["ideal", "realistic", "gyro held at 100 Hz"],
)
def test_frames_are_whole_sensor_frames_of_floats(sensors: SensorConfig | None) -> None:
    """Every field there (the sensors make frames without the class's defaults), the IMU's
    vectors tuples of floats as the robot's backend makes them, the motor healthy."""
    backend = SimBackend(SimConfig() if sensors is None else SimConfig(sensors=sensors))
    frames = [backend.reset(HANG)]
    for _ in range(3):
        backend.step()
        frames.append(backend.read())
    for frame in frames:
        assert type(frame) is SensorFrame and len(frame) == len(SensorFrame._fields)
        assert frame == SensorFrame(*frame[:7])  # the defaults: motor_fault 0, valid
        for vector, size in ((frame.imu_gyro_rad_s, 3), (frame.imu_accel_m_s2, 3)):
            assert type(vector) is tuple and len(vector) == size
        assert type(frame.imu_attitude_wxyz) is tuple and len(frame.imu_attitude_wxyz) == 4
        values = [*frame[:4], *frame.imu_gyro_rad_s, *frame.imu_accel_m_s2]
        assert all(type(v) is float for v in [*values, *frame.imu_attitude_wxyz])


def test_sensors_read_the_motor_convention_and_the_imu() -> None:
    backend = SimBackend(SimConfig(sensors=SensorConfig()))  # ideal sensors
    _hang_from_elbow_bent(backend)
    for _ in range(300):
        backend.step()
    frame = backend.read()
    gt = backend.ground_truth()
    assert frame.elbow_pos_rad == pytest.approx(gt.qpos[3])
    assert frame.elbow_vel_rad_s == pytest.approx(gt.qvel[3])
    # hanging from hook_2 the pinned q2 is minus the encoder angle
    assert backend.pinned_state(Support.HOOK_2)[1] == pytest.approx(-frame.elbow_pos_rad)
    # the gyro's magnitude is link_2's absolute rate (planar: all about x), sampled one
    # physics step (0.83 ms) before the encoder
    rate = abs(gt.qvel[2] + gt.qvel[3])
    assert np.linalg.norm(frame.imu_gyro_rad_s) == pytest.approx(rate, abs=0.02)
    # at (near) rest the accelerometer reads 1 g
    assert np.linalg.norm(frame.imu_accel_m_s2) == pytest.approx(9.81, abs=0.3)
    assert np.linalg.norm(frame.imu_attitude_wxyz) == pytest.approx(1.0)


def test_torque_is_saturated_lagged_and_delayed() -> None:
    ideal = SensorConfig()
    backend = SimBackend(SimConfig(actuator=ActuatorConfig(time_constant_s=0.01), sensors=ideal))
    backend.reset(HANG)
    backend.apply(30.0)  # beyond the qdd100's 16 N m peak
    for _ in range(3):  # 10 ms = one time constant
        backend.step()
    # the torque estimate is sampled at the start of the last physics step
    sampled_s = 3 * backend.control_period_s - backend.model.opt.timestep
    expected = 16.0 * (1 - math.exp(-sampled_s / 0.01))
    assert backend.read().elbow_torque_nm == pytest.approx(expected, rel=0.01)
    for _ in range(30):
        backend.step()
    assert backend.read().elbow_torque_nm == pytest.approx(16.0, rel=1e-3)

    delayed = SimBackend(SimConfig(actuator=ActuatorConfig(latency_s=0.005), sensors=ideal))
    delayed.reset(HANG)
    delayed.apply(1.0)
    delayed.step()
    assert delayed.read().elbow_torque_nm == 0.0  # 3.3 ms < 5 ms latency
    delayed.step()
    assert delayed.read().elbow_torque_nm == pytest.approx(1.0)


def test_sensor_noise_bias_and_rate() -> None:
    sensors = SensorConfig(
        elbow_pos_rad=ChannelNoise(std=0.01, bias=0.05),
        imu_gyro_rad_s=ChannelNoise(rate_hz=100.0),
    )
    backend = SimBackend(SimConfig(sensors=sensors))
    backend.reset(HANG, seed=4)
    errors, gyro_changes, last_gyro = [], 0, None
    backend.apply(1.0)
    for _ in range(300):
        backend.step()
        frame = backend.read()
        errors.append(frame.elbow_pos_rad - backend.ground_truth().qpos[3])
        if last_gyro is not None and not np.array_equal(frame.imu_gyro_rad_s, last_gyro):
            gyro_changes += 1
        last_gyro = frame.imu_gyro_rad_s
    assert np.mean(errors) == pytest.approx(0.05, abs=0.003)
    assert np.std(errors) == pytest.approx(0.01, rel=0.15)
    assert 98 <= gyro_changes <= 101  # 100 Hz for 1 s, held between samples


def test_deterministic_per_seed() -> None:
    noisy = SimConfig(
        actuator=ActuatorConfig(torque_noise_std_nm=0.2),
        sensors=SensorConfig(elbow_vel_rad_s=ChannelNoise(std=0.05)),
    )

    def run(seed: int) -> np.ndarray:
        backend = SimBackend(noisy)
        backend.reset(InitialCondition(fixed_point=FixedPoint.B, support_bar=2), seed=seed)
        readings = []
        for i in range(150):
            backend.apply(2.5 if i < 30 else 0.0)
            backend.step()
            readings.append(backend.read().elbow_vel_rad_s)
        return np.concatenate([readings, backend.ground_truth().qpos])

    np.testing.assert_array_equal(run(1), run(1))
    assert not np.array_equal(run(1), run(2))


def test_ground_truth_reports_hooks_on_bars() -> None:
    backend = SimBackend()
    backend.reset(InitialCondition(fixed_point=FixedPoint.F, support_bar=1))
    for _ in range(60):
        backend.step()
    gt = backend.ground_truth()
    assert gt.seated_bar == {Support.HOOK_1: 1, Support.HOOK_2: 2}
    assert gt.touching_bars == {Support.HOOK_1: (1,), Support.HOOK_2: (2,)}
    weight_n = backend.scene.robot.total_mass_kg * 9.81
    total = gt.bar_force_n[Support.HOOK_1] + gt.bar_force_n[Support.HOOK_2]
    assert weight_n <= total < 1.5 * weight_n  # the V-shape adds horizontal pull
    assert gt.support is Support.HOOK_1


@pytest.mark.parametrize(
    "initial",
    [
        InitialCondition(fixed_point=FixedPoint.B, support_bar=0),
        InitialCondition(fixed_point=FixedPoint.F, support_bar=5),
        InitialCondition(fixed_point=FixedPoint.Z, support_bar=6),
    ],
)
def test_initial_conditions_off_the_ladder_are_refused(initial: InitialCondition) -> None:
    with pytest.raises(UsageError, match="bar"):
        SimBackend().reset(initial)


def test_control_rate_above_physics_rate_is_refused() -> None:
    with pytest.raises(UsageError, match="control rate 5000"):
        SimConfig(control_rate_hz=5000.0)


def test_default_sensors_are_noisy_so_seeds_differ() -> None:
    """A plain SimConfig reads like the robot (realistic_sensors); SensorConfig() is ideal."""
    readings = []
    for seed in (0, 0, 1):
        backend = SimBackend(SimConfig(seed=seed))
        backend.reset(HANG)
        backend.step()
        readings.append(backend.read().elbow_pos_rad)
    assert readings[0] == readings[1] != readings[2]
    truth = backend.pinned_state(Support.HOOK_1)[1]
    assert 0.0 < abs(readings[2] - truth) < 5 * 0.002


def test_noise_is_one_normal_draw_per_noisy_value_in_channel_order() -> None:
    """The batched draw gives what one ``rng.normal(0, std, size)`` per channel gave (the
    sensors before issue 17), value for value: elbow angle, rate, torque, gyro (3), accel
    (3), then the attitude's turn about x; an ideal channel draws nothing."""
    sensors = SensorConfig(
        elbow_pos_rad=ChannelNoise(std=0.002, bias=0.01),
        elbow_torque_nm=ChannelNoise(std=0.05),
        imu_gyro_rad_s=ChannelNoise(std=0.03),
        imu_attitude_rad=ChannelNoise(std=0.01),
    )
    noisy = SimBackend(SimConfig(sensors=sensors, seed=4))
    ideal = SimBackend(SimConfig(sensors=SensorConfig(), seed=4))
    start = InitialCondition(fixed_point=None, support_bar=2, x=(0.4, 0.3, 0.0, 0.0))
    rng = np.random.default_rng(4)

    def check(got: SensorFrame, true: SensorFrame) -> None:
        assert got.elbow_pos_rad == true.elbow_pos_rad + (0.01 + rng.normal(0.0, 0.002, 1)[0])
        assert got.elbow_vel_rad_s == true.elbow_vel_rad_s
        assert got.elbow_torque_nm == true.elbow_torque_nm + (0.0 + rng.normal(0.0, 0.05, 1)[0])
        np.testing.assert_array_equal(
            got.imu_gyro_rad_s, true.imu_gyro_rad_s + (0.0 + rng.normal(0.0, 0.03, 3))
        )
        np.testing.assert_array_equal(got.imu_accel_m_s2, true.imu_accel_m_s2)
        half = 0.5 * (0.0 + rng.normal(0.0, 0.01, 1)[0])
        w, x, y, z = true.imu_attitude_wxyz
        c, s = math.cos(half), math.sin(half)
        turned = [c * w - s * x, c * x + s * w, c * y - s * z, c * z + s * y]
        np.testing.assert_allclose(got.imu_attitude_wxyz, turned, rtol=0, atol=1e-15)

    check(noisy.reset(start), ideal.reset(start))
    for k in range(50):
        for backend in (noisy, ideal):
            backend.apply(math.sin(0.1 * k))
            backend.step()
        check(noisy.read(), ideal.read())


def test_noise_drawn_ahead_in_blocks_is_the_per_tick_stream() -> None:
    """The backend's sensors draw 300 ticks of noise per call (nothing else uses its
    generator); a suite drawing one tick at a time from the same seed, reading the same
    state, gives the same frames, bit for bit, across block boundaries and a reset."""
    backend = SimBackend(SimConfig(seed=3))
    scene = backend.scene
    per_tick = SensorSuite(
        backend.model,
        backend.config.sensors,
        scene.qpos_adr["elbow"],
        scene.dof_adr["elbow"],
        scene.actuator,
    )
    start = InitialCondition(fixed_point=None, support_bar=2, x=(0.4, 0.3, 0.0, 0.0))
    for seed in (3, 8):
        rng = np.random.default_rng(seed)
        per_tick.reset()
        frames = [(backend.reset(start, seed), per_tick.read(backend.data, rng))]
        for k in range(700):
            backend.apply(math.sin(0.02 * k))
            backend.step()
            frames.append((backend.read(), per_tick.read(backend.data, rng)))
        for got, expected in frames:
            assert got.elbow_pos_rad == expected.elbow_pos_rad
            assert got.elbow_vel_rad_s == expected.elbow_vel_rad_s
            assert got.elbow_torque_nm == expected.elbow_torque_nm
            np.testing.assert_array_equal(got.imu_gyro_rad_s, expected.imu_gyro_rad_s)
            np.testing.assert_array_equal(got.imu_accel_m_s2, expected.imu_accel_m_s2)
            np.testing.assert_array_equal(got.imu_attitude_wxyz, expected.imu_attitude_wxyz)


def test_torque_noise_shares_the_generator_tick_by_tick() -> None:
    """With torque noise the generator serves the sensors and the actuator in turn, one tick
    at a time: the reset's 10 sensor values, then per step the torque's, then 10 more."""
    config = SimConfig(actuator=ActuatorConfig(torque_noise_std_nm=0.1), seed=5)
    backend = SimBackend(config)
    backend.reset(HANG)
    rng = np.random.default_rng(5)
    rng.standard_normal(10)  # the reset's frame (realistic_sensors: 10 noisy values)
    for k in range(400):
        command = math.sin(0.02 * k)
        backend.apply(command)
        backend.step()
        noise = 0.0 + 0.1 * rng.standard_normal()
        assert backend.data.ctrl[backend.scene.actuator] == command + noise
        rng.standard_normal(10)
