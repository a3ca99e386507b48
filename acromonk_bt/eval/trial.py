"""One campaign trial: its world (mission, plant, perturbations) built from a scenario, flown
in the contact simulation, judged on the ground truth; a pure function of (scenario,
controller, seed) -> one result row. ``campaign.py`` runs many of them.
"""

from __future__ import annotations

import atexit
import functools
import logging
import math
import os
import tempfile
import time
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from acromonk_bt.backend import Backend, InitialCondition
from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.loader import Mission, load_mission
from acromonk_bt.control.plans import load_plan
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.eval.missions import code_mission, node
from acromonk_bt.eval.scenarios import (
    ADDED_MASS_DISTANCE_M,
    BOX_MASS_KG,
    BOX_SIZE_M,
    TREE_MISSIONS,
    Scenario,
)
from acromonk_bt.eval.starts import released_start
from acromonk_bt.identified import JointParameters, shipped_joints
from acromonk_bt.ladder import Ladder
from acromonk_bt.metrics import METRIC_KEYS
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import default_urdf, resource_path
from acromonk_bt.runner import Runner, RunResult, TickLog
from acromonk_bt.sim.backend import ActuatorConfig, GroundTruth, SimBackend, SimConfig
from acromonk_bt.sim.scene import AddedMass, Obstacle, SceneConfig
from acromonk_bt.sim.sensors import ChannelNoise, SensorConfig
from acromonk_bt.sim.wrappers import (
    IMPULSE_DURATION_S,
    BackendWrapper,
    DelayedReadings,
    Impulse,
    SettleOnClose,
)

log = logging.getLogger(__name__)

# Table IV's "Average RMS Error" (metrics.JointErrors): position and velocity averaged over
# both joints, torque measured against commanded; the elbow-only RMS keys are METRIC_KEYS'.
PAPER_RMS_KEYS = ("paper_rms_pos_rad", "paper_rms_vel_rad_s", "paper_rms_torque_nm")
# the largest |torque| the runner sent (after its clamp): what the motor limit bounds, where
# max_torque_nm is the measured one (with the torque noise in it)
COMMAND_KEY = "max_command_nm"
# the mean duration of the trial's swing nodes (the planned swing and its hold until the
# touch), what Table IV's single-swing duration measures on the robot (1.944 s: the swing,
# as `acromonk metrics` splits a robot log), where duration_s spans the whole trial
SWING_DURATION_KEY = "swing_duration_s"
RESULT_COLUMNS = (
    "scenario",
    "family",
    "mission",
    "level",
    "controller",
    "seed",
    "success",
    "outcome",
    "bars_advanced",
    "recoveries",
    "swings",
    *METRIC_KEYS,
    *PAPER_RMS_KEYS,
    SWING_DURATION_KEY,
    COMMAND_KEY,
    "wall_s",
    "message",
)
SETTLE_S = 0.5  # after the mission, at zero torque, before the ground truth is judged
# A swing that starts from a state: the plan's first state plus noise, then catch; the
# swing node's parameters as trees/lib/brachiation.yaml flies it (BF holds its final elbow
# angle up to 0.4 s until the hook touches the bar ahead; without the hold 86 pd / 79
# tvlqr of 100 sigma_BR0 trials landed, the support arm early or late).
_STATE_MISSIONS = {
    "bf_from_br0": ("BF", "FC", "F", 2, {"hold_s": 0.4}),
    "fb_from_fr0": ("FB", "BC", "B", 0, {}),
}


@dataclass(frozen=True)
class Trial:
    """One campaign entry: everything its result depends on. ``identified_damping``
    (joint parameters from ``acromonk sysid --write``) replaces the scene's in the plant;
    ``mesh_scene``: ``SceneConfig.mesh_scene`` (mesh hooks, identified joints), not the
    default scene."""

    scenario: Scenario
    controller: str
    seed: int
    identified_damping: JointParameters | None = None
    mesh_scene: bool = False


