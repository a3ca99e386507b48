"""Issue 20's map: the catch's impact (speed x direction x elbow torque) against which hooks
hold afterwards, in the default scene and the mesh scene (acromonk_bt.eval.impact).

Prints, per scene, torque and direction, the outcome at each set speed (C catch: both hold,
F flow: old released and new seated, M miss: new not seated, X fall: neither holds, - no
approach from that direction) with the speed the groove really met the bar at, the kinetic
energy the idle-elbow flowing landings hand on to the next swing, then the flowing
columns' margins to "knocks the new hook off too". --plot writes the map.

Run: .venv/bin/python benchmarks/bench_impact.py [--plot docs/impact_map.png]
(~2 min on one core.)
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from acromonk_bt.eval.impact import (  # noqa: E402
    ImpactBench,
    ImpactResult,
    ImpactSetup,
    Outcome,
    flow_margins,
    impact_map,
    plan_end_impact,
)
from acromonk_bt.sim.scene import SceneConfig  # noqa: E402
from acromonk_bt.viz.figures import save_figure  # noqa: E402

SPEEDS_M_S = tuple(0.25 * k for k in range(1, 13))  # 0.25 .. 3 m/s (at 0 the direction is void)
ANGLES_DEG = tuple(float(a) for a in range(-60, 30, 10))  # -60 .. +20 deg from straight down
TORQUES_NM = (-2.0, -0.8, 0.0, 0.8)  # FC pushes -0.8 N m; all within the 3.5 N m limit
IMPACT_SETUP = ImpactSetup()  # the default, flown and printed
LETTER = {
    Outcome.CATCH: "C",
    Outcome.FLOW: "F",
    Outcome.MISS: "M",
    Outcome.FALL: "X",
    Outcome.BLOCKED: "-",
}
COLOR = {
    Outcome.CATCH: "tab:blue",
    Outcome.FLOW: "tab:green",
    Outcome.MISS: "tab:orange",
    Outcome.FALL: "tab:red",
}
LABEL = {
    Outcome.CATCH: "catch: both hooks hold (BR needed)",
    Outcome.FLOW: "flow: old released, new seated",
    Outcome.MISS: "miss: old holds, new not seated",
    Outcome.FALL: "fall: neither holds",
}


def _print_table(name: str, results: dict[tuple[float, float, float], ImpactResult]) -> None:
    print(f"\n{name}: outcome / speed at contact (m/s) for set speeds {SPEEDS_M_S} m/s")
    for torque in TORQUES_NM:
        for angle in ANGLES_DEG:
            cells = []
            for speed in SPEEDS_M_S:
                r = results[(torque, angle, speed)]
                cells.append(
                    f"{LETTER[r.outcome]}{r.contact_speed_m_s:4.2f}"
                    if r.outcome is not Outcome.BLOCKED
                    else "  -  "
                )
            print(f"  {torque:+4.1f} N m {angle:+4.0f} deg  " + " ".join(cells))
    print(
        f"{name}: flowing landings, elbow idle: kinetic energy at contact -> handed on to the "
        f"next swing {IMPACT_SETUP.carried_after_s} s after the old hook let go (J)"
    )
    for angle in ANGLES_DEG:
        flows = [
            results[(0.0, angle, speed)]
            for speed in SPEEDS_M_S
            if results[(0.0, angle, speed)].outcome is Outcome.FLOW
        ]
        if flows:
            cells = [f"{r.kinetic_in_j:.2f}->{r.kinetic_out_j:.3f}" for r in flows]
            most = max(r.carried_fraction for r in flows)
            print(f"  {angle:+4.0f} deg  " + " ".join(cells) + f"  (at most {100 * most:.1f} %)")
    print(f"{name}: flowing columns (set speeds; margin: first fall above minus fastest flow)")
    for m in flow_margins(results):
        fall = (
            f"none <= {max(SPEEDS_M_S)}"
            if math.isnan(m.first_fall_above_m_s)
            else f"{m.first_fall_above_m_s}"
        )
        margin = "> sweep" if math.isnan(m.margin_m_s) else f"{m.margin_m_s:.2f}"
        print(
            f"  {m.torque_nm:+4.1f} N m {m.angle_deg:+4.0f} deg: flow at {m.flow_speeds_m_s}, "
            f"first fall above {fall}, margin {margin} m/s, "
            f"new groove thrown up to {1000 * m.max_dislodged_m:.1f} mm"
        )


def _plot(
    maps: dict[str, dict[tuple[float, float, float], ImpactResult]],
    plans: dict[str, dict[float, ImpactResult]],
    path: Path,
) -> None:
    fig = Figure(figsize=(4.0 * len(TORQUES_NM), 4.0 * len(maps) + 0.6))
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(maps), len(TORQUES_NM), sharex=True, sharey=True, squeeze=False)
    for row, (name, results) in zip(axes, maps.items(), strict=True):
        for ax, torque in zip(row, TORQUES_NM, strict=True):
            for outcome, color in COLOR.items():
                cells = [
                    r for (t, _, _), r in results.items() if t == torque and r.outcome is outcome
                ]
                ax.scatter(
                    [r.contact_angle_deg for r in cells],
                    [r.contact_speed_m_s for r in cells],
                    s=18,
                    color=color,
                    label=LABEL[outcome],
                )
            blocked = [
                r
                for (t, _, _), r in results.items()
                if t == torque and r.outcome is Outcome.BLOCKED
            ]
            ax.scatter(
                [r.impact.angle_deg for r in blocked],
                [r.impact.speed_m_s for r in blocked],
                s=14,
                marker="x",
                color="0.6",
                label="no approach (set values)",
            )
            ax.scatter(
                [plans[name][torque].contact_angle_deg],
                [plans[name][torque].contact_speed_m_s],
                s=90,
                marker="*",
                color="k",
                label="the BF plan's end, flown as an impact",
            )
            ax.set_title(f"{name}, elbow {torque:+.1f} N m", fontsize=10)
            ax.grid(True, lw=0.3)
        row[0].set_ylabel("groove speed at contact / m/s")
    fig.supxlabel(
        "groove's direction at contact / deg from straight down (+: away from the support)",
        y=0.11,
    )
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=9)
    fig.suptitle("The catch's impact on bar 2 and which hooks hold 1 s later (hook_1 on bar 1)")
    fig.subplots_adjust(left=0.05, right=0.99, top=0.92, bottom=0.18, hspace=0.25, wspace=0.08)
    save_figure(fig, path)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", type=Path, metavar="PNG", help="write the map here")
    args = parser.parse_args()
    scenes = {"default scene": SceneConfig(), "mesh scene": SceneConfig.mesh_scene()}
    maps = {
        name: impact_map(scene, SPEEDS_M_S, ANGLES_DEG, TORQUES_NM, IMPACT_SETUP)
        for name, scene in scenes.items()
    }
    plan = plan_end_impact()
    print(f"BF plan's end: {plan.speed_m_s:.3f} m/s at {plan.angle_deg:+.1f} deg (set)")
    plans = {}
    for name, scene in scenes.items():
        bench = ImpactBench(scene)
        plans[name] = {t: bench.fly(replace(plan, torque_nm=t)) for t in TORQUES_NM}
        for torque, r in plans[name].items():
            print(
                f"  {name}, {torque:+4.1f} N m: {r.outcome.value} at "
                f"{r.contact_speed_m_s:.2f} m/s, {r.contact_angle_deg:+.0f} deg (contact)"
            )
    for name, results in maps.items():
        _print_table(name, results)
        counts = {o: sum(r.outcome is o for r in results.values()) for o in Outcome}
        print(f"{name}: " + ", ".join(f"{o.value} {n}" for o, n in counts.items()))
    if args.plot is not None:
        _plot(maps, plans, args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
