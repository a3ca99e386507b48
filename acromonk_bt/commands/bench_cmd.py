"""``acromonk bench``: Monte Carlo campaigns in the contact simulation, scenario x controller
x seeded trials, with a report next to the paper's numbers."""

from __future__ import annotations

import argparse
import datetime as dt
import os
import platform
import sys
from pathlib import Path

from acromonk_bt import __version__
from acromonk_bt.cli import EXIT_INTERRUPTED, EXIT_OK
from acromonk_bt.commands.common import print_table, seed
from acromonk_bt.control.registry import CONTROLLER_KINDS
from acromonk_bt.errors import UsageError
from acromonk_bt.eval.campaign import progress_bar, run_campaign
from acromonk_bt.eval.report import markdown, plot_success, summarize, write_text
from acromonk_bt.eval.scenarios import BENCH_MISSIONS, default_scenarios, on_missions, select
from acromonk_bt.eval.trial import trials_of
from acromonk_bt.identified import load_identified
from acromonk_bt.metrics import format_metric, metric_heading

BENCH_CONTROLLERS = tuple(c for c in ("pd", "tvlqr", "rl") if c in CONTROLLER_KINDS)
EXECUTORS = ("process", "serial", "ray")
SCENES = ("default", "mesh")
_DEFAULT_JOINTS = {"default": "the URDF's", "mesh": "models/identified.yaml"}
_PRINTED = ("energy_j", "duration_s")  # the metrics on the console; report.md has all


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    parser = sub.add_parser(
        "bench",
        help=help_text,
        description="Run every scenario (the paper's hardware tests and robustness sweeps) "
        "with each controller over seeded trials, in parallel; write "
        "OUT/<timestamp>/results.csv (appended as trials finish), report.md and plots. "
        "Ctrl-C keeps the finished trials.",
    )
    parser.add_argument("--trials", type=int, default=20, help="trials per cell (default 20)")
    parser.add_argument(
        "--controllers",
        default=",".join(BENCH_CONTROLLERS),
        metavar="A,B",
        help=f"default: {','.join(BENCH_CONTROLLERS)}",
    )
    parser.add_argument(
        "--scenarios", metavar="NAMES", help="scenario or family names, comma-separated (all)"
    )
    parser.add_argument(
        "--mission",
        metavar="NAME",
        help="fly the scenarios on this shipped multi-bar mission instead of the single "
        f"swing ({', '.join(BENCH_MISSIONS)}; docs/eval.md, 'On a mission')",
    )
    parser.add_argument("--seed", type=seed, default=0, help="first trial seed (default 0)")
    parser.add_argument("--jobs", type=int, help="worker processes (default: all cores)")
    parser.add_argument("--executor", choices=EXECUTORS, default="process", help="default: process")
    parser.add_argument("--address", help="Ray cluster address for --executor ray (e.g. auto)")
    parser.add_argument(
        "--out", type=Path, default=Path("bench"), metavar="DIR", help="default: ./bench"
    )
    parser.add_argument(
        "--scene-params",
        type=Path,
        metavar="YAML",
        help="plant joint parameters from 'acromonk sysid --write' (default: the URDF's; "
        "models/identified.yaml with --scene mesh)",
    )
    parser.add_argument(
        "--scene",
        choices=SCENES,
        default="default",
        help="default: the hand-made hooks and the URDF's dampings; mesh: the hooks fitted to "
        "the authors' meshes and models/identified.yaml (docs/fidelity.md)",
    )
    parser.add_argument("--list", action="store_true", help="list the scenarios and exit")
    parser.set_defaults(func=run)


def _controllers(text: str) -> list[str]:
    names = [c for c in text.split(",") if c]
    unknown = [c for c in names if c not in CONTROLLER_KINDS]
    if not names or unknown:
        raise UsageError(
            f"--controllers {text}",
            f"unknown controller(s) {', '.join(unknown)}" if unknown else "no controller",
            "one or more of " + ", ".join(CONTROLLER_KINDS),
        )
    return names


