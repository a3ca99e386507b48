"""A YAML reader that trusts nothing: plain data only, every key's line kept.

The file is size-capped before it is parsed and read as UTF-8. Its event stream (libyaml
when present) is composed here, not by PyYAML's composer, so that tags (``!secret``,
``!!python/...``), merge keys (``<<:``), anchors and aliases (no recursive aliases, no
alias bombs), duplicate keys, non-string keys, non-finite numbers and nesting beyond
``MAX_YAML_DEPTH`` / ``MAX_YAML_NODES`` are refused in one line naming ``file:line``,
before any of it becomes a Python object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from acromonk_bt.behaviors.limits import (
    MAX_FILE_BYTES,
    MAX_NAME_CHARS,
    MAX_YAML_DEPTH,
    MAX_YAML_NODES,
)
from acromonk_bt.errors import UsageError, shown

_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml: ~20x faster events
_RESOLVER = yaml.resolver.Resolver()
_SCALARS = yaml.SafeLoader("")  # only its scalar constructor is used
_MERGE_TAG = "tag:yaml.org,2002:merge"
_NOTHING = object()


@dataclass(frozen=True)
class At:
    """Where a value was written: ``file:line``, or a note such as 'from the command line'."""

    file: Path
    line: int | None = None
    note: str = ""

    def __str__(self) -> str:
        text = f"{self.file}:{self.line}" if self.line is not None else str(self.file)
        return f"{text} ({self.note})" if self.note else text


class YMap(dict):
    """A YAML mapping that remembers its file and the line of every key."""

    def __init__(self, file: Path, line: int) -> None:
        super().__init__()
        self.file, self.line = file, line
        self.key_lines: dict[str, int] = {}

    def at(self, key: str | None = None) -> At:
        return At(self.file, self.key_lines.get(key, self.line) if key else self.line)

    def where(self, key: str | None = None) -> str:
        return str(self.at(key))


class YList(list):
    """A YAML sequence that remembers its file and the line of every item."""

    def __init__(self, file: Path, line: int) -> None:
        super().__init__()
        self.file, self.line = file, line
        self.item_lines: list[int] = []

    def at(self, index: int | None = None) -> At:
        return At(self.file, self.item_lines[index] if index is not None else self.line)

    def where(self, index: int | None = None) -> str:
        return str(self.at(index))


def _line(event: yaml.Event) -> int:
    return event.start_mark.line + 1


class _Composer:
    """Events -> YMap / YList / scalars, refusing what a mission never needs."""

    def __init__(self, events: Any, file: Path) -> None:
        self.events = events
        self.file = file
        self.n_nodes = 0

    def fail(self, event: yaml.Event, problem: str, hint: str | None = None) -> UsageError:
        return UsageError(f"{self.file}:{_line(event)}", problem, hint)

    def node(self, event: yaml.Event, depth: int, key: str | None) -> Any:
        self.n_nodes += 1
        if self.n_nodes > MAX_YAML_NODES:
            raise self.fail(event, f"more than {MAX_YAML_NODES} YAML nodes", "split the file")
        if depth > MAX_YAML_DEPTH:
            raise self.fail(
                event, f"nested more than {MAX_YAML_DEPTH} levels deep", "use subtrees instead"
            )
        if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
            raise self.fail(
                event,
                "YAML anchors and aliases (&name, *name) are not allowed",
                "write the value out, or make it a subtree or a parameter",
            )
        tag = getattr(event, "tag", None)
        if tag is not None:
            raise self.fail(event, f"YAML tag '{tag}' is not allowed", "mission files hold data")
        if isinstance(event, yaml.ScalarEvent):
            return self.scalar(event, key)
        if isinstance(event, yaml.SequenceStartEvent):
            items = YList(self.file, _line(event))
            for item in iter(self.events.__next__, None):
                if isinstance(item, yaml.SequenceEndEvent):
                    return items
                items.append(self.node(item, depth + 1, key))
                items.item_lines.append(_line(item))
        if isinstance(event, yaml.MappingStartEvent):
            return self.mapping(event, depth)
        raise self.fail(event, f"unexpected YAML {type(event).__name__}")

    def mapping(self, event: yaml.Event, depth: int) -> YMap:
        result = YMap(self.file, _line(event))
        for key_event in iter(self.events.__next__, None):
            if isinstance(key_event, yaml.MappingEndEvent):
                return result
            key = self.node(key_event, depth + 1, None)
            if not isinstance(key, str):
                raise self.fail(key_event, f"key {shown(key)} is not a string", "quote it")
            if len(key) > MAX_NAME_CHARS:
                raise self.fail(key_event, f"a key of {len(key)} characters", "keys are names")
            line = _line(key_event)
            if key in result:
                raise self.fail(
                    key_event,
                    f"duplicate key '{key}' (first at line {result.key_lines[key]})",
                    "remove one of them",
                )
            result[key] = self.node(next(self.events), depth + 1, key)
            result.key_lines[key] = line
        return result

    def scalar(self, event: yaml.ScalarEvent, key: str | None) -> Any:
        tag = _RESOLVER.resolve(yaml.ScalarNode, event.value, event.implicit)
        if tag == _MERGE_TAG:
            raise self.fail(event, "YAML merge keys (<<) are not allowed", "write the keys out")
        node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark, event.style)
        try:
            value = _SCALARS.construct_object(node, deep=True)
        except (yaml.YAMLError, ValueError, OverflowError) as exc:
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise self.fail(
                event, f"cannot read the value {event.value[:40]!r} ({reason})", "quote it"
            ) from None
        if isinstance(value, float) and not math.isfinite(value):
            name = f"'{key}' = " if key else ""
            raise self.fail(
                event, f"{name}{event.value} is not a finite number", "numbers must be finite"
            )
        return value


def _decode(data: bytes, path: Path) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise UsageError(
            f"{path}:{line}",
            f"not UTF-8 text (byte 0x{data[exc.start]:02x})",
            "save the file as UTF-8",
        ) from None


def read_bytes(path: Path, limit: int, what: str) -> bytes:
    """The bytes of regular file ``path``, refused beyond ``limit`` before it is parsed."""
    try:
        if not path.exists():
            raise UsageError(str(path), f"no such {what}", "check the path")
        if not path.is_file():
            raise UsageError(str(path), f"not a regular file ({what} expected)")
        size = path.stat().st_size
        if size > limit:
            raise UsageError(
                str(path),
                f"{size} bytes; a {what} may have at most {limit}",
                "is it the right file?",
            )
        with path.open("rb") as stream:
            data = stream.read(limit + 1)
    except OSError as exc:
        raise UsageError(str(path), f"cannot read it ({exc.strerror or exc})") from None
    if len(data) > limit:
        raise UsageError(str(path), f"more than {limit} bytes; a {what} may have at most {limit}")
    return data


def read_yaml(path: Path) -> YMap:
    """Compose ``path`` into YMap/YList/scalars; refuse what ``_Composer`` refuses, empty
    files, several documents and anything but a mapping at the top."""
    text = _decode(read_bytes(path, MAX_FILE_BYTES, "tree file"), path)
    events = yaml.parse(text, Loader=_Loader)
    document: Any = _NOTHING
    n_documents = 0
    try:
        for event in events:
            if isinstance(event, yaml.DocumentStartEvent):
                n_documents += 1
                if n_documents > 1:
                    raise UsageError(
                        f"{path}:{_line(event)}", "more than one YAML document", "remove '---'"
                    )
            elif isinstance(event, yaml.NodeEvent):
                document = _Composer(events, path).node(event, 1, None)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 1
        problem = (exc.problem or exc.context or "syntax error").strip()
        if "maximum nesting depth" in problem:  # libyaml's own cap (1000 levels)
            raise UsageError(
                f"{path}:{line}", f"nested more than {MAX_YAML_DEPTH} levels deep"
            ) from None
        raise UsageError(
            f"{path}:{line}", f"invalid YAML: {problem}", "check indentation, colons and quotes"
        ) from None
    except yaml.reader.ReaderError as exc:
        line = text.count("\n", 0, max(exc.position, 0)) + 1
        raise UsageError(
            f"{path}:{line}",
            f"invalid YAML: character #x{exc.character:04x} is not allowed",
            "remove control characters",
        ) from None
    except yaml.YAMLError as exc:
        first = str(exc).splitlines()[0] if str(exc) else "syntax error"
        raise UsageError(str(path), f"invalid YAML: {first}") from None
    if document is _NOTHING:
        raise UsageError(f"{path}:1", "empty file", "a mission needs at least a 'root:' node")
    if not isinstance(document, YMap):
        raise UsageError(
            f"{path}:1", "the file is a list or a scalar, not a mapping", "start with root:"
        )
    return document
