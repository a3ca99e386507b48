"""``RLPolicy``: the numpy forward pass, its file format, its rate and its stop at q_F."""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from acromonk_bt.control.rl_policy import (
    HOOK_2_TORQUE_SCALE,
    NumpyPolicy,
    RLPolicy,
    make_rl_policy,
    shipped_policy,
)
from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support

Q_F = [0.63, 2.0]


def _policy(seed: int = 0, sizes=(4, 8, 8, 1)) -> NumpyPolicy:
    rng = np.random.default_rng(seed)
    weights = tuple(rng.normal(0, 0.7, (o, i)) for i, o in itertools.pairwise(sizes))
    biases = tuple(rng.normal(0, 0.1, o) for o in sizes[1:])
    meta = {"torque_limit_nm": 3.0, "q_target_rad": Q_F, "target_tolerance_rad": 0.05}
    return NumpyPolicy(weights, biases, "tanh", meta)


def test_forward_pass_is_the_tanh_mlp_clipped_to_one() -> None:
    policy = _policy()
    obs = np.array([-0.5, -1.9, -0.3, 1.5])
    (w0, w1, w2), (b0, b1, b2) = policy.weights, policy.biases
    expected = w2 @ np.tanh(w1 @ np.tanh(w0 @ obs + b0) + b1) + b2
    assert policy.action(obs) == pytest.approx(float(np.clip(expected[0], -1.0, 1.0)))
    big = NumpyPolicy(policy.weights, (*policy.biases[:2], np.array([50.0])), "tanh", policy.meta)
    assert big.action(obs) == 1.0
    assert policy.layer_sizes == (4, 8, 8, 1)


def test_save_and_load_round_trip(tmp_path: Path) -> None:
    policy = _policy()
    path = tmp_path / "p.npz"
    policy.save(path)
    loaded = NumpyPolicy.load(path)
    assert not list(tmp_path.glob("*.tmp"))
    for a, b in zip(policy.weights + policy.biases, loaded.weights + loaded.biases, strict=True):
        np.testing.assert_array_equal(a, b)
    assert loaded.meta["q_target_rad"] == Q_F and loaded.activation == "tanh"


def test_bad_files_are_one_line_usage_errors(tmp_path: Path) -> None:
    junk = tmp_path / "junk.npz"
    junk.write_text("not a zip")
    with pytest.raises(UsageError, match=r"junk\.npz: not a policy file"):
        NumpyPolicy.load(junk)
    with pytest.raises(UsageError, match="not a policy file"):
        NumpyPolicy.load(tmp_path / "missing.npz")
    wrong = _policy(sizes=(3, 8, 1))
    wrong.save(tmp_path / "wrong.npz")
    with pytest.raises(UsageError, match="do not chain 4 -> 1"):
        NumpyPolicy.load(tmp_path / "wrong.npz")


@dataclass(frozen=True)
class _CountingPolicy(NumpyPolicy):
    update_times_s: list[float] = field(default_factory=list)
    clock: list[float] = field(default_factory=lambda: [0.0])

    def action(self, observation: np.ndarray) -> float:
        self.update_times_s.append(self.clock[0])
        return super().action(observation)


def test_torque_is_held_between_updates_at_80_hz() -> None:
    base = _policy()
    policy = _CountingPolicy(base.weights, base.biases, base.activation, base.meta)
    controller = RLPolicy(policy, rate_hz=80.0)
    controller.reset(None)
    rng = np.random.default_rng(1)
    torques = []
    for t in np.arange(0.0, 0.5 - 1e-9, 1.0 / 300.0):  # the runner's 300 Hz ticks
        policy.clock[0] = t
        torques.append(controller.torque(t, np.array([-0.5, -1.9, 0, 0]) + rng.normal(0, 0.3, 4)))
    updates = np.array(policy.update_times_s)
    assert len(updates) == 40  # 0.5 s at 80 Hz
    # each update is on the first 300 Hz tick at or after its 12.5 ms slot
    slots = np.arange(40) * 0.0125
    assert np.all(updates >= slots - 1e-9) and np.all(updates < slots + 1.0 / 300.0)
    changes = np.flatnonzero(np.diff(torques)) + 1
    assert set(changes) <= set(np.round(updates * 300.0).astype(int))


