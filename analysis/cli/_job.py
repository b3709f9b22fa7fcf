"""The one way a command that writes results runs: check, lock, work, commit, report.

Every check comes before any work (the options, the memory estimate, the
output location), then the folder is locked, the work runs under a progress
bar, and its files are committed together (:mod:`analysis.output`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path

from analysis.cli._progress import progress_bar
from analysis.cli._resources import check_memory
from analysis.output import FolderBusyError, OutputFolder, OutputLocationError, check_location
from analysis.scenarios import Progress, Workload

__all__ = ["WorkFailed", "run_job", "working"]

#: The work: given a progress callback (None: report none), the text to print and the files.
Work = Callable[[Progress | None], tuple[str, Mapping[str, bytes]]]


class WorkFailed(Exception):
    """The work raised after every check had passed: a failure, not bad input (exit status 1).

    Its ``__cause__`` is the error the work raised (its traceback is printed), or None for
    a failure outside the program (a scheduler lost, a file in the way: one line); its
    message says what was kept.
    """


@contextmanager
def working(
    kept: str,
    bad_input: tuple[type[Exception], ...] = (),
    outside: tuple[type[Exception], ...] = (),
) -> Iterator[None]:
    """Mark the work: an error raised in it (but an ``OSError``, a busy or unusable folder,
    or one of ``bad_input``) becomes :class:`WorkFailed`, so that a ``ValueError`` from
    deep in a run is not reported as bad input.

    Parameters
    ----------
    kept : str
        What a failure leaves, for the message (``"the previous results are untouched"``).
    bad_input : tuple of exception types
        Errors that stay bad input though raised in the work (a scheduler found
        unreachable as the study starts).
    outside : tuple of exception types
        Failures outside the program (a scheduler lost on the way): a
        :class:`WorkFailed` of one line, their message and ``kept``, without a traceback.

    Examples
    --------
    >>> with working("nothing was written"):
    ...     raise ValueError("x must be > 0, got -1")
    Traceback (most recent call last):
    ...
    analysis.cli._job.WorkFailed: the run failed (ValueError: x must be > 0, got -1); ...
    """
    try:
        yield
    except outside as error:
        raise WorkFailed(f"{error}; {kept}") from None
    except (OSError, FolderBusyError, OutputLocationError, *bad_input):
        raise
    except Exception as error:
        raise WorkFailed(f"the run failed ({type(error).__name__}: {error}); {kept}") from error


def run_job(
    work: Work,
    *,
    workload: Workload,
    asked: str,
    out: str | Path,
    command: Sequence[str],
    label: str,
    quiet: bool,
) -> int:
    """Run ``work`` into the output folder ``out``, all checks first; return exit status 0.

    Parameters
    ----------
    work : callable
        ``work(progress) -> (text, files)``.
    workload : Workload
        The work's estimate (progress total and memory).
    asked : str
        The options that set its size, for the memory message.
    out : str or pathlib.Path
        The ``--out`` folder (the user's text).
    command : sequence of str
        The command line, recorded with the files.
    label : str
        Progress bar label.
    quiet : bool
        ``--quiet``: no progress bar.

    Returns
    -------
    int
        0.

    Raises
    ------
    ValueError
        Memory, output location, busy folder (before any work).
    OSError
        If the files could not be written (previous results untouched).
    WorkFailed
        If ``work`` raised (previous results untouched).
    """
    check_memory(workload, asked)
    folder = check_location(out)
    with OutputFolder(folder, command) as output:
        kept = f"the previous results in {out} are untouched"
        with progress_bar(workload, label=label, quiet=quiet) as progress, working(kept):
            text, files = work(progress)
        written = output.commit(files)
    print(text)
    print()
    for path in written:
        print(f"wrote {path}")
    for note in output.notes:
        print(f"note: {note}")
    return 0
