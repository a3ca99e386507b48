"""Monte Carlo campaigns: each trial a pure function of (scenario, controller, seed) -> one
result row, run in parallel (processes on this machine, or a Ray cluster), its rows appended
to ``results.csv`` as trials finish so an interrupted campaign keeps what it ran.
"""

from __future__ import annotations

import atexit
import concurrent.futures as cf
import csv
import functools
import inspect
import logging
import math
import os
import signal
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from collections import deque
from collections.abc import Callable, Generator, Iterable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from acromonk_bt.backend import InitialCondition, SensorFrame
from acromonk_bt.behaviors.loader import Mission, load_mission
from acromonk_bt.control.plans import load_plan
from acromonk_bt.errors import UsageError
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.eval.metrics import METRIC_KEYS
from acromonk_bt.eval.scenarios import (
    ADDED_MASS_DISTANCE_M,
    BOX_MASS_KG,
    BOX_SIZE_M,
    Scenario,
)
from acromonk_bt.identified import JointParameters
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import default_urdf, resource_path
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import ActuatorConfig, SimBackend, SimConfig
from acromonk_bt.sim.scene import AddedMass, Obstacle, SceneConfig
from acromonk_bt.sim.sensors import ChannelNoise, SensorConfig

log = logging.getLogger(__name__)

RESULT_COLUMNS = (
    "scenario",
    "family",
    "level",
    "controller",
    "seed",
    "success",
    "outcome",
    "bars_advanced",
    "recoveries",
    "swings",
    *METRIC_KEYS,
    "wall_s",
    "message",
)
SETTLE_S = 0.5  # after the mission, at zero torque, before the ground truth is judged
IMPULSE_DURATION_S = 0.01
IMPULSE_WINDOW_S = (0.3, 2.0)  # after the start: during BR and the BF swing
_SWING_BODY = {Support.HOOK_1: "link_2", Support.HOOK_2: "hook_1"}
# A swing that starts from a state: the plan's first state plus noise, then catch.
_STATE_MISSIONS = {
    "bf_from_br0": ("BF", "FC", "F", 2),
    "fb_from_fr0": ("FB", "BC", "B", 0),
}


@dataclass(frozen=True)
class Trial:
    """One campaign entry: everything its result depends on. ``identified_damping``
    (joint parameters from ``acromonk sysid --write``) replaces the URDF's in the plant."""

    scenario: Scenario
    controller: str
    seed: int
    identified_damping: JointParameters | None = None


def trials_of(
    scenarios: Iterable[Scenario],
    controllers: Iterable[str],
    n_trials: int,
    seed: int = 0,
    identified_damping: JointParameters | None = None,
) -> list[Trial]:
    """Scenario x controller x seed; deterministic scenarios once. Seeds are shared across
    controllers (common random numbers: each controller meets the same perturbations)."""
    controllers = list(controllers)
    return [
        Trial(s, c, seed + k, identified_damping)
        for s in scenarios
        for c in controllers
        for k in range(n_trials if s.stochastic else 1)
    ]


# the world of a trial -----------------------------------------------------------------------
@functools.lru_cache(maxsize=4)
def _robot(urdf: str) -> RobotModel:
    return RobotModel(Path(urdf))


@functools.lru_cache(maxsize=16)
def _scaled_urdf(parameter: str, scale: float) -> Path:
    """The measured URDF with one arm's mass and inertia times ``scale`` (a temp file)."""
    tree = ET.parse(default_urdf())
    links = {"arm_1_mass": ("hook_1",), "arm_2_mass": ("link_2", "hook_2", "imu")}[parameter]
    for link in tree.getroot().iter("link"):
        if link.get("name") not in links or link.find("inertial") is None:
            continue
        inertial = link.find("inertial")
        mass = inertial.find("mass")
        mass.set("value", repr(float(mass.get("value")) * scale))
        inertia = inertial.find("inertia")
        for key, value in inertia.attrib.items():
            inertia.set(key, repr(float(value) * scale))
    fd, name = tempfile.mkstemp(prefix=f"acromonk_{parameter}_{scale:.3f}_", suffix=".urdf")
    atexit.register(os.unlink, name)
    with os.fdopen(fd, "wb") as handle:
        tree.write(handle, encoding="utf-8", xml_declaration=True)
    return Path(name)