def test_torque_scale_and_the_stop_at_the_target() -> None:
    policy = _policy()
    x = np.array([-0.5, -1.9, 0.4, 1.2])
    full = RLPolicy(policy, rate_hz=250.0)
    scaled = RLPolicy(policy, rate_hz=250.0, torque_scale=0.92)
    for c in (full, scaled):
        c.reset(None)
    assert scaled.torque(0.0, x) == pytest.approx(0.92 * full.torque(0.0, x))
    at_target = np.array([Q_F[0] + 0.03, Q_F[1] - 0.03, -2.0, -1.0])
    assert full.torque(0.004, at_target) == 0.0 and full.reached
    assert full.finished  # the swing node ends the swing there (the catch follows)
    assert full.torque(0.008, x) == 0.0  # latched until the next reset
    full.reset(None)
    assert full.torque(0.0, x) != 0.0


def test_rejects_bad_rate_and_scale() -> None:
    with pytest.raises(UsageError, match="rate"):
        RLPolicy(_policy(), rate_hz=0.0)
    with pytest.raises(UsageError, match="torque scale"):
        RLPolicy(_policy(), torque_scale=-1.0)


def test_the_shipped_policy_says_what_it_was_trained_for() -> None:
    """Per arm, its clone PPO fine-tuned in two runs in a row (docs/rl.md): 3 s episodes
    (the clones' plans take 1.9 s), decisions at 83 Hz, the landing paid only with the
    support still seated; each arm flies its own file at its own torque, a file flown on
    the other arm at HOOK_2_TORQUE_SCALE."""
    for support in (Support.HOOK_1, Support.HOOK_2):
        policy = NumpyPolicy.load(shipped_policy(support))
        assert policy.layer_sizes == (4, 64, 64, 1)
        assert policy.meta["support"] == support.value and policy.meta["seed"] == 0
        assert policy.meta["trained_control_rate_hz"] == 250.0
        assert policy.meta["trained_decision_rate_hz"] == pytest.approx(250.0 / 3)
        assert RLPolicy(policy).horizon_s == policy.meta["episode_s"] == 3.0
        assert policy.meta["reward"]["landing_needs_seated_support"] is True
        assert make_rl_policy(support).torque_scale == 1.0
    assert shipped_policy(Support.HOOK_2) != shipped_policy(Support.HOOK_1)
    other_arm = make_rl_policy(Support.HOOK_2, path=shipped_policy(Support.HOOK_1))
    assert other_arm.torque_scale == HOOK_2_TORQUE_SCALE


def test_numpy_equals_the_torch_policys_deterministic_action() -> None:
    pytest.importorskip("torch")
    pytest.importorskip("gymnasium")
    sb3 = pytest.importorskip("stable_baselines3")
    from acromonk_bt.rl.env import AcroMonkBFEnv
    from acromonk_bt.rl.export import policy_from_model

    model = sb3.PPO("MlpPolicy", AcroMonkBFEnv(), seed=5, device="cpu")
    # SB3 initialises the action layer with gain 0.01: scale it to reach saturation
    model.policy.action_net.weight.data.mul_(100.0)
    policy = policy_from_model(model)
    obs = np.random.default_rng(0).normal(0.0, 2.0, (500, 4)).astype(np.float32)
    torch_action, _ = model.predict(obs, deterministic=True)
    numpy_action = np.array([policy.action(o) for o in obs])
    assert np.abs(torch_action[:, 0]).max() > 0.5  # the comparison covers large actions
    np.testing.assert_allclose(numpy_action, torch_action[:, 0], atol=1e-5, rtol=0)


def test_a_policy_trained_to_hold_the_target_keeps_acting_there() -> None:
    base = _policy()
    hold = NumpyPolicy(base.weights, base.biases, "tanh", {**base.meta, "end_at_target": False})
    controller = RLPolicy(hold, rate_hz=250.0)
    controller.reset(None)
    at_target = np.array([Q_F[0] + 0.03, Q_F[1] - 0.03, -2.0, -1.0])
    assert controller.torque(0.0, at_target) == pytest.approx(3.0 * hold.action(at_target))
    assert controller.reached and not controller.finished  # the swing node lets it go on
