"""``acromonk rl train|export``: the PPO BF policy (needs the ``[rl]`` extra, imported only
when these commands run)."""

from __future__ import annotations

import argparse
import importlib
import json
import logging
from dataclasses import replace
from pathlib import Path
from types import ModuleType

import numpy as np

from acromonk_bt.commands.common import print_table, seed
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rl_policy import DEFAULT_POLICY_RATE_HZ, make_rl_policy
from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support

WARM_START_EPISODE_S = 5.0  # the BF plans the experts track take 4.37 s, then the hold


def _rl_module(name: str) -> ModuleType:
    """Import ``acromonk_bt.rl.<name>``, or say how to install the extra it needs."""
    try:
        return importlib.import_module(f"acromonk_bt.rl.{name}")
    except ModuleNotFoundError as error:
        if error.name not in {"torch", "gymnasium", "stable_baselines3"}:
            raise
        raise UsageError(
            "acromonk rl", f"needs {error.name}", "install the extra: make rl (pip install '.[rl]')"
        ) from None


def _add_env_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--hold-target",
        action="store_true",
        help="episodes go on at q_F and r_tar pays each step (default: end there, as the paper)",
    )
    parser.add_argument(
        "--support",
        choices=[s.value for s in Support],
        default=None,
        dest="env_support",
        help="the support arm (default hook_1; rl export: the training run's)",
    )
    parser.add_argument(
        "--episode-s",
        type=float,
        default=None,
        help="episode length (default: the paper's 2 s; 5 s with --warm-start, the BF plans "
        "take 4.37 s)",
    )


def _env_config(args: argparse.Namespace):  # -> BFEnvConfig (imported with the extra)
    env = _rl_module("env")
    episode_s = args.episode_s
    if episode_s is None:
        episode_s = WARM_START_EPISODE_S if getattr(args, "warm_start", None) else 2.0
    if not episode_s > 0.0:
        raise UsageError("rl", f"--episode-s {episode_s}", "use a positive length, e.g. 5")
    swing = env.SwingConfig(support=Support(args.env_support or Support.HOOK_1.value))
    return env.BFEnvConfig(swing=swing, end_at_target=not args.hold_target, episode_s=episode_s)


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    rl = sub.add_parser("rl", help=help_text)
    rl_sub = rl.add_subparsers(dest="rl_command", metavar="SUBCOMMAND", required=True)
    train = rl_sub.add_parser("train", help="PPO on AcroMonkBF-v0 (SB3 defaults, seeded)")
    train.add_argument("--out", type=Path, required=True, metavar="DIR", help="run directory")
    train.add_argument("--steps", type=int, default=2_000_000, help="total environment steps")
    train.add_argument("--seed", type=seed, default=0)
    train.add_argument("--eval-every", type=int, default=20_000, metavar="STEPS")
    train.add_argument("--eval-episodes", type=int, default=20)
    train.add_argument("--checkpoint-every", type=int, default=50_000, metavar="STEPS")
    train.add_argument("--resume", type=Path, metavar="ZIP", help="continue from a checkpoint")
    train.add_argument(
        "--arrival-starts",
        type=float,
        default=0.0,
        metavar="P",
        help="probability of starting an episode above the target bar instead of after BR",
    )
    train.add_argument(
        "--warm-start",
        choices=["tvlqr", "pd"],
        help="first clone this plan tracker into the actor (DART + DAgger), then fine-tune",
    )
    train.add_argument(
        "--fine-tune",
        action="store_true",
        help="--resume is a clone (warm_start.zip): fine-tune it (small std, lr, clip)",
    )
    train.add_argument("--clone-rounds", type=int, default=6, help="DAgger rounds")
    train.add_argument("--expert-episodes", type=int, default=300, help="DART episodes")
    train.add_argument("--dagger-episodes", type=int, default=100, help="per DAgger round")
    train.add_argument(
        "--start-noise",
        type=float,
        default=1.0,
        metavar="K",
        help="start states: the simulated release + K sigma_BR0 noise (default 1)",
    )
    train.add_argument(
        "--landing-reward",
        type=float,
        default=0.0,
        help="pay this when the catch at q_F seats the hook (not in the paper; default 0)",
    )
    _add_env_options(train)
    train.set_defaults(func=run_train)
    export = rl_sub.add_parser("export", help="write an SB3 PPO policy as a numpy .npz")
    export.add_argument("checkpoint", type=Path, metavar="ZIP", help="SB3 PPO .zip")
    export.add_argument("--out", type=Path, required=True, metavar="NPZ")
    export.add_argument("--note", default="", help="provenance kept in the file")
    _add_env_options(export)
    export.set_defaults(func=run_export)
    evaluate = rl_sub.add_parser(
        "evaluate", help="landing rate of a policy over seeded single-BF trials in the contact sim"
    )
    evaluate.add_argument("policy", type=Path, nargs="?", metavar="NPZ", help="default: shipped")
    evaluate.add_argument(
        "--controller",
        choices=["rl", "pd", "tvlqr"],
        default="rl",
        help="pd/tvlqr: the plan trackers on the same trials (the shipped BF plan), to compare",
    )
    evaluate.add_argument("--trials", type=int, default=100)
    evaluate.add_argument("--first-seed", type=seed, default=0)
    evaluate.add_argument("--support", choices=[s.value for s in Support], default="hook_1")
    evaluate.add_argument(
        "--max-swing-s", type=float, help="default: the policy's training episode length"
    )
    evaluate.add_argument("--rate", type=float, default=DEFAULT_POLICY_RATE_HZ, help="policy Hz")
    evaluate.add_argument("--sim-rate", type=float, default=250.0, help="control tick Hz")
    evaluate.add_argument("--torque-scale", type=float, help="default: the support's own")
    evaluate.add_argument("--start-noise", type=float, default=0.0, help="times sigma_BR0")
    evaluate.set_defaults(func=run_evaluate)


