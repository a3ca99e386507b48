"""A study of issue 15's Test 4 with gearbox play: the mesh scene with the elbow's rotor
coupled to link 2 through a dead band and a spring (``SceneConfig.gearbox``), per play
width and stiffness:

- FR with the robot's logged torque (FB_pd_1x_, clipped to 3.5 N m) from ``--starts``
  rests in F (0.05-1.05 s) on each support: how many free the front hook (>= 20 mm off bar
  2 at the hand-over) with the support seated (within the 5 mm seat tolerance
  throughout), the support's worst and hand-over offsets, the encoder's closing at 42 /
  70 ms (the robot's: -0.044 / -0.092 rad), the mean hand-over state;
- BR from rest at +2.5 N m as the encoder reads it (rotor side), with the motor's logged
  torque onset (7 ms dead, 2.5 ms rise): the encoder's turn and
  link 2's (the IMU's arm's) turn at 20 ms, the peak elbow rate in the first 30 ms, the
  switch time, against the robot's six logged BRs (encoder 4-20 mrad, IMU arm < 1/3 of it;
  spikes of 1.9-2.1 rad/s at 14-16 ms in four).

Run: nice -n 10 .venv/bin/python benchmarks/bench_gearbox_play.py [--upstream DIR]
     [--starts 20] [--variants 0:0 0.01:300 ...]   (play mrad*1e-3 : stiffness N m/rad)
(~10-30 s per variant on this machine.)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from acromonk_bt.behaviors.limits import HARDWARE_MOTOR_LIMIT_NM  # noqa: E402
from acromonk_bt.eval.logs import read_log  # noqa: E402
from acromonk_bt.eval.release import (  # noqa: E402
    ReleaseTrace,
    fly_logged_fr,
    logged_back_releases,
    simulated_back_release,
)
from acromonk_bt.ladder import Ladder  # noqa: E402
from acromonk_bt.model import Support  # noqa: E402
from acromonk_bt.sim.backend import ActuatorConfig  # noqa: E402
from acromonk_bt.sim.scene import GearboxPlay, SceneConfig  # noqa: E402

DEFAULT_VARIANTS = (
    "0:0",
    *(f"{play}:{k}" for play in (0, 0.005, 0.01, 0.02) for k in (100, 300, 1000, 3000)),
    "0.005:300:0.2",
    "0.01:300:0.5",
    "0.01:1000:0.2",
    "0.015:1000:0.5",
)
# the motor's torque onset at a release from rest in the logs (Test 2): 7 ms dead, 2.5 ms
# rise; FR flies the torque the motor measured, which has it already
ONSET = ActuatorConfig(time_constant_s=0.0025, latency_s=0.007)


def parse_variant(text: str) -> GearboxPlay | None:
    """'play_rad:stiffness[:damping]'; stiffness 0 means no rotor body (the mesh scene)."""
    play, stiffness, *rest = (float(v) for v in text.split(":"))
    if stiffness == 0.0:
        return None
    return GearboxPlay(play, stiffness, rest[0] if rest else 0.05)


def br_text(trace: ReleaseTrace) -> str:
    """A BR's encoder and IMU-arm turn at 20 ms, its early peak and dip, and its switch."""
    k = int(np.searchsorted(trace.time_s, 0.02))
    moved = trace.x[k] - trace.x[0]
    arm = moved[0] if trace.support is Support.HOOK_2 else moved[0] + moved[1]
    early = trace.time_s <= 0.03
    peak = int(np.argmax(np.where(early, trace.x[:, 3], -np.inf)))
    after = (trace.time_s > trace.time_s[peak]) & (trace.time_s <= 0.045)
    return (
        f"BR: encoder {moved[1] * 1e3:5.1f} mrad, IMU arm {arm * 1e3:+5.1f} mrad at 20 ms; "
        f"peak {trace.x[peak, 3]:.2f} rad/s at {trace.time_s[peak] * 1e3:.0f} ms, "
        f"dip {trace.x[after, 3].min():+.2f}; switch {trace.time_s[trace.switch]:.3f} s"
    )


def br_row(scene: SceneConfig) -> str:
    trace = simulated_back_release(scene, "scene", actuator=ONSET, as_encoder_reads=True)
    return f"{br_text(trace)} at ({', '.join(f'{v:+.3f}' for v in trace.switch_x)})"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--upstream", type=Path, default=ROOT.parent.parent / "shared" / "reference" / "upstream"
    )
    parser.add_argument("--starts", type=int, default=20)
    parser.add_argument("--variants", nargs="+", default=list(DEFAULT_VARIANTS))
    args = parser.parse_args()
    hardware = args.upstream / "hardware"
    if not hardware.is_dir():
        print(f"{args.upstream}: no hardware/ logs (give --upstream)", file=sys.stderr)
        return 2
    try:
        variants = [(text, parse_variant(text)) for text in args.variants]
    except ValueError as error:
        print(f"--variants: {error} (give play_rad:stiffness[:damping])", file=sys.stderr)
        return 2
    log = read_log(hardware / "FB_pd_1x_.csv")
    for name in ("BF_pd_5x", "BF_tvlqr_1x"):
        for trace in logged_back_releases(read_log(hardware / f"{name}.csv"), name):
            print(f"robot {trace.label:24s} {br_text(trace)}")
    rests = [0.05 + k / max(args.starts - 1, 1) for k in range(args.starts)]
    for text, gearbox in variants:
        scene = SceneConfig.mesh_scene(ladder=Ladder((0.0, 0.34, 0.68)), gearbox=gearbox)
        tolerance = scene.contact.seat_tolerance_m
        label = (
            "rigid"
            if gearbox is None
            else f"play {gearbox.play_rad * 1e3:g} mrad, k {gearbox.stiffness_nm_rad:g}"
        )
        print(f"\n{label} ({text}); {br_row(scene)}")
        for support in Support:
            flights = [
                fly_logged_fr(log, scene, support, rest, HARDWARE_MOTOR_LIMIT_NM) for rest in rests
            ]
            freed = sum(f.front_m >= 0.02 for f in flights)
            counted = sum(f.front_m >= 0.02 and f.support_worst_m <= tolerance for f in flights)
            worst = [f.support_worst_m * 1e3 for f in flights]
            now = [f.support_m * 1e3 for f in flights]
            x = np.mean([f.x for f in flights], axis=0)
            closing = [
                np.mean([np.interp(t_s, f.time_s, f.encoder_rad) for f in flights])
                for t_s in (0.042, 0.07)
            ]
            print(
                f"  FR {support.value}: freed {freed}/{len(flights)}, counted {counted}; support "
                f"worst {min(worst):.1f}-{max(worst):.1f} mm, at hand-over {min(now):.1f}-"
                f"{max(now):.1f} mm; front {min(f.front_m for f in flights) * 1e3:.1f}-"
                f"{max(f.front_m for f in flights) * 1e3:.1f} mm; encoder {closing[0]:+.3f} / "
                f"{closing[1]:+.3f} rad at 42 / 70 ms; state "
                f"({', '.join(f'{v:+.3f}' for v in x)})",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
