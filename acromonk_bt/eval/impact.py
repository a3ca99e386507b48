"""The catch's impact against its outcome: does the landing on the bar ahead unhook the
old support, and does the new hook stay seated (issue 20, its first, scene-independent step).

The robot hangs from hook_1 on bar 1 as the shipped BF plan ends (``trajectories/BF.hook_1``):
the swing hook (hook_2) about to land on bar 2. Its groove is placed
``standoff_m`` back from that seat along the chosen direction and given the chosen velocity
(speed and direction in the swing plane, through the pinned model's Jacobian: the support
hook's groove is the pinned frame's origin, so it stays put in its own groove). A constant
elbow torque acts from the start, through the impact, for ``torque_s``; then the elbow is
idle. After ``duration_s`` the scene's ground truth says which hooks hold:

- old hook kept: hook_1 seated on bar 1 or touching it (at the hand-over it may rock in its
  groove, a fraction of a millimetre off the bar: ``release.release_state``'s rule);
- new hook seated: hook_2's groove within the scene's seat tolerance of bar 2's centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import Enum
from pathlib import Path

import numpy as np

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.errors import UsageError
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import resource_path
from acromonk_bt.sim.backend import GroundTruth, SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.sim.sensors import SensorConfig
from acromonk_bt.trajectory import Trajectory

_WHERE = "impact"
PLAN = resource_path("trajectories", "BF.hook_1.csv")  # the shipped BF plan, hook_1
LADDER = Ladder.uniform(4, 0.34)
OLD_BAR, NEW_BAR = 1, 2  # hook_1 hangs from bar 1, hook_2 lands on bar 2
OLD, NEW = Support.HOOK_1, Support.HOOK_2
MOTOR_LIMIT_NM = 3.5  # every commanded torque stays within the robot's motor limit


class Outcome(str, Enum):
    """Which hooks hold after the impact."""

    CATCH = "catch"  # new hook seated, old kept: the ordinary catch, a BR must follow
    FLOW = "flow"  # new hook seated, old released: the flowing gait's landing
    MISS = "miss"  # new hook not seated, old kept: the recovery's case
    FALL = "fall"  # neither holds: the impact knocked the new hook off too
    BLOCKED = "blocked"  # no approach: from this direction the hook starts inside the bar


@dataclass(frozen=True)
class Impact:
    """The swing hook's groove velocity relative to the bar, m/s, at ``standoff_m`` before
    its seat: ``angle_deg`` from straight down, positive toward the bar's far side (away
    from the support, +y); and the elbow torque held through it (motor convention: FC's
    push into the groove is negative)."""

    speed_m_s: float
    angle_deg: float
    torque_nm: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.speed_m_s <= 5.0:
            raise UsageError(_WHERE, f"impact speed {self.speed_m_s} m/s", "use 0..5 m/s")
        if not -90.0 <= self.angle_deg <= 90.0:
            raise UsageError(_WHERE, f"impact angle {self.angle_deg} deg", "use -90..90 deg")
        if abs(self.torque_nm) > MOTOR_LIMIT_NM:
            raise UsageError(
                _WHERE, f"elbow torque {self.torque_nm} N m", f"use |torque| <= {MOTOR_LIMIT_NM}"
            )

    @property
    def direction_yz(self) -> np.ndarray:
        angle = math.radians(self.angle_deg)
        return np.array([math.sin(angle), -math.cos(angle)])


@dataclass(frozen=True)
class ImpactSetup:
    """How an impact is flown: the start's distance from the seat, the torque's duration,
    the time until the hooks are looked at, the simulation rate."""

    standoff_m: float = 0.008  # the groove this far from its seat: ~1 bar radius + clearance
    torque_s: float = 0.15  # FC pushes 0.1 s; the impact comes within the first 0.05 s
    # hooks looked at this long after the start: a hook the impact threw up to 19 mm from
    # its seat (mesh scene) may still be sliding back at 0.5 s; 1.0 and 1.3 s agree on
    # 131 of 132 mesh-scene impacts
    duration_s: float = 1.0
    rate_hz: float = 1000.0
    # the state handed on is read this long after the old hook let go: the new hook's
    # contact is over by then (the bench's impacts release 9-30 ms after the start)
    carried_after_s: float = 0.02

    def __post_init__(self) -> None:
        if self.standoff_m <= 0.0 or self.duration_s <= self.torque_s or self.torque_s < 0.0:
            raise UsageError(
                _WHERE, "standoff must be > 0, 0 <= torque_s < duration_s", "see ImpactSetup"
            )


@dataclass(frozen=True)
class ImpactResult:
    """One impact: its outcome, the ground truth behind it, and what the hook really met.

    ``contact_speed_m_s``, ``contact_angle_deg``: the groove's velocity (as ``Impact``'s)
    over the period in which hook_2 first touches bar 2, nan if it never did (gravity and
    the torque speed it up over the standoff). ``old_left_s``: when hook_1 first lost bar 1
    (neither seated nor touching; nan if never). ``new_dislodged_m``: how far the new
    hook's groove was thrown from bar 2's centre after it first seated (nan if it never
    seated): the impact's nearness to knocking it off. ``kinetic_in_j``: the robot's
    kinetic energy at that first contact (hanging from hook_1); ``kinetic_out_j`` and
    ``state_out``: its kinetic energy and pinned state hanging from hook_2,
    ``carried_after_s`` after the old hook let go (nan if it never did): what a flowing
    landing hands the next swing. With the elbow idle, out - in is what the impact took."""

    impact: Impact
    outcome: Outcome
    seated_bar: dict[Support, int | None]
    touching_bars: dict[Support, tuple[int, ...]]
    contact_speed_m_s: float = math.nan
    contact_angle_deg: float = math.nan
    old_left_s: float = math.nan
    new_dislodged_m: float = math.nan
    kinetic_in_j: float = math.nan
    kinetic_out_j: float = math.nan
    state_out: tuple[float, float, float, float] = (math.nan,) * 4

    @property
    def carried_fraction(self) -> float:
        """The share of the landing's kinetic energy the swing after it starts with."""
        return self.kinetic_out_j / self.kinetic_in_j

    @property
    def old_kept(self) -> bool:
        return self.outcome in (Outcome.CATCH, Outcome.MISS, Outcome.BLOCKED)

    @property
    def new_seated(self) -> bool:
        return self.outcome in (Outcome.CATCH, Outcome.FLOW)


