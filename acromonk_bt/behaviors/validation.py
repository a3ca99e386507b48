"""The checks of a node type that its JSON Schema cannot express (a swing's controller and
plans, a check's blackboard key), run by the loader on every node before anything is
built. Each node class names its own (``CHECK``); the loader knows no node by name."""

from __future__ import annotations

import string
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.controllers import controller_names, swings_flown_by
from acromonk_bt.behaviors.paths import AllowedFolders
from acromonk_bt.behaviors.plan_check import check_plan_file
from acromonk_bt.behaviors.schema import closest
from acromonk_bt.behaviors.yaml_reader import At
from acromonk_bt.control.plans import gap_plan_paths, gap_plans_folder, plan_support
from acromonk_bt.errors import UsageError
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import Support


@dataclass
class MissionContext:
    """What a node's check may consult: the mission's folders, motor limit, blackboard key
    kinds and ladder; plans already checked are not read again."""

    allowed: AllowedFolders
    motor_limit_nm: float
    blackboard_kinds: dict[str, str]
    ladder: Ladder
    _checked_plans: set[Path] = field(default_factory=set, init=False, repr=False)

    def check_plan(self, path: Path, at: At) -> None:
        """``path`` (named at ``at``) confined to the allowed folders and a valid plan."""
        real = self.allowed.confine(path, at, "plan")
        if real not in self._checked_plans:
            check_plan_file(real, at, self.motor_limit_nm)
            self._checked_plans.add(real)


# (parameters with defaults, where each given one was written, the node's line, context);
# a check may rewrite parameters, e.g. make a path absolute.
NodeCheck = Callable[[dict[str, Any], dict[str, At], At, MissionContext], None]


def check_swing(
    params: dict[str, Any], origins: dict[str, At], at: At, context: MissionContext
) -> None:
    """The controller flies this swing; every plan the swing may fly is found and valid."""
    _check_controller(params["controller"], params["behavior"], origins.get("controller", at))
    if params["trajectory"] is not None:
        params["trajectory"] = _trajectory(params, origins["trajectory"], context)
    if params["gap_plans"]:
        params["gap_plans"] = _gap_plans(params, origins["gap_plans"], context)


def check_comparison(
    params: dict[str, Any], origins: dict[str, At], at: At, context: MissionContext
) -> None:
    """A check's key is set by someone and holds a number."""
    key, where = params["key"], str(origins.get("key", at))
    kinds = context.blackboard_kinds
    if key not in kinds:
        raise UsageError(where, f"blackboard key '{key}' is never set", closest(key, sorted(kinds)))
    if kinds[key] not in keys.COMPARABLE_KINDS:
        raise UsageError(
            where,
            f"blackboard key '{key}' holds a {kinds[key]}; check compares numbers",
            "check a number key such as /mission/bar",
        )


def _check_controller(name: str, behavior: str, at: At) -> None:
    if name not in controller_names():
        raise UsageError(str(at), f"unknown controller '{name}'", closest(name, controller_names()))
    only = swings_flown_by(name)
    if only is not None and behavior not in only:
        raise UsageError(
            str(at),
            f"controller '{name}' cannot fly a {behavior} swing (it flies {', '.join(only)})",
            "use pd or tvlqr for this swing",
        )


def check_format(template: str, at: At) -> None:
    """A ``trajectory:`` may hold one format field, ``{support}``, and nothing else."""
    hint = "the only field is {support}; write a literal brace as {{ or }}"
    try:
        fields = [f for f in string.Formatter().parse(template) if f[1] is not None]
    except ValueError as exc:
        raise UsageError(str(at), f"trajectory '{template}': {exc}", hint) from None
    for _, name, spec, conversion in fields:
        if name != "support" or spec or conversion:
            shown = f"{name}!{conversion}" if conversion else name
            shown = f"{{{shown}:{spec}}}" if spec else f"{{{shown}}}"
            raise UsageError(
                str(at), f"trajectory '{template}': unknown format field '{shown}'", hint
            )


def _trajectory(params: dict[str, Any], at: At, context: MissionContext) -> str:
    """The ``trajectory:`` template made absolute (relative to the file it was written in),
    after every plan it names was found in the allowed folders and checked."""
    template = str(params["trajectory"])
    check_format(template, at)
    if not Path(template).is_absolute():
        folder = str(at.file.absolute().parent).replace("{", "{{").replace("}", "}}")
        template = f"{folder}/{template}"
    hook_1_for_both = params["plan"] == "hook_1"
    for support in dict.fromkeys(plan_support(s, hook_1_for_both) for s in Support):
        path = Path(template.format(support=support.value))
        real = context.allowed.confine(path, at, "trajectory")
        if not real.is_file():
            raise UsageError(
                str(at),
                f"trajectory '{path}' does not exist",
                "paths are relative to the tree file",
            )
        context.check_plan(path, at)
    return template


def _gap_plans(params: dict[str, Any], at: At, context: MissionContext) -> str:
    """The ``gap_plans:`` folder, absolute, once it holds a valid plan for every bar of the
    ladder in an allowed folder."""
    folder = gap_plans_folder(params["gap_plans"])
    context.allowed.confine(folder, at, "gap_plans folder")
    if not folder.is_dir():
        raise UsageError(
            str(at),
            f"gap_plans folder '{folder}' does not exist",
            "give a folder under trajectories/ or an absolute one",
        )
    hook_1_for_both = params["plan"] == "hook_1"
    try:
        paths = gap_plan_paths(folder, params["behavior"], context.ladder, hook_1_for_both)
    except UsageError as exc:
        raise UsageError(str(at), f"gap_plans: {exc.problem}: {exc.where}", exc.hint) from None
    for path in paths.values():
        context.check_plan(path, at)
    return str(folder.absolute())
