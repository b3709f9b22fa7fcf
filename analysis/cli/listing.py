"""``hybridkit list``: the scenarios, in the thesis's order."""

from __future__ import annotations

import argparse

from analysis.cli._arguments import add_command
from analysis.scenarios import SCENARIOS

__all__ = ["handle", "register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``list`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``hybridkit`` parser's subcommands.
    """
    parser = add_command(
        subparsers,
        "list",
        help="list the scenarios",
        description="List the scenarios of `hybridkit run` in natural order (fig3-7, fig3-8, "
        "figA-1, figA-2, ..., figA-10, ...), each with its description.",
    )
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Print one line per scenario; return 0.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by the ``list`` parser (no options).

    Returns
    -------
    int
        0.
    """
    for name, scenario in SCENARIOS.items():
        print(f"{name:16} {scenario.description}")
    return 0
