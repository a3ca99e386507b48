"""The ``acromonk`` command: parses arguments and wires the commands; no logic of its own.

Every command module under ``acromonk_bt.commands`` exposes ``register(subparsers,
help_text)``, which adds its sub-command and sets ``func(args) -> int`` as the handler.
Only the module of the command being run is imported (and with it the numerics it needs);
the others are listed from ``COMMANDS`` by name and one-line help, so ``acromonk --help``
imports neither numpy nor the simulators, solvers and plotting libraries.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence
from dataclasses import dataclass

from acromonk_bt.errors import UsageError


@dataclass(frozen=True)
class Command:
    """A top-level command: the module that registers it and its line in ``--help``."""

    module: str
    help: str


COMMANDS = {
    "model": Command("acromonk_bt.commands.model_cmd", "inspect the robot model"),
    "trajopt": Command(
        "acromonk_bt.commands.trajopt_cmd", "plan swings by direct collocation (CasADi + IPOPT)"
    ),
    "tree": Command(
        "acromonk_bt.commands.tree_cmd", "validate, show and document behaviour-tree files"
    ),
    "run": Command(
        "acromonk_bt.commands.run_cmd",
        "run a mission tree (default: five forward brachiations in simulation)",
    ),
    "hw": Command(
        "acromonk_bt.commands.hw_cmd", "talk to the robot's motor and IMU (nothing moves)"
    ),
    "view": Command(
        "acromonk_bt.commands.view_cmd", "open a run recording (recording.rrd) in the rerun viewer"
    ),
    "metrics": Command(
        "acromonk_bt.commands.metrics_cmd",
        "Table IV metrics of a run log (acromonk run --log, or the authors' robot logs)",
    ),
    "sysid": Command(
        "acromonk_bt.commands.sysid_cmd",
        "fit joint friction, armature and torque scale by replaying robot logs",
    ),
    "bench": Command(
        "acromonk_bt.commands.bench_cmd",
        "Monte Carlo campaign: scenarios x controllers x seeded trials in simulation",
    ),
    "rl": Command(
        "acromonk_bt.commands.rl_cmd", "train and export the reinforcement-learning BF policy"
    ),
}

EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class _Version(argparse.Action):
    """``--version``, reading the version only when asked (see ``acromonk_bt.__getattr__``)."""

    def __init__(self, option_strings: Sequence[str], dest: str, help: str | None = None):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, help=help)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        import acromonk_bt

        print(f"acromonk {acromonk_bt.__version__}")
        parser.exit()


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (hint: {self.prog} --help)\n")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser with ``command``'s arguments registered and every other command as its
    name and help only (enough for ``acromonk --help``; None: only those)."""
    parser = _Parser(
        prog="acromonk",
        description="Make the AcroMonk brachiate: models, plans, behaviour trees, sim and robot.",
    )
    parser.add_argument("--version", action=_Version, help="show the version and exit")
    parser.add_argument("-v", "--verbose", action="store_true", help="log diagnostics")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, entry in COMMANDS.items():
        if name == command:
            importlib.import_module(entry.module).register(sub, entry.help)
        else:
            sub.add_parser(name, help=entry.help, add_help=False)
    return parser


def _command_of(argv: Sequence[str]) -> str | None:
    """The command ``argv`` runs: its first word that is not an option (the global options
    take no value), if it names one."""
    word = next((a for a in argv if not a.startswith("-")), None)
    return word if word in COMMANDS else None


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(_command_of(argv))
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
