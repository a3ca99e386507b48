"""The identified joint parameters: one file, each value with its source."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.cli import main
from acromonk_bt.errors import UsageError
from acromonk_bt.identified import (
    ArmInertials,
    JointParameters,
    SensorParameters,
    load_identified,
    write_identified,
)


def test_the_shipped_file_loads_and_names_where_each_value_comes_from():
    shipped = load_identified()
    assert shipped.joints != JointParameters.urdf()
    for name, source in shipped.sources.items():
        assert "BF_pd_5x" in source, name
    # the rotor inertia at the output: the fit lands near the ~0.006 kg m^2 of issue 15
    assert 0.003 < shipped.joints.elbow_armature_kg_m2 < 0.01


def test_written_parameters_read_back(tmp_path):
    joints = JointParameters(0.05, 0.07, 0.004, 0.02, 0.95)
    sources = {name: f"measured: {name}" for name in joints.as_dict()}
    write_identified(tmp_path / "p.yaml", joints, sources)
    back = load_identified(tmp_path / "p.yaml")
    assert back.joints == joints and back.sources == sources


def test_the_encoder_zero_maps_true_states_to_logged_ones_and_back(tmp_path):
    """logged q2 = true q2 + offset, logged q1 = true q1 - offset (q1 is the IMU's link-2
    angle less the logged q2), rates unchanged; written and read back with its source."""
    sensors = SensorParameters(elbow_encoder_offset_rad=0.025)
    x = np.array([[-0.5, -2.0, 0.3, 1.4]])
    np.testing.assert_allclose(sensors.logged(x), [[-0.525, -1.975, 0.3, 1.4]])
    np.testing.assert_allclose(sensors.true(sensors.logged(x)), x)
    joints = JointParameters()
    sources = {name: "URDF" for name in joints.as_dict()}
    write_identified(
        tmp_path / "p.yaml", joints, sources, sensors, {"elbow_encoder_offset_rad": "B"}
    )
    back = load_identified(tmp_path / "p.yaml")
    assert back.sensors == sensors and back.sensor_sources == {"elbow_encoder_offset_rad": "B"}
    assert load_identified().sensors.elbow_encoder_offset_rad == pytest.approx(0.025, abs=0.005)


def test_a_missing_key_keeps_the_urdf_value_and_says_so(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(
        "joints:\n  elbow_armature_kg_m2: {value: 0.005, source: qdd100 datasheet}\n",
        encoding="utf-8",
    )
    loaded = load_identified(path)
    assert loaded.joints == JointParameters(elbow_armature_kg_m2=0.005)
    assert loaded.sources["elbow_viscous_nms_rad"].startswith("URDF")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("joints:\n  elbow_inertia: {value: 1, source: x}\n", "unknown key joints.elbow_inertia"),
        ("joints:\n  elbow_coulomb_nm: 0.1\n", "joints.elbow_coulomb_nm must be"),
        ("joints:\n  elbow_coulomb_nm: {value: fast, source: x}\n", "is not a number"),
        ("joints:\n  elbow_coulomb_nm: {value: -0.1, source: x}\n", "elbow_coulomb_nm = -0.1"),
        ("- a list\n", "no 'joints' mapping"),
        ("joints: {}\nsensors:\n  imu_offset: {value: 1, source: x}\n", "unknown key sensors.imu"),
        (
            "joints: {}\nsensors:\n  elbow_encoder_offset_rad: {value: 2, source: x}\n",
            "elbow_encoder_offset_rad = 2.0",
        ),
        ("joints: {}\ninertial: {arms: {}}\n", "'inertial' must have 'arms' and 'joints'"),
        ("joints: {}\ninertial: {arms: {}, joints: {}}\n", "missing key arms.arm1_inertia_kg_m2"),
    ],
)
def test_bad_files_are_one_line_errors_naming_the_key(tmp_path, text, message):
    path = tmp_path / "p.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(UsageError, match=message) as error:
        load_identified(path)
    assert str(path) in str(error.value) and "\n" not in str(error.value)


def test_bench_refuses_a_bad_parameter_file_with_exit_2(tmp_path, capsys):
    path = tmp_path / "p.yaml"
    path.write_text("joints:\n  nope: {value: 1, source: x}\n", encoding="utf-8")
    assert main(["bench", "--scene-params", str(path), "--scenarios", "nominal_bf"]) == 2
    assert "unknown key joints.nope" in capsys.readouterr().err


def test_the_shipped_inertial_option_is_physical_and_says_where_it_comes_from():
    """The regression's arms and joints (an option beside the default joints): each value
    names its fit, the total mass is the URDF's (the scale's choice), the armature is the
    qdd100's size."""
    shipped = load_identified()
    assert shipped.inertial is not None and shipped.inertial_joints is not None
    for name, source in shipped.inertial_sources.items():
        assert "base-parameters" in source, name
    total = shipped.inertial.arm1_mass_kg + shipped.inertial.arm2_mass_kg
    assert total == pytest.approx(1.673, abs=0.001)
    assert 0.003 < shipped.inertial_joints.elbow_armature_kg_m2 < 0.01


def test_an_unphysical_arm_is_refused_in_one_line(tmp_path):
    """J m < |m c|^2 is an inertia about the centre of mass below zero."""
    with pytest.raises(UsageError, match="J m >= "):
        ArmInertials(1.0, 0.3, 0.0, 0.05, 0.6, 0.08, 0.0, 0.014)