@functools.lru_cache(maxsize=8)
def _state_mission_file(kind: str, controller: str) -> Path:
    behavior, catch, point, _ = _STATE_MISSIONS[kind]
    text = (
        f"version: 1\nname: {kind}\nladder: {{n_bars: 4, spacing_m: 0.34}}\n"
        "start: {fixed_point: B, support_bar: 1, support: hook_1}\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        f"      - swing: {{behavior: {behavior}, controller: {controller}}}\n"
        f"      - catch: {{kind: {catch}}}\n      - at_fixed_point: {{point: {point}}}\n"
    )
    fd, name = tempfile.mkstemp(prefix=f"acromonk_{kind}_", suffix=".yaml")
    atexit.register(os.unlink, name)
    with os.fdopen(fd, "w", encoding="utf-8") as handle:
        handle.write(text)
    return Path(name)


def _mission(s: Scenario, controller: str, rng: np.random.Generator) -> tuple[Mission, int]:
    """The mission of ``s`` and the bar the robot must end on."""
    if s.mission in _STATE_MISSIONS:
        behavior, _, _, target = _STATE_MISSIONS[s.mission]
        mission = load_mission(_state_mission_file(s.mission, controller))
        x0 = load_plan(behavior, Support.HOOK_1).x0.copy()
        if s.initial_sigma is not None:
            x0 += rng.normal(0.0, s.initial_sigma)
        start = InitialCondition(fixed_point=None, x=tuple(float(v) for v in x0), support_bar=1)
        return replace(mission, start=start), target
    n_bars = 7 if s.mission == "forward_5x" else 4
    ladder = Ladder.uniform(n_bars, s.spacing_m)
    mission = load_mission(
        resource_path("trees", f"{s.mission}.yaml"),
        params={"controller": controller},
        ladder=ladder,
    )
    return mission, mission.start.support_bar + (5 if s.mission == "forward_5x" else 1)


def plant_damping(s: Scenario, identified: JointParameters | None) -> JointParameters:
    """The damping the plant simulates: identified (or the URDF's), over (1 + e) when the
    controller's damping is off by e."""
    base = identified if identified is not None else JointParameters.urdf()
    if s.model_error is None or s.model_error[0] != "damping":
        return base
    scale = 1.0 / (1.0 + s.model_error[1])
    return replace(
        base,
        hook_bar_viscous_nms_rad=base.hook_bar_viscous_nms_rad * scale,
        elbow_viscous_nms_rad=base.elbow_viscous_nms_rad * scale,
    )


def _sim_config(
    s: Scenario, ladder: Ladder, urdf: Path | None, joints: JointParameters, seed: int
) -> SimConfig:
    obstacles = ()
    if s.box:
        target_y = ladder.bar_yz(2)[0]
        obstacles = (Obstacle(centre_y_m=target_y, size_m=BOX_SIZE_M, mass_kg=BOX_MASS_KG),)
    masses = ()
    if s.added_mass_kg > 0.0:
        masses = (AddedMass(Support.HOOK_2, s.added_mass_kg, ADDED_MASS_DISTANCE_M),)
    noise = ChannelNoise(std=s.sensor_std)
    sensors = (
        SensorConfig(
            elbow_pos_rad=noise,
            elbow_vel_rad_s=noise,
            imu_gyro_rad_s=noise,
            imu_attitude_rad=noise,
        )
        if s.sensor_std > 0.0
        else SensorConfig()
    )
    return SimConfig(
        scene=SceneConfig(
            ladder=ladder,
            joints=joints,
            urdf_path=urdf,
            obstacles=obstacles,
            added_masses=masses,
        ),
        actuator=ActuatorConfig(
            time_constant_s=s.torque_lag_s, torque_noise_std_nm=s.torque_noise_std_nm
        ),
        sensors=sensors,
        seed=seed,
    )


class PerturbedBackend:
    """A SimBackend whose readings arrive ``delay_ticks`` late and whose swing arm may get
    one impulse (world y, z force for ``IMPULSE_DURATION_S`` from ``impulse_at_s``).

    ``close`` first lets the robot hang ``settle_s`` at zero torque, so that the ground
    truth afterwards says where it came to rest, not where a catch was mid-bounce.
    """

    def __init__(
        self,
        sim: SimBackend,
        delay_ticks: int = 0,
        impulse_at_s: float | None = None,
        impulse_force_yz_n: tuple[float, float] = (0.0, 0.0),
        settle_s: float = 0.0,
    ) -> None:
        self.sim = sim
        self.settle_ticks = round(settle_s / sim.control_period_s)
        self.control_period_s = sim.control_period_s
        self.delay_ticks = delay_ticks
        self.impulse_at_s = impulse_at_s
        self.impulse_force_yz_n = impulse_force_yz_n
        self._frames: deque[SensorFrame] = deque()
        self._body = -1
        self._open = False

    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        frame = self.sim.reset(initial, seed)
        self._frames = deque([frame] * (self.delay_ticks + 1))
        self._body = self.sim.model.body(_SWING_BODY[Support(initial.support)]).id
        self._open = True
        return frame

    def read(self) -> SensorFrame:
        """The reading of ``delay_ticks`` ago, stamped with the current time."""
        if self.delay_ticks == 0:
            return self._frames[0]
        return replace(self._frames[0], time_s=self._frames[-1].time_s)

    def apply(self, torque_nm: float) -> None:
        self.sim.apply(torque_nm)

    def step(self) -> None:
        if self.impulse_at_s is not None:
            t = self.sim.time_s
            on = self.impulse_at_s <= t < self.impulse_at_s + IMPULSE_DURATION_S
            fy, fz = self.impulse_force_yz_n if on else (0.0, 0.0)
            self.sim.data.xfrc_applied[self._body, 1:3] = (fy, fz)
        self.sim.step()
        self._frames.append(self.sim.read())
        self._frames.popleft()

    def close(self) -> None:
        if self._open:
            self._open = False
            for _ in range(self.settle_ticks):
                self.sim.apply(0.0)
                self.sim.step()
        self.sim.close()


