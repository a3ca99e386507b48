"""Swing controllers by name: the control package's kinds (pd, tvlqr, feedforward) and any
registered with ``register_controller`` (tests, plug-ins, later the RL policy)."""

from __future__ import annotations

from collections.abc import Callable

from acromonk_bt.control import registry
from acromonk_bt.control.base import Controller
from acromonk_bt.model import RobotModel, Support

# (robot, support, use_hook_1_plan_for_both, torque_limit_nm) -> Controller
ControllerFactory = Callable[[RobotModel, Support, bool, float], Controller]

_EXTRA: dict[str, ControllerFactory] = {}
# The swings a controller can fly, where it cannot fly all of them: the RL policies are
# trained on BF swings only (policies/bf_<support>.npz); on a ZB it would fly BF's policy.
_ONLY: dict[str, tuple[str, ...]] = {"rl": ("BF",)}


def register_controller(
    name: str, factory: ControllerFactory, swings: tuple[str, ...] | None = None
) -> None:
    """Make ``controller: name`` available to swing nodes (to ``swings`` only, if given)."""
    _EXTRA[name] = factory
    if swings is not None:
        _ONLY[name] = tuple(swings)
    else:
        _ONLY.pop(name, None)


def swings_flown_by(name: str) -> tuple[str, ...] | None:
    """The swings controller ``name`` can fly; None: every swing."""
    return _ONLY.get(name)


def controller_names() -> list[str]:
    """Every name a swing node accepts."""
    return sorted(set(registry.CONTROLLER_KINDS) | set(_EXTRA))


def make_controller(
    name: str,
    robot: RobotModel,
    support: Support,
    use_hook_1_plan_for_both: bool,
    torque_limit_nm: float,
    control_period_s: float = 1.0 / registry.DEFAULT_CONTROL_RATE_HZ,
    actuation_delay_s: float = 0.0,
) -> Controller:
    """Build controller ``name`` for swings hanging from ``support``, ticked every
    ``control_period_s``, its torque taking effect ``actuation_delay_s`` after the reading."""
    if name in _EXTRA:
        return _EXTRA[name](robot, support, use_hook_1_plan_for_both, torque_limit_nm)
    return registry.make_controller(
        name,
        robot,
        support,
        use_hook_1_plan_for_both,
        torque_limit_nm=torque_limit_nm,
        control_rate_hz=1.0 / control_period_s,
        actuation_delay_s=actuation_delay_s,
    )
