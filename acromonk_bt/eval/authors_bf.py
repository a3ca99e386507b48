"""Issue 15's third robot test: the authors' BF plan, flown with their controllers, lands.

The plan is the authors' ``closed_loop/BF_tvlqr.csv`` (the robot's logs follow it within
0.017 rad); the controllers are their PD (``hyperparameters_BF_pid.txt``) and TVLQR
(``hyperparameters_BF_tvlqr.txt``, whose Q, Qf, R are read from the file). Each trial
starts at the scene's own BR release state (``release.release_state``, the mean over
seeds) plus N(0, sigma_BR0), with noise on every sensor channel, flies the plan through
the EKF as a mission does (swing, FC catch, the motor off for ``SETTLE_S`` as before the
next release, at F) and counts as landed when the mission succeeds and, in the scene (ground
truth, at the end), the swing hook's groove is seated on the bar ahead (within the scene's
seat tolerance) and the support hook still holds its own bar (seated or touching it, as
``release.release_state`` asks). The mission's own "at F?" check reads the estimate and
accepts the hook within 0.04 m of the bar, which a mesh hook resting on its lip 5-20 mm
from the groove also passes: that is not a landing.
"""

from __future__ import annotations

import math
import re
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from acromonk_bt.backend import InitialCondition
from acromonk_bt.behaviors.controllers import register_controller
from acromonk_bt.control.pd import PDController, PDGains
from acromonk_bt.control.tvlqr import TVLQRController, TVLQRWeights
from acromonk_bt.errors import UsageError
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.eval.missions import code_mission, node
from acromonk_bt.eval.release import release_state
from acromonk_bt.eval.scenarios import SENSOR_NOISE_STD, SIGMA_BR0
from acromonk_bt.eval.starts import released_start
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.sim.sensors import ChannelNoise, SensorConfig
from acromonk_bt.trajectory import Trajectory

_WHERE = "authors' BF"
PLAN = Path("trajectories") / "closed_loop" / "BF_tvlqr.csv"
PD_FILE = Path("trajectories") / "closed_loop" / "hyperparameters_BF_pid.txt"
TVLQR_FILE = Path("trajectories") / "closed_loop" / "hyperparameters_BF_tvlqr.txt"
CONTROLLERS = ("authors_pd", "authors_tvlqr")
LADDER = Ladder.uniform(4, 0.34)
SUPPORT_BAR = 1
SETTLE_S = 0.5  # the motor off after the catch, as the pause before the next release


def _numbers(text: str) -> list[float]:
    return [float(v) for v in re.findall(r"[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?", text)]


def read_hyperparameters(path: Path) -> dict[str, list[float]]:
    """``name=[numbers ...]`` blocks of an authors' hyperparameter file (Kp, Q, R, ...)."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise UsageError(str(path), f"cannot read ({exc.strerror})") from None
    blocks = re.findall(r"^([A-Za-z][\w ()]*)=(.*?)(?=^[A-Za-z][\w ()]*=|\Z)", text, re.M | re.S)
    return {name.strip(): _numbers(value) for name, value in blocks}


def authors_pd_gains(upstream_dir: Path) -> PDGains:
    """Kp and Kd of their BF PD (their Ki, 1 N m/(rad s), has no counterpart in ours)."""
    values = read_hyperparameters(upstream_dir / PD_FILE)
    return PDGains(kp_nm_rad=values["Kp"][0], kd_nms_rad=values["Kd"][0])


def authors_tvlqr_weights(upstream_dir: Path) -> TVLQRWeights:
    """The diagonals of their BF Q and Qf and their R."""
    values = read_hyperparameters(upstream_dir / TVLQR_FILE)
    q, qf = (np.reshape(values[k], (4, 4)) for k in ("Q", "Qf"))
    return TVLQRWeights(q_diag=tuple(np.diag(q)), qf_diag=tuple(np.diag(qf)), r=values["R"][0])


def register_authors_controllers(upstream_dir: Path) -> None:
    """Make ``authors_pd`` and ``authors_tvlqr`` available to swing nodes."""
    gains, weights = authors_pd_gains(upstream_dir), authors_tvlqr_weights(upstream_dir)
    register_controller(
        "authors_pd", lambda robot, support, both, limit: PDController(gains, limit), ("BF",)
    )
    register_controller(
        "authors_tvlqr",
        lambda robot, support, both, limit: TVLQRController(
            robot.pinned(Support.HOOK_1 if both else support), weights, None, limit
        ),
        ("BF",),
    )


def _mission(plan_template: str, controller: str, x0: np.ndarray):
    steps = (
        node(
            "swing",
            _WHERE,
            behavior="BF",
            controller=controller,
            trajectory=plan_template,
            plan="hook_1",
        ),
        node("catch", _WHERE, kind="FC"),
        node("idle", _WHERE, duration_s=SETTLE_S),
        node("at_fixed_point", _WHERE, point="F"),
    )
    return code_mission(
        name="authors_bf",
        description="the authors' BF plan from the scene's release, then FC and a rest",
        ladder=LADDER,
        start=InitialCondition(
            fixed_point=None, x=tuple(float(v) for v in x0), support_bar=SUPPORT_BAR
        ),
        max_time_s=6.0,
        root=node("sequence", _WHERE, *steps, memory=True),
    )


@dataclass(frozen=True)
class Landing:
    """One trial: did it land (the mission succeeded, the swing groove is seated on bar 2 at
    the end and the support holds bar 1), did the mission succeed, is the support's groove
    seated at the end (else the bar rests off it, in the hook), the runner's message, how
    near the swing hook's groove came to the target bar's centre (m, ground truth, every
    control period), where it was then and at the end as (along the ladder, up) from that
    centre (m; along < 0 is short of the bar), and the support groove's worst distance from
    its own bar."""

    controller: str
    seed: int
    landed: bool
    mission_success: bool
    support_seated: bool
    message: str
    start: tuple[float, float, float, float]
    closest_m: float
    closest_offset_m: tuple[float, float]
    end_offset_m: tuple[float, float]
    support_worst_m: float


class _Watched(SimBackend):
    """The backend, noting the swing hook's (hook_2's) nearest approach to bar 2, its
    offset there and at the last step, and the support groove's worst offset from bar 1."""

    closest_m = math.inf
    closest_offset_m = (math.nan, math.nan)
    end_offset_m = (math.nan, math.nan)
    support_worst_m = 0.0

    def step(self) -> None:
        super().step()
        offset = self.scene.groove_yz(self.data, Support.HOOK_2) - LADDER.bar_yz(SUPPORT_BAR + 1)
        self.end_offset_m = (float(offset[0]), float(offset[1]))
        distance = float(np.linalg.norm(offset))
        if distance < self.closest_m:
            self.closest_m, self.closest_offset_m = distance, self.end_offset_m
        support = self.scene.groove_yz(self.data, Support.HOOK_1) - LADDER.bar_yz(SUPPORT_BAR)
        self.support_worst_m = max(self.support_worst_m, float(np.linalg.norm(support)))