def run_trial(trial: Trial) -> dict:
    """``fly_trial``, with a trial that raises recorded as a row of outcome "error"."""
    began = time.perf_counter()
    try:
        return fly_trial(trial)
    except Exception as exc:  # one broken trial must not end a campaign of hundreds
        log.exception("trial %s failed", trial)
        return {
            **dict.fromkeys(RESULT_COLUMNS),
            "scenario": trial.scenario.name,
            "family": trial.scenario.family,
            "level": trial.scenario.level,
            "controller": trial.controller,
            "seed": trial.seed,
            "success": False,
            "outcome": "error",
            "bars_advanced": 0,
            "recoveries": 0,
            "swings": 0,
            "wall_s": time.perf_counter() - began,
            "message": f"{exc.__class__.__name__}: {exc}",
        }


def fly_trial(trial: Trial) -> dict:
    """Fly one trial in the contact sim; the result row (``RESULT_COLUMNS``).

    Success means the tree succeeded and, in the simulation's ground truth after
    ``SETTLE_S`` at zero torque, a hook is seated on the bar the mission had to reach.
    """
    began = time.perf_counter()
    s = trial.scenario
    seeds = np.random.SeedSequence(trial.seed)
    sim_seed = int(seeds.generate_state(1)[0])
    rng = np.random.default_rng(seeds.spawn(1)[0])
    nominal = _robot(str(default_urdf()))
    mission, target_bar = _mission(s, trial.controller, rng)
    plant_urdf = None
    if s.model_error is not None and s.model_error[0] != "damping":
        plant_urdf = _scaled_urdf(s.model_error[0], 1.0 / (1.0 + s.model_error[1]))
    damping = plant_damping(s, trial.identified_damping)
    sim = SimBackend(_sim_config(s, mission.ladder, plant_urdf, damping, sim_seed))
    impulse_at, force = None, (0.0, 0.0)
    if s.impulse_ns > 0.0:
        impulse_at = float(rng.uniform(*IMPULSE_WINDOW_S))
        angle = float(rng.uniform(0.0, 2.0 * math.pi))
        magnitude = s.impulse_ns / IMPULSE_DURATION_S
        force = (magnitude * math.cos(angle), magnitude * math.sin(angle))
    delay_ticks = round(s.delay_s / sim.control_period_s)
    backend = PerturbedBackend(sim, delay_ticks, impulse_at, force, SETTLE_S)
    runner = Runner(mission, backend, ImuPassThrough(nominal), nominal, max_time_s=s.max_time_s)
    result = runner.run(seed=sim_seed)
    truth = sim.ground_truth()
    seated = target_bar in truth.seated_bar.values()
    totals = result.totals.as_dict() if result.totals else dict.fromkeys(METRIC_KEYS)
    return {
        "scenario": s.name,
        "family": s.family,
        "level": s.level,
        "controller": trial.controller,
        "seed": trial.seed,
        "success": bool(result.success and seated),
        "outcome": result.outcome.value,
        "bars_advanced": result.bars_advanced,
        "recoveries": result.recoveries,
        "swings": len(result.swings),
        **totals,
        "wall_s": time.perf_counter() - began,
        "message": result.message
        if seated or not result.success
        else f"tree succeeded, but no hook is seated on bar {target_bar}",
    }


