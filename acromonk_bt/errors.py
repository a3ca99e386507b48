"""The one error type that the CLI turns into a one-line message and exit code 2."""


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
        super().__init__(text)


def require_at_least(where: str, config: object, names: tuple[str, ...], minimum: int = 1) -> None:
    """A config's counts checked when it is made: the first of its fields ``names`` below
    ``minimum`` raises ``UsageError`` naming the field and its value."""
    for name in names:
        value = getattr(config, name)
        if value < minimum:
            raise UsageError(where, f"{name} = {value}", f"use >= {minimum}")
