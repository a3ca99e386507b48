"""The state a release leaves the robot in, measured in the contact scene as a mission flies it.

A swing plan must start where its release ends: BF where BR from rest in B ends (the swing
hook on the bar ``gap_behind_m`` behind), FB where FR from rest in F ends (the swing hook on
the bar ``gap_ahead_m`` ahead). The tree's own nodes (at_fixed_point, idle, release; FR
retried as ``backward_brachiation`` retries it) run on the MuJoCo backend through the EKF,
and the ground-truth pinned state at the tick the release succeeds (where the swing takes
over) is averaged over seeds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors.actions import RELEASE_PROFILES
from acromonk_bt.behaviors.loader import Mission
from acromonk_bt.errors import UsageError
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.eval.logs import RunLog
from acromonk_bt.eval.missions import code_mission, node
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support, motor_sign
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import ActuatorConfig, SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.sim.sensors import SensorConfig

_WHERE = "release state"
# where each release starts, and the bar its swing hook leaves (support bar 1)
_START = {"BR": (FixedPoint.B, 0), "FR": (FixedPoint.F, 2)}
# trees/lib/brachiation.yaml, front_release: a jammed FR rests FR_REST_S at zero torque (the
# front hook drops back into its groove) and is tried again, FR_RETRIES more times
FR_RETRIES = 3
FR_REST_S = 0.5
BR_JAMMED_TORQUE_NM = 3.0  # trees/lib/brachiation.yaml: a BR that did not lift, tried harder


def release_mission(ladder: Ladder, support: Support, pause_s: float, kind: str = "BR") -> Mission:
    """From rest in B (BR) or F (FR) on bar 1: wait ``pause_s`` (the missions' ``pause_s``),
    then the release, tried again as the missions' trees try it (FR after a rest, BR once
    more harder)."""
    point, _ = _START[kind]
    release = node("release", _WHERE, kind=kind)
    if kind == "FR":
        rest = node("idle", _WHERE, duration_s=FR_REST_S)
        again = node("sequence", _WHERE, rest, node("release", _WHERE, kind=kind), memory=True)
        retried = node("retry", _WHERE, again, num_failures=FR_RETRIES)
        release = node("selector", _WHERE, release, retried, memory=True)
    else:
        harder = node("release", _WHERE, kind=kind, torque_nm=BR_JAMMED_TORQUE_NM)
        release = node("selector", _WHERE, release, harder, memory=True)
    steps = (
        node("at_fixed_point", _WHERE, point=point.value),
        node("idle", _WHERE, duration_s=pause_s),
        release,
    )
    return code_mission(
        name=f"release {kind}",
        description=f"{kind} from rest in {point.value}",
        ladder=ladder,
        start=InitialCondition(point, support_bar=1, support=Support(support)),
        max_time_s=pause_s + 5.0,
        root=node("sequence", _WHERE, *steps, memory=True),
    )


def release_state(
    model: RobotModel,
    gap_behind_m: float,
    gap_ahead_m: float,
    support: Support,
    pause_s: float = 1.0,
    seeds: range = range(5),
    kind: str = "BR",
    scene: SceneConfig | None = None,
    actuator: ActuatorConfig | None = None,
) -> np.ndarray:
    """Mean ground-truth pinned state [q1, q2, dq1, dq2] when the release succeeds, over
    ``seeds``, in ``scene`` (the default scene's; its ladder is replaced by the gaps'), with
    the elbow motor's ``actuator`` response (None: the torque acts at once).

    Raises ``UsageError`` when the release fails to lift the hook for some seed, or leaves
    the support hook off its bar: neither seated (groove within the seat tolerance of the
    bar's centre) nor touching it (at the hand-over it may be rocking in its groove, a
    fraction of a millimetre off the bar, or sliding back into it).
    """
    if kind not in _START:
        raise UsageError(_WHERE, f"release kind {kind!r}", "use BR or FR")
    ladder = Ladder((0.0, gap_behind_m, gap_behind_m + gap_ahead_m), where=_WHERE)
    mission = release_mission(ladder, support, pause_s, kind)
    point, left_bar = _START[kind]
    hook = Support(support)
    config = replace(scene, ladder=ladder) if scene is not None else SceneConfig(ladder=ladder)
    states = []
    for seed in seeds:
        sim = SimConfig(scene=config, seed=seed)
        backend = SimBackend(sim if actuator is None else replace(sim, actuator=actuator))
        estimator = ImuEncoderEkf(model.damped())
        result = Runner(mission, backend, estimator, model).run(seed=seed)
        truth = backend.ground_truth()
        on_bar = truth.holds(hook, 1)
        if not result.success or not on_bar:
            problem = result.message if not result.success else "the support hook is off its bar"
            raise UsageError(
                _WHERE,
                f"{kind} from {point.value} with gaps {gap_behind_m:.3f} / "
                f"{gap_ahead_m:.3f} m failed (seed {seed}, bar {left_bar}): {problem}",
                "the release needs a gap the hook can leave",
            )
        states.append(backend.pinned_state(hook))
    return np.mean(states, axis=0)


@dataclass(frozen=True)
class ReleaseTrace:
    """One BR from ``support``: the clock from the torque's onset (s), the states (n, 4) in
    the pinned frame of the support as a log of that support would show them (the elbow rate
    positive in the release's direction), and the sample where the release switched to the
    swing."""

    label: str
    support: Support
    time_s: np.ndarray
    x: np.ndarray
    switch: int

    @property
    def switch_x(self) -> np.ndarray:
        return self.x[self.switch]


def logged_back_releases(log: RunLog, label: str) -> list[ReleaseTrace]:
    """The BRs of an authors' robot log: before each swing, the run of ticks commanding the
    same nonzero torque as the tick before the swing (the release's constant torque); the
    last of them is the switch. Swings from hook_2 (negative BR torque in the motor's
    convention) have their elbow angle and rate negated, so that every trace reads as
    hook_1's."""
    starts = np.flatnonzero(
        (log.swing >= 0) & (np.concatenate([[-1], log.swing[:-1]]) != log.swing)
    )
    traces = []
    for k, first in enumerate(starts):
        last = first - 1
        command = log.torque_cmd_nm[last] if last >= 0 else math.nan
        if not math.isfinite(command) or command == 0.0:
            continue
        begin = last
        while begin > 0 and log.torque_cmd_nm[begin - 1] == command and log.swing[begin - 1] < 0:
            begin -= 1
        x = log.x[begin : last + 1].copy()
        if command < 0.0:
            x[:, [1, 3]] *= -1.0
        time_s = log.time_s[begin : last + 1] - log.time_s[begin]
        traces.append(
            ReleaseTrace(
                f"{label} #{k + 1} ({command:+.1f} N m)",
                Support.HOOK_1 if command > 0.0 else Support.HOOK_2,
                time_s,
                x,
                x.shape[0] - 1,
            )
        )
    return traces


def simulated_back_release(
    scene: SceneConfig,
    label: str,
    torque_nm: float = 2.5,
    actuator: ActuatorConfig | None = None,
    rate_hz: float = 1000.0,
    duration_s: float = 0.2,
    as_encoder_reads: bool = False,
) -> ReleaseTrace:
    """BR from rest in B on bar 1 (hook_1), the constant ``torque_nm`` from t = 0 for
    ``duration_s``, ideal sensors at ``rate_hz``: the true states; the switch where the
    release node would switch on the true state (after 0.05 s, dq2 > 1.45 rad/s).
    ``as_encoder_reads``: the elbow as the encoder reads it (the rotor's side of a
    gearbox's play) and q1 as link 2's angle minus it, the way the robot logs them."""
    profile = RELEASE_PROFILES["BR"]
    sim = SimConfig(scene=scene, control_rate_hz=rate_hz, sensors=SensorConfig())
    backend = SimBackend(sim if actuator is None else replace(sim, actuator=actuator))
    backend.reset(InitialCondition(FixedPoint.B, support_bar=1, support=Support.HOOK_1))

    def state() -> np.ndarray:
        x = backend.pinned_state(Support.HOOK_1)
        if as_encoder_reads:
            s, d = backend.scene, backend.data
            q2 = float(d.qpos[s.qpos_adr[s.encoder_joint]])
            dq2 = float(d.qvel[s.dof_adr[s.encoder_joint]])
            x = np.array([x[0] + x[1] - q2, q2, x[2] + x[3] - dq2, dq2])
        return x

    time_s, states = [0.0], [state()]
    for _ in range(round(duration_s * rate_hz)):
        backend.apply(torque_nm)
        backend.step()
        time_s.append(backend.time_s)
        states.append(state())
    t, x = np.asarray(time_s), np.asarray(states)
    late = np.flatnonzero(
        (t >= profile.min_duration_s) & (x[:, 3] > profile.velocity_threshold_rad_s)
    )
    return ReleaseTrace(label, Support.HOOK_1, t, x, int(late[0]) if late.size else t.size - 1)


@dataclass(frozen=True)
class FrontRelease:
    """One FR flown open loop with a logged torque (distances in m from the bars' centres)."""

    support_worst_m: float  # the support groove's largest distance from bar 1
    support_m: float  # at the hand-over (where the logged plan starts)
    front_m: float  # the front groove from bar 2, at the hand-over
    x: np.ndarray  # the pinned state hanging from the support, at the hand-over
    time_s: np.ndarray  # each control tick from the torque's onset
    encoder_rad: np.ndarray  # the elbow as the encoder reads it (pinned q2 sign), from its start


def fly_logged_fr(
    log: RunLog, scene: SceneConfig, support: Support, rest_s: float, limit_nm: float
) -> FrontRelease:
    """FR from rest in F (bar 1, after ``rest_s``) with the torque the robot's motor
    measured in ``log`` (FB_pd_1x_: -3.5 N m rising over ~7 ms, -2.5 from 0.042 s, +3 from
    0.054 s) until its plan's first sample (0.214 s), clipped to ``limit_nm`` (the log
    peaks at 3.73), open loop at 1 kHz, ideal sensors."""
    end = int(np.flatnonzero(log.x_des[:, 1] != 0.0)[0])  # the plan's first sample
    t_log, u_log = log.time_s[:end], np.clip(log.torque_nm[:end], -limit_nm, limit_nm)
    ladder = scene.ladder
    backend = SimBackend(SimConfig(scene=scene, control_rate_hz=1000.0, sensors=SensorConfig()))
    backend.reset(InitialCondition(FixedPoint.F, support_bar=1, support=support))
    for _ in range(round(rest_s * 1000.0)):
        backend.apply(0.0)
        backend.step()
    t0, worst = backend.time_s, 0.0
    sign = motor_sign(support)
    encoder_0 = sign * backend.read().elbow_pos_rad
    time_s, encoder = [], []
    while backend.time_s - t0 < log.time_s[end]:
        backend.apply(sign * float(np.interp(backend.time_s - t0, t_log, u_log)))
        backend.step()
        time_s.append(backend.time_s - t0)
        encoder.append(sign * backend.read().elbow_pos_rad - encoder_0)
        truth = backend.ground_truth()
        worst = max(worst, float(np.linalg.norm(truth.groove_yz_m[support] - ladder.bar_yz(1))))
    return FrontRelease(
        support_worst_m=worst,
        support_m=float(np.linalg.norm(truth.groove_yz_m[support] - ladder.bar_yz(1))),
        front_m=float(np.linalg.norm(truth.groove_yz_m[support.other] - ladder.bar_yz(2))),
        x=backend.pinned_state(support),
        time_s=np.asarray(time_s),
        encoder_rad=np.asarray(encoder),
    )
