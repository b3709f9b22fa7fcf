"""The ``hybridkit`` console script: :func:`analysis.cli.main`, with its loading inside
the same interrupt handling as its work.

Loading the command line imports numpy, scipy and matplotlib (about half a second).
Ctrl-C in that time ends the command with status 130 and one line, as it does
during the work, instead of a traceback of the import.
"""

from __future__ import annotations

import sys

__all__ = ["main"]

#: The exit status of an interrupted command (``analysis.cli.EXIT_INTERRUPTED``).
EXIT_INTERRUPTED = 130


def main() -> int:
    """Load the command line and run it on ``sys.argv``; its exit status."""
    try:
        from analysis.cli import main as run
    except KeyboardInterrupt:
        print("hybridkit: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    return run()