def trials_of(
    scenarios: Iterable[Scenario],
    controllers: Iterable[str],
    n_trials: int,
    seed: int = 0,
    identified_damping: JointParameters | None = None,
    mesh_scene: bool = False,
) -> list[Trial]:
    """Scenario x controller x seed; deterministic scenarios once. Seeds are shared across
    controllers (common random numbers: each controller meets the same perturbations)."""
    controllers = list(controllers)
    return [
        Trial(s, c, seed + k, identified_damping, mesh_scene)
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


def _state_mission(s: Scenario, controller: str, x0: np.ndarray) -> Mission:
    """Swing, catch, then be at the fixed point, from the pinned state ``x0`` on bar 1."""
    behavior, catch, point, _, swing = _STATE_MISSIONS[s.mission]
    where = f"scenario {s.name}"
    steps = (
        node("swing", where, behavior=behavior, controller=controller, **swing),
        node("catch", where, kind=catch),
        node("at_fixed_point", where, point=point),
    )
    return code_mission(
        name=s.mission,
        description=f"{behavior} from a state near its plan's start, then {catch}",
        ladder=Ladder.uniform(4, 0.34),
        start=InitialCondition(fixed_point=None, x=tuple(float(v) for v in x0), support_bar=1),
        max_time_s=s.max_time_s,
        root=node("sequence", where, *steps, memory=True),
    )


def _mission(s: Scenario, controller: str) -> tuple[Mission, int]:
    """The mission of ``s`` and the bar the robot must end on (a state mission from its
    plan's start: ``fly`` draws the trial's, ``starts.released_start``)."""
    if s.mission in _STATE_MISSIONS:
        behavior, _, _, target, _ = _STATE_MISSIONS[s.mission]
        x0 = load_plan(behavior, Support.HOOK_1).x0.copy()
        return _state_mission(s, controller, x0), target
    tree = TREE_MISSIONS[s.mission]
    ladder = Ladder.uniform(tree.n_bars, s.spacing_m)
    mission = load_mission(
        resource_path("trees", f"{s.mission}.yaml"),
        params={"controller": controller},
        ladder=ladder,
    )
    return mission, mission.start.support_bar + tree.bars_to_advance


def plant_damping(
    s: Scenario, identified: JointParameters | None, mesh_scene: bool = False
) -> JointParameters:
    """The damping the plant simulates: ``identified`` (or the scene's: the URDF's, the
    shipped identified file's in the mesh scene), over (1 + e) when the controller's damping
    is off by e."""
    if identified is not None:
        base = identified
    else:
        base = shipped_joints() if mesh_scene else JointParameters.urdf()
    if s.model_error is None or s.model_error[0] != "damping":
        return base
    scale = 1.0 / (1.0 + s.model_error[1])
    return replace(
        base,
        hook_bar_viscous_nms_rad=base.hook_bar_viscous_nms_rad * scale,
        elbow_viscous_nms_rad=base.elbow_viscous_nms_rad * scale,
    )


def _sim_config(
    s: Scenario,
    ladder: Ladder,
    urdf: Path | None,
    joints: JointParameters,
    seed: int,
    mesh_scene: bool = False,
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
    make_scene = SceneConfig.mesh_scene if mesh_scene else SceneConfig
    return SimConfig(
        scene=make_scene(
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


def _perturbed(s: Scenario, sim: SimBackend, rng: np.random.Generator) -> Backend:
    """``sim`` behind the scenario's wrappers: settling before the ground truth is judged,
    a random push on the swing arm, late readings."""
    backend: Backend = SettleOnClose(sim, SETTLE_S)
    if s.impulse_ns > 0.0:
        at_s = float(rng.uniform(*s.impulse_window_s))
        angle = float(rng.uniform(0.0, 2.0 * math.pi))
        magnitude = s.impulse_ns / IMPULSE_DURATION_S
        backend = Impulse(backend, at_s, (magnitude * math.cos(angle), magnitude * math.sin(angle)))
    delay_ticks = round(s.delay_s / sim.control_period_s)
    if delay_ticks > 0:
        backend = DelayedReadings(backend, delay_ticks)
    return backend


class SwingStartNoise:
    """Adds N(0, ``sigma``) to the plant's pinned state [q1, q2, dq1, dq2] at the first tick
    of every BF swing of a mission: the spread at each release switch that the paper's
    sigma_BR0 measures (Sec. III-B), where a single-swing trial adds it to its start. A
    ``TickRecorder``: the runner's hook that knows when a swing starts; the support hook's
    groove stays where it is. ``kicks`` counts the swings it perturbed."""

    def __init__(
        self, sim: SimBackend, sigma: tuple[float, float, float, float], rng: np.random.Generator
    ) -> None:
        self.sim = sim
        self.sigma = np.asarray(sigma, dtype=float)
        self.rng = rng
        self.kicks = 0
        self._runner: Runner | None = None
        self._last_swing = -1

    def start(self, runner: Runner, log: TickLog) -> None:
        self._runner = runner
        self._last_swing = -1

    def on_tick(self, log: TickLog) -> None:
        k = log.n - 1
        swing = int(log.swing[k])
        if swing == self._last_swing:
            return
        self._last_swing = swing
        if swing < 0 or self._runner.bb.get(keys.SWINGS)[swing].behavior != "BF":
            return
        support = log.support_at(k)
        scene, data = self.sim.scene, self.sim.data
        x = scene.pinned_state(data, support) + self.rng.normal(0.0, self.sigma)
        scene.set_pinned_state(data, x, support, scene.groove_yz(data, support))
        self.kicks += 1

    def finish(self, result: RunResult) -> None:
        pass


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
            "mission": trial.scenario.mission,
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


@dataclass(frozen=True)
class Flight:
    """What one trial did, for its row and for a look at why it failed: the run, the ground
    truth after the settling, the bar to reach, the push's time (None: no push)."""

    result: RunResult
    truth: GroundTruth
    target_bar: int
    push_at_s: float | None

    @property
    def seated(self) -> bool:
        return self.target_bar in self.truth.seated_bar.values()


def fly(trial: Trial) -> Flight:
    """Fly one trial in the contact sim (its world from the scenario and the seed)."""
    s = trial.scenario
    seeds = np.random.SeedSequence(trial.seed)
    sim_seed = int(seeds.generate_state(1)[0])
    rng = np.random.default_rng(seeds.spawn(1)[0])
    nominal = _robot(str(default_urdf()))
    mission, target_bar = _mission(s, trial.controller)
    plant_urdf = None
    if s.model_error is not None and s.model_error[0] != "damping":
        plant_urdf = _scaled_urdf(s.model_error[0], 1.0 / (1.0 + s.model_error[1]))
    damping = plant_damping(s, trial.identified_damping, trial.mesh_scene)
    config = _sim_config(s, mission.ladder, plant_urdf, damping, sim_seed, trial.mesh_scene)
    sim = SimBackend(config)
    if s.initial_sigma is not None:
        x0 = released_start(
            sim, np.array(mission.start.x), s.initial_sigma, rng, 1, f"scenario {s.name}"
        )
        mission = _state_mission(s, trial.controller, x0)
    backend = _perturbed(s, sim, rng)
    estimator = ImuPassThrough(nominal)
    recorder = None
    if s.swing_start_sigma is not None:
        recorder = SwingStartNoise(sim, s.swing_start_sigma, rng)
    runner = Runner(
        mission, backend, estimator, nominal, max_time_s=s.max_time_s, recorder=recorder
    )
    result = runner.run(seed=sim_seed)
    push = backend
    while isinstance(push, BackendWrapper) and not isinstance(push, Impulse):
        push = push.backend
    push_at_s = push.at_s if isinstance(push, Impulse) else None
    return Flight(result, sim.ground_truth(), target_bar, push_at_s)


def fly_trial(trial: Trial) -> dict:
    """Fly one trial in the contact sim; the result row (``RESULT_COLUMNS``).

    Success means the tree succeeded and, in the simulation's ground truth after
    ``SETTLE_S`` at zero torque, a hook is seated on the bar the mission had to reach.
    """
    began = time.perf_counter()
    s = trial.scenario
    flight = fly(trial)
    result, seated = flight.result, flight.seated
    totals = result.totals.as_dict() if result.totals else dict.fromkeys(METRIC_KEYS)
    log = result.log
    errors = log.joint_errors().as_dict()
    paper_rms = {
        paper: errors[key]
        for paper, key in (
            ("paper_rms_pos_rad", "rms_pos_rad"),
            ("paper_rms_vel_rad_s", "rms_vel_rad_s"),
            ("paper_rms_torque_nm", "rms_torque_nm"),
        )
    }
    return {
        "scenario": s.name,
        "family": s.family,
        "mission": s.mission,
        "level": s.level,
        "controller": trial.controller,
        "seed": trial.seed,
        "success": bool(result.success and seated),
        "outcome": result.outcome.value,
        "bars_advanced": result.bars_advanced,
        "recoveries": result.recoveries,
        "swings": len(result.swings),
        **totals,
        **paper_rms,
        SWING_DURATION_KEY: float(np.mean([m.duration_s for m in result.swing_metrics]))
        if result.swing_metrics
        else math.nan,
        COMMAND_KEY: float(np.max(np.abs(log.u_cmd_nm[: log.n]))) if log.n else math.nan,
        "wall_s": time.perf_counter() - began,
        "message": result.message
        if seated or not result.success
        else f"tree succeeded, but no hook is seated on bar {flight.target_bar}",
    }