def speed_and_angle(velocity_yz: np.ndarray) -> tuple[float, float]:
    """A groove velocity as ``Impact`` reads it: speed (m/s), degrees from straight down."""
    return float(np.linalg.norm(velocity_yz)), math.degrees(
        math.atan2(velocity_yz[0], -velocity_yz[1])
    )


def plan_end_impact(plan_path: Path = PLAN) -> Impact:
    """The shipped BF plan's end as an impact: its swing hook's speed and direction (the
    plan ends 29 mm above the bar, moving down its support arm's arc)."""
    xf = Trajectory.from_csv(plan_path).xf
    velocity = RobotModel().pinned(OLD).frame_velocity(NEW.value, xf[:2], xf[2:])
    return Impact(*speed_and_angle(velocity))


def _seat_yz(backend: SimBackend) -> np.ndarray:
    """hook_2's groove relative to hook_1's at the scene's own F (both hooks resting on
    their bars: the mesh hooks' grooves sit on the lips, not on the bar's centre)."""
    backend.reset(InitialCondition(FixedPoint.F, support_bar=OLD_BAR, support=OLD))
    truth = backend.ground_truth()
    return truth.groove_yz_m[NEW] - truth.groove_yz_m[OLD]


def _old_holds(truth: GroundTruth) -> bool:
    return truth.holds(OLD, OLD_BAR)


