"""YAML tree files -> checked ``Mission`` -> py_trees tree.

A file is read by ``yaml_reader`` (plain data only, every key's line kept, size and
nesting capped), checked against the JSON Schema of ``schema.py``, its ``include:`` files
loaded (from the allowed folders only, ``paths.py``), its subtrees expanded with their
parameters (depth and node count capped, ``limits.py``), and every node checked against
its type's schema, the mission's motor limit and its type's own check (``validation.py``:
controllers, plan files, blackboard keys), all before anything is built. Any problem is a
``UsageError`` naming ``file:line`` (the line where a value was written, also when it
reached a node through ``$parameters``), the key and a hint.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import jsonschema
import py_trees

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.limits import (
    DEFAULT_MOTOR_LIMIT_NM,
    MAX_INCLUDED_FILES,
    MAX_SUBTREE_DEPTH,
    MAX_TREE_DEPTH,
    MAX_TREE_NODES,
)
from acromonk_bt.behaviors.params import NodeType
from acromonk_bt.behaviors.paths import AllowedFolders
from acromonk_bt.behaviors.registry import NODE_TYPES, RESERVED_KEYS
from acromonk_bt.behaviors.schema import StrictValidator, closest, first_error, validate_document
from acromonk_bt.behaviors.validation import MissionContext
from acromonk_bt.behaviors.yaml_reader import At, YList, YMap, read_yaml
from acromonk_bt.errors import UsageError, shown
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import Support
from acromonk_bt.resources import resource_path

DEFAULT_MAX_TIME_S = 60.0
_STRUCTURAL = ("name", "children", "child")
_WHOLE_REF = re.compile(r"^\$([a-z_][a-z0-9_]*)$")
_INLINE_REF = re.compile(r"\$\{([a-z_][a-z0-9_]*)\}")


def _locate(document: Any, path: list[str | int]) -> str:
    """``file:line`` of the deepest existing element along a schema error's path."""
    where = document.where()
    current = document
    for part in path:
        if isinstance(current, YMap) and part in current.key_lines:
            where = current.where(str(part))
            current = current[part]
        elif isinstance(current, YList) and isinstance(part, int) and part < len(current):
            where = current.where(part)
            current = current[part]
        else:
            break
    return where


@dataclass(frozen=True)
class NodeSpec:
    """A checked node: its type, display name, parameters (defaults filled in), children."""

    type: str
    name: str
    params: dict[str, Any]
    children: tuple[NodeSpec, ...] = ()
    where: str = ""
    origins: dict[str, At] = field(default_factory=dict, compare=False, repr=False)

    def walk(self) -> Iterator[NodeSpec]:
        """This node and every descendant, depth first."""
        yield self
        for child in self.children:
            yield from child.walk()


@dataclass(frozen=True)
class Subtree:
    """A named subtree as written: declared parameters (null = required), where each was
    declared, and its root node."""

    name: str
    params: dict[str, Any]
    param_at: dict[str, At]
    root: Any
    at: At
    doc: str = ""

    @property
    def where(self) -> str:
        return str(self.at)


@dataclass(frozen=True)
class _Arg:
    """A parameter's value and where it was written."""

    value: Any
    at: At


@dataclass
class _Library:
    subtrees: dict[str, Subtree] = field(default_factory=dict)
    loaded: set[Path] = field(default_factory=set)


@dataclass(frozen=True)
class Mission:
    """A tree file, checked: the tree to build and where and how long it runs."""

    path: Path
    name: str
    description: str
    ladder: Ladder
    start: InitialCondition
    max_time_s: float
    params: dict[str, Any]
    blackboard: dict[str, Any]
    root: NodeSpec
    subtrees: tuple[str, ...] = ()
    motor_limit_nm: float = DEFAULT_MOTOR_LIMIT_NM  # every torque of every node, N m

    def build(self) -> py_trees.behaviour.Behaviour:
        """A fresh py_trees tree for this mission."""
        return build_tree(self.root)


def _checked_document(path: Path) -> YMap:
    document = read_yaml(path)
    problem = validate_document(document)
    if problem is not None:
        at, text, hint = problem
        raise UsageError(_locate(document, at), text, hint)
    return document


def _resolve_include(name: str, base: Path, allowed: AllowedFolders, at: At) -> Path | None:
    """The include ``name``: beside ``base``, else under trees/; refused outside ``allowed``."""
    for candidate in (base.parent / name, resource_path("trees", name)):
        if candidate.exists():
            target = allowed.confine(candidate, at, "include")
            if not target.is_file():
                raise UsageError(str(at), f"include '{name}' is not a file", "name a YAML file")
            return target
    return None


