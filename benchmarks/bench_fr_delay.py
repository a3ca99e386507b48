"""hook_2's FR under the actuation delay, as the missions fly it: after a BC landing.

In the delayed scene (``bench_latency.py``'s model: ``ActuatorConfig(latency_s)``, the
hardware config's encoder-rate and gyro noise, the elbow-rate stop) the robot starts in F
on bar 3 hanging from hook_1, rests 1 s and flies FR -> FB -> BC (tvlqr) to bar 2, switches
to hook_2, rests 1 s and flies hook_2's FR -> FB -> BC to bar 1. After a landing the robot
rests at the same state in every seed, so the sensor noise alone does not sample hook_2's
release; ``--torque-noise`` adds white noise to the applied torque, per tick. hook_2's FR
is a bare ``release`` (hook_1's ``front_release``; a jam ends the run: ``front_release``'s
retry rescued none, the unseated support hook slides off its bar during the rest), its kick
ending at each
``--kicks`` travel (``shipped``: ``RELEASE_PROFILES``). Per kick: hook_2's brachiations
completed (of those whose hook_1 brachiation did), how the others failed, and what the
releases measured (docs/trees.md, "hook_2's kick under the delay").

Run: ``.venv/bin/python benchmarks/bench_fr_delay.py --torque-noise 0.01 --seeds 0-59
--kicks 0.075,0.08`` (~3 s a seed and kick).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "disable")

import numpy as np  # noqa: E402
from bench_latency import delayed_backend  # noqa: E402  (this folder)
from bench_virtual_load import parse_seeds  # noqa: E402

from acromonk_bt.backend import BackendStop  # noqa: E402
from acromonk_bt.behaviors.actions import RELEASE_PROFILES  # noqa: E402
from acromonk_bt.behaviors.loader import load_mission  # noqa: E402
from acromonk_bt.commands.common import print_table  # noqa: E402
from acromonk_bt.estimation.ekf import ImuEncoderEkf  # noqa: E402
from acromonk_bt.model import RobotModel, Support  # noqa: E402
from acromonk_bt.runner import Runner, RunResult, TickLog  # noqa: E402
from acromonk_bt.sim.backend import SimBackend  # noqa: E402

RELEASE_NODE = "FR"


def mission_text(kick_travel_rad: float | None) -> str:
    """hook_1's backward brachiation, then hook_2's with its FR's kick ending at the travel."""
    fr2 = "{release: {kind: FR}}"
    if kick_travel_rad is not None:
        fr2 = f"{{release: {{kind: FR, kick_travel_rad: {kick_travel_rad}}}}}"

    def brachiation(fr: str) -> str:
        return (
            f"{fr}, {{swing: {{behavior: FB, controller: tvlqr}}}}, {{catch: {{kind: BC}}}}, "
            "{at_fixed_point: {point: B}}"
        )

    rest = "{idle: {duration_s: 1.0}}"
    return (
        f"include: [{ROOT / 'trees' / 'lib' / 'brachiation.yaml'}]\n"
        "ladder: {n_bars: 5, spacing_m: 0.34}\n"
        "start: {fixed_point: F, support_bar: 3, support: hook_1}\n"
        "root: {sequence: {memory: true, children: ["
        f"{rest}, {brachiation('{front_release: {}}')}, {{switch_support: {{to: B}}}}, "
        f"{rest}, {brachiation(fr2)}, {{idle: {{duration_s: 0.2}}}}]}}}}\n"
    )


@dataclass
class Hook2Release:
    """What hook_2's FR measured: the kick's end, the support hook's hop, the hand-over."""

    ticks: list[tuple[float, np.ndarray, np.ndarray]] = field(default_factory=list)
    hand_over: np.ndarray | None = None
    seated: bool = False  # the support hook in its groove at the hand-over
    front_held: bool = False  # the front hook still touching a bar then

    def kick_ticks(self, kick_torque_nm: float, torque_nm: float) -> tuple[float, np.ndarray]:
        """Ticks of kick (the mean tick counted by its share) and the reading that ended it."""
        u = np.array([t[0] for t in self.ticks])
        last = int(np.argmax(u != kick_torque_nm)) if (u != kick_torque_nm).any() else len(u) - 1
        share = (torque_nm - u[last]) / (torque_nm - kick_torque_nm)
        return last + share, self.ticks[last][1]

    def groove_drop_mm(self) -> float:
        """How far the support hook's groove went below where it started, mm."""
        z = np.array([t[2][1] for t in self.ticks])
        return float(z[0] - z.min()) * 1000.0


