"""YAML tree files -> checked ``Mission`` -> py_trees tree.

A file is composed with PyYAML (keeping every key's line), checked against the JSON
Schema of ``schema.py``, its ``include:`` files loaded, its subtrees expanded with their
parameters, and every node checked against its type's schema, all before anything is
built. Any problem is a ``UsageError`` naming ``file:line``, the key and a hint.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import jsonschema
import py_trees
import yaml

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.controllers import controller_names
from acromonk_bt.behaviors.registry import NODE_TYPES, RESERVED_KEYS, NodeType
from acromonk_bt.behaviors.schema import closest, first_error, validate_document
from acromonk_bt.control.plans import gap_plan_paths, gap_plans_folder
from acromonk_bt.errors import UsageError
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import Support
from acromonk_bt.resources import resource_path

DEFAULT_MAX_TIME_S = 60.0
_STRUCTURAL = ("name", "children", "child")
_WHOLE_REF = re.compile(r"^\$([a-z_][a-z0-9_]*)$")
_INLINE_REF = re.compile(r"\$\{([a-z_][a-z0-9_]*)\}")


class YMap(dict):
    """A YAML mapping that remembers its file and the line of every key and value."""

    def __init__(self, file: Path, line: int) -> None:
        super().__init__()
        self.file, self.line = file, line
        self.key_lines: dict[str, int] = {}

    def where(self, key: str | None = None) -> str:
        return f"{self.file}:{self.key_lines.get(key, self.line) if key else self.line}"


class YList(list):
    """A YAML sequence that remembers its file and the line of every item."""

    def __init__(self, file: Path, line: int) -> None:
        super().__init__()
        self.file, self.line = file, line
        self.item_lines: list[int] = []

    def where(self, index: int | None = None) -> str:
        return f"{self.file}:{self.item_lines[index] if index is not None else self.line}"


_SCALARS = yaml.SafeLoader("")  # only its scalar constructor is used


def _convert(node: yaml.Node, file: Path) -> Any:
    line = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        result = YMap(file, line)
        for key_node, value_node in node.value:
            key = _convert(key_node, file)
            key_line = key_node.start_mark.line + 1
            if not isinstance(key, str):
                raise UsageError(f"{file}:{key_line}", f"key {key!r} is not a string")
            if key in result:
                raise UsageError(
                    f"{file}:{key_line}",
                    f"duplicate key '{key}' (first at line {result.key_lines[key]})",
                    "remove one of them",
                )
            result[key] = _convert(value_node, file)
            result.key_lines[key] = key_line
        return result
    if isinstance(node, yaml.SequenceNode):
        items = YList(file, line)
        for item in node.value:
            items.append(_convert(item, file))
            items.item_lines.append(item.start_mark.line + 1)
        return items
    return _SCALARS.construct_object(node, deep=True)


def read_yaml(path: Path) -> YMap:
    """Compose ``path`` into YMap/YList/scalars; refuse unreadable, empty or non-mapping files."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UsageError(str(path), "no such tree file", "check the path") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(str(path), f"cannot read it ({exc})") from None
    if not text.strip():
        raise UsageError(f"{path}:1", "empty file", "a mission needs at least a 'root:' node")
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 1
        problem = (exc.problem or exc.context or "syntax error").strip()
        raise UsageError(
            f"{path}:{line}", f"invalid YAML: {problem}", "check indentation, colons and quotes"
        ) from None
    except yaml.YAMLError as exc:
        raise UsageError(str(path), f"invalid YAML: {exc}") from None
    if node is None:
        raise UsageError(f"{path}:1", "empty file", "a mission needs at least a 'root:' node")
    document = _convert(node, path)
    if not isinstance(document, YMap):
        raise UsageError(
            f"{path}:1",
            "the file is a list or a scalar, not a mapping",
            "start with root:",
        )
    return document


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

    def walk(self) -> Iterator[NodeSpec]:
        """This node and every descendant, depth first."""
        yield self
        for child in self.children:
            yield from child.walk()


@dataclass(frozen=True)
class Subtree:
    """A named subtree as written: declared parameters (null = required) and its root node."""

    name: str
    params: dict[str, Any]
    root: Any
    where: str
    doc: str = ""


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


def _resolve_include(name: str, base: Path) -> Path | None:
    for candidate in (base.parent / name, resource_path("trees", name)):
        if candidate.is_file():
            return candidate.resolve()
    return None