def _load_library(
    document: YMap,
    path: Path,
    library: _Library,
    stack: tuple[Path, ...],
    allowed: AllowedFolders,
) -> None:
    """Load ``include:`` files (depth first, cycles refused) and register the subtrees."""
    library.loaded.add(path)
    includes = document.get("include", YList(path, document.line))
    for index, name in enumerate(includes):
        at = includes.at(index)
        target = _resolve_include(name, path, allowed, at)
        if target is None:
            raise UsageError(
                str(at), f"include '{name}': no such file", f"paths are relative to {path.parent}"
            )
        if target in stack:
            chain = " -> ".join(p.name for p in (*stack, target))
            raise UsageError(str(at), f"recursive include ({chain})")
        if target not in library.loaded:
            if len(library.loaded) >= MAX_INCLUDED_FILES:
                raise UsageError(
                    str(at), f"more than {MAX_INCLUDED_FILES} files included", "merge libraries"
                )
            _load_library(_checked_document(target), target, library, (*stack, target), allowed)
    subtrees = document.get("subtrees", {})
    for name, body in subtrees.items():
        where = subtrees.where(name)
        if name in NODE_TYPES:
            raise UsageError(where, f"subtree '{name}' has the name of a node type", "rename it")
        if name in library.subtrees:
            raise UsageError(
                where,
                f"subtree '{name}' is already defined at {library.subtrees[name].where}",
                "rename one of them",
            )
        params = body.get("params", YMap(path, body.line))
        library.subtrees[name] = Subtree(
            name,
            dict(params),
            {key: params.at(key) for key in params},
            body["root"],
            subtrees.at(name),
            body.get("doc", ""),
        )


def _substitute(value: Any, env: dict[str, _Arg], at: At, scope: str) -> _Arg:
    """``$name``: the parameter (its value and where it was written); ``${name}`` inside a
    string: its text; anything else as it is, written at ``at``."""
    if not isinstance(value, str):
        return _Arg(value, at)
    whole = _WHOLE_REF.match(value)
    if whole:
        return _lookup(whole.group(1), env, at, scope)
    text = _INLINE_REF.sub(lambda m: str(_lookup(m.group(1), env, at, scope).value), value)
    return _Arg(text, at)


def _lookup(name: str, env: dict[str, _Arg], at: At, scope: str) -> _Arg:
    if name not in env:
        hint = closest(name, list(env)) if env else f"declare it under params: of {scope}"
        raise UsageError(str(at), f"'${name}' is not a parameter of {scope}", hint)
    return env[name]


