"""``acromonk rl train|export|evaluate|plot``: the PPO BF policy. train and export need the
``[rl]`` extra, imported only when they run; evaluate and plot are numpy (and matplotlib)."""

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
from acromonk_bt.control.rl_policy import DEFAULT_POLICY_RATE_HZ, NumpyPolicy, make_rl_policy
from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support

# the BF plans the experts track take 1.874 / 1.880 s (one pump), then the swing's 0.4 s hold
WARM_START_EPISODE_S = 3.0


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
        help="episode length (default: the paper's 2 s; with --warm-start 3 s, the BF plans "
        "take 1.9 s; with --actor-from the policy's own)",
    )


def _env_config(args: argparse.Namespace):  # -> BFEnvConfig (imported with the extra)
    env = _rl_module("env")
    episode_s = args.episode_s
    actor_from = getattr(args, "actor_from", None)
    if episode_s is None and actor_from is not None and actor_from.is_file():
        episode_s = NumpyPolicy.load(actor_from).meta.get("episode_s")
    if episode_s is None:
        episode_s = WARM_START_EPISODE_S if getattr(args, "warm_start", None) else 2.0
    if not episode_s > 0.0:
        raise UsageError("rl", f"--episode-s {episode_s}", "use a positive length, e.g. 5")
    swing = env.SwingConfig(support=Support(args.env_support or Support.HOOK_1.value))
    return env.BFEnvConfig(swing=swing, end_at_target=not args.hold_target, episode_s=episode_s)


