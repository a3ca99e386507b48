"""Whether the single-swing trials of a bench campaign start with the swing hook inside a bar.

A state scenario (initial_noise_br0: BF from the scene's release + N(0, sigma_BR0)) places
the robot at the plan's x0 plus noise; x0 leaves the swing hook's shell 0.83 mm off the bar
behind, so a noisy start can put the hook into that bar, and MuJoCo's contact then kicks the
arm apart in the first few ms: a state the robot never is in. This script places each trial's
start state in its trial's scene (the same seed, so the same noise as the campaign) and reads
the deepest overlap of the swing hook's geoms with a bar, then prints landings per class
(clear start / hook inside a bar) and one line per failed trial.
The start is the plain draw (``starts.released_start``'s first, the same rng as ``trial.fly``):
what campaigns before eval/starts.py flew; since then a draw deeper than 0.5 mm is drawn again.

Run: .venv/bin/python benchmarks/start_contacts.py bench/<timestamp>/results.csv [...]
(the default scene; rows of other scenarios are skipped). Not a ``bench_*.py``: no timing.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from acromonk_bt.eval.campaign import read_results  # noqa: E402
from acromonk_bt.eval.scenarios import STATE_MISSIONS, default_scenarios  # noqa: E402
from acromonk_bt.eval.trial import _mission, _sim_config, plant_damping  # noqa: E402
from acromonk_bt.model import Support  # noqa: E402
from acromonk_bt.sim.backend import SimBackend  # noqa: E402


def start_overlap_m(scenario_name: str, controller: str, seed: int) -> float:
    """Deepest overlap (m, 0: clear) of the swing hook with a bar at the trial's first state,
    the noise drawn as ``trial.fly`` draws it for ``seed``."""
    s = {x.name: x for x in default_scenarios()}[scenario_name]
    seeds = np.random.SeedSequence(seed)
    sim_seed = int(seeds.generate_state(1)[0])
    mission, _ = _mission(s, controller)
    config = _sim_config(s, mission.ladder, None, plant_damping(s, None, False), sim_seed)
    sim = SimBackend(config)
    sim.reset(mission.start, sim_seed)
    if s.initial_sigma is not None:
        rng = np.random.default_rng(seeds.spawn(1)[0])
        x0 = np.array(mission.start.x) + rng.normal(0.0, s.initial_sigma)
        sim.reset(replace(mission.start, x=tuple(x0)), sim_seed)
    support = Support(mission.start.support)
    swing, bars = set(sim.scene.hook_geoms[support.other]), set(sim.scene.bar_geoms)
    depth = 0.0
    for i in range(sim.data.ncon):
        contact = sim.data.contact[i]
        pair = {int(contact.geom1), int(contact.geom2)}
        if pair & swing and pair & bars:
            depth = max(depth, -float(contact.dist))
    return depth


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="+", type=Path, help="results.csv of acromonk bench")
    args = parser.parse_args()
    rows = [r for path in args.results for r in read_results(path)]
    rows = [r for r in rows if r["mission"] in STATE_MISSIONS]
    counts: dict[tuple[str, str, bool], list[int]] = {}
    failed = []
    for row in sorted(rows, key=lambda r: (r["scenario"], r["controller"], int(r["seed"]))):
        depth = start_overlap_m(row["scenario"], row["controller"], int(row["seed"]))
        inside = depth > 0.0
        landed_total = counts.setdefault((row["scenario"], row["controller"], inside), [0, 0])
        landed_total[0] += bool(row["success"])
        landed_total[1] += 1
        if not row["success"]:
            failed.append(
                f"{row['scenario']} {row['controller']} seed {row['seed']}: swing hook "
                f"{depth * 1e3:.1f} mm into a bar at the start | {row['message'][:60]}"
            )
    print("\n".join(failed))
    print(f"{'scenario':20s} {'controller':10s} {'start':18s} landed")
    for (scenario, controller, inside), (landed, total) in sorted(counts.items()):
        start = "hook inside a bar" if inside else "clear"
        print(f"{scenario:20s} {controller:10s} {start:18s} {landed}/{total}")


if __name__ == "__main__":
    main()