class _Expander:
    """Turns YAML nodes into ``NodeSpec``s: subtrees expanded, parameters checked."""

    def __init__(self, library: _Library, context: MissionContext) -> None:
        self.library = library
        self.context = context
        self.n_nodes = 0
        self._validators: dict[str, jsonschema.protocols.Validator] = {}

    def _validator(self, node_type: NodeType) -> jsonschema.protocols.Validator:
        if node_type.name not in self._validators:
            self._validators[node_type.name] = StrictValidator(node_type.schema())
        return self._validators[node_type.name]

    def expand(
        self,
        node: Any,
        env: dict[str, _Arg],
        scope: str,
        stack: tuple[str, ...],
        at: At,
        depth: int,
    ) -> NodeSpec:
        if not isinstance(node, YMap) or len(node) != 1:
            found = f"{len(node)} keys" if isinstance(node, YMap) else shown(node)
            raise UsageError(
                node.where() if isinstance(node, (YMap, YList)) else str(at),
                f"a node is a mapping with exactly one key, its type; found {found}",
                "write e.g. '- catch: {kind: FC}'",
            )
        if depth > MAX_TREE_DEPTH:
            raise UsageError(
                node.where(),
                f"the expanded tree is more than {MAX_TREE_DEPTH} levels deep",
                "flatten the tree",
            )
        ((type_name, body),) = node.items()
        at = node.at(type_name)
        if body is None:
            body = YMap(node.file, node.key_lines[type_name])
        if not isinstance(body, YMap):
            raise UsageError(
                str(at),
                f"'{shown(type_name)[1:-1]}' takes a mapping of parameters, not {shown(body)}",
                "use {} for none",
            )
        values = YMap(body.file, body.line)
        origins: dict[str, At] = {}
        for key, value in body.items():
            arg = (
                _Arg(value, body.at(key))
                if key in ("children", "child")
                else _substitute(value, env, body.at(key), scope)
            )
            values[key] = arg.value
            values.key_lines[key] = body.key_lines[key]
            origins[key] = arg.at
        if type_name in self.library.subtrees:
            return self._call(type_name, values, origins, stack, at, depth)
        if type_name not in NODE_TYPES:
            raise UsageError(
                str(at),
                f"unknown node type {shown(type_name)}",
                closest(type_name, [*NODE_TYPES, *self.library.subtrees]),
            )
        return self._node(NODE_TYPES[type_name], values, origins, env, scope, stack, at, depth)

    def _node(
        self,
        node_type: NodeType,
        values: YMap,
        origins: dict[str, At],
        env: dict[str, _Arg],
        scope: str,
        stack: tuple[str, ...],
        at: At,
        depth: int,
    ) -> NodeSpec:
        self.n_nodes += 1
        if self.n_nodes > MAX_TREE_NODES:
            raise UsageError(
                str(at),
                f"the expanded tree has more than {MAX_TREE_NODES} nodes",
                "a subtree called more than once at several levels multiplies its nodes",
            )
        problem = first_error(self._validator(node_type), values)
        if problem is not None:
            path, text, hint = problem
            if text.startswith("unknown key"):
                text = text.replace("unknown key", "unknown parameter", 1) + f" of {node_type.name}"
            elif text.startswith("missing required key"):
                text = f"{node_type.name}: " + text.replace("key", "parameter", 1)
            where = origins.get(path[0]) if path and isinstance(path[0], str) else None
            raise UsageError(str(where or at), text, hint)
        params = node_type.with_defaults({k: v for k, v in values.items() if k not in _STRUCTURAL})
        self._check_torques(node_type, params, values, origins)
        if node_type.check is not None:
            node_type.check(params, origins, at, self.context)
        children: list[NodeSpec] = []
        if node_type.kind == "composite":
            items = values["children"]
            children = [
                self.expand(item, env, scope, stack, items.at(i), depth + 1)
                for i, item in enumerate(items)
            ]
        elif node_type.kind == "decorator":
            children = [
                self.expand(values["child"], env, scope, stack, values.at("child"), depth + 1)
            ]
        name = values.get("name") or node_type.default_name(params)
        return NodeSpec(node_type.name, name, params, tuple(children), str(at), origins)

    def _check_torques(
        self, node_type: NodeType, params: dict[str, Any], values: YMap, origins: dict[str, At]
    ) -> None:
        """A torque given is within the motor limit; a default above it is lowered to it."""
        limit = self.context.motor_limit_nm
        for param in node_type.params:
            value = params[param.name]
            if not param.torque or value is None:
                continue
            if param.name not in values:
                params[param.name] = min(value, limit)
            elif abs(value) > limit:
                raise UsageError(
                    str(origins[param.name]),
                    f"{node_type.name}: '{param.name}' = {value:g} N m is beyond the mission's "
                    f"motor limit of {limit:g} N m",
                    "the motor limit bounds every torque (motor_limit_nm:, at most 3.5 N m)",
                )

    def _call(
        self,
        name: str,
        args: YMap,
        origins: dict[str, At],
        stack: tuple[str, ...],
        at: At,
        depth: int,
    ) -> NodeSpec:
        subtree = self.library.subtrees[name]
        if name in stack:
            chain = " -> ".join((*stack, name))
            raise UsageError(
                str(at), f"recursive subtree ({chain})", "a subtree may not contain itself"
            )
        if len(stack) >= MAX_SUBTREE_DEPTH:
            raise UsageError(
                str(at),
                f"subtree calls nested more than {MAX_SUBTREE_DEPTH} deep ({stack[0]} -> ... "
                f"-> {name})",
                "flatten the subtrees",
            )
        declared = subtree.params
        display = args.get("name")
        for key in args:
            if key != "name" and key not in declared:
                hint = closest(key, list(declared)) if declared else f"'{name}' takes no parameters"
                raise UsageError(
                    args.where(key), f"unknown parameter '{key}' of subtree '{name}'", hint
                )
        missing = [p for p, default in declared.items() if default is None and p not in args]
        if missing:
            raise UsageError(str(at), f"subtree '{name}' needs parameter '{missing[0]}'")
        env = {key: _Arg(value, subtree.param_at[key]) for key, value in declared.items()}
        env.update({k: _Arg(v, origins[k]) for k, v in args.items() if k != "name"})
        spec = self.expand(
            subtree.root, env, f"subtree '{name}'", (*stack, name), subtree.at, depth
        )
        ((_, body),) = subtree.root.items() if isinstance(subtree.root, YMap) else ((0, {}),)
        explicit = body.get("name") if isinstance(body, YMap) else None
        return replace(spec, name=display or (spec.name if explicit else name))


def _ladder(document: YMap) -> Ladder:
    section = document.get("ladder")
    where = document.where("ladder") if section is not None else str(document.file)
    if section is None:
        return Ladder.uniform()
    radius = section.get("radius_m")
    extra = {"radius_m": radius} if radius is not None else {}
    if "bars_m" in section:
        if "n_bars" in section or "spacing_m" in section:
            raise UsageError(where, "give either bars_m or n_bars + spacing_m", None)
        return Ladder(tuple(section["bars_m"]), where=where, **extra)
    ladder = Ladder.uniform(section.get("n_bars", 6), section.get("spacing_m", 0.34), **extra)
    return replace(ladder, where=where)


