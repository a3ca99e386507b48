"""Backend wrappers: the forwarding base changes nothing, each perturbation only its own part."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.wrappers import BackendWrapper, DelayedReadings, Impulse, SettleOnClose

START = InitialCondition(fixed_point=FixedPoint.B, support_bar=2)


def _fly(backend, ticks: int = 60) -> np.ndarray:
    backend.reset(START, seed=3)
    readings = []
    for i in range(ticks):
        backend.apply(2.0 if i < 20 else 0.0)
        backend.step()
        readings.append(backend.read().elbow_pos_rad)
    return np.array(readings)


def test_the_forwarding_base_flies_exactly_like_the_bare_backend():
    np.testing.assert_array_equal(_fly(BackendWrapper(SimBackend())), _fly(SimBackend()))


def test_wrappers_stack_and_unwrap_to_the_simulation():
    sim = SimBackend()
    stacked = DelayedReadings(Impulse(SettleOnClose(sim, 0.1), 0.0, (0.0, 0.0)), 2)
    assert stacked.unwrapped is sim
    assert stacked.control_period_s == sim.control_period_s


def test_settle_on_close_hangs_the_robot_at_zero_torque_once():
    """0.5 s at 300 Hz is 150 ticks of zero torque after the mission, then the sim closes."""
    sim = SimBackend(SimConfig())
    backend = SettleOnClose(sim, 0.5)
    backend.reset(START)
    backend.apply(1.0)
    backend.step()
    t_end_s = sim.time_s
    backend.close()
    assert sim.time_s == pytest.approx(t_end_s + 0.5, abs=1e-9)
    assert sim.ground_truth().torque_nm == 0.0
    backend.close()  # a second close does not settle again
    assert sim.time_s == pytest.approx(t_end_s + 0.5, abs=1e-9)


def test_an_impulse_needs_a_simulated_robot_and_a_delay_a_count_of_ticks():
    class Robot:  # any other backend: it has a control period but no MuJoCo data to push
        control_period_s = 1.0 / 300.0

    with pytest.raises(TypeError, match="SimBackend"):
        Impulse(BackendWrapper(Robot()), 0.0, (1.0, 0.0))
    with pytest.raises(ValueError, match="ticks"):
        DelayedReadings(SimBackend(), -1)


def test_a_wrapper_declares_what_it_wraps_delay_and_hooks():
    # the runner reads the actuation delay (for the controllers' prediction) and the hooks
    # (for the swing nodes' bar-clearance shell) off the backend it is given: a perturbation
    # wrapped round a delayed mesh-hook scene must not hide them
    from acromonk_bt.sim.backend import ActuatorConfig
    from acromonk_bt.sim.scene import SceneConfig

    config = SimConfig(scene=SceneConfig.mesh_scene(), actuator=ActuatorConfig(latency_s=0.0033))
    inner = SimBackend(config)
    wrapped = Impulse(DelayedReadings(inner, 1), at_s=1.0, force_yz_n=(0.0, 1.0))
    assert inner.actuation_delay_s > 0.003 - 1e-9  # 0.0033 s rounded to the 0.83 ms substep
    assert wrapped.actuation_delay_s == inner.actuation_delay_s
    assert wrapped.hook_geometry is inner.hook_geometry is config.scene.hook
    assert BackendWrapper(SimBackend()).hook_geometry == SceneConfig().hook
