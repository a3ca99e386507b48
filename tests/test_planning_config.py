"""Trajectory-optimization configuration: the shipped files and one-line errors for bad ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from acromonk_bt.errors import UsageError
from acromonk_bt.planning.config import (
    BEHAVIORS,
    authors_config_path,
    default_config_path,
    load_config,
)

GOOD = """\
behavior: BF
x0: [-0.631562, -1.872709, -0.633643, 1.456502]
xf: [0.6806784082777885, 1.9198621771937625, -3.0, -2.5]
time_weight: 50.0
initial_guess_durations_s: [2.0]
"""


@pytest.mark.parametrize("behavior", BEHAVIORS)
def test_authors_configs_have_the_authors_settings(behavior: str):
    c = load_config(authors_config_path(behavior))
    assert c.behavior == behavior
    assert c.state_weight_diag == (0.0, 0.0, 1.0, 1.0) and c.torque_weight == 100.0
    assert c.state_limit == pytest.approx((2.0944, 2.8798, 10.0, 10.0), abs=1e-4)
    assert c.torque_limit_nm == 3.0 and c.n_knots == 20 and c.zero_initial_torque
    assert (c.min_time_step_s, c.max_time_step_s) == (0.1, 0.8)
    assert c.time_weight == (50.0 if behavior in ("ZF", "BF") else 0.0)
    assert c.ladder_spacing_m == 0.34 and c.bar_clearance_m == 0.01
    xf_back = (-0.5585, -1.9722, -0.5, -3.0)
    xf_front = (0.6807, 1.9199, -3.0, -2.5)
    assert c.xf == pytest.approx(xf_back if behavior.endswith("B") else xf_front, abs=1e-4)


def test_defaults_fill_in_and_replace_checks(tmp_path: Path):
    path = tmp_path / "bf.yaml"
    path.write_text(GOOD)
    c = load_config(path)
    assert c.torque_limit_nm == 3.0 and c.n_knots == 20
    assert c.replace(ladder_spacing_m=0.4).ladder_spacing_m == 0.4
    with pytest.raises(UsageError, match="ladder_spacing_m"):
        c.replace(ladder_spacing_m=-1.0)


def test_duration_bounds_scale_the_time_step_with_the_knots(tmp_path: Path):
    """With min/max_duration_s the interval bounds are those over n_knots - 1: 40 knots
    allow the same durations as 20 (the authors' per-interval 0.1 s gave T >= 3.9 s)."""
    path = tmp_path / "bf.yaml"
    path.write_text(GOOD + "min_duration_s: 0.5\nmax_duration_s: 8.0\n")
    for n in (20, 40, 61):
        lo, hi = load_config(path).replace(n_knots=n).time_step_bounds_s()
        assert (lo * (n - 1), hi * (n - 1)) == pytest.approx((0.5, 8.0))
    path.write_text(GOOD)
    assert load_config(path).time_step_bounds_s() == (0.1, 0.8)  # the authors' intervals


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("behavior: [BF\n", r"bad\.yaml:\d+: not valid YAML"),
        ("- 1\n- 2\n", "expected a mapping"),
        (GOOD + "torque_limit: 3\n", "unknown key 'torque_limit'"),
        (GOOD.replace("time_weight: 50.0\n", ""), "missing key 'time_weight'"),
        (GOOD.replace("[2.0]", "2.0"), "key 'initial_guess_durations_s'"),
        (GOOD + "torque_limit_nm: fast\n", "key 'torque_limit_nm' = 'fast' is not a finite"),
        (GOOD + "torque_limit_nm: 0\n", "key 'torque_limit_nm' = 0.0 must be positive"),
        (GOOD + "n_knots: 2\n", "key 'n_knots'"),
        (GOOD + "energy_weight: -1\n", "'energy_weight' must be >= 0"),
        (GOOD + "release_shell_margin_m: -0.001\n", "key 'release_shell_margin_m' = -0.001"),
        (GOOD + "damping: 1\n", "key 'damping' = 1 is not true/false"),
        (GOOD + "warm_start_from_plan: yes please\n", "key 'warm_start_from_plan'"),
        (GOOD.replace("behavior: BF", "behavior: XY"), "key 'behavior' = 'XY'"),
        (GOOD.replace("1.456502]", "1.456502, 0]"), "key 'x0'.*not a list of 4"),
        (GOOD + "state_limit: [0.5, 2.9, 10, 10]\n", r"key 'x0'\[0\] = -0.631562 is outside"),
        (GOOD + "max_time_step_s: 0.05\n", "max_time_step_s"),
        (GOOD + "min_duration_s: 0\n", "key 'min_duration_s' = 0.0 must be positive"),
        (GOOD + "min_duration_s: 4\nmax_duration_s: 3\n", "time-step bounds cross"),
        (
            GOOD + "initial_guess_plan_by_support: {hook_3: BF.hook_1.yaml}\n",
            "key 'initial_guess_plan_by_support'",
        ),
        (
            GOOD + "initial_guess_plan_by_support: {hook_2: ../BF.hook_1.yaml}\n",
            r"key 'initial_guess_plan_by_support\.hook_2' = '\.\./BF\.hook_1\.yaml' is not a",
        ),
    ],
)
def test_bad_files_name_the_key(tmp_path: Path, text: str, expected: str):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(UsageError, match=expected) as info:
        load_config(path)
    message = str(info.value)
    assert "\n" not in message and str(path) in message