def _start(document: YMap, ladder: Ladder) -> InitialCondition:
    section = document.get("start", {})
    where = document.where("start") if "start" in document else str(document.file)
    if "x" in section and "fixed_point" in section:
        raise UsageError(where, "give start.fixed_point or start.x, not both")
    x = tuple(float(v) for v in section["x"]) if "x" in section else None
    start = InitialCondition(
        fixed_point=None if x is not None else FixedPoint(section.get("fixed_point", "B")),
        support_bar=section.get("support_bar", 1),
        support=Support(section.get("support", "hook_1")),
        x=x,
    )
    label = start.fixed_point.value if start.fixed_point is not None else "x"
    needed = {"B": -1, "F": 1, "Z": 0, "x": 0}[label]
    for bar in (start.support_bar, start.support_bar + needed):
        if not 0 <= bar < ladder.n_bars:
            raise UsageError(
                where,
                f"start at {label} on bar {start.support_bar} needs bar {bar}, "
                f"the ladder has bars 0..{ladder.n_bars - 1}",
                "change start.support_bar or the ladder",
            )
    return start


def _mission_params(
    document: YMap, path: Path, overrides: dict[str, Any] | None
) -> dict[str, _Arg]:
    """The mission's ``params:``, each with its line; ``overrides`` replace declared ones."""
    section = document.get("params", YMap(path, document.line))
    env = {key: _Arg(value, section.at(key)) for key, value in section.items()}
    for key, value in (overrides or {}).items():
        if key not in env:
            raise UsageError(
                str(path),
                f"the mission has no parameter '{key}'",
                f"its parameters: {', '.join(env) or 'none'}",
            )
        if isinstance(value, float) and not math.isfinite(value):
            raise UsageError(str(path), f"parameter '{key}' = {value} is not a finite number")
        env[key] = _Arg(value, At(path, None, f"{key} = {value!r} from the command line"))
    return env


def load_mission(
    path: str | Path,
    params: dict[str, Any] | None = None,
    ladder: Ladder | None = None,
    allow_dirs: Iterable[Path] = (),
) -> Mission:
    """Load and check the mission in ``path``; ``params`` override its ``params:`` values,
    ``ladder`` its ``ladder:`` section; ``allow_dirs`` are folders it may read plans and
    includes from besides its own, trees/ and trajectories/."""
    path = Path(path)
    document = _checked_document(path)
    if "root" not in document:
        raise UsageError(
            document.where(), "no 'root:' node", "a mission needs root:, e.g. root: {single_bf: {}}"
        )
    allowed = AllowedFolders.for_mission(path, allow_dirs)
    motor_limit_nm = float(document.get("motor_limit_nm", DEFAULT_MOTOR_LIMIT_NM))
    library = _Library()
    _load_library(document, path.resolve(), library, (path.resolve(),), allowed)
    env = _mission_params(document, path, params)
    blackboard = dict(document.get("blackboard", {}))
    section = document.get("blackboard")
    for key in blackboard:
        if key in RESERVED_KEYS:
            raise UsageError(section.where(key), f"'{key}' is set by the runner", "use another key")
    kinds = {**keys.KINDS, **{key: keys.kind_of(value) for key, value in blackboard.items()}}
    ladder = ladder if ladder is not None else _ladder(document)
    context = MissionContext(allowed, motor_limit_nm, kinds, ladder)
    root = _Expander(library, context).expand(
        document["root"], env, "the mission", (), document.at("root"), 1
    )
    return Mission(
        path=path,
        name=document.get("name", path.stem),
        description=document.get("description", ""),
        ladder=ladder,
        start=_start(document, ladder),
        max_time_s=float(document.get("max_time_s", DEFAULT_MAX_TIME_S)),
        params={key: arg.value for key, arg in env.items()},
        blackboard=blackboard,
        root=root,
        subtrees=tuple(library.subtrees),
        motor_limit_nm=motor_limit_nm,
    )


def mission_ladder(path: str | Path) -> Ladder:
    """The ``ladder:`` of the mission file ``path`` (checked), without building its tree."""
    return _ladder(_checked_document(Path(path)))


def build_tree(spec: NodeSpec) -> py_trees.behaviour.Behaviour:
    """The py_trees behaviour (and descendants) of a checked node."""
    children = [build_tree(child) for child in spec.children]
    return NODE_TYPES[spec.type].build(spec.name, dict(spec.params), children)