def fly_authors_bf(
    upstream_dir: Path,
    controllers: tuple[str, ...] = CONTROLLERS,
    seeds: range = range(100),
    scene: SceneConfig | None = None,
    sensor_std: float = SENSOR_NOISE_STD,
    release_seeds: range = range(5),
    robot: RobotModel | None = None,
    start: np.ndarray | None = None,
    start_std: np.ndarray = SIGMA_BR0,
) -> list[Landing]:
    """Every (controller, seed) trial; common random numbers: each controller meets the
    same starts and sensor noise. ``robot``: the controllers' and the EKF's model (give
    the scene's inertials to both); ``start``: the mean start instead of the scene's
    release, drawn with ``start_std`` (0: exactly)."""
    register_authors_controllers(upstream_dir)
    base = scene if scene is not None else SceneConfig()
    robot = robot if robot is not None else RobotModel()
    mean = (
        release_state(robot, 0.34, 0.34, Support.HOOK_1, seeds=release_seeds, scene=base)
        if start is None
        else np.asarray(start, dtype=float)
    )
    plan = Trajectory.from_upstream_csv(upstream_dir / PLAN)
    noise = ChannelNoise(std=sensor_std)
    sensors = SensorConfig(
        elbow_pos_rad=noise, elbow_vel_rad_s=noise, imu_gyro_rad_s=noise, imu_attitude_rad=noise
    )
    results = []
    with tempfile.TemporaryDirectory(prefix="acromonk_authors_bf_") as folder:
        plan.to_csv(Path(folder) / "BF.hook_1.csv")
        template = str(Path(folder) / "BF.{support}.csv")
        for seed in seeds:
            config = SimConfig(scene=replace(base, ladder=LADDER), sensors=sensors, seed=seed)
            x0 = released_start(
                SimBackend(config),
                mean,
                start_std,
                np.random.default_rng(seed),
                SUPPORT_BAR,
                _WHERE,
            )
            for controller in controllers:
                backend = _Watched(config)
                mission = _mission(template, controller, x0)
                estimator = ImuEncoderEkf(robot.damped())
                runner = Runner(mission, backend, estimator, robot)
                result = runner.run(seed=seed)
                truth = backend.ground_truth()
                swing_seated = truth.seated_bar[Support.HOOK_2] == SUPPORT_BAR + 1
                support_seated = truth.seated_bar[Support.HOOK_1] == SUPPORT_BAR
                support_holds = truth.holds(Support.HOOK_1, SUPPORT_BAR)
                start = tuple(x0.tolist())
                results.append(
                    Landing(
                        controller,
                        seed,
                        result.success and swing_seated and support_holds,
                        result.success,
                        support_seated,
                        result.message,
                        start,
                        backend.closest_m,
                        backend.closest_offset_m,
                        backend.end_offset_m,
                        backend.support_worst_m,
                    )
                )
    return results
