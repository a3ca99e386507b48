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


def register_controller(name: str, factory: ControllerFactory) -> None:
    """Make ``controller: name`` available to swing nodes."""
    _EXTRA[name] = factory


def controller_names() -> list[str]:
    """Every name a swing node accepts."""
    return sorted(set(registry.CONTROLLER_KINDS) | set(_EXTRA))


def make_controller(
    name: str,
    robot: RobotModel,
    support: Support,
    use_hook_1_plan_for_both: bool,
    torque_limit_nm: float,
) -> Controller:
    """Build controller ``name`` for swings hanging from ``support``."""
    if name in _EXTRA:
        return _EXTRA[name](robot, support, use_hook_1_plan_for_both, torque_limit_nm)
    return registry.make_controller(
        name, robot, support, use_hook_1_plan_for_both, torque_limit_nm=torque_limit_nm
    )
