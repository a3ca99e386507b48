"""Open-loop replay of the authors' BF torque after a simulated BR (issue 3 acceptance).

Result: the swing falls ~0.5 m short of the front bar. Not the contact's fault: the pinned
model with the URDF's damping (0.044 hook, 0.06 elbow) misses the same way from the same
state, and without damping the same torques land the hook within ~4 cm of the bar. The
authors planned without damping and closed the loop with PD/TVLQR; open loop, the 0.06 N m
s/rad elbow loss alone at ~5 rad/s drains the swing.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.sim.backend import SimBackend
from acromonk_bt.trajectory import Trajectory


def _rollout(model: RobotModel, plan: Trajectory, x0: np.ndarray, t0_s: float = 0.0) -> np.ndarray:
    solution = solve_ivp(
        lambda t, x: model.f(x, plan.input(t)),
        (t0_s, plan.duration_s),
        x0,
        max_step=0.002,
        rtol=1e-9,
        atol=1e-9,
    )
    return solution.y[:, -1]


def test_open_loop_bf_replay_after_back_release(upstream_dir: Path) -> None:
    plan = Trajectory.from_upstream_csv(upstream_dir / "trajectories" / "BF_traj.csv")
    backend = SimBackend()
    backend.reset(InitialCondition(fixed_point=FixedPoint.B, support_bar=2))
    for _ in range(60):
        backend.step()
    start = backend.time_s
    while not (backend.time_s - start >= 0.05 - 1e-9 and backend.read().elbow_vel_rad_s > 1.45):
        backend.apply(2.5)
        backend.step()
    x_switch = backend.pinned_state(Support.HOOK_1)
    swing_start = backend.time_s
    front_bar = backend.scene.ladder.bar_yz(3)
    closest_m = np.inf
    # the pinned model has no bars: it is compared from the last tick the swing hook touched
    # the bar behind (its tip drags off that bar for ~40 ms after the switch)
    x_free, t_free_s = x_switch, 0.0
    while backend.time_s - swing_start < plan.duration_s - 1e-9:
        backend.apply(plan.input(backend.time_s - swing_start))
        backend.step()
        gt = backend.ground_truth()
        assert gt.seated_bar[Support.HOOK_1] == 2, "the support hook came off during the swing"
        if gt.touching_bars[Support.HOOK_2]:
            x_free = backend.pinned_state(Support.HOOK_1)
            t_free_s = backend.time_s - swing_start
        closest_m = min(
            closest_m, float(np.linalg.norm(gt.groove_yz_m[Support.HOOK_2] - front_bar))
        )
    x_sim = backend.pinned_state(Support.HOOK_1)

    pinned = RobotModel(damping=True).pinned(Support.HOOK_1)
    assert t_free_s < 0.1, "the swing hook stayed on the bar behind"
    x_model = _rollout(RobotModel(damping=True), plan, x_free, t_free_s)
    x_ideal = _rollout(RobotModel(damping=False), plan, plan.x0)
    reach = pinned.frame_position
    miss_sim = reach("hook_2", x_sim[:2]) - (front_bar - backend.scene.ladder.bar_yz(2))
    miss_model = reach("hook_2", x_model[:2]) - (front_bar - backend.scene.ladder.bar_yz(2))
    miss_ideal = reach("hook_2", x_ideal[:2]) - np.array([0.34, 0.0])
    print(
        f"BF replay: switch x = {np.round(x_switch, 3)}, end x = {np.round(x_sim, 3)}; "
        f"swing hook ends {np.round(miss_sim, 3)} m from the front bar (closest "
        f"{closest_m:.3f} m); damped pinned model {np.round(miss_model, 3)} m; undamped "
        f"from x_BR0 {np.round(miss_ideal, 3)} m"
    )
    # the plan itself is sound on the undamped model it was made for
    assert np.linalg.norm(miss_ideal) < 0.05
    # once free of the bars, the simulated flight is the damped pinned model's (the scene's
    # contact-free dynamics are the URDF's; measured: its hook ends 4 mm from the scene's)
    assert np.all(np.abs(x_sim[:2] - x_model[:2]) < 0.03), (x_sim, x_model)
    # and, like it, short of the catch region
    assert closest_m > 0.3