def run(args: argparse.Namespace) -> int:
    names = args.scenarios.split(",") if args.scenarios else None
    scenarios = select(default_scenarios(), names)
    left_out: list[str] = []
    if args.mission is not None:
        scenarios, left_out = on_missions(scenarios, args.mission, named=bool(names))
    if args.list:
        print_table(
            ["scenario", "family", "level", "trials", "description"],
            [
                [
                    s.name,
                    s.family,
                    f"{s.level:g} {s.unit}".strip(),
                    "seeded" if s.stochastic else "1",
                    s.description,
                ]
                for s in scenarios
            ],
        )
        if left_out:
            print(f"not flown on {args.mission}: {'; '.join(left_out)}")
        return EXIT_OK
    if args.trials < 1:
        raise UsageError(f"--trials {args.trials}", "must be at least 1")
    if args.jobs is not None and args.jobs < 1:
        raise UsageError(f"--jobs {args.jobs}", "must be at least 1")
    if args.address is not None and args.executor != "ray":
        raise UsageError("--address", "only applies to --executor ray")
    controllers = _controllers(args.controllers)
    identified = load_identified(args.scene_params).joints if args.scene_params else None
    mesh = args.scene == "mesh"
    trials = trials_of(scenarios, controllers, args.trials, args.seed, identified, mesh)
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    out = args.out / stamp
    try:
        out.mkdir(parents=True, exist_ok=False)
    except OSError as exc:
        raise UsageError(f"--out {args.out}", f"cannot create {out} ({exc.strerror})") from None
    jobs = args.jobs or os.cpu_count() or 1
    print(
        f"{len(trials)} trials ({len(scenarios)} scenarios x {len(controllers)} controllers, "
        f"{args.trials} seeds where seeded) on {jobs if args.executor == 'process' else 1} "
        f"{'process(es)' if args.executor != 'ray' else 'Ray cluster'} -> {out}",
        flush=True,
    )
    outcome = run_campaign(
        trials,
        out / "results.csv",
        executor=args.executor,
        jobs=jobs,
        address=args.address,
        progress=progress_bar,
    )
    if outcome.interrupted:
        sys.stderr.write("\n")
    cells = summarize(outcome.rows, scenarios, controllers)
    header = [
        f"# acromonk bench {stamp}",
        "",
        f"acromonk {__version__}, {platform.node()} ({os.cpu_count()} cores), "
        f"executor {args.executor}; {len(outcome.rows)} of {outcome.total} trials ran"
        + (" (interrupted)" if outcome.interrupted else "")
        + f"; seeds {args.seed}..{args.seed + args.trials - 1}; plant joint parameters "
        + (f"from {args.scene_params}" if identified else _DEFAULT_JOINTS[args.scene])
        + ("; the mesh scene (SceneConfig.mesh_scene)" if mesh else "")
        + ".",
        "",
        *(
            [
                f"Mission: `trees/{args.mission}.yaml` for every scenario (`--mission`)."
                + (f" Not flown on it: {'; '.join(left_out)}." if left_out else ""),
                "",
            ]
            if args.mission
            else []
        ),
        "Command: `acromonk " + " ".join(sys.argv[1:]) + "`",
    ]
    write_text(out / "report.md", markdown(cells, scenarios, header))
    plot_success(cells, scenarios, out)
    print_table(
        ["scenario", "controller", "success", *map(metric_heading, _PRINTED)],
        [
            [
                c.scenario,
                c.controller,
                f"{c.successes}/{c.trials}",
                *(format_metric(c.means[k]) for k in _PRINTED),
            ]
            for c in cells
        ],
    )
    if outcome.interrupted:
        print(
            f"interrupted: {len(outcome.rows)} of {outcome.total} trials ran; "
            f"kept in {out / 'results.csv'}, report in {out / 'report.md'}"
        )
        return EXIT_INTERRUPTED
    print(f"report: {out / 'report.md'}")
    return EXIT_OK
