"""The hooks' profiles from the authors' meshes, and the capsules fitted to them."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("stl", reason="numpy-stl is not installed (acromonk model hooks needs it)")
pytest.importorskip("shapely", reason="shapely is not installed (acromonk model hooks needs it)")

from shapely.geometry import Point

from acromonk_bt.cli import main
from acromonk_bt.hooks import load_mesh_hooks
from acromonk_bt.model import Support
from acromonk_bt.sim import hook_profile as hp


@pytest.fixture(scope="module")
def meshes(upstream_dir):
    return upstream_dir / "models" / "meshes"


@pytest.fixture(scope="module")
def profiles(meshes):
    return {hook: hp.hook_profile(meshes, hook) for hook in Support}


def test_both_hooks_placed_as_the_mjcf_does_have_one_shape(profiles):
    """hook_1 (one mesh on the motor arm) and hook_2 (three parts on link_2), each in its own
    body frame turned to the canonical one, are the same hook to 0.1 mm: the placement and
    the frames agree."""
    one, two = profiles[Support.HOOK_1], profiles[Support.HOOK_2]
    assert one.hausdorff_distance(two) < 1e-4


def test_the_groove_seats_the_bar_of_the_stick_mesh(meshes, profiles):
    """The bar (12 mm, from the stick mesh) sits in the groove at the body origin: the
    groove's lips are within 1 mm of the bar's surface, and no more than 1 mm of the bar
    is inside the hook (the mesh's groove is 11.3 mm, 0.7 mm under the bar)."""
    bar = hp.bar_radius_m(meshes)
    assert bar == pytest.approx(0.012, abs=1e-5)
    for profile in profiles.values():
        assert bar - 1e-3 < hp.groove_radius_m(profile) < bar
        inside = profile.intersection(Point(0.0, 0.0).buffer(bar, quad_segs=64)).area
        assert inside < 0.001 * np.pi * 2.0 * bar  # a sliver under 1 mm thick


def test_capsules_fit_the_groove_and_tip_within_half_a_millimetre(profiles):
    """The target of issue 15: <= 0.5 mm along the groove and the tip (the outline within
    25 mm of the groove centre), with few capsules (simulation speed); the rest of the hook,
    where 5 mm wall capsules round the corners, within 1 mm above the mount's flare (d < 60
    mm: the flare's square corners at the cut, d = 70 mm, are the arm capsule's place)."""
    profile = profiles[Support.HOOK_1]
    capsules = hp.capsule_cover(profile)
    assert len(capsules) <= 60
    assert hp.fit_error_m(profile, capsules, hp.GROOVE_TIP_RADIUS_M) <= 0.0005
    assert hp.fit_error_m(profile, capsules, max_d_m=0.06) <= 0.001
    # solid, not a shell: the capsules cover all but 6 % of the profile's area (the
    # corners the 5 mm capsules round, and slivers between them deep inside the walls)
    assert hp.cover_shape(capsules).area > 0.94 * profile.area


def test_the_groove_capsules_are_where_the_seated_bar_rests(profiles):
    """The low-friction bearing capsules hug the bar's circle (the groove arc and its lips),
    and there are enough of them to span both lips (+-60 degrees about the top)."""
    profile = profiles[Support.HOOK_1]
    capsules = hp.capsule_cover(profile)
    flags = hp.groove_capsules(capsules, hp.groove_radius_m(profile))
    groove = [c for c, g in zip(capsules, flags, strict=True) if g]
    ends = np.array([p for c in groove for p in (c.a, c.b)])
    assert len(groove) >= 6
    angles = np.degrees(np.arctan2(ends[:, 1], -ends[:, 0]))  # 0 at the top, + to the tip
    assert angles.min() < -55.0 and angles.max() > 55.0


def test_the_shipped_hook_file_is_this_fit_of_these_meshes(meshes):
    """models/hooks.yaml is what `acromonk model hooks --write` makes of the authors'
    meshes today (to 1 um): the scene needs no meshes at run time, and a change of the
    fit or of the meshes shows here."""
    shipped = load_mesh_hooks()
    assert "hook_1.STL sha256:" in shipped.provenance
    for hook in Support:
        fitted = hp.fit_hook(meshes, hook)
        ours = shipped.hook(hook.value)
        got = np.array([(*c.a_df, *c.b_df, c.radius_m) for c in ours.capsules])
        want = np.array([(*c.a, *c.b, c.radius_m) for c in fitted.capsules])
        np.testing.assert_allclose(got, want, atol=1e-6)
        assert [c.groove for c in ours.capsules] == fitted.groove
        np.testing.assert_allclose(ours.shell_points_df, fitted.shell, atol=1e-6)
        assert ours.fit_error_groove_tip_m <= 0.0005


def test_model_hooks_prints_the_fit_and_writes_a_png_per_hook(meshes, tmp_path, capsys):
    written = tmp_path / "hooks.yaml"
    args = ["model", "hooks", str(meshes), "--out", str(tmp_path), "--write", str(written)]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "hook_1" in out and "hook_2" in out and "12.00 mm" in out
    for hook in Support:
        assert (tmp_path / f"{hook.value}_profile.png").stat().st_size > 20_000
    assert load_mesh_hooks(written).hooks == load_mesh_hooks().hooks


def test_a_missing_mesh_is_a_one_line_error(tmp_path, capsys):
    assert main(["model", "hooks", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "stick_2.STL" in err
