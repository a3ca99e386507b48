"""PPO throughput on ``AcroMonkBF-v0``: the env alone and ``rl train`` over two worker
processes, before and after the env's per-tick savings (issue 18), in one run.

"before" is the code of a baseline commit exported with ``git archive`` (as in
bench_startup.py), "after" this tree; each runs in its own child process, alternately, so
that the machine's load falls on both alike. Every child flies the fine-tune recipe's env
(``rl_cmd.RECIPES["fine-tune"]``: mission starts, action repeat 3, the shaped reward) with
the shipped hook_1 clone's actions plus a seeded jitter (long episodes, as fine-tuning
sees, and some collisions). Three measures:

- same: one seeded trace of observations, rewards and episode ends from each tree, and
  whether they agree to the last bit (the savings must not change what the env computes);
- env: decisions per CPU second of one env in one process (no SB3; CPU time, so that the
  other engineers' load does not enter);
- train: ``rl train``'s own steps per second (run.json; evaluations excluded) for a short
  fine-tune from the clone with n_envs=2 (SubprocVecEnv): the env plus SB3's overhead.

Needs the ``[rl]`` extra. Run:
/work/venvs/rl/bin/python benchmarks/bench_rl_env.py [--baseline REV] [--seconds S] [--runs N]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_startup import export  # noqa: E402 (the benchmarks folder, not a package)

BASELINE = "b516994"  # main when this session started (before the env's per-tick savings)
CLONE = "policies/clone_tvlqr_hook_1.npz"
TRACE_STEPS = 3000  # decisions in the compared trace (~15 episodes, mission starts included)
TRAIN_STEPS = 16_384  # PPO steps per measured fine-tune (2 updates of 2 x 4096)

_CHILD = """
import json, sys, time
from dataclasses import replace
from pathlib import Path
import numpy as np
from acromonk_bt.commands.rl_cmd import RECIPES
from acromonk_bt.control.rl_policy import NumpyPolicy
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig
from acromonk_bt.rl.episode import SwingConfig

mode, arg, out = sys.argv[1], float(sys.argv[2]), Path(sys.argv[3])
r = RECIPES["fine-tune"]
policy = NumpyPolicy.load(Path("CLONE_PATH"))
config = BFEnvConfig(
    swing=SwingConfig(mission_start_probability=r["mission_starts"]),
    episode_s=policy.meta["episode_s"],
    landing_reward=r["landing_reward"],
    landing_needs_seated_support=r["landing_needs_seated_support"],
    shaping=r["shaping"],
    energy_weight_per_j=r["energy_weight"],
    action_repeat=r["action_repeat"],
    collision_per_tick_left=r["collision_per_tick_left"],
)
config = replace(config, reward=replace(config.reward, elbow_vel_penalty_cap=r["vel_penalty_cap"]))

def fly(env, steps=10**9, seconds=1e9):
    rng = np.random.default_rng(7)
    obs, _ = env.reset(seed=0)
    trace, n, start = [], 0, time.process_time()
    while n < steps and time.process_time() - start < seconds:
        action = policy.action(obs) / policy.torque_limit_nm + rng.normal(0.0, 0.05)
        obs, reward, terminated, truncated, _ = env.step(np.array([action], np.float32))
        trace.append((*obs.tolist(), reward, terminated, truncated))
        if terminated or truncated:
            obs, _ = env.reset()
        n += 1
    return trace, n, time.process_time() - start

if mode == "same":
    trace, _, _ = fly(AcroMonkBFEnv(config), steps=int(arg))
    np.save(out, np.array(trace, dtype=float))
elif mode == "env":
    env = AcroMonkBFEnv(config)
    fly(env, steps=200)  # imports and first episode out of the clock
    _, n, s = fly(env, seconds=arg)
    out.write_text(json.dumps({"steps_per_s": n / s}))
else:
    import tempfile
    from acromonk_bt.rl import train
    cfg = train.TrainConfig(
        total_timesteps=int(arg), n_envs=2, n_steps=r["n_steps"], gamma=r["gamma"],
        eval_every_steps=10**9, eval_trials=1, fine_tune_std=r["init_std"],
        fine_tune_learning_rate=r["fine_tune_lr"], fine_tune_clip_range=r["clip_range"],
        target_kl=r["target_kl"], value_warmup_steps=r["value_warmup"],
    )
    with tempfile.TemporaryDirectory() as run:
        train.train(cfg, Path(run), config, actor_from=Path("CLONE_PATH"))
        budget = json.loads((Path(run) / "run.json").read_text())["budget"]
    out.write_text(json.dumps({"steps_per_s": budget["steps_per_s"]}))
""".replace("CLONE_PATH", CLONE)


def child(tree: Path, mode: str, arg: float, out: Path) -> None:
    """Run ``_CHILD`` in ``mode`` with ``tree``'s acromonk_bt (cwd and PYTHONPATH)."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    subprocess.run(
        [sys.executable, "-c", _CHILD, mode, str(arg), str(out)],
        cwd=tree,
        env=env,
        check=True,
        capture_output=True,
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE, help=f"before (default {BASELINE})")
    parser.add_argument("--seconds", type=float, default=10.0, help="CPU s per env measurement")
    parser.add_argument("--runs", type=int, default=3, help="alternating measurements per tree")
    parser.add_argument("--train-steps", type=int, default=TRAIN_STEPS, help="0: no train rows")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        trees = {"before": export(args.baseline, tmp / "before"), "after": ROOT}
        traces = {}
        for name, tree in trees.items():
            child(tree, "same", TRACE_STEPS, tmp / f"{name}.npy")
            traces[name] = np.load(tmp / f"{name}.npy")
        rates: dict[tuple[str, str], list[float]] = {}
        measures = [("env", args.seconds)]
        if args.train_steps > 0:
            measures.append(("train", args.train_steps))
        for _ in range(args.runs):
            for mode, arg in measures:
                for name, tree in trees.items():
                    out = tmp / f"{name}_{mode}.json"
                    child(tree, mode, arg, out)
                    rate = json.loads(out.read_text())["steps_per_s"]
                    rates.setdefault((mode, name), []).append(rate)
    before, after = traces["before"], traces["after"]
    same = before.shape == after.shape and np.array_equal(before, after)
    diff = float(np.max(np.abs(before - after))) if before.shape == after.shape else float("inf")
    print(f"baseline {args.baseline} vs this tree; load average {os.getloadavg()[0]:.1f}")
    print(
        f"same seed, {TRACE_STEPS} decisions: obs, rewards, ends identical to the last bit: "
        f"{'yes' if same else 'NO'} (max |difference| {diff:.3g})"
    )
    print(f"{'measure':<34}{'before /s':>11}{'after /s':>11}{'after/before':>14}")
    for mode, label in (
        ("env", "env alone (1 process, per CPU s)"),
        ("train", "rl train, n_envs=2 (SubprocVecEnv)"),
    ):
        if (mode, "after") not in rates:
            continue
        b = statistics.median(rates[(mode, "before")])
        a = statistics.median(rates[(mode, "after")])
        print(f"{label:<34}{b:>11.0f}{a:>11.0f}{a / b:>14.2f}")
    print(f"(medians of {args.runs} alternating runs each)")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