def run_train(args: argparse.Namespace) -> int:
    train = _rl_module("train")
    logging.getLogger("acromonk_bt.rl").setLevel(logging.INFO)
    config = train.TrainConfig(
        total_timesteps=args.steps,
        seed=args.seed,
        eval_every_steps=args.eval_every,
        eval_episodes=args.eval_episodes,
        checkpoint_every_steps=args.checkpoint_every,
    )
    env_config = _env_config(args)
    if not args.start_noise >= 0.0:
        raise UsageError("rl train", f"--start-noise {args.start_noise}", "use >= 0")
    swing = replace(
        env_config.swing,
        arrival_start_probability=args.arrival_starts,
        start_noise_scale=args.start_noise,
    )
    env_config = replace(env_config, swing=swing, landing_reward=args.landing_reward)
    clone = None
    if args.warm_start:
        clone = _rl_module("clone").CloneConfig(
            expert=args.warm_start,
            seed=args.seed,
            expert_episodes=args.expert_episodes,
            dagger_rounds=args.clone_rounds,
            dagger_episodes=args.dagger_episodes,
        )
        if args.resume is not None:
            raise UsageError("rl train", "--warm-start with --resume", "use one of them")
    if args.fine_tune and args.resume is None:
        raise UsageError("rl train", "--fine-tune without --resume", "give the clone's .zip")
    train.train(config, args.out, env_config, args.resume, clone, args.fine_tune)
    print(f"trained {args.steps} steps, seed {args.seed}: {args.out}")
    return 0


def _trained_env(checkpoint: Path) -> dict | None:
    """The env section of the run.json beside ``checkpoint`` (or its run directory's)."""
    for run_dir in (checkpoint.parent, checkpoint.parent.parent):
        run = run_dir / "run.json"
        if run.is_file():
            try:
                return json.loads(run.read_text(encoding="utf-8"))["env"]
            except (ValueError, KeyError):
                return None
    return None


def run_export(args: argparse.Namespace) -> int:
    """The support and episode length default to the training run's (its run.json)."""
    export = _rl_module("export")
    trained = _trained_env(args.checkpoint)
    if trained is not None:
        if args.episode_s is None:
            args.episode_s = float(trained["episode_s"])
        if args.env_support is None:
            args.env_support = trained["swing"]["support"]
    policy = export.export_checkpoint(args.checkpoint, args.out, args.note, _env_config(args))
    print(f"exported {args.checkpoint} -> {args.out} (layers {policy.layer_sizes})")
    return 0


def run_evaluate(args: argparse.Namespace) -> int:
    """Numpy only: works without the extra."""
    from acromonk_bt.rl.episode import BFSwing, SwingConfig
    from acromonk_bt.rl.landing import landing_trials

    if args.trials < 1:
        raise UsageError("rl evaluate", f"--trials {args.trials}", "use >= 1")
    support = Support(args.support)
    swing = BFSwing(
        SwingConfig(
            support=support, control_rate_hz=args.sim_rate, start_noise_scale=args.start_noise
        )
    )
    plan = None
    if args.controller == "rl":
        controller = make_rl_policy(
            support, path=args.policy, rate_hz=args.rate, torque_scale=args.torque_scale
        )
        horizon_s, rate = controller.horizon_s, f"{args.rate:g}"
        scale = f"{controller.torque_scale:g}"
    else:
        if args.policy is not None:
            raise UsageError("rl evaluate", f"a policy file with --controller {args.controller}")
        robot = swing.backend.scene.robot
        controller = make_controller(args.controller, robot, support)
        plan = load_plan("BF", support)
        horizon_s, rate, scale = WARM_START_EPISODE_S, f"{args.sim_rate:g}", "-"
    seeds = range(args.first_seed, args.first_seed + args.trials)
    max_swing_s = horizon_s if args.max_swing_s is None else args.max_swing_s
    if not max_swing_s > 0.0:
        raise UsageError("rl evaluate", f"--max-swing-s {max_swing_s}", "use a positive time")
    results = landing_trials(controller, swing, seeds, max_swing_s=max_swing_s, plan=plan)
    landed = [r for r in results if r.landed]
    energy_landed = f"{np.mean([r.energy_j for r in landed]):.3f}" if landed else "-"
    print_table(
        [
            "controller",
            "support",
            "Hz",
            "scale",
            "trials",
            "landed",
            "landed, support seated",
            "collided",
            "closest |q-q_F| rad",
            "energy J",
            "energy J (landed)",
        ],
        [
            [
                args.controller,
                support.value,
                rate,
                scale,
                str(len(results)),
                str(len(landed)),
                str(sum(r.support_seated for r in landed)),
                str(sum(r.collided for r in results)),
                f"{np.median([r.closest_rad for r in results]):.3f} (median)",
                f"{np.mean([r.energy_j for r in results]):.3f} (mean)",
                energy_landed,
            ]
        ],
    )
    return 0
