"""Trials start from releases: a sigma_BR0 draw that puts a hook inside a bar is drawn again."""

from __future__ import annotations

import numpy as np

from acromonk_bt.control.plans import load_plan
from acromonk_bt.eval.scenarios import SIGMA_BR0
from acromonk_bt.eval.starts import MAX_START_DEPTH_M, released_start
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import Support
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig


def _deepest_m(backend: SimBackend) -> float:
    data = backend.data
    return max([0.0] + [-float(data.contact[i].dist) for i in range(data.ncon)])


def test_no_start_is_inside_a_bar_and_a_clear_draw_is_kept():
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=Ladder.uniform(4, 0.34))))
    mean = load_plan("BF", Support.HOOK_1).x0
    kept_first = 0
    for seed in range(20):
        plain = mean + np.random.default_rng(seed).normal(0.0, SIGMA_BR0)
        x0 = released_start(backend, mean, SIGMA_BR0, np.random.default_rng(seed), 1, "test")
        # the backend is left at the drawn start: no contact deeper than the rule's
        assert _deepest_m(backend) <= MAX_START_DEPTH_M
        kept_first += bool(np.array_equal(x0, plain))
    # x0 keeps the swing hook 0.8 mm off the bar behind and sigma_BR0 moves it ~15 mm, so
    # about half the plain draws are inside that bar (45 of seeds 0-99): some are drawn
    # again, and the clear ones are kept as drawn
    assert 3 <= kept_first <= 17
