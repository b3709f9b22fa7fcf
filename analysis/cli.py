"""The ``hybridkit`` command line.

Each subcommand lives in its own module and exposes ``register(subparsers)``;
this module only assembles them, so adding a command never edits another.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from analysis import cli_discretisation, cli_gains, cli_run

COMMANDS = (cli_run, cli_discretisation, cli_gains)


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="hybridkit",
        description="Hybrid dynamical systems and multi-robot source seeking.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in COMMANDS:
        command.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``hybridkit`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except ValueError as error:
        print(f"hybridkit {args.command}: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
