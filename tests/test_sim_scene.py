"""The MuJoCo scene: built from the URDF, hooks where the paper puts them, bad ladders refused."""

from __future__ import annotations

import itertools
import math

import mujoco
import numpy as np
import pytest

from acromonk_bt.errors import UsageError
from acromonk_bt.hooks import HookGeometry, load_mesh_hooks
from acromonk_bt.identified import load_identified
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import Support
from acromonk_bt.sim.scene import (
    SOLVER_TOLERANCE,
    AddedMass,
    ContactParameters,
    Obstacle,
    Scene,
    SceneConfig,
)


@pytest.fixture(scope="module")
def scene() -> Scene:
    return Scene()


def test_masses_and_inertias_come_from_the_urdf(scene: Scene) -> None:
    m = scene.model
    robot_mass = sum(m.body_mass[m.body(name).id] for name in ("hook_1", "link_2", "hook_2", "imu"))
    assert robot_mass == pytest.approx(scene.robot.total_mass_kg, rel=1e-12)
    assert m.body_mass[m.body("hook_1").id] == pytest.approx(1.0419)
    assert m.dof_damping[scene.dof_adr["elbow"]] == pytest.approx(0.06)
    assert scene.hook_bar_damping_nms_rad == pytest.approx(0.044)
    assert m.actuator_ctrlrange[scene.actuator].tolist() == [-16.0, 16.0]


def test_the_mesh_scene_has_the_identified_joints() -> None:
    """``SceneConfig.mesh_scene``: models/identified.yaml's losses, armature and torque
    scale (the default scene: the URDF's dampings alone, above)."""
    joints = load_identified().joints
    scene = Scene(SceneConfig.mesh_scene())
    m, elbow = scene.model, scene.dof_adr["elbow"]
    assert m.dof_damping[elbow] == pytest.approx(joints.elbow_viscous_nms_rad)
    assert m.dof_armature[elbow] == pytest.approx(joints.elbow_armature_kg_m2)
    assert m.dof_frictionloss[elbow] == pytest.approx(joints.elbow_coulomb_nm)
    assert m.actuator_gear[scene.actuator][0] == pytest.approx(joints.elbow_torque_scale)
    assert scene.hook_bar_damping_nms_rad == pytest.approx(joints.hook_bar_viscous_nms_rad)
    assert scene.config.contact.seat_tolerance_m == pytest.approx(0.005)


def test_the_mesh_scene_s_hooks_are_the_shipped_mesh_capsules(scene: Scene) -> None:
    """Every capsule of models/hooks.yaml in its hook body (hook_2's turned by pi), the
    groove's with the groove friction; the default scene: the hand-made chain."""
    shipped = load_mesh_hooks()
    mesh = Scene(SceneConfig.mesh_scene())
    m = mesh.model
    for hook, sign in ((Support.HOOK_1, 1.0), (Support.HOOK_2, -1.0)):
        capsules = shipped.hook(hook.value).capsules
        geoms = [m.geom(f"{hook.value}_hook_{i}") for i in range(len(capsules))]
        assert len(mesh.hook_geoms[hook]) == len(capsules) + 1  # and the arm
        for capsule, geom in zip(capsules, geoms, strict=True):
            assert geom.size[0] == pytest.approx(capsule.radius_m)
            centre = sign * (np.asarray(capsule.a_df) + np.asarray(capsule.b_df)) / 2.0
            np.testing.assert_allclose(geom.pos[1:], centre, atol=1e-9)
            groove = mesh.config.contact.groove_friction
            assert (geom.friction[0] == pytest.approx(groove)) == capsule.groove
    assert len(scene.hook_geoms[Support.HOOK_1]) == HookGeometry().n_arc_capsules + 3


def test_the_bars_are_the_stick_mesh_s_and_the_mesh_hooks_rest_on_their_lips(
    scene: Scene,
) -> None:
    """The ladder's bars are the authors' stick mesh's radius (12 mm, recorded in the hook
    file it was fitted with); the mesh hooks rest on them 1.19 mm down the arm (the 11.3 mm
    groove is under the bar), the hand-made hooks' groove fits them."""
    assert Ladder.uniform().radius_m == pytest.approx(load_mesh_hooks().bar_radius_m, abs=1e-6)
    mesh = Scene(SceneConfig.mesh_scene())
    for hook in (Support.HOOK_1, Support.HOOK_2):
        assert mesh.seat_d_m[hook] == pytest.approx(0.00119, abs=0.0001)
        assert scene.seat_d_m[hook] == 0.0