class Hook2Recorder:
    """Watches the release hanging from hook_2 (the runner's support) tick by tick."""

    def __init__(self, sim: SimBackend) -> None:
        self.sim = sim
        self.release = Hook2Release()
        self._node: int | None = None
        self._was_running = False

    def start(self, runner: Runner, log: TickLog) -> None:
        self._node = None

    def on_tick(self, log: TickLog) -> None:
        k = log.n - 1
        if log.support_at(k) is not Support.HOOK_2:
            return
        running = [
            i
            for i, node in enumerate(log.nodes)
            if node.name == RELEASE_NODE and str(node.status).endswith("RUNNING")
        ]
        if running and self._node in (None, running[0]):
            self._node = running[0]
            truth = self.sim.ground_truth()
            groove = truth.groove_yz_m[Support.HOOK_2]
            self.release.ticks.append((float(log.u_cmd_nm[k]), log.x[k].copy(), groove))
            self._was_running = True
        elif self._was_running and self.release.hand_over is None:
            truth = self.sim.ground_truth()
            self.release.hand_over = log.x[k].copy()
            self.release.seated = truth.seated_bar[Support.HOOK_2] is not None
            self.release.front_held = truth.touching_bars[Support.HOOK_1] != ()

    def finish(self, result: RunResult) -> None:
        pass


def fly(
    tree: Path, seed: int, torque_noise_nm: float, periods: float, hw_config: Path
) -> tuple[str, Hook2Release]:
    """One flight: its outcome (completed, hook_1 failed, jam, support fell, both off, FB/BC
    missed) and hook_2's release."""
    mission = load_mission(tree)
    sim, backend = delayed_backend(hw_config, mission.ladder, periods, seed, torque_noise_nm)
    recorder = Hook2Recorder(sim)
    runner = Runner(
        mission, backend, ImuEncoderEkf(RobotModel(damping=True)), RobotModel(), recorder=recorder
    )
    try:
        success = runner.run(seed=seed).success
    except BackendStop:
        success = False
    release = recorder.release
    if success:
        return "completed", release
    if not release.ticks:
        return "hook_1 failed", release
    if release.hand_over is None or len(release.ticks) >= round(
        RELEASE_PROFILES["FR"].timeout_s * sim.config.control_rate_hz
    ):
        return "jam", release
    if not release.seated:
        return "support fell" if release.front_held else "both off", release
    return "FB/BC missed", release


def _range(values: list[float], digits: int) -> str:
    return f"{min(values):.{digits}f}..{max(values):.{digits}f}" if values else "-"


def measures(releases: list[Hook2Release]) -> list[str]:
    """The releases' kick ticks, dq2 at the kick's end, support groove drop, hand-over dq2."""
    profile = RELEASE_PROFILES["FR"]
    kicks = [r.kick_ticks(profile.kick_torque_nm, profile.torque_nm) for r in releases]
    hand = [r.hand_over[3] for r in releases if r.hand_over is not None]
    return [
        _range([t for t, _ in kicks], 2),
        _range([float(x[3]) for _, x in kicks], 2),
        _range([r.groove_drop_mm() for r in releases], 1),
        _range(hand, 2),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0-59")
    parser.add_argument("--kicks", default="shipped", help="hook_2's kick travels, rad")
    parser.add_argument("--torque-noise", type=float, default=0.01, help="N m per tick")
    parser.add_argument("--periods", type=float, default=1.0, help="actuation delay, periods")
    parser.add_argument("--hw-config", type=Path, default=ROOT / "configs" / "virtual.yaml")
    args = parser.parse_args()
    seeds = parse_seeds(args.seeds)
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for kick in args.kicks.split(","):
            travel = None if kick == "shipped" else float(kick)
            tree = Path(folder) / f"fr_delay_{kick}.yaml"
            tree.write_text(mission_text(travel))
            flights = [fly(tree, s, args.torque_noise, args.periods, args.hw_config) for s in seeds]
            outcomes = [o for o, _ in flights]
            sampled = [(o, r) for o, r in flights if o != "hook_1 failed"]
            done = [r for o, r in sampled if o == "completed"]
            failed = [r for o, r in sampled if o != "completed"]
            why = ", ".join(
                f"{o} {outcomes.count(o)}" for o in sorted(set(outcomes) - {"completed"})
            )
            rows.append([kick, f"{len(done)}/{len(sampled)}", why, *measures(done)])
            rows.append(["", "failed", "", *measures(failed)])
    print(
        f"hook_2's FR -> FB -> BC after a landing, {args.periods:g} period(s) of delay, "
        f"torque noise {args.torque_noise:g} N m, seeds {args.seeds}"
    )
    header = ["kick rad", "completed", "other outcomes", "kick ticks", "dq2 at kick end"]
    header += ["support groove down mm", "hand-over dq2"]
    print_table(header, rows)


if __name__ == "__main__":
    main()
