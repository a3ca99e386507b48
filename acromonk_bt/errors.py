"""The one error type that the CLI turns into a one-line message and exit code 2."""

import math
from typing import Any


def shown(value: Any, limit: int = 80) -> str:
    """``repr(value)``, cut to ``limit`` characters: a message stays short whatever it quotes."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _one_line(text: str) -> str:
    """Control and line-break characters (from a file's keys or values) escaped."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def number_written_as_text(value: Any) -> str | None:
    """The hint for a number YAML 1.1 reads as text (``1e9``: no dot, no exponent sign;
    or a quoted number): how to write it as a number. None when ``value`` is no number."""
    if not isinstance(value, str):
        return None
    try:
        number = float(value)
    except ValueError:
        return None
    if not math.isfinite(number):
        return None
    if "e" not in value.lower():
        return "unquote it"
    return f"YAML reads {value} as text; write {number:.1e}"


class UsageError(Exception):
    """Bad input from the user: a file, a key or a value, with a hint how to fix it.

    The message is one line: ``<where>: <what is wrong> (hint: <fix>)``.
    """

    def __init__(self, where: str, problem: str, hint: str | None = None) -> None:
        self.where = where
        self.problem = problem
        self.hint = hint
        text = f"{where}: {problem}"
        if hint:
            text += f" (hint: {hint})"
        super().__init__(_one_line(text))


def require_at_least(where: str, config: object, names: tuple[str, ...], minimum: int = 1) -> None:
    """A config's counts checked when it is made: the first of its fields ``names`` below
    ``minimum`` raises ``UsageError`` naming the field and its value."""
    for name in names:
        value = getattr(config, name)
        if value < minimum:
            raise UsageError(where, f"{name} = {value}", f"use >= {minimum}")
