"""Argument types and the subcommand constructor shared by every ``hybridkit`` command.

Every value is checked as the command line is parsed, before any work, and a
bad one is refused by argparse with exit status 2 and a message naming the
flag (``argument --runs: must be an integer >= 1, got '0'``).
"""

from __future__ import annotations

import argparse
import math
import textwrap
from pathlib import Path

from models.backends import numba_installed

__all__ = [
    "EXIT_STATUSES",
    "add_command",
    "add_reading_argument",
    "check_backend",
    "count",
    "finite_positive",
    "folder",
    "seed",
]

#: The exit statuses of every subcommand, printed in each one's help.
EXIT_STATUSES = (
    "exit status: 0 done; 1 a check failed (a gain condition), the results could not be "
    "written, or the run failed (previous results untouched; a study keeps its finished "
    "chunks), or standard output closed early (| head); 2 bad input (nothing run, "
    "nothing written); "
    "130 interrupted (Ctrl-C), 143 terminated (SIGTERM): the output folder keeps its previous "
    "results, or the new ones if they were complete"
)


def add_command(
    subparsers: argparse._SubParsersAction, name: str, **kwargs
) -> argparse.ArgumentParser:
    """A subcommand parser that takes no abbreviated options and documents the exit statuses.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``hybridkit`` parser's subcommands.
    name : str
        The subcommand's name.
    **kwargs
        Passed to ``add_parser`` (``help``, ``description``, ...); an
        ``epilog`` is followed by :data:`EXIT_STATUSES`.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    paragraphs = [kwargs.pop("epilog", None), EXIT_STATUSES]
    if "description" in kwargs:
        kwargs["description"] = textwrap.fill(kwargs["description"], 78)
    return subparsers.add_parser(
        name,
        allow_abbrev=False,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="\n\n".join(textwrap.fill(p, 78) for p in paragraphs if p),
        **kwargs,
    )


def add_reading_argument(parser: argparse.ArgumentParser, default: str = "calibrated") -> None:
    """Add ``--reading printed|calibrated|FILE.toml``, the reading profile.

    The value stays a string: ``analysis.scenarios.load_reading`` reads and
    checks it before any work, so a bad file is refused with its field named.
    ``default`` says, in the help, what runs without the option.
    """
    parser.add_argument(
        "--reading",
        default=None,
        metavar="printed|calibrated|FILE.toml",
        help="the reading profile of Chapters 3-5 (the interpretations the thesis leaves "
        "open): the literal text, the calibrated readings, or a TOML file with every field "
        f"(default: {default}; docs/thesis-mapping.md, 'Reading profiles')",
    )


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None


def count(text: str) -> int:
    """An integer >= 1 (``--runs``).

    Examples
    --------
    >>> count("3")
    3
    """
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return value


def seed(text: str) -> int:
    """An integer in ``[0, 2**63)``, what numpy's generators take (``--seed``).

    Examples
    --------
    >>> seed("2020")
    2020
    """
    value = _integer(text)
    if not 0 <= value < 2**63:
        raise argparse.ArgumentTypeError(f"must be an integer from 0 to 2**63 - 1, got {text!r}")
    return value


def finite_positive(text: str) -> float:
    """A finite number > 0 (``--t-final``, ``--periods``); ``inf`` and ``nan`` are refused.

    Examples
    --------
    >>> finite_positive("0.025")
    0.025
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def folder(text: str) -> Path:
    """A non-empty path without NUL (``--out``); whether it can be written is checked
    before any run.

    Examples
    --------
    >>> folder("out/fig3-8").name
    'fig3-8'
    """
    if not text.strip() or "\0" in text:  # no file system takes a NUL in a name
        raise argparse.ArgumentTypeError(f"must name a folder, got {text!r}")
    return Path(text)


def check_backend(backend: str, available: tuple[str, ...], name: str) -> None:
    """Refuse ``--backend numba`` for a command without a compiled loop, or without numba.

    Parameters
    ----------
    backend : str
        The ``--backend`` given (``"auto"``, ``"numpy"`` or ``"numba"``).
    available : tuple of str
        The backends of what will run.
    name : str
        Its name, for the message.

    Raises
    ------
    ValueError
        Naming the flag and what is allowed.
    """
    if backend != "numba":
        return
    if "numba" not in available:
        raise ValueError(
            f"--backend numba: {name} has no 'numba' backend; it has {', '.join(available)} "
            "(--backend auto picks it)"
        )
    if not numba_installed():
        raise ValueError(
            '--backend numba needs numba, which is not installed: pip install "hybridkit[numba]"'
        )
