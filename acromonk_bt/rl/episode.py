"""One BF swing in the contact sim, shared by training and evaluation (numpy only).

The swing starts where the robot's BF starts: after the paper's back release, reproduced
in the MuJoCo scene (+2.5 N m for >= 0.05 s until the measured elbow rate exceeds
1.45 rad/s), not at the paper's x_BR0: our hook lets go of the bar differently from the
robot's (tests/test_sim_contact.py measures x_BR0 + 3..4 sigma), and the policy must work
from the state our BR really leaves.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.control.base import Controller
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.model import Support, motor_sign
from acromonk_bt.rl.reward import TARGET_TOLERANCE_RAD, BFGeometry
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.trajectory import Trajectory

# Paper Sec. III-B: spread of the state at the BR -> BF switch over 20 trials.
SIGMA_BR0 = np.array([0.03, 0.03, 0.08, 0.11])
SUPPORT_LOST_M = 0.01  # support groove this far from its bar centre: the robot fell off
LANDED_BELOW_M = 0.005  # a target-bar contact with the groove lower than this is from below
# After the release the swing hook's tip drags off the back bar for ~40 ms, touching it at
# most 0.006 mm deep; a hook driven back into the bar sinks 0.7 mm or more (solref 5 ms).
GRAZE_DEPTH_M = 0.0001
CATCH_IDLE_S, CATCH_TORQUE_NM, CATCH_S, REST_S = 0.1, -0.8, 0.1, 0.3  # paper Sec. III-B
PREVIOUS_OBS_NOISE_STD = 0.025  # the mission start's first BF sees the state as the env does


@dataclass(frozen=True)
class SwingConfig:
    """The scene and the start of the swing."""

    scene: SceneConfig = field(default_factory=SceneConfig)
    support: Support = Support.HOOK_1
    support_bar: int = 2
    control_rate_hz: float = 250.0  # paper Sec. III-C2
    settle_s: float = 0.2  # at B before the release, so contacts are at rest
    release_torque_nm: float = 2.5
    release_min_s: float = 0.05
    release_elbow_vel_rad_s: float = 1.45
    release_timeout_s: float = 0.3
    start_noise_scale: float = 1.0  # times SIGMA_BR0 added to the released state
    # Probability that a start is an arrival instead of a release: the swing groove up to
    # 4.5 cm behind and 6 cm above the target bar, moving forward and down (a start-state
    # curriculum). A policy from BR parks the hook's tip on the back of the bar (groove
    # 3 cm behind, at bar height); starts there and above teach what seats the hook,
    # which BR starts rarely find.
    arrival_start_probability: float = 0.0
    arrival_offset_m: tuple[tuple[float, float], tuple[float, float]] = (
        (-0.045, 0.01),
        (-0.01, 0.06),
    )
    arrival_velocity_m_s: tuple[tuple[float, float], tuple[float, float]] = (
        (0.0, 0.6),
        (-0.8, 0.0),
    )
    # Probability that a start is the mission's: the other arm first flies its BF onto the
    # support bar (TVLQR on its shipped plan, from the bar behind), the paper's catch pushes
    # its hook in, and BR follows at once, with the robot still swinging (forward_5x flies
    # BR right after each catch). A policy trained only on releases from rest completed 5
    # of 10 forward_5x seeds without a pause (docs/rl.md). If that first BF does not seat
    # the hook, the start is the release from rest.
    mission_start_probability: float = 0.0
    mission_hold_s: float = 0.4  # the first BF's hold after its plan (the tree's swing hold_s)


class BFSwing:
    """The contact sim set up for BF swings from ``config.support_bar``.

    ``start(rng)`` releases the back hook and returns the pinned state; ``step(u)``
    applies the pinned-model torque for one control period; ``contacts()`` says whether
    something other than the support hook on its bar and the swing hook seating on the
    target bar from above touches.
    """

    def __init__(self, config: SwingConfig | None = None) -> None:
        self.config = config if config is not None else SwingConfig()
        cfg = self.config
        self.backend = SimBackend(SimConfig(scene=cfg.scene, control_rate_hz=cfg.control_rate_hz))
        scene = self.backend.scene
        self.support, self.swing = cfg.support, cfg.support.other
        self.pinned = scene.robot.pinned(cfg.support)
        self.geometry = BFGeometry.from_ladder(self.pinned, scene.ladder, cfg.support_bar)
        self._sign = motor_sign(cfg.support)
        m = scene.model
        arm = {hook: m.geom(f"{hook.value}_arm").id for hook in (self.support, self.swing)}
        self._support_hook = scene.hook_geoms[self.support] - {arm[self.support]}
        self._swing_hook = scene.hook_geoms[self.swing] - {arm[self.swing]}
        self._robot = scene.hook_geoms[self.support] | scene.hook_geoms[self.swing]
        self._support_bar_geom = scene.bar_geoms[cfg.support_bar]
        self._target_bar_geom = scene.bar_geoms[cfg.support_bar + 1]
        self._back_bar_geom = scene.bar_geoms[cfg.support_bar - 1]
        self._support_bar_yz = scene.ladder.bar_yz(cfg.support_bar)
        self._target_bar_yz = scene.ladder.bar_yz(cfg.support_bar + 1)

    @property
    def time_s(self) -> float:
        return self.backend.time_s

    def start(self, rng: np.random.Generator) -> np.ndarray:
        """Reset at B, settle, back-release, add ``start_noise_scale`` * sigma_BR0 noise.

        Noise that would push a hook into a bar is drawn again (up to 20 times, then none).
        With ``mission_start_probability``, the other arm first lands on the support bar
        (else, if its hook does not seat, the start from rest). With
        ``arrival_start_probability``, start above the target bar instead (a collision-free
        draw, else the release). Returns the pinned state the swing starts from.
        """
        cfg = self.config
        initial = InitialCondition(
            fixed_point=FixedPoint.B, support_bar=cfg.support_bar, support=cfg.support
        )
        seed = int(rng.integers(2**31))
        # no draw without mission starts: the seeded releases (rl evaluate's) stay as they were
        p_mission = cfg.mission_start_probability
        mission = p_mission > 0.0 and rng.random() < p_mission
        if not (mission and self._after_catch(seed, rng)):
            p_arrival = cfg.arrival_start_probability
            if p_arrival > 0.0 and rng.random() < p_arrival and self._arrive(initial, seed, rng):
                return self.state()
            self._settle(initial, seed)
        self._release()
        if cfg.start_noise_scale > 0.0:
            self._perturb(rng)
        return self.state()

    def _settle(self, initial: InitialCondition, seed: int) -> None:
        """Reset to ``initial`` and let the contacts come to rest for ``settle_s``."""
        backend = self.backend
        backend.reset(initial, seed=seed)
        for _ in range(round(self.config.settle_s / backend.control_period_s)):
            backend.step()

    def _arrive(self, initial: InitialCondition, seed: int, rng: np.random.Generator) -> bool:
        """Reset to a drawn arrival (``_arrival``) that no hook sinks into a bar from; False
        after 20 draws."""
        backend = self.backend
        for _ in range(20):
            x = self._arrival(rng)
            backend.reset(replace(initial, fixed_point=None, x=tuple(x)), seed=seed)
            if not self.collided() and not any(
                backend.data.contact[i].dist < -1e-3 for i in range(backend.data.ncon)
            ):
                return True
        return False

    def _after_catch(self, seed: int, rng: np.random.Generator) -> bool:
        """Fly the other arm's BF onto the support bar and catch it (the mission's BF
        before this one); True if the support hook is then seated in B, ready for BR."""
        cfg, backend = self.config, self.backend
        other = self.swing
        initial = InitialCondition(
            fixed_point=FixedPoint.B, support_bar=cfg.support_bar - 1, support=other
        )
        self._settle(initial, seed)
        sign = motor_sign(other)
        self._release(sign)
        tracker, plan, q_target = self._previous_swing
        tracker.reset(plan)
        period_s = backend.control_period_s
        t_s = 0.0
        while t_s < plan.duration_s + cfg.mission_hold_s:
            x = backend.pinned_state(other)
            if np.linalg.norm(x[:2] - q_target) < TARGET_TOLERANCE_RAD:
                break
            noise = rng.normal(0.0, PREVIOUS_OBS_NOISE_STD, 4)
            backend.apply(sign * tracker.torque(t_s, x + noise))
            backend.step()
            t_s += period_s
        self.catch(rest_s=0.0, sign=sign)
        return self.support_seated() and not self.collided()

    @cached_property
    def _previous_swing(self) -> tuple[Controller, Trajectory, np.ndarray]:
        """TVLQR on the other arm's shipped BF plan, and that swing's target q_F."""
        scene = self.backend.scene
        pinned = scene.robot.pinned(self.swing)
        geometry = BFGeometry.from_ladder(pinned, scene.ladder, self.config.support_bar - 1)
        tracker = make_controller("tvlqr", scene.robot, self.swing)
        return tracker, load_plan("BF", self.swing), geometry.q_target_rad

    def _arrival(self, rng: np.random.Generator) -> np.ndarray:
        """A pinned state with the swing groove near the target bar, moving as drawn."""
        cfg = self.config
        offset = np.array([rng.uniform(*r) for r in cfg.arrival_offset_m])
        velocity = np.array([rng.uniform(*r) for r in cfg.arrival_velocity_m_s])
        q = self.pinned.inverse_kinematics(self.geometry.p_front_m + offset, elbow_up=True)
        return np.concatenate([q, self.pinned.inverse_kinematics_velocity(q, velocity)])

    def _release(self, sign: float | None = None) -> None:
        """BR from B; ``sign``: the motor sign of the support (default: this swing's)."""
        cfg, backend = self.config, self.backend
        sign = self._sign if sign is None else sign
        start = backend.time_s
        while backend.time_s - start < cfg.release_timeout_s:
            elapsed = backend.time_s - start
            rate = sign * backend.read().elbow_vel_rad_s
            if elapsed >= cfg.release_min_s - 1e-9 and rate > cfg.release_elbow_vel_rad_s:
                return
            backend.apply(sign * cfg.release_torque_nm)
            backend.step()
        raise RuntimeError(f"back release did not pass the elbow rate in {cfg.release_timeout_s} s")

    def _perturb(self, rng: np.random.Generator) -> None:
        scene, data = self.backend.scene, self.backend.data
        x0 = self.state()
        groove = scene.groove_yz(data, self.support)
        for _ in range(20):
            noise = rng.normal(0.0, self.config.start_noise_scale * SIGMA_BR0)
            scene.set_pinned_state(data, x0 + noise, self.support, groove)
            if not any(data.contact[i].dist < -1e-3 for i in range(data.ncon)):
                return
        scene.set_pinned_state(data, x0, self.support, groove)

    def state(self) -> np.ndarray:
        """Ground-truth pinned x = [q1, q2, dq1, dq2] of the support."""
        return self.backend.pinned_state(self.support)

    def swing_groove(self, q: np.ndarray) -> np.ndarray:
        """p: the swing hook's groove (y, z) relative to the support bar, m."""
        return self.pinned.frame_position(self.swing.value, q)

    def catch(self, rest_s: float = REST_S, sign: float | None = None) -> None:
        """The paper's front catch (idle, then the push into the bar), then ``rest_s`` at
        zero torque; ``sign``: the motor sign of the support (default: this swing's)."""
        backend = self.backend
        sign = self._sign if sign is None else sign
        period_s = backend.control_period_s
        for duration_s, torque_nm in (
            (CATCH_IDLE_S, 0.0),
            (CATCH_S, CATCH_TORQUE_NM),
            (rest_s, 0.0),
        ):
            for _ in range(round(duration_s / period_s)):
                backend.apply(sign * torque_nm)
                backend.step()

    def step(self, u_nm: float) -> None:
        """Apply the pinned-model elbow torque ``u_nm`` for one control period."""
        self.backend.apply(self._sign * u_nm)
        self.backend.step()

    def collided(self) -> bool:
        """A robot geom touches anything but: the support hook its bar, the swing hook (not
        its arm) the target bar with its groove above the bar's centre (a landing), or the
        swing hook grazing the back bar (the release: its tip drags off the bar after the
        switch, as the robot's does)."""
        data = self.backend.data
        if data.ncon == 0:
            return False
        groove_z = self.backend.scene.groove_yz(data, self.swing)[1]
        landing_allowed = groove_z > self._target_bar_yz[1] - LANDED_BELOW_M
        contacts = data.contact  # its fields as arrays: no object per contact
        for dist, g1, g2 in zip(
            contacts.dist.tolist(), contacts.geom1.tolist(), contacts.geom2.tolist(), strict=True
        ):
            if dist > 0.0:
                continue
            mine, other = (g1, g2) if g1 in self._robot else (g2, g1)
            if mine in self._support_hook and other == self._support_bar_geom:
                continue
            if landing_allowed and mine in self._swing_hook and other == self._target_bar_geom:
                continue
            grazing = dist > -GRAZE_DEPTH_M
            if grazing and mine in self._swing_hook and other == self._back_bar_geom:
                continue
            return True
        return False

    def support_lost(self) -> bool:
        """The support groove has left its bar."""
        groove = self.backend.scene.groove_yz(self.backend.data, self.support)
        return bool(np.hypot(*(groove - self._support_bar_yz)) > SUPPORT_LOST_M)

    def support_seated(self) -> bool:
        """The support hook is still seated on its bar (the scene's seat test)."""
        scene = self.backend.scene
        return scene.seated_bar(self.backend.data, self.support) == self.config.support_bar

    def landed(self) -> bool:
        """The swing hook is seated on the target bar (the scene's seat test)."""
        scene = self.backend.scene
        return scene.seated_bar(self.backend.data, self.swing) == self.config.support_bar + 1