@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_pinned_state_round_trips_and_matches_kinematics(scene: Scene, support: Support) -> None:
    rng = np.random.default_rng(1)
    d = scene.new_data()
    pinned = scene.robot.pinned(support)
    bar = scene.ladder.bar_yz(2)
    for _ in range(20):
        x = np.concatenate([rng.uniform(-2.0, 2.0, 2), rng.uniform(-3.0, 3.0, 2)])
        scene.set_pinned_state(d, x, support, bar)
        np.testing.assert_allclose(scene.pinned_state(d, support), x, atol=1e-12)
        np.testing.assert_allclose(scene.groove_yz(d, support), bar, atol=1e-12)
        swing = scene.groove_yz(d, support.other)
        np.testing.assert_allclose(
            swing, bar + pinned.frame_position(support.other.value, x[:2]), atol=1e-9
        )
        imu = d.site_xpos[scene.imu_site][1:3]
        np.testing.assert_allclose(imu, bar + pinned.frame_position("imu", x[:2]), atol=1e-9)


def test_hook_matches_the_paper_shape() -> None:
    hook = HookGeometry()
    line = hook.centreline_df(0.012, np.array([0.06, -0.02]))
    arc = line[: hook.n_arc_capsules + 1]
    # the arc hugs the bar: capsule centres 12 + 0.5 + 4 mm from the groove centre
    np.testing.assert_allclose(np.linalg.norm(arc, axis=1), 0.0165, atol=1e-12)
    incline = line[hook.n_arc_capsules + 1] - arc[-1]
    angle = math.degrees(math.atan2(-incline[1], incline[0]))
    assert angle == pytest.approx(20.0)
    assert np.linalg.norm(line[hook.n_arc_capsules + 1]) == pytest.approx(0.035)
    # the tip wraps over the top (-d) to the mouth side (+f); the leg is off-centre (-f)
    assert arc[0][1] > 0.0 and arc[0][0] < 0.0
    assert line[-1][1] == pytest.approx(-0.02)


def test_only_robot_against_world_collides(scene: Scene) -> None:
    m = scene.model
    robot = [g for hook in scene.hook_geoms.values() for g in hook]
    for a in robot:
        for b in robot:
            assert not (m.geom_contype[a] & m.geom_conaffinity[b])
        for bar in scene.bar_geoms:
            assert m.geom_contype[a] & m.geom_conaffinity[bar]
    for a in scene.bar_geoms:
        for b in scene.bar_geoms:
            assert not (m.geom_contype[a] & m.geom_conaffinity[b])
    assert m.geom_margin[robot].max() == 0.0
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


@pytest.mark.parametrize(
    "positions",
    [(0.0, 0.22, 0.80), (0.0, 0.58), (0.0, 0.3, 0.75, 1.0, 1.45)],
)
def test_irregular_ladders_in_the_paper_range_build(positions: tuple[float, ...]) -> None:
    scene = Scene(SceneConfig(ladder=Ladder(positions)))
    assert len(scene.bar_geoms) == len(positions)
    ys = [scene.model.geom_pos[g][1] for g in scene.bar_geoms]
    np.testing.assert_allclose(ys, positions)


@pytest.mark.parametrize(
    ("make", "names"),
    [
        (lambda: Ladder((0.0, 0.02)), "0.020 m"),  # overlapping bars
        (lambda: Ladder((0.0, 0.34, 0.30)), "0.300 m"),  # out of order
        (lambda: Ladder((0.0, 0.34), radius_m=0.0), "radius 0.0 m"),
        (lambda: Ladder((0.0, 0.34), radius_m=-0.01), "radius -0.01 m"),
        (lambda: Scene(SceneConfig(ladder=Ladder((0.0, 0.70)))), "0.700 m apart"),
    ],
)
def test_bad_ladders_are_refused_in_one_line(make, names: str) -> None:
    with pytest.raises(UsageError) as error:
        make()
    message = str(error.value)
    assert names in message
    assert "\n" not in message
    assert "hint" in message


def test_obstacle_and_added_mass() -> None:
    box = Obstacle(centre_y_m=0.34, size_m=(0.13, 0.08, 0.28), mass_kg=0.16)
    payload = AddedMass(arm=Support.HOOK_2, mass_kg=0.2, distance_m=0.15)
    scene = Scene(SceneConfig(obstacles=(box,), added_masses=(payload,)))
    m = scene.model
    assert m.body_mass[m.body("obstacle_0").id] == pytest.approx(0.16)
    robot = [m.body(n).id for n in ("hook_1", "link_2", "hook_2", "imu")]
    subtree = m.body_subtreemass[m.body("hook_1").id]
    assert subtree == pytest.approx(sum(m.body_mass[robot]) + 0.2)
    d = scene.new_data()
    mujoco.mj_forward(m, d)
    bottom = d.xpos[m.body("obstacle_0").id][2] - 0.14
    assert bottom == pytest.approx(-0.75)


