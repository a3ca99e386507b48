"""Simulation speed of the mesh-fitted hooks (models/hooks.yaml, 48 capsules a hook) against
the default scene's hand-made chain (12 capsules), side by side in one run: SimBackend control
ticks per second while the robot swings with its support hook seated (a bar in contact) and
its swing hook passing the bars, in alternating one-second blocks so that the machine's
load falls on both alike.

Run: .venv/bin/python benchmarks/bench_hooks.py [--blocks 10]
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from acromonk_bt.backend import InitialCondition
from acromonk_bt.hooks import HookGeometry, load_mesh_hooks
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig

BLOCK_TICKS = 300  # one simulated second at 300 Hz


def _block(backend: SimBackend, start_tick: int) -> float:
    """Wall seconds for one block of a PD-pumped 2 rad elbow swing."""
    began = time.perf_counter()
    for k in range(start_tick, start_tick + BLOCK_TICKS):
        t = k * backend.control_period_s
        frame = backend.read()
        reference = 1.0 * math.sin(3.0 * t)
        backend.apply(4.0 * (reference - frame.elbow_pos_rad) - 0.2 * frame.elbow_vel_rad_s)
        backend.step()
    return time.perf_counter() - began


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", type=int, default=10)
    args = parser.parse_args()
    cases = {
        "mesh hooks": SceneConfig(hook=load_mesh_hooks()),
        "hand-made hooks (default)": SceneConfig(hook=HookGeometry()),
    }
    backends = {}
    for name, scene in cases.items():
        backend = SimBackend(SimConfig(scene=scene))
        backend.reset(InitialCondition(fixed_point=None, x=(0.3, 0.0, 0.0, 0.0), support_bar=2))
        backends[name] = backend
    walls: dict[str, list[float]] = {name: [] for name in cases}
    for block in range(args.blocks):
        for name, backend in backends.items():
            walls[name].append(_block(backend, block * BLOCK_TICKS))
    geoms = {name: b.scene.model.ngeom for name, b in backends.items()}
    print(f"{'scene':26s} {'geoms':>5s} {'ticks/s (median of blocks)':>28s}")
    rates = {}
    for name, wall in walls.items():
        rates[name] = BLOCK_TICKS / statistics.median(wall)
        print(f"{name:26s} {geoms[name]:5d} {rates[name]:28.0f}")
    mesh, hand = rates["mesh hooks"], rates["hand-made hooks (default)"]
    print(f"mesh / hand-made: {mesh / hand:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