# ``--recipe``: the settings of a documented run, each still overridable by its own flag.
# "paper": Table III as printed and SB3's defaults. "landing": the changes docs/rl.md
# measures (a landing pay-off, potential-based shaping of the per-state rewards, an
# elbow-work charge, r_vel capped per step, a collision charged for the time it saves,
# decisions at ~83 Hz, a start-state curriculum that fades out).
RECIPES: dict[str, dict[str, object]] = {
    "paper": {},
    "landing": {
        "landing_reward": 300.0,
        "shaping": "potential",
        "energy_weight": 1.0,
        "action_repeat": 3,
        "arrival_starts": 0.3,
        "arrival_anneal": 0.5,
        "vel_penalty_cap": 1.0,
        "collision_per_tick_left": 1.0,
    },
    # fine-tuning a warm start (--actor-from a clone) for a cheaper landing: the landing
    # recipe's reward with the elbow's work charged 30 per J (between landings r_vel and
    # r_tb- differ by 3-4: at 30/J 0.1 J of work counts as much), releases only; the critic is
    # fitted first on the clone's own rollouts with the actor frozen; a small exploration
    # (std 0.03 = 0.09 N m: the hook_1 clone lands 18 of 20 without noise, 8 with 0.03, 0
    # with 0.13, its own spread about TVLQR's action), a small learning rate and clip range,
    # a KL stop, long rollouts, and a discount that sees the landing from the release
    # (0.999^370 decisions = 0.69; 0.99^370 = 0.02); half the starts are the mission's (BR
    # right after the other arm's landing), so that forward_5x flies without a pause; the
    # landing pays only with the support hook still seated (a landing that pulls it out of
    # its groove fails the mission's next back release); the critic's warm-up is 32,768
    # steps (it explained 0.90 of the return's variance after them; 16,384 left 0.39-0.56
    # under the seated pay-off, and the first actor updates lost landings, docs/rl.md)
    "fine-tune": {
        "mission_starts": 0.5,
        "landing_reward": 300.0,
        "landing_needs_seated_support": True,
        "shaping": "potential",
        "energy_weight": 30.0,
        "action_repeat": 3,
        "vel_penalty_cap": 1.0,
        "collision_per_tick_left": 1.0,
        "value_warmup": 32_768,
        "target_kl": 0.01,
        "init_std": 0.03,
        "fine_tune_lr": 3e-5,
        "clip_range": 0.1,
        "gamma": 0.999,
        "n_steps": 4096,
    },
}
TRAIN_DEFAULTS: dict[str, object] = {
    "landing_reward": 0.0,
    "landing_needs_seated_support": False,
    "shaping": "table3",
    "energy_weight": 0.0,
    "action_repeat": 1,
    "arrival_starts": 0.0,
    "arrival_anneal": 0.0,
    "mission_starts": 0.0,
    "vel_penalty_cap": None,
    "collision_per_tick_left": 0.0,
    "distance_potential": 0.0,
    "gamma": 0.99,
    "n_steps": 2048,
    "value_warmup": 0,
    "target_kl": None,
    "init_std": 0.1,
    "fine_tune_lr": 3e-5,
    "clip_range": 0.05,
}


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    rl = sub.add_parser("rl", help=help_text)
    rl_sub = rl.add_subparsers(dest="rl_command", metavar="SUBCOMMAND", required=True)
    train = rl_sub.add_parser(
        "train", help="PPO on AcroMonkBF-v0 over worker processes, seeded, with a learning curve"
    )
    train.add_argument("--out", type=Path, required=True, metavar="DIR", help="run directory")
    train.add_argument(
        "--recipe",
        choices=sorted(RECIPES),
        default="paper",
        help="paper: Table III and SB3 defaults; landing: the changes of docs/rl.md (default "
        "paper; the flags below override a recipe's values)",
    )
    train.add_argument("--steps", type=int, default=2_000_000, help="PPO steps (decisions)")
    train.add_argument("--seed", type=seed, default=0)
    train.add_argument("--envs", type=int, default=2, help="worker processes (default 2)")
    train.add_argument(
        "--eval-every",
        type=int,
        default=50_000,
        metavar="STEPS",
        help="checkpoint, numpy export and landing trials this often (default 50000)",
    )
    train.add_argument(
        "--eval-trials", type=int, default=20, help="landing trials per evaluation (default 20)"
    )
    train.add_argument("--gamma", type=float, default=None, help="discount (SB3: 0.99)")
    train.add_argument("--n-steps", type=int, default=None, help="PPO rollout per env (SB3: 2048)")
    train.add_argument(
        "--budget-min",
        type=float,
        default=None,
        metavar="MIN",
        help="stop after this much wall time (then the last evaluation), whatever --steps says",
    )
    train.add_argument("--resume", type=Path, metavar="ZIP", help="continue from a checkpoint")
    train.add_argument(
        "--arrival-starts",
        type=float,
        default=None,
        metavar="P",
        help="probability of starting an episode above the target bar instead of after BR "
        "(a start-state curriculum; default 0)",
    )
    train.add_argument(
        "--arrival-anneal",
        type=float,
        default=None,
        metavar="FRACTION",
        help="--arrival-starts falls linearly to 0 at this fraction of the run (default 0: "
        "held all run)",
    )
    train.add_argument(
        "--mission-starts",
        type=float,
        default=None,
        metavar="P",
        help="probability of starting an episode as the mission does: BR right after the other "
        "arm's BF and catch onto the support bar, the robot still swinging (default 0)",
    )
    train.add_argument(
        "--shaping",
        choices=["table3", "potential"],
        default=None,
        help="table3: r_tb+ and r_tc paid every step as printed; potential: paid as their "
        "change from step to step (default table3)",
    )
    train.add_argument(
        "--energy-weight",
        type=float,
        default=None,
        metavar="PER_J",
        help="charge the elbow's mechanical work |u dq2| this much per J (not in the paper; "
        "default 0)",
    )
    train.add_argument(
        "--vel-penalty-cap",
        type=float,
        default=None,
        metavar="R",
        help="r_vel (the elbow-rate penalty) at most R per tick (not in the paper; default none)",
    )
    train.add_argument(
        "--collision-per-tick-left",
        type=float,
        default=None,
        metavar="R",
        help="a collision also costs R per tick the episode had left (not in the paper; default 0)",
    )
    train.add_argument(
        "--distance-potential",
        type=float,
        default=None,
        metavar="PER_M",
        help="with --shaping potential: also -PER_M x the swing groove's distance to the "
        "target bar (not in the paper; default 0)",
    )
    train.add_argument(
        "--action-repeat",
        type=int,
        default=None,
        metavar="TICKS",
        help="250 Hz ticks per policy decision, torque held (paper: 1; 3 is ~83 Hz)",
    )
    train.add_argument(
        "--warm-start",
        choices=["tvlqr", "pd"],
        help="first clone this plan tracker into the actor (DART + DAgger), then fine-tune",
    )
    train.add_argument(
        "--actor-from",
        type=Path,
        metavar="NPZ",
        help="start the actor from this exported policy (e.g. a clone), then fine-tune it",
    )
    train.add_argument(
        "--value-warmup",
        type=int,
        default=None,
        metavar="STEPS",
        help="fine-tuning: fit only the critic for the first STEPS, the actor frozen (default 0)",
    )
    train.add_argument(
        "--init-std",
        type=float,
        default=None,
        help="fine-tuning: the action std, in torque-limit units (default 0.1)",
    )
    train.add_argument(
        "--fine-tune-lr", type=float, default=None, help="fine-tuning learning rate (3e-5)"
    )
    train.add_argument("--clip-range", type=float, default=None, help="fine-tuning clip (0.05)")
    train.add_argument(
        "--target-kl",
        type=float,
        default=None,
        help="stop an update's epochs past 1.5 x this KL (default: none)",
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
        default=None,
        help="pay this when the catch at q_F seats the hook (not in the paper; default 0)",
    )
    train.add_argument(
        "--landing-needs-seated-support",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="pay the landing only if the support hook is still seated after the catch, as "
        "the mission's next back release needs (not in the paper; default no)",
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
    evaluate.add_argument(
        "--start-noise", type=float, default=1.0, help="times sigma_BR0 (default 1, the issue's)"
    )
    evaluate.add_argument(
        "--against",
        choices=["tvlqr", "pd", "none"],
        default="tvlqr",
        help="a plan tracker flown on the same trials, for comparison (default tvlqr)",
    )
    evaluate.set_defaults(func=run_evaluate)
    audit = rl_sub.add_parser(
        "audit", help="what each change to the Table III reward pays for fixed behaviours"
    )
    audit.add_argument(
        "policies",
        type=Path,
        nargs="*",
        metavar="NPZ",
        help="policies to fly beside TVLQR, no torque and -3 N m (e.g. one that parks the hook)",
    )
    audit.add_argument("--trials", type=int, default=10)
    audit.add_argument("--first-seed", type=seed, default=0)
    audit.add_argument("--episode-s", type=float, default=5.0, help="default 5 (TVLQR's plan)")
    audit.add_argument("--support", choices=[s.value for s in Support], default="hook_1")
    audit.add_argument("--rate", type=float, default=DEFAULT_POLICY_RATE_HZ, help="policy Hz")
    audit.set_defaults(func=run_audit)
    plot = rl_sub.add_parser("plot", help="plot a training run's learning curve (curve.csv)")
    plot.add_argument("curve", type=Path, metavar="CSV", help="RUN/curve.csv")
    plot.add_argument("--out", type=Path, required=True, metavar="PNG")
    plot.add_argument("--title", default="")
    plot.set_defaults(func=run_plot)


def _recipe_value(args: argparse.Namespace, name: str) -> object:
    """A flag's value if given, else the recipe's, else the paper's default."""
    given = getattr(args, name)
    if given is not None:
        return given
    return RECIPES[args.recipe].get(name, TRAIN_DEFAULTS[name])


def run_train(args: argparse.Namespace) -> int:
    train = _rl_module("train")
    logging.getLogger("acromonk_bt.rl").setLevel(logging.INFO)
    values = {name: _recipe_value(args, name) for name in TRAIN_DEFAULTS}
    config = train.TrainConfig(
        total_timesteps=args.steps,
        seed=args.seed,
        n_envs=args.envs,
        eval_every_steps=args.eval_every,
        eval_trials=args.eval_trials,
        gamma=float(values["gamma"]),
        n_steps=int(values["n_steps"]),
        arrival_anneal_fraction=float(values["arrival_anneal"]),
        fine_tune_std=float(values["init_std"]),
        fine_tune_learning_rate=float(values["fine_tune_lr"]),
        fine_tune_clip_range=float(values["clip_range"]),
        target_kl=None if values["target_kl"] is None else float(values["target_kl"]),
        value_warmup_steps=int(values["value_warmup"]),
        max_wall_s=None if args.budget_min is None else 60.0 * args.budget_min,
    )
    env_config = _env_config(args)
    if not args.start_noise >= 0.0:
        raise UsageError("rl train", f"--start-noise {args.start_noise}", "use >= 0")
    arrival = float(values["arrival_starts"])
    if not 0.0 <= arrival <= 1.0:
        raise UsageError("rl train", f"--arrival-starts {arrival}", "use a probability, 0..1")
    mission = float(values["mission_starts"])
    if not 0.0 <= mission <= 1.0:
        raise UsageError("rl train", f"--mission-starts {mission}", "use a probability, 0..1")
    swing = replace(
        env_config.swing,
        arrival_start_probability=arrival,
        mission_start_probability=mission,
        start_noise_scale=args.start_noise,
    )
    env_config = replace(
        env_config,
        swing=swing,
        landing_reward=float(values["landing_reward"]),
        landing_needs_seated_support=bool(values["landing_needs_seated_support"]),
        shaping=str(values["shaping"]),
        energy_weight_per_j=float(values["energy_weight"]),
        action_repeat=int(values["action_repeat"]),
        collision_per_tick_left=float(values["collision_per_tick_left"]),
        distance_potential_per_m=float(values["distance_potential"]),
        reward=replace(env_config.reward, elbow_vel_penalty_cap=values["vel_penalty_cap"]),
    )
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
    if args.actor_from is not None:
        if args.resume is not None or args.warm_start:
            raise UsageError("rl train", "--actor-from with --resume or --warm-start", "use one")
        if not args.actor_from.is_file():
            raise UsageError(str(args.actor_from), "no such policy", "give an exported .npz")
    model = train.train(
        config, args.out, env_config, args.resume, clone, args.fine_tune, args.actor_from
    )
    print(f"trained to {model.num_timesteps} steps, seed {args.seed}, recipe {args.recipe}")
    print(f"learning curve: {args.out / 'curve.csv'}; best policy: {args.out / 'best.npz'}")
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
    """The support, episode length and reward settings default to the training run's (its
    run.json)."""
    export = _rl_module("export")
    trained = _trained_env(args.checkpoint)
    if trained is not None:
        if args.episode_s is None:
            args.episode_s = float(trained["episode_s"])
        if args.env_support is None:
            args.env_support = trained["swing"]["support"]
    env_config = _env_config(args)
    if trained is not None:  # what the policy was trained with goes into its meta
        kept = (
            "action_repeat",
            "shaping",
            "landing_reward",
            "landing_needs_seated_support",
            "energy_weight_per_j",
        )
        env_config = replace(env_config, **{k: trained[k] for k in kept if k in trained})
    policy = export.export_checkpoint(args.checkpoint, args.out, args.note, env_config)
    print(f"exported {args.checkpoint} -> {args.out} (layers {policy.layer_sizes})")
    return 0


def _summary_row(
    name: str, support: Support, rate: str, scale: str, summary, reference
) -> list[str]:
    """One table row; energy also as a fraction of ``reference``'s (the tracker's)."""
    energy = summary.energy_landed_j
    ratio = "-"
    if reference is not None and summary.landed and reference.landed:
        ratio = f"{energy / reference.energy_landed_j:.2f}"
    return [
        name,
        support.value,
        rate,
        scale,
        str(summary.trials),
        str(summary.landed),
        str(summary.support_seated),
        str(summary.collided),
        f"{summary.closest_median_rad:.3f}",
        f"{summary.swing_s_landed:.2f}" if summary.landed else "-",
        f"{energy:.3f}" if summary.landed else "-",
        ratio,
    ]


def run_evaluate(args: argparse.Namespace) -> int:
    """Numpy only: works without the extra."""
    from acromonk_bt.rl.episode import BFSwing, SwingConfig
    from acromonk_bt.rl.landing import (
        PLAN_TRACKER_MAX_SWING_S,
        LandingSummary,
        landing_trials,
        plan_tracker,
    )

    if args.trials < 1:
        raise UsageError("rl evaluate", f"--trials {args.trials}", "use >= 1")
    if not args.start_noise >= 0.0:
        raise UsageError("rl evaluate", f"--start-noise {args.start_noise}", "use >= 0")
    if args.max_swing_s is not None and not args.max_swing_s > 0.0:
        raise UsageError("rl evaluate", f"--max-swing-s {args.max_swing_s}", "use a positive time")
    support = Support(args.support)
    swing = BFSwing(
        SwingConfig(
            support=support, control_rate_hz=args.sim_rate, start_noise_scale=args.start_noise
        )
    )
    seeds = range(args.first_seed, args.first_seed + args.trials)

    def tracker_row(name: str) -> tuple[list[str], LandingSummary]:
        controller, plan = plan_tracker(name, swing)
        max_swing_s = args.max_swing_s or PLAN_TRACKER_MAX_SWING_S
        summary = LandingSummary.of(
            landing_trials(controller, swing, seeds, max_swing_s=max_swing_s, plan=plan)
        )
        return _summary_row(name, support, f"{args.sim_rate:g}", "-", summary, None), summary

    if args.controller != "rl":
        if args.policy is not None:
            raise UsageError("rl evaluate", f"a policy file with --controller {args.controller}")
        rows = [tracker_row(args.controller)[0]]
    else:
        policy = make_rl_policy(
            support, path=args.policy, rate_hz=args.rate, torque_scale=args.torque_scale
        )
        max_swing_s = args.max_swing_s or policy.horizon_s
        reference_row, reference = (None, None)
        if args.against != "none":
            reference_row, reference = tracker_row(args.against)
        summary = LandingSummary.of(landing_trials(policy, swing, seeds, max_swing_s=max_swing_s))
        scale = f"{policy.torque_scale:g}"
        rows = [_summary_row("rl", support, f"{args.rate:g}", scale, summary, reference)]
        rows += [reference_row] if reference_row else []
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
            "closest |q-q_F| rad (median)",
            "swing s (landed)",
            "energy J (landed)",
            f"energy / {args.against}" if args.against != "none" else "energy ratio",
        ],
        rows,
    )
    return 0