def _load_library(document: YMap, path: Path, library: _Library, stack: tuple[Path, ...]) -> None:
    """Load ``include:`` files (depth first, cycles refused) and register the subtrees."""
    library.loaded.add(path)
    includes = document.get("include", YList(path, document.line))
    for index, name in enumerate(includes):
        target = _resolve_include(name, path)
        if target is None:
            raise UsageError(
                includes.where(index),
                f"include '{name}': no such file",
                f"paths are relative to {path.parent}",
            )
        if target in stack:
            chain = " -> ".join(p.name for p in (*stack, target))
            raise UsageError(includes.where(index), f"recursive include ({chain})")
        if target not in library.loaded:
            _load_library(_checked_document(target), target, library, (*stack, target))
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
        params = body.get("params", {})
        library.subtrees[name] = Subtree(
            name, dict(params), body["root"], where, body.get("doc", "")
        )


def _substitute(value: Any, env: dict[str, Any], where: str, scope: str) -> Any:
    if not isinstance(value, str):
        return value
    whole = _WHOLE_REF.match(value)
    if whole:
        return _lookup(whole.group(1), env, where, scope)
    return _INLINE_REF.sub(lambda m: str(_lookup(m.group(1), env, where, scope)), value)


def _lookup(name: str, env: dict[str, Any], where: str, scope: str) -> Any:
    if name not in env:
        hint = closest(name, list(env)) if env else f"declare it under params: of {scope}"
        raise UsageError(where, f"'${name}' is not a parameter of {scope}", hint)
    return env[name]


class _Expander:
    """Turns YAML nodes into ``NodeSpec``s: subtrees expanded, parameters checked."""

    def __init__(self, library: _Library, blackboard_keys: set[str]) -> None:
        self.library = library
        self.blackboard_keys = blackboard_keys
        self._validators: dict[str, jsonschema.protocols.Validator] = {}

    def _validator(self, node_type: NodeType) -> jsonschema.protocols.Validator:
        if node_type.name not in self._validators:
            self._validators[node_type.name] = jsonschema.Draft202012Validator(node_type.schema())
        return self._validators[node_type.name]

    def expand(
        self, node: Any, env: dict[str, Any], scope: str, stack: tuple[str, ...], where: str
    ) -> NodeSpec:
        if not isinstance(node, YMap) or len(node) != 1:
            found = f"{len(node)} keys" if isinstance(node, YMap) else repr(node)
            raise UsageError(
                node.where() if isinstance(node, (YMap, YList)) else where,
                f"a node is a mapping with exactly one key, its type; found {found}",
                "write e.g. '- catch: {kind: FC}'",
            )
        ((type_name, body),) = node.items()
        at = node.where(type_name)
        if body is None:
            body = YMap(node.file, node.key_lines[type_name])
        if not isinstance(body, YMap):
            raise UsageError(
                at, f"'{type_name}' takes a mapping of parameters, not {body!r}", "use {} for none"
            )
        values = YMap(body.file, body.line)
        for key, value in body.items():
            values[key] = (
                value
                if key in ("children", "child")
                else _substitute(value, env, body.where(key), scope)
            )
            values.key_lines[key] = body.key_lines[key]
        if type_name in self.library.subtrees:
            return self._call(type_name, values, stack, at)
        if type_name not in NODE_TYPES:
            raise UsageError(
                at,
                f"unknown node type '{type_name}'",
                closest(type_name, [*NODE_TYPES, *self.library.subtrees]),
            )
        return self._node(NODE_TYPES[type_name], values, env, scope, stack, at)

    def _node(
        self,
        node_type: NodeType,
        values: YMap,
        env: dict[str, Any],
        scope: str,
        stack: tuple[str, ...],
        at: str,
    ) -> NodeSpec:
        problem = first_error(self._validator(node_type), values)
        if problem is not None:
            path, text, hint = problem
            if text.startswith("unknown key"):
                text = text.replace("unknown key", "unknown parameter", 1) + f" of {node_type.name}"
            elif text.startswith("missing required key"):
                text = f"{node_type.name}: " + text.replace("key", "parameter", 1)
            raise UsageError(_locate(values, path) if path else at, text, hint)
        params = node_type.with_defaults({k: v for k, v in values.items() if k not in _STRUCTURAL})
        self._check_references(node_type, params, values, at)
        children: list[NodeSpec] = []
        if node_type.kind == "composite":
            items = values["children"]
            children = [
                self.expand(item, env, scope, stack, items.where(i)) for i, item in enumerate(items)
            ]
        elif node_type.kind == "decorator":
            children = [self.expand(values["child"], env, scope, stack, values.where("child"))]
        name = values.get("name") or node_type.default_name(params)
        return NodeSpec(node_type.name, name, params, tuple(children), at)

    def _check_references(
        self, node_type: NodeType, params: dict[str, Any], values: YMap, at: str
    ) -> None:
        """Checks the schema cannot express: controller names, plan files, blackboard keys."""
        if node_type.name == "swing":
            if params["controller"] not in controller_names():
                raise UsageError(
                    values.where("controller"),
                    f"unknown controller '{params['controller']}'",
                    closest(params["controller"], controller_names()),
                )
            if params["trajectory"] is not None:
                template = str(params["trajectory"])
                absolute = (
                    str(values.file.parent / template)
                    if not Path(template).is_absolute()
                    else template
                )
                for support in Support:
                    path = Path(absolute.format(support=support.value))
                    if not path.is_file():
                        raise UsageError(
                            values.where("trajectory"),
                            f"trajectory '{path}' does not exist",
                            "paths are relative to the tree file",
                        )
                params["trajectory"] = absolute
        if node_type.name == "check" and params["key"] not in self.blackboard_keys:
            raise UsageError(
                values.where("key"),
                f"blackboard key '{params['key']}' is never set",
                closest(params["key"], sorted(self.blackboard_keys)),
            )

    def _call(self, name: str, args: YMap, stack: tuple[str, ...], at: str) -> NodeSpec:
        subtree = self.library.subtrees[name]
        if name in stack:
            chain = " -> ".join((*stack, name))
            raise UsageError(at, f"recursive subtree ({chain})", "a subtree may not contain itself")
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
            raise UsageError(at, f"subtree '{name}' needs parameter '{missing[0]}'")
        env = {**declared, **{k: v for k, v in args.items() if k != "name"}}
        spec = self.expand(subtree.root, env, f"subtree '{name}'", (*stack, name), subtree.where)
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


