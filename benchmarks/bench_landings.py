"""Where each catch's hook lands, in the ground truth: the groove's offset from its bar.

The seat test reads the hook's offset from the estimate (docs/trees.md, "The catch's seat
phase"); this prints the scene's own figure for every catch of a mission: the landing hook's
groove centre minus its bar's centre (dy along the ladder, + ahead; dz, + up), mm, when the
paper's push ends (the seat phase's start: where the landing left the hook) and when the
catch ends, the support hook's distance from its own bar then (a hard landing pulls it out),
and the seat pushes it took. Seated is within 1.5 mm; a hook lying on top of its bar reads
15-19 mm above it.

Run: ``.venv/bin/python benchmarks/bench_landings.py --tree trees/paper_ladder.yaml``
(pd and tvlqr, seeds 0-9, the plain scene as ``acromonk run`` flies it); ``--periods 1``
for the scene with the virtual robot's actuation delay (``bench_latency.py``'s), and
``--torque-noise 0.02`` for its motor's torque noise too (``bench_fr_delay.py``'s).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "disable")

import numpy as np  # noqa: E402
from bench_latency import delayed_backend  # noqa: E402  (this folder: the delayed scene)
from bench_virtual_load import parse_seeds  # noqa: E402

from acromonk_bt.behaviors.actions import CATCH_BARS  # noqa: E402
from acromonk_bt.behaviors.conditions import NEIGHBOUR_BARS  # noqa: E402
from acromonk_bt.behaviors.loader import load_mission  # noqa: E402
from acromonk_bt.commands.common import print_table, scene_parameters  # noqa: E402
from acromonk_bt.estimation.ekf import ImuEncoderEkf  # noqa: E402
from acromonk_bt.model import RobotModel, Support  # noqa: E402
from acromonk_bt.runner import Runner  # noqa: E402
from acromonk_bt.sim.backend import SimBackend, SimConfig  # noqa: E402
from acromonk_bt.sim.scene import HOOKS, SceneConfig  # noqa: E402
from acromonk_bt.sim.wrappers import BackendWrapper  # noqa: E402


class GrooveLog(BackendWrapper):
    """Both grooves' world (y, z) after every control step of the scene under ``backend``."""

    def __init__(self, backend) -> None:
        super().__init__(backend)
        self.sim: SimBackend = self.unwrapped
        self.time_s: list[float] = []
        self.groove_yz: dict[Support, list[np.ndarray]] = {hook: [] for hook in HOOKS}

    def step(self) -> None:
        self.backend.step()
        self.time_s.append(self.sim.time_s)
        for hook in HOOKS:
            self.groove_yz[hook].append(self.sim.scene.groove_yz(self.sim.data, hook))

    def at(self, hook: Support, time_s: float) -> np.ndarray:
        """``hook``'s groove at the last step at or before ``time_s``."""
        k = max(int(np.searchsorted(self.time_s, time_s + 1e-9)) - 1, 0)
        return self.groove_yz[hook][k]


def _backend(mission, periods: float, seed: int, hw_config: Path, torque_noise_nm: float):
    """The scene ``acromonk run`` flies, or with ``periods`` of delay ``bench_latency``'s
    (with ``torque_noise_nm`` of the motor's white torque noise)."""
    if periods > 0:
        return delayed_backend(hw_config, mission.ladder, periods, seed, torque_noise_nm)[1]
    model = RobotModel()
    config = SceneConfig(ladder=mission.ladder, **scene_parameters(model))
    return SimBackend(SimConfig(scene=config, seed=seed))


def fly(
    tree: Path,
    controller: str,
    seed: int,
    periods: float,
    hw_config: Path,
    torque_noise_nm: float = 0.0,
) -> list[list]:
    """One flight's catches: a row each (controller, seed, catch, hook, bar, offsets, ...)."""
    mission = load_mission(tree, params={"controller": controller})
    log = GrooveLog(_backend(mission, periods, seed, hw_config, torque_noise_nm))
    estimator = ImuEncoderEkf(RobotModel(damping=True))
    result = Runner(mission, log, estimator, RobotModel()).run(seed=seed)
    ticks = result.log
    rows = []
    for number, catch in enumerate(result.catches, start=1):
        # the tick before the seat phase's start: a catch seated there switches the support
        # in its last tick
        k = max(int(np.searchsorted(ticks.time_s[: ticks.n], catch.seat_start_s)) - 1, 0)
        support = ticks.support_at(k)
        hook = support.other
        bar = int(ticks.bar[k]) + NEIGHBOUR_BARS[CATCH_BARS[catch.kind]]  # the catch's own
        bar_yz = mission.ladder.bar_yz(bar)
        landed = (log.at(hook, catch.seat_start_s) - bar_yz) * 1e3
        ended = (log.at(hook, catch.end_time_s) - bar_yz) * 1e3
        support_yz = mission.ladder.bar_yz(int(ticks.bar[k]))
        support_off = np.linalg.norm(log.at(support, catch.end_time_s) - support_yz) * 1e3
        rows.append(
            [
                controller,
                str(seed),
                str(number),
                catch.kind,
                hook.value,
                str(bar),
                f"{landed[0]:+.1f}",
                f"{landed[1]:+.1f}",
                f"{ended[0]:+.1f}",
                f"{ended[1]:+.1f}",
                f"{support_off:.1f}",
                str(len(catch.pushes)),
                "yes" if catch.seated else "no",
                "yes" if result.success else "no",
            ]
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tree", type=Path, default=ROOT / "trees" / "paper_ladder.yaml")
    parser.add_argument("--controllers", default="pd,tvlqr")
    parser.add_argument("--seeds", default="0-9")
    parser.add_argument(
        "--periods", type=float, default=0.0, help="actuation delay, periods (0: plain scene)"
    )
    parser.add_argument("--hw-config", type=Path, default=ROOT / "configs" / "virtual.yaml")
    parser.add_argument(
        "--torque-noise", type=float, default=0.0, help="with --periods: motor torque noise, N m"
    )
    args = parser.parse_args()
    if args.torque_noise and not args.periods:
        parser.error("--torque-noise needs --periods (the delayed scene's motor)")
    rows = []
    for controller in args.controllers.split(","):
        for seed in parse_seeds(args.seeds):
            flight = fly(
                args.tree, controller, seed, args.periods, args.hw_config, args.torque_noise
            )
            for row in flight:  # as each flight ends (a flight may have no catch)
                print(" ".join(row), file=sys.stderr, flush=True)
            rows += flight
    scene = f"{args.periods:g} period(s) of actuation delay" if args.periods else "plain scene"
    if args.torque_noise:
        scene += f", torque noise {args.torque_noise:g} N m"
    print(f"{args.tree.name}, {scene}; groove minus bar centre, mm (y + ahead, z + up)")
    header = ["controller", "seed", "catch", "kind", "hook", "bar", "landed dy", "landed dz"]
    header += ["end dy", "end dz", "support off", "pushes", "seated", "mission"]
    print_table(header, rows)


if __name__ == "__main__":
    main()
