"""The gearbox-play option of the scene (``SceneConfig.gearbox``): off by default, and when
on the rotor carries the armature and the encoder and turns the link through its play and
spring (docs/fidelity.md, Test 4, the gearbox-play study)."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.errors import UsageError
from acromonk_bt.identified import load_identified
from acromonk_bt.model import ELBOW_JOINT, Support
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import ROTOR_JOINT, GearboxPlay, Scene, SceneConfig
from acromonk_bt.sim.sensors import SensorConfig

PLAY = GearboxPlay(play_rad=0.02, stiffness_nm_rad=1000.0, damping_nms_rad=0.05)


@pytest.mark.parametrize(
    "config", [SceneConfig(), SceneConfig.mesh_scene()], ids=["default", "mesh"]
)
def test_without_the_option_the_rotor_is_the_link(config: SceneConfig) -> None:
    """No rotor body, no tendon, the actuator on the elbow and the encoder reading it:
    the scenes the missions fly are the ones they were before the option existed."""
    scene = Scene(config)
    m = scene.model
    assert config.gearbox is None
    assert (m.nq, m.nv, m.ntendon, m.nbody) == (4, 4, 0, 6)
    assert scene.encoder_joint == ELBOW_JOINT
    assert int(m.actuator_trnid[scene.actuator, 0]) == m.joint(ELBOW_JOINT).id


def test_the_rotor_carries_the_armature_and_the_actuator() -> None:
    scene = Scene(SceneConfig.mesh_scene(gearbox=PLAY))
    m, joints = scene.model, load_identified().joints
    rotor, elbow = scene.dof_adr[ROTOR_JOINT], scene.dof_adr[ELBOW_JOINT]
    assert m.dof_armature[rotor] == pytest.approx(joints.elbow_armature_kg_m2)
    assert m.dof_armature[elbow] == 0.0
    assert int(m.actuator_trnid[scene.actuator, 0]) == m.joint(ROTOR_JOINT).id
    assert m.actuator_gear[scene.actuator, 0] == pytest.approx(joints.elbow_torque_scale)
    assert m.tendon_lengthspring[0].tolist() == pytest.approx([-0.01, 0.01])
    assert scene.encoder_joint == ROTOR_JOINT


def test_a_held_torque_winds_the_spring_beyond_the_play() -> None:
    """In F (both hooks on bars, the chain rigid) a 0.5 N m motor torque, well inside what
    the grooves hold (the lips are reached at 2.0 N m, hook_statics), turns the encoder
    ahead of the link by half the play plus torque / stiffness, to 5 % (the links settle
    within the contacts' 1-5 mm; 0.5 s is ~20 of the rotor's spring periods)."""
    backend = SimBackend(
        SimConfig(scene=SceneConfig.mesh_scene(gearbox=PLAY), sensors=SensorConfig())
    )
    frame = backend.reset(InitialCondition(FixedPoint.F, support_bar=1, support=Support.HOOK_1))
    assert frame.elbow_pos_rad == pytest.approx(backend.ground_truth().qpos[3], abs=1e-12)
    for _ in range(500):
        backend.apply(0.5)
        backend.step()
    frame = backend.read()
    twist = frame.elbow_pos_rad - backend.ground_truth().qpos[3]
    scale = load_identified().joints.elbow_torque_scale
    expected = PLAY.play_rad / 2 + 0.5 * scale / PLAY.stiffness_nm_rad
    assert twist == pytest.approx(expected, rel=0.05)


def test_the_encoder_turns_first_at_a_release() -> None:
    """BR's +2.5 N m from rest in B: the rotor crosses its half play (10 mrad) within 20 ms
    while link 2 (the IMU's arm), which no torque reaches before that, stays within a
    third of the encoder's turn (the robot's encoder turns 4-20 mrad in 20 ms, its IMU arm
    less than a third of that, tests/test_fidelity.py)."""
    backend = SimBackend(
        SimConfig(scene=SceneConfig.mesh_scene(gearbox=PLAY), sensors=SensorConfig())
    )
    start = backend.reset(InitialCondition(FixedPoint.B, support_bar=1, support=Support.HOOK_1))
    link_start = backend.pinned_state(Support.HOOK_1)
    for _ in range(20):
        backend.apply(2.5)
        backend.step()
        encoder = backend.read().elbow_pos_rad - start.elbow_pos_rad
        if encoder - (backend.ground_truth().qpos[3] - link_start[1]) >= PLAY.play_rad / 2:
            break
    else:
        pytest.fail("the rotor did not cross its play within 20 ms")
    x = backend.pinned_state(Support.HOOK_1)
    imu_arm = (x[0] + x[1]) - (link_start[0] + link_start[1])
    assert abs(imu_arm) < encoder / 3.0


@pytest.mark.parametrize(
    "make",
    [
        lambda: GearboxPlay(-0.01, 1000.0),
        lambda: GearboxPlay(0.01, 0.0),
        lambda: GearboxPlay(0.01, 1000.0, -1.0),
        lambda: SceneConfig(gearbox=PLAY),  # no armature to carry: the rotor would be massless
    ],
    ids=["negative play", "no stiffness", "negative damping", "no joints"],
)
def test_bad_gearboxes_are_refused_in_one_line(make) -> None:
    with pytest.raises(UsageError) as error:
        make()
    assert "\n" not in str(error.value)


def test_the_rotor_starts_with_the_link() -> None:
    scene = Scene(SceneConfig.mesh_scene(gearbox=PLAY))
    data = scene.new_data()
    scene.set_pinned_state(data, np.array([-0.5, -1.9, 0.3, 1.2]), Support.HOOK_1, np.zeros(2))
    a, v = scene.qpos_adr, scene.dof_adr
    assert data.qpos[a[ROTOR_JOINT]] == data.qpos[a[ELBOW_JOINT]] == -1.9
    assert data.qvel[v[ROTOR_JOINT]] == data.qvel[v[ELBOW_JOINT]] == 1.2