# running many -------------------------------------------------------------------------------
def _quiet_worker() -> None:
    """Workers leave Ctrl-C to the parent (which stops scheduling) and log only errors."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    logging.getLogger("acromonk_bt").setLevel(logging.ERROR)


def _process_results(trials: list[Trial], jobs: int) -> Generator[dict, None, None]:
    """Rows as the trials finish. On Ctrl-C the queued trials are dropped, the running ones
    (at most one per worker) finish and are yielded, then the interrupt goes on."""
    executor = cf.ProcessPoolExecutor(max_workers=jobs, initializer=_quiet_worker)
    futures = [executor.submit(run_trial, t) for t in trials]
    seen: set[cf.Future] = set()
    try:
        for future in cf.as_completed(futures):
            seen.add(future)
            yield future.result()
    except KeyboardInterrupt:
        for future in futures:
            future.cancel()
        for future in futures:
            if future not in seen and not future.cancelled():
                seen.add(future)
                yield future.result()
        raise
    finally:
        executor.shutdown(wait=True, cancel_futures=True)


def _ray_results(trials: list[Trial], address: str | None) -> Generator[dict, None, None]:
    try:
        import ray
    except ImportError:
        raise UsageError(
            "--executor ray",
            "Ray is not installed",
            "pip install 'acromonk_bt[cluster]', or use --executor process",
        ) from None
    ray.init(address=address, ignore_reinit_error=True, log_to_driver=False)
    remote = ray.remote(run_trial)
    pending = [remote.remote(t) for t in trials]
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        for ref in pending:
            ray.cancel(ref)


def _format(value: object) -> object:
    if value is None:
        return ""
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.6g}"
    return value


@dataclass(frozen=True)
class CampaignOutcome:
    """How many of the campaign's trials ran, and whether Ctrl-C cut it short."""

    rows: list[dict]
    total: int
    interrupted: bool


def run_campaign(
    trials: list[Trial],
    results_csv: Path,
    executor: str = "process",
    jobs: int | None = None,
    address: str | None = None,
    progress: Callable[[int, int, float], None] | None = None,
) -> CampaignOutcome:
    """Run ``trials``, appending each finished row to ``results_csv`` (flushed at once).

    ``executor``: "process" (all cores by default), "serial" (in this process), "ray".
    Ctrl-C stops scheduling; the rows of finished trials stay in the file.
    """
    jobs = jobs if jobs is not None else os.cpu_count() or 1
    if executor == "process":
        results: Generator[dict, None, None] = _process_results(trials, jobs)
    elif executor == "serial":
        results = (run_trial(t) for t in trials)
    elif executor == "ray":
        results = _ray_results(trials, address)
    else:
        raise UsageError(f"--executor {executor}", "unknown executor", "process, serial or ray")
    rows: list[dict] = []
    began = time.perf_counter()
    interrupted = False
    with results_csv.open("a", encoding="utf-8", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=RESULT_COLUMNS)
        if handle.tell() == 0:
            writer.writeheader()

        def keep(row: dict) -> None:
            writer.writerow({k: _format(row[k]) for k in RESULT_COLUMNS})
            handle.flush()
            rows.append(row)
            if progress is not None:
                progress(len(rows), len(trials), time.perf_counter() - began)

        try:
            for row in results:
                keep(row)
        except KeyboardInterrupt:
            interrupted = True
            # Ctrl-C while a row was being written: let the executor drain its running trials
            if inspect.getgeneratorstate(results) == inspect.GEN_SUSPENDED:
                try:
                    keep(results.throw(KeyboardInterrupt()))
                    for row in results:
                        keep(row)
                except (KeyboardInterrupt, StopIteration):
                    pass
    return CampaignOutcome(rows, len(trials), interrupted)


def progress_bar(done: int, total: int, elapsed_s: float) -> None:
    """One self-overwriting line on stderr: bar, count, rate, time left."""
    width = 30
    filled = int(width * done / total) if total else width
    rate = done / elapsed_s * 60.0 if elapsed_s > 0 else 0.0
    left = (total - done) / (done / elapsed_s) if done and elapsed_s > 0 else math.nan
    eta = f"{left:4.0f} s left" if math.isfinite(left) else ""
    sys.stderr.write(
        f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} trials, {rate:.0f}/min {eta} "
    )
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def read_results(path: Path) -> list[dict]:
    """The rows of a ``results.csv`` (numbers as floats, success as bool)."""
    rows = []
    with path.open(encoding="utf-8", newline="") as handle:
        for raw in csv.DictReader(handle):
            row: dict = dict(raw)
            row["success"] = raw["success"] == "True"
            for key in ("level", *METRIC_KEYS, "wall_s"):
                row[key] = float(raw[key]) if raw[key] not in ("", None) else math.nan
            for key in ("seed", "bars_advanced", "recoveries", "swings"):
                row[key] = int(raw[key])
            rows.append(row)
    return rows
