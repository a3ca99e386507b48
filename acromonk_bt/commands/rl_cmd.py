"""``acromonk rl train|export``: the PPO BF policy (needs the ``[rl]`` extra, imported only
when these commands run)."""

from __future__ import annotations

import argparse
import importlib
import logging
from pathlib import Path
from types import ModuleType

from acromonk_bt.errors import UsageError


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


def register(sub: argparse._SubParsersAction) -> None:
    rl = sub.add_parser("rl", help="train and export the reinforcement-learning BF policy")
    rl_sub = rl.add_subparsers(dest="rl_command", metavar="SUBCOMMAND", required=True)
    train = rl_sub.add_parser("train", help="PPO on AcroMonkBF-v0 (SB3 defaults, seeded)")
    train.add_argument("--out", type=Path, required=True, metavar="DIR", help="run directory")
    train.add_argument("--steps", type=int, default=2_000_000, help="total environment steps")
    train.add_argument("--seed", type=int, default=0)
    train.add_argument("--eval-every", type=int, default=20_000, metavar="STEPS")
    train.add_argument("--eval-episodes", type=int, default=20)
    train.add_argument("--checkpoint-every", type=int, default=50_000, metavar="STEPS")
    train.add_argument("--resume", type=Path, metavar="ZIP", help="continue from a checkpoint")
    train.set_defaults(func=run_train)
    export = rl_sub.add_parser("export", help="write an SB3 PPO policy as a numpy .npz")
    export.add_argument("checkpoint", type=Path, metavar="ZIP", help="SB3 PPO .zip")
    export.add_argument("--out", type=Path, required=True, metavar="NPZ")
    export.add_argument("--note", default="", help="provenance kept in the file")
    export.set_defaults(func=run_export)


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
    train.train(config, args.out, resume=args.resume)
    print(f"trained {args.steps} steps, seed {args.seed}: {args.out}")
    return 0


def run_export(args: argparse.Namespace) -> int:
    export = _rl_module("export")
    policy = export.export_checkpoint(args.checkpoint, args.out, note=args.note)
    print(f"exported {args.checkpoint} -> {args.out} (layers {policy.layer_sizes})")
    return 0