def run_plot(args: argparse.Namespace) -> int:
    """The learning curve of a run (numpy and matplotlib)."""
    from acromonk_bt.rl.curve import plot_curve, read_curve

    rows = read_curve(args.curve)
    plot_curve(rows, args.out, args.title)
    print(f"{len(rows)} evaluations, {rows[-1].steps} steps: {args.out}")
    return 0


def run_audit(args: argparse.Namespace) -> int:
    """Needs gymnasium (the env); the policies fly as numpy."""
    audit = _rl_module("audit")
    from acromonk_bt.rl.episode import BFSwing, SwingConfig
    from acromonk_bt.rl.landing import plan_tracker

    if args.trials < 1:
        raise UsageError("rl audit", f"--trials {args.trials}", "use >= 1")
    if not args.episode_s > 0.0:
        raise UsageError("rl audit", f"--episode-s {args.episode_s}", "use a positive length")
    support = Support(args.support)
    env_config = _rl_module("env").BFEnvConfig(swing=SwingConfig(support=support))
    swing = BFSwing(env_config.swing)  # the plan trackers' robot; audit flies its own env
    behaviours = {
        "tvlqr": plan_tracker("tvlqr", swing),
        "no torque": (audit.Constant(0.0), None),
        "-3 N m": (audit.Constant(-3.0), None),
    }
    for path in args.policies:
        behaviours[path.stem] = (make_rl_policy(support, path=path, rate_hz=args.rate), None)
    seeds = range(args.first_seed, args.first_seed + args.trials)
    records = audit.audit(behaviours, seeds, args.episode_s, env_config)
    header = ["behaviour", "landed", "support seated", "reached q_F", "collided", "s", "|work| J"]
    header += [f"return: {name}" for name in audit.VARIANTS]
    rows = []
    for name, runs in records.items():
        row = [
            name,
            f"{sum(r.landed for r in runs)}/{len(runs)}",
            str(sum(r.landed and r.support_seated for r in runs)),
            str(sum(r.reached for r in runs)),
            str(sum(r.collided for r in runs)),
            f"{np.mean([r.swing_s for r in runs]):.2f}",
            f"{np.mean([r.abs_work_j for r in runs]):.2f}",
        ]
        for variant in audit.VARIANTS.values():
            row.append(f"{np.mean([r.variant_return(variant) for r in runs]):.1f}")
        rows.append(row)
    print_table(header, rows)
    slopes = [
        [name, *(f"{audit.landing_work_slope(runs, v):.1f}" for v in audit.VARIANTS.values())]
        for name, runs in records.items()
        if sum(r.landed for r in runs) >= 2
    ]
    print("\nAmong each behaviour's landings, does less work pay more? Return per J of |work|:")
    print_table(["behaviour", *audit.VARIANTS], slopes)
    return 0
