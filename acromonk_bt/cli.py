"""The ``acromonk`` command: parses arguments and wires the commands; no logic of its own.

Every command module under ``acromonk_bt.commands`` exposes ``register(subparsers)``,
which adds its sub-command and sets ``func(args) -> int`` as the handler.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence

from acromonk_bt import __version__
from acromonk_bt.errors import UsageError

# One module per command group; each is imported only to register its parser.
COMMAND_MODULES = (
    "acromonk_bt.commands.model_cmd",
    "acromonk_bt.commands.trajopt_cmd",
    "acromonk_bt.commands.tree_cmd",
    "acromonk_bt.commands.run_cmd",
    "acromonk_bt.commands.hw_cmd",
    "acromonk_bt.commands.view_cmd",
    "acromonk_bt.commands.metrics_cmd",
    "acromonk_bt.commands.sysid_cmd",
    "acromonk_bt.commands.bench_cmd",
    "acromonk_bt.commands.rl_cmd",
)

EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (hint: {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="acromonk",
        description="Make the AcroMonk brachiate: models, plans, behaviour trees, sim and robot.",
    )
    parser.add_argument("--version", action="version", version=f"acromonk {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log diagnostics")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    if not hasattr(args, "func"):
        parser.print_help()
        return EXIT_USAGE
    try:
        return int(args.func(args))
    except UsageError as exc:
        print(f"acromonk: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("acromonk: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