@pytest.mark.parametrize("arm", [Support.HOOK_1, Support.HOOK_2])
def test_added_mass_sits_where_it_is_asked(arm) -> None:
    """Its centre of mass is ``distance_m`` from the arm's groove (MjSpec's unset ipos would
    put it at twice the body position)."""
    scene = Scene(SceneConfig(added_masses=(AddedMass(arm=arm, mass_kg=0.2, distance_m=0.15),)))
    m = scene.model
    d = scene.new_data()
    mujoco.mj_forward(m, d)
    com = d.xipos[m.body(f"added_mass_{arm.value}_0.150").id][1:3]
    assert np.linalg.norm(com - scene.groove_yz(d, arm)) == pytest.approx(0.15, abs=1e-6)


def test_the_loose_box_stands_still_on_the_floor() -> None:
    """The paper's 160 g cardboard box, left alone for 1 s, stays where it was put."""
    box = Obstacle(centre_y_m=0.34, size_m=(0.13, 0.08, 0.28), mass_kg=0.16)
    scene = Scene(SceneConfig(obstacles=(box,)))
    m = scene.model
    d = scene.new_data()
    mujoco.mj_forward(m, d)
    body = m.body("obstacle_0").id
    start = d.xpos[body].copy()
    for _ in range(int(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
    assert np.linalg.norm(d.xpos[body] - start) < 0.002  # m
    assert np.linalg.norm(d.cvel[body]) < 0.01


def test_the_contact_solver_converges_so_releases_agree() -> None:
    """10 s of double support at 100x the solver's tolerance and at its tolerance end within
    1e-9 rad: the scene's physics is the converged solution, not where a MuJoCo release's
    termination test happens to stop (4.0.1 and 4.1.0 drifted 1e-4 rad apart at the default
    1e-8; docs/mujoco-versions.md)."""
    scene = Scene()
    assert scene.model.opt.tolerance == SOLVER_TOLERANCE
    ends = []
    for tolerance in (SOLVER_TOLERANCE, 1e-2 * SOLVER_TOLERANCE):
        scene.model.opt.tolerance = tolerance
        d = scene.new_data()
        q_b = scene.robot.pinned(Support.HOOK_1).inverse_kinematics(np.array([-0.34, 0.0]))
        scene.set_pinned_state(
            d, np.array([*q_b, 0.0, 0.0]), Support.HOOK_1, scene.ladder.bar_yz(2)
        )
        most_iterations = 0
        for _ in range(round(10.0 / scene.model.opt.timestep)):
            mujoco.mj_step(scene.model, d)
            most_iterations = max(most_iterations, int(d.solver_niter[0]))
        assert most_iterations < scene.model.opt.iterations  # stopped converged, not capped
        ends.append(scene.pinned_state(d, Support.HOOK_1))
    np.testing.assert_allclose(ends[0], ends[1], atol=1e-9)


@pytest.mark.parametrize("wide_tolerance", [False, True])
def test_seated_bars_is_the_nearest_bar_within_the_tolerance(
    scene: Scene, wide_tolerance: bool
) -> None:
    """The backend's one-pass seat check against a search over every bar: grooves on, near
    and just outside each bar's tolerance circle, midway between bars and past the ends;
    also with a tolerance wider than half the bars' spacing (0.2 m at 0.34 m), where a
    groove can be within it of two bars and the nearer one counts."""
    if wide_tolerance:
        scene = Scene(SceneConfig(contact=ContactParameters(seat_tolerance_m=0.2)))
    rng = np.random.default_rng(3)
    d = scene.new_data()
    ladder, tolerance = scene.ladder, scene.config.contact.seat_tolerance_m
    bars = [ladder.bar_yz(i) for i in range(ladder.n_bars)]
    midways = [(a + b) / 2 for a, b in itertools.pairwise(bars)]
    centres = [*bars, *midways]
    centres += [bars[0] - [0.2, 0.0], bars[-1] + [0.2, 0.0]]
    sites = [scene.groove_site[hook] for hook in (Support.HOOK_1, Support.HOOK_2)]
    for _ in range(400):
        for site in sites:
            centre = centres[rng.integers(len(centres))]
            radius = tolerance * rng.choice([0.0, 0.5, 0.999, 1.001, 2.0])
            angle = rng.uniform(0.0, 2.0 * math.pi)
            d.site_xpos[site, 1:] = centre + radius * np.array([math.cos(angle), math.sin(angle)])
        expected = []
        for site in sites:
            distances = [math.dist(d.site_xpos[site, 1:], bar) for bar in bars]
            nearest = int(np.argmin(distances))
            expected.append(nearest if distances[nearest] < tolerance else None)
        assert scene.seated_bars(d) == tuple(expected)
        assert scene.seated_bars(d) == tuple(
            scene.seated_bar(d, hook) for hook in (Support.HOOK_1, Support.HOOK_2)
        )