class ImpactBench:
    """Impacts in one scene (its ladder replaced by ``LADDER``); ideal sensors."""

    def __init__(self, scene: SceneConfig | None = None, setup: ImpactSetup | None = None):
        base = scene if scene is not None else SceneConfig()
        self.setup = setup if setup is not None else ImpactSetup()
        config = SimConfig(
            scene=replace(base, ladder=LADDER),
            control_rate_hz=self.setup.rate_hz,
            sensors=SensorConfig(),
        )
        self.backend = SimBackend(config)
        self.pinned = self.backend.scene.robot.pinned(OLD)
        self.pinned_new = self.backend.scene.robot.pinned(NEW)
        self.seat_yz = _seat_yz(self.backend)

    def start_state(self, impact: Impact) -> np.ndarray:
        """The pinned state [q1, q2, dq1, dq2] (hook_1) before ``impact``."""
        direction = impact.direction_yz
        q = self.pinned.inverse_kinematics(
            self.seat_yz - self.setup.standoff_m * direction, elbow_up=True
        )
        dq = self.pinned.inverse_kinematics_velocity(q, impact.speed_m_s * direction)
        return np.concatenate([q, dq])

    def fly(self, impact: Impact) -> ImpactResult:
        """Place, push, simulate, look."""
        backend, setup, scene = self.backend, self.setup, self.backend.scene
        x0 = self.start_state(impact)
        backend.reset(InitialCondition(fixed_point=None, x=tuple(x0.tolist()), support_bar=OLD_BAR))
        start = backend.ground_truth()
        if NEW_BAR in start.touching_bars[NEW] or start.seated_bar[NEW] is not None:
            return ImpactResult(impact, Outcome.BLOCKED, start.seated_bar, start.touching_bars)
        contact: np.ndarray | None = None
        old_left = dislodged = kinetic_in = kinetic_out = math.nan
        state_out = (math.nan,) * 4
        bar_yz = LADDER.bar_yz(NEW_BAR)
        torque_ticks = round(setup.torque_s * setup.rate_hz)
        for tick in range(round(setup.duration_s * setup.rate_hz)):
            x = backend.pinned_state(OLD)  # the groove's velocity as it meets the bar
            velocity = self.pinned.frame_velocity(NEW.value, x[:2], x[2:])
            backend.apply(impact.torque_nm if tick < torque_ticks else 0.0)
            backend.step()
            if contact is None or math.isnan(old_left):
                truth = backend.ground_truth()
                if contact is None and NEW_BAR in truth.touching_bars[NEW]:
                    contact = velocity
                    kinetic_in = self.pinned.kinetic_energy(x)
                if math.isnan(old_left) and not _old_holds(truth):
                    old_left = backend.time_s
            elif math.isnan(kinetic_out) and backend.time_s >= old_left + setup.carried_after_s:
                handed_on = backend.pinned_state(NEW)
                kinetic_out = self.pinned_new.kinetic_energy(handed_on)
                state_out = tuple(float(v) for v in handed_on)
            if math.isnan(dislodged):
                if scene.seated_bar(backend.data, NEW) == NEW_BAR:
                    dislodged = 0.0
            else:
                off_m = float(np.linalg.norm(scene.groove_yz(backend.data, NEW) - bar_yz))
                dislodged = max(dislodged, off_m)
        end = backend.ground_truth()
        outcome = {
            (True, True): Outcome.CATCH,
            (False, True): Outcome.FLOW,
            (True, False): Outcome.MISS,
            (False, False): Outcome.FALL,
        }[(_old_holds(end), end.seated_bar[NEW] == NEW_BAR)]
        speed, angle = speed_and_angle(contact) if contact is not None else (math.nan,) * 2
        return ImpactResult(
            impact,
            outcome,
            end.seated_bar,
            end.touching_bars,
            speed,
            angle,
            old_left,
            dislodged,
            kinetic_in,
            kinetic_out,
            state_out,
        )


def impact_map(
    scene: SceneConfig | None,
    speeds_m_s: tuple[float, ...],
    angles_deg: tuple[float, ...],
    torques_nm: tuple[float, ...],
    setup: ImpactSetup | None = None,
) -> dict[tuple[float, float, float], ImpactResult]:
    """Every (torque, angle, speed) impact in ``scene``."""
    bench = ImpactBench(scene, setup)
    return {
        (torque, angle, speed): bench.fly(Impact(speed, angle, torque))
        for torque in torques_nm
        for angle in angles_deg
        for speed in speeds_m_s
    }


@dataclass(frozen=True)
class FlowMargin:
    """Along the speed axis at one (torque, angle): the speeds whose landing flows, and the
    slowest faster impact that knocks the new hook off too (nan: none in the sweep), and
    the farthest a flowing landing threw the new hook's groove from its seat (m)."""

    torque_nm: float
    angle_deg: float
    flow_speeds_m_s: tuple[float, ...]
    first_fall_above_m_s: float
    max_dislodged_m: float

    @property
    def margin_m_s(self) -> float:
        """From the fastest flowing speed to the first knock-off above it."""
        if not self.flow_speeds_m_s:
            return math.nan
        return self.first_fall_above_m_s - max(self.flow_speeds_m_s)


def flow_margins(results: dict[tuple[float, float, float], ImpactResult]) -> list[FlowMargin]:
    """``FlowMargin`` of every (torque, angle) column that flows at some speed."""
    columns: dict[tuple[float, float], list[ImpactResult]] = {}
    for (torque, angle, _), result in results.items():
        columns.setdefault((torque, angle), []).append(result)
    margins = []
    for (torque, angle), column in columns.items():
        column.sort(key=lambda r: r.impact.speed_m_s)
        flowing = [r for r in column if r.outcome is Outcome.FLOW]
        flows = tuple(r.impact.speed_m_s for r in flowing)
        if not flows:
            continue
        falls = [
            r.impact.speed_m_s
            for r in column
            if r.outcome is Outcome.FALL and r.impact.speed_m_s > max(flows)
        ]
        dislodged = max(r.new_dislodged_m for r in flowing)
        margins.append(
            FlowMargin(torque, angle, flows, min(falls) if falls else math.nan, dislodged)
        )
    return margins
