"""An SB3 PPO checkpoint's actor as plain numpy weights (``NumpyPolicy``), for run time
without torch. SB3's defaults observe the raw state (no normalisation wrapper)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from stable_baselines3 import PPO

from acromonk_bt.control.rl_policy import NumpyPolicy
from acromonk_bt.errors import UsageError
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig

_ACTIVATION_NAMES = {torch.nn.Tanh: "tanh", torch.nn.ReLU: "relu"}


def _actor_layers(model: PPO) -> list[torch.nn.Module]:
    """The deterministic actor's modules in order: mlp_extractor.policy_net, action_net."""
    return [*model.policy.mlp_extractor.policy_net, model.policy.action_net]


def policy_from_model(
    model: PPO, env_config: BFEnvConfig | None = None, note: str = ""
) -> NumpyPolicy:
    """The deterministic actor of ``model``: mlp_extractor.policy_net, then action_net."""
    layers = _actor_layers(model)
    linear = [m for m in layers if isinstance(m, torch.nn.Linear)]
    kinds = {type(m) for m in layers if not isinstance(m, torch.nn.Linear)}
    if len(kinds) > 1 or not kinds <= set(_ACTIVATION_NAMES):
        raise UsageError("rl export", f"unsupported layers {sorted(k.__name__ for k in kinds)}")
    activation = _ACTIVATION_NAMES[kinds.pop()] if kinds else "tanh"
    env_config = env_config if env_config is not None else BFEnvConfig()
    swing = env_config.swing
    geometry = AcroMonkBFEnv(env_config).swing.geometry
    meta = {
        "torque_limit_nm": env_config.reward.torque_limit_nm,
        "trained_control_rate_hz": swing.control_rate_hz,
        "trained_decision_rate_hz": swing.control_rate_hz / env_config.action_repeat,
        "reward": {
            "shaping": env_config.shaping,
            "landing_reward": env_config.landing_reward,
            "landing_needs_seated_support": env_config.landing_needs_seated_support,
            "energy_weight_per_j": env_config.energy_weight_per_j,
        },
        "support": swing.support.value,
        "q_target_rad": geometry.q_target_rad.tolist(),
        "target_tolerance_rad": env_config.reward.target_tolerance_rad,
        "end_at_target": env_config.end_at_target,
        "episode_s": env_config.episode_s,
        "num_timesteps": int(model.num_timesteps),
        "seed": model.seed,
        "note": note,
    }
    return NumpyPolicy(
        weights=tuple(m.weight.detach().cpu().numpy().astype(np.float64) for m in linear),
        biases=tuple(m.bias.detach().cpu().numpy().astype(np.float64) for m in linear),
        activation=activation,
        meta=meta,
    )


def load_actor(model: PPO, policy: NumpyPolicy) -> None:
    """Set ``model``'s deterministic actor to ``policy``'s weights (the inverse of
    ``policy_from_model``): a warm start from an exported policy, e.g. a clone."""
    linear = [m for m in _actor_layers(model) if isinstance(m, torch.nn.Linear)]
    shapes = [tuple(m.weight.shape) for m in linear]
    if shapes != [w.shape for w in policy.weights] or policy.activation != "tanh":
        raise UsageError(
            "rl train",
            f"a {policy.activation} policy with layers {policy.layer_sizes}",
            f"the actor is tanh with weights {shapes} (SB3's MlpPolicy)",
        )
    with torch.no_grad():
        for module, weight, bias in zip(linear, policy.weights, policy.biases, strict=True):
            module.weight.copy_(torch.as_tensor(weight, dtype=torch.float32))
            module.bias.copy_(torch.as_tensor(bias, dtype=torch.float32))


def export_checkpoint(
    checkpoint: Path, out: Path, note: str = "", env_config: BFEnvConfig | None = None
) -> NumpyPolicy:
    """Load an SB3 PPO ``.zip`` and write its actor to ``out`` (.npz)."""
    if not checkpoint.is_file():
        raise UsageError(str(checkpoint), "no such checkpoint", "give a .zip saved by rl train")
    try:
        model = PPO.load(checkpoint, device="cpu")
    except (ValueError, KeyError, OSError) as error:
        raise UsageError(str(checkpoint), f"not an SB3 PPO checkpoint ({error})") from None
    policy = policy_from_model(model, env_config, note)
    policy.save(out)
    return policy
