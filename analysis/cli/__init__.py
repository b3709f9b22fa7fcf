"""The ``hybridkit`` command line.

Each subcommand lives in its own module (``run``, ``listing``,
``discretisation``, ``gains``, ``basin``) and exposes ``register(subparsers)`` and
``handle(args)``; this module only assembles them and maps outcomes to exit
statuses, the same for every subcommand (and makes the process fit for a
batch job: figures are rendered with Agg whatever ``MPLBACKEND`` says, and
text that the terminal's encoding cannot show is printed escaped):

====  ==============================================================
0     done
1     a check failed (a gain condition), the results could not be
      written (disk full, I/O error), a simulation failed (its
      traceback is printed, then one line saying what was kept): the
      previous results are untouched (a study keeps its finished
      chunks); a Dask scheduler lost during a study (one line); or
      standard output was closed before all was printed
      (``hybridkit list | head -1``: nothing is said)
2     bad input: a bad option or value, an unusable ``--out``, a folder
      another run holds, a run too large for the memory; nothing was run
      and nothing written
130   interrupted (Ctrl-C): the output folder holds its previous results
      (or the new ones, if they were complete before the signal)
143   terminated (SIGTERM): likewise
====  ==============================================================

Examples
--------
>>> main(["list"])  # doctest: +ELLIPSIS
bouncing-ball    HyEQ's bouncing ball: 30 jump times
fig3-7           ...
0
"""

from __future__ import annotations

import argparse
import os
import select
import signal
import sys
import threading
import traceback
from collections.abc import Sequence

from analysis import __version__
from analysis.cli import basin, discretisation, falsify, gains, listing, reproduce, run
from analysis.cli._job import WorkFailed

__all__ = [
    "EXIT_FAILED",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_TERMINATED",
    "EXIT_USAGE",
    "build_parser",
    "main",
]

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143

COMMANDS = (run, listing, discretisation, gains, basin, reproduce, falsify)


class _Terminated(BaseException):
    """SIGTERM, raised where the program is, so that cleanups run."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered (no abbreviated options).

    Returns
    -------
    argparse.ArgumentParser
        ``hybridkit``'s parser.
    """
    parser = argparse.ArgumentParser(
        prog="hybridkit",
        description="Hybrid dynamical systems and multi-robot source seeking.",
        allow_abbrev=False,
    )
    parser.add_argument("--version", action="version", version=f"hybridkit {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in COMMANDS:
        command.register(subparsers)
    return parser


def _raise_terminated(signum, frame):
    raise _Terminated


def _batch_process() -> None:
    """Figures are files: render them with Agg, whatever ``MPLBACKEND`` names (a misspelt
    backend fails matplotlib's import, an interactive one needs a display); print what the
    output's encoding cannot hold (``LC_ALL=C``) as escapes instead of failing; a standard
    stream the process was started without (``>&- 2>&-``) is the null device, so that
    neither a message nor a worker's output lands in a file that took its descriptor."""
    for number, name in enumerate(("stdin", "stdout", "stderr")):
        try:
            os.fstat(number)
        except OSError:  # closed: hold the descriptor with the null device
            null = os.open(os.devnull, os.O_RDWR)
            if null != number:
                os.dup2(null, number)
                os.close(null)
        if getattr(sys, name) is None:
            setattr(sys, name, open(os.devnull, "r" if number == 0 else "w"))  # noqa: SIM115
    if os.environ.get("MPLBACKEND", "agg").lower() != "agg":
        os.environ["MPLBACKEND"] = "agg"
        if "matplotlib" in sys.modules:
            sys.modules["matplotlib"].use("agg")
    for stream in (sys.stdout, sys.stderr):
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(errors="backslashreplace")


def _stdout_closed() -> bool:
    """Whether standard output is a pipe whose reader has gone (``| head``); if so, send
    the rest of the output (Python's final flush too) to the null device."""
    try:
        fd = sys.stdout.fileno()
        poll = select.poll()
    except (AttributeError, OSError, ValueError):  # replaced in-process, or no poll (Windows)
        return False
    poll.register(fd, select.POLLOUT)
    if not any(events & select.POLLERR for _, events in poll.poll(0)):
        return False  # the broken pipe was another one (a worker's)
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, fd)
    os.close(null)
    return True


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``hybridkit`` console script; returns the exit status.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after ``hybridkit``; default ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status (see the module docstring).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    _batch_process()
    try:
        status = _dispatch(argv)
        sys.stdout.flush()  # here, where a reader that has left can still be answered
        return status
    except BrokenPipeError:
        if _stdout_closed():
            return EXIT_FAILED
        raise


def _dispatch(argv: list[str]) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # --help, --version (0) and usage errors (2)
        return int(exit_.code or 0)
    except KeyboardInterrupt:
        return EXIT_INTERRUPTED
    args.command_line = ["hybridkit", *argv]
    prefix = f"hybridkit {args.command}"
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _raise_terminated) if main_thread else None
    try:
        return int(args.handler(args) or 0)
    except WorkFailed as failure:
        if failure.__cause__ is not None:  # a failure of the program, not of its surroundings
            traceback.print_exception(failure.__cause__, file=sys.stderr)
        print(f"{prefix}: error: {failure}", file=sys.stderr)
        return EXIT_FAILED
    except ValueError as error:
        print(f"{prefix}: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        if _stdout_closed():
            return EXIT_FAILED
        raise
    except OSError as error:
        print(f"{prefix}: error: could not write the results: {error}", file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except _Terminated:
        print(f"{prefix}: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    finally:
        if main_thread:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
