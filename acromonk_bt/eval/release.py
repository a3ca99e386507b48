"""The state a release leaves the robot in, measured in the contact scene as a mission flies it.

A swing plan must start where its release ends: BF where BR from rest in B ends (the swing
hook on the bar ``gap_behind_m`` behind), FB where FR from rest in F ends (the swing hook on
the bar ``gap_ahead_m`` ahead). The tree's own nodes (at_fixed_point, idle, release; FR
retried as ``backward_brachiation`` retries it) run on the MuJoCo backend through the EKF,
and the ground-truth pinned state at the tick the release succeeds (where the swing takes
over) is averaged over seeds.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors.loader import Mission
from acromonk_bt.errors import UsageError
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.eval.missions import code_mission, node
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig

_WHERE = "release state"
# where each release starts, and the bar its swing hook leaves (support bar 1)
_START = {"BR": (FixedPoint.B, 0), "FR": (FixedPoint.F, 2)}
FR_RETRIES = 4  # trees/lib/brachiation.yaml: a jammed FR is tried again
BR_JAMMED_TORQUE_NM = 3.0  # trees/lib/brachiation.yaml: a BR that did not lift, tried harder


def release_mission(ladder: Ladder, support: Support, pause_s: float, kind: str = "BR") -> Mission:
    """From rest in B (BR) or F (FR) on bar 1: wait ``pause_s`` (the missions' ``pause_s``),
    then the release, tried again as the missions' trees try it (FR retried, BR once more
    harder)."""
    point, _ = _START[kind]
    release = node("release", _WHERE, kind=kind)
    if kind == "FR":
        release = node("retry", _WHERE, release, num_failures=FR_RETRIES)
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
) -> np.ndarray:
    """Mean ground-truth pinned state [q1, q2, dq1, dq2] when the release succeeds, over
    ``seeds``, in ``scene`` (the default scene's; its ladder is replaced by the gaps').

    Raises ``UsageError`` when the release fails to lift the hook for some seed, or leaves
    the support hook off its bar: neither seated (groove within the seat tolerance of the
    bar's centre) nor touching it (at the hand-over it may be rocking in its groove, a
    fraction of a millimetre off the bar, or sliding back into it).
    """
    if kind not in _START:
        raise UsageError(_WHERE, f"release kind {kind!r}", "use BR or FR")
    ladder = Ladder((0.0, gap_behind_m, gap_behind_m + gap_ahead_m), where=_WHERE)
    mission = release_mission(ladder, support, pause_s, kind)
    _, left_bar = _START[kind]
    states = []
    for seed in seeds:
        config = replace(scene, ladder=ladder) if scene is not None else SceneConfig(ladder=ladder)
        backend = SimBackend(SimConfig(scene=config, seed=seed))
        estimator = ImuEncoderEkf(RobotModel(model.urdf_path, damping=True))
        result = Runner(mission, backend, estimator, model).run(seed=seed)
        truth = backend.ground_truth()
        hook = Support(support)
        on_bar = truth.seated_bar[hook] == 1 or 1 in truth.touching_bars[hook]
        if not result.success or not on_bar:
            problem = result.message if not result.success else "the support hook is off its bar"
            raise UsageError(
                _WHERE,
                f"{kind} from {_START[kind][0].value} with gaps {gap_behind_m:.3f} / "
                f"{gap_ahead_m:.3f} m failed (seed {seed}, bar {left_bar}): {problem}",
                "the release needs a gap the hook can leave",
            )
        states.append(backend.pinned_state(Support(support)))
    return np.mean(states, axis=0)
