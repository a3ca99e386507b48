"""Simulation cost in instructions: raw ``mj_step`` and SimBackend per control period,
before and after issue 17, counted by callgrind (valgrind) in one process.

Wall-clock ratios on a shared machine move with its load (bench_sim.py's 0.60-0.72 for the
same code); instruction counts do not. Each loop of bench_sim.py's two cases (the same
scene, sensors, torques and blocks) runs between two CALLGRIND_TOGGLE_COLLECT requests of a
three-function helper compiled here, so only the loop is counted; "before" is a baseline
commit exported with ``git archive``, imported in the same process after "after". The
Python overhead is SimBackend's count less raw's. Needs valgrind, its callgrind.h and a C
compiler; it takes ~2 min (valgrind runs the interpreter ~50x slower).

Run: .venv/bin/python benchmarks/bench_sim_instructions.py [--baseline REV] [--periods N]
"""

from __future__ import annotations

import argparse
import ctypes
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_sim import _swing_torque  # noqa: E402 (the benchmarks folder, not a package)
from bench_startup import BASELINE, export  # noqa: E402

_HELPER_C = """
#include <valgrind/callgrind.h>
void bench_zero(void) { CALLGRIND_ZERO_STATS; }
void bench_toggle(void) { CALLGRIND_TOGGLE_COLLECT; }
void bench_dump(const char *name) { CALLGRIND_DUMP_STATS_AT(name); }
"""
CASES = ("swinging", "B")


def _loops(backend: Any, swing: bool) -> tuple[Callable[[int], None], Callable[[int], None]]:
    """bench_sim.py's two loops of ``n`` control periods: raw mj_step on a copy of the
    backend's state, and the backend (a SimBackend of the tree being counted, imported at
    run time: hence Any)."""
    import mujoco

    scene, m = backend.scene, backend.model
    raw = scene.new_data()
    mujoco.mj_copyData(raw, m, backend.data)
    elbow_q, elbow_v = scene.qpos_adr["elbow"], scene.dof_adr["elbow"]
    actuator, substeps = scene.actuator, backend.substeps

    def raw_loop(n: int) -> None:
        for _ in range(n):
            if swing:
                raw.ctrl[actuator] = _swing_torque(raw.time, raw.qpos[elbow_q], raw.qvel[elbow_v])
            mujoco.mj_step(m, raw, substeps)

    def backend_loop(n: int) -> None:
        for _ in range(n):
            if swing:
                frame = backend.read()
                backend.apply(
                    _swing_torque(frame.time_s, frame.elbow_pos_rad, frame.elbow_vel_rad_s)
                )
            backend.step()

    return raw_loop, backend_loop


def worker(helper: str, periods: int, trees: dict[str, str]) -> None:
    """Count each tree's loops; the dumps are named ``<code>:<case>:<raw|backend>``."""
    marks = ctypes.CDLL(helper)
    for code, tree in trees.items():
        for name in [k for k in sys.modules if k.split(".")[0] == "acromonk_bt"]:
            del sys.modules[name]  # this tree's acromonk_bt, not the one imported before
        sys.path.insert(0, tree)
        from acromonk_bt.backend import FixedPoint, InitialCondition
        from acromonk_bt.sim.backend import SimBackend

        sys.path.remove(tree)
        for case in CASES:
            backend = SimBackend()
            if case == "swinging":
                start = InitialCondition(fixed_point=None, support_bar=2, x=(0.3, 0.0, 0.0, 0.0))
            else:
                start = InitialCondition(fixed_point=FixedPoint.B, support_bar=2)
            backend.reset(start)
            loops = _loops(backend, swing=case == "swinging")
            for kind, loop in zip(("raw", "backend"), loops, strict=True):
                loop(300)  # warm: a block of noise drawn, every path taken once
                marks.bench_zero()
                marks.bench_toggle()
                loop(periods)
                marks.bench_toggle()
                marks.bench_dump(f"{code}:{case}:{kind}".encode())


def _counts(folder: Path) -> dict[str, int]:
    counts = {}
    for path in folder.glob("callgrind.out*"):
        text = path.read_text(errors="replace")
        name = re.search(r"^desc: Trigger: Client Request: (\S+)", text, re.M)
        total = re.search(r"^(?:summary|totals): (\d+)", text, re.M)
        if name and total:
            counts[name.group(1)] = int(total.group(1))
    return counts


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE, help=f"before (default {BASELINE})")
    parser.add_argument("--periods", type=int, default=300, help="control periods per loop")
    parser.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        helper, *pairs = args.worker
        worker(helper, args.periods, dict(pair.split("=", 1) for pair in pairs))
        return 0
    for tool in ("valgrind", "cc"):
        if shutil.which(tool) is None:
            print(f"bench_sim_instructions: {tool} not found (install valgrind and a C compiler)")
            return 2
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        (tmp_path / "helper.c").write_text(_HELPER_C)
        helper = tmp_path / "helper.so"
        built = subprocess.run(
            ["cc", "-O2", "-shared", "-fPIC", "-o", str(helper), str(tmp_path / "helper.c")],
            capture_output=True,
            text=True,
        )
        if built.returncode != 0:
            print("bench_sim_instructions: cannot build the helper (valgrind/callgrind.h missing?)")
            return 2
        before = export(args.baseline, tmp_path / "before")
        out = tmp_path / "callgrind.out"
        command = ["valgrind", "--tool=callgrind", "--collect-atstart=no"]
        command += [f"--callgrind-out-file={out}", sys.executable, __file__]
        command += ["--periods", str(args.periods), "--worker", str(helper)]
        command += [f"after={ROOT}", f"before={before}"]
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        env.update(PYTHONHASHSEED="0", MUJOCO_GL="disable")
        subprocess.run(command, check=True, capture_output=True, env=env)
        counts = {k: v / args.periods for k, v in _counts(tmp_path).items()}
    print(
        f"instructions per control period (4 physics steps), callgrind, {args.periods} periods "
        f"per loop; before = {args.baseline} (git archive), after = this checkout"
    )
    header = ("case", "code", "raw mj_step", "SimBackend", "Python overhead", "raw / SimBackend")
    widths = (18, 6, 11, 10, 15, 16)
    print("  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)))
    print("  ".join("-" * w for w in widths))
    for case in CASES:
        name = "hanging, swinging" if case == "swinging" else "double support (B)"
        for code in ("before", "after"):
            raw, backend = counts[f"{code}:{case}:raw"], counts[f"{code}:{case}:backend"]
            cells = (name, code, f"{raw / 1e3:.1f}k", f"{backend / 1e3:.1f}k")
            cells += (f"{(backend - raw) / 1e3:.1f}k", f"{raw / backend:.3f}")
            print("  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