def test_missing_file(tmp_path: Path):
    with pytest.raises(UsageError, match="no such configuration file"):
        load_config(tmp_path / "nope.yaml")


def test_shipped_bf_differs_from_the_authors_only_where_the_scene_needs_it():
    """Damped, 40 knots, per-support release states, shell clearance, an xf on the arc, the
    duration's bounds, the mesh-hook scene's plans as the (warm) start and a weight on the
    elbow's work (trajectories/BF.yaml says why for each); every other setting is the
    authors'."""
    ours = load_config(default_config_path("BF")).to_dict()
    authors = load_config(authors_config_path("BF")).to_dict()
    changed = {k for k in ours if ours[k] != authors[k]}
    assert changed == {
        "x0_by_support",
        "xf",
        "n_knots",
        "damping",
        "hook_clearance_m",
        "min_duration_s",
        "max_duration_s",
        "initial_guess_plan_by_support",
        "warm_start_from_plan",
        "energy_weight",
    }
    assert ours["damping"] and ours["n_knots"] == 40
    # the robot's pace: no knot interval bound sets the duration (the 0.1 s bound: T >= 3.9 s)
    assert ours["min_duration_s"] / (ours["n_knots"] - 1) < 0.05


def test_shipped_fb_differs_from_the_authors_only_where_the_scene_needs_it():
    """Damped, 40 knots, per-support FR release states, shell clearance, a time weight and
    an xf that BC seats, aimed higher for hook_2 (trajectories/FB.yaml says why for each)."""
    ours = load_config(default_config_path("FB")).to_dict()
    authors = load_config(authors_config_path("FB")).to_dict()
    changed = {k for k in ours if ours[k] != authors[k]}
    assert changed == {
        "x0_by_support",
        "xf",
        "xf_by_support",
        "time_weight",
        "initial_guess_durations_s",
        "hold_initial_guess_duration",
        "n_knots",
        "damping",
        "hook_clearance_m",
    }


def test_xf_by_support_replaces_xf_for_that_arm_only():
    config = load_config(default_config_path("FB"))
    assert config.xf_by_support is not None
    hook_2 = config.for_support("hook_2")
    np.testing.assert_allclose(hook_2.xf, config.xf_by_support["hook_2"])
    assert hook_2.xf_by_support is None and hook_2.x0_by_support is None
    np.testing.assert_allclose(config.for_support("hook_1").xf, config.xf)


def test_xf_by_support_names_a_bad_entry(tmp_path: Path):
    text = (
        default_config_path("FB")
        .read_text()
        .replace("  hook_2: [-0.616436148246299,", "  hook_3: [-0.616436148246299,")
    )
    path = tmp_path / "FB.yaml"
    path.write_text(text)
    with pytest.raises(UsageError, match="key 'xf_by_support'"):
        load_config(path)


def test_zb_hook_2_starts_from_hook_1s_plan_and_only_hook_2_keeps_that_entry():
    config = load_config(default_config_path("ZB"))
    assert config.initial_guess_plan_by_support == {"hook_2": "ZB.hook_1.yaml"}
    hook_2 = config.for_support("hook_2")
    assert hook_2.initial_guess_plan_by_support == {"hook_2": "ZB.hook_1.yaml"}
    assert hook_2.for_support("hook_2") == hook_2
    assert config.for_support("hook_1").initial_guess_plan_by_support is None
    np.testing.assert_allclose(hook_2.x0, (0.111, -0.077, 0.0, 0.0))


def test_zf_hook_2_starts_from_hook_1s_plan_and_each_arm_keeps_only_its_entry():
    config = load_config(default_config_path("ZF"))
    assert config.initial_guess_plan_by_support == {
        "hook_1": "ZF.authors_plan.yaml",
        "hook_2": "ZF.hook_1.yaml",
    }
    hook_2 = config.for_support("hook_2")
    assert hook_2.initial_guess_plan_by_support == {"hook_2": "ZF.hook_1.yaml"}
    assert hook_2.for_support("hook_2") == hook_2
    hook_1 = config.for_support("hook_1")
    assert hook_1.initial_guess_plan_by_support == {"hook_1": "ZF.authors_plan.yaml"}