def load_mission(
    path: str | Path, params: dict[str, Any] | None = None, ladder: Ladder | None = None
) -> Mission:
    """Load and check the mission in ``path``; ``params`` override its ``params:`` values and
    ``ladder`` its ``ladder:`` section."""
    path = Path(path)
    document = _checked_document(path)
    if "root" not in document:
        raise UsageError(
            document.where(), "no 'root:' node", "a mission needs root:, e.g. root: {single_bf: {}}"
        )
    library = _Library()
    _load_library(document, path.resolve(), library, (path.resolve(),))
    mission_params = dict(document.get("params", {}))
    for key, value in (params or {}).items():
        if key not in mission_params:
            raise UsageError(
                str(path),
                f"the mission has no parameter '{key}'",
                f"its parameters: {', '.join(mission_params) or 'none'}",
            )
        mission_params[key] = value
    blackboard = dict(document.get("blackboard", {}))
    section = document.get("blackboard")
    for key in blackboard:
        if key in RESERVED_KEYS:
            raise UsageError(section.where(key), f"'{key}' is set by the runner", "use another key")
    expander = _Expander(library, set(blackboard) | set(keys.RUNNER_KEYS))
    root = expander.expand(
        document["root"], mission_params, "the mission", (), document.where("root")
    )
    ladder = ladder if ladder is not None else _ladder(document)
    _check_gap_plans(root, ladder)
    return Mission(
        path=path,
        name=document.get("name", path.stem),
        description=document.get("description", ""),
        ladder=ladder,
        start=_start(document, ladder),
        max_time_s=float(document.get("max_time_s", DEFAULT_MAX_TIME_S)),
        params=mission_params,
        blackboard=blackboard,
        root=root,
        subtrees=tuple(library.subtrees),
    )


def _check_gap_plans(root: NodeSpec, ladder: Ladder) -> None:
    """Every swing with ``gap_plans`` finds a plan for each bar of this ladder."""
    for spec in root.walk():
        if spec.type == "swing" and spec.params["gap_plans"]:
            folder = gap_plans_folder(spec.params["gap_plans"])
            hook_1_for_both = spec.params["plan"] == "hook_1"
            gap_plan_paths(folder, spec.params["behavior"], ladder, hook_1_for_both)


def mission_ladder(path: str | Path) -> Ladder:
    """The ``ladder:`` of the mission file ``path`` (checked), without building its tree."""
    return _ladder(_checked_document(Path(path)))


def build_tree(spec: NodeSpec) -> py_trees.behaviour.Behaviour:
    """The py_trees behaviour (and descendants) of a checked node."""
    children = [build_tree(child) for child in spec.children]
    return NODE_TYPES[spec.type].build(spec.name, dict(spec.params), children)
