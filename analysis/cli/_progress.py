"""Progress bars on a terminal only: runs' simulated time (or a study's chunks) done, the rate,
time left."""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from analysis.scenarios import Progress, Workload

__all__ = ["chunk_bar", "progress_bar"]


@contextmanager
def progress_bar(
    workload: Workload, *, label: str, quiet: bool = False
) -> Iterator[Progress | None]:
    """A ``tqdm`` bar over ``workload.total`` if standard error is a terminal and not ``quiet``.

    Parameters
    ----------
    workload : Workload
        Total and unit of the bar.
    label : str
        Shown before the bar (the scenario's name).
    quiet : bool
        ``--quiet``: no bar at all; default False.

    Yields
    ------
    callable or None
        ``update(amount)``, to pass to the scenario as its progress; None when
        no bar is shown (output redirected to a file or a pipe, or
        ``--quiet``), so that the scenario shows no bar of its own either.
    """
    if quiet or not sys.stderr.isatty():
        yield None
        return
    from tqdm import tqdm

    with tqdm(
        total=workload.total,
        unit=f" {workload.unit}",
        desc=label,
        leave=False,
        dynamic_ncols=True,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.0f}/{total:.0f}{unit} simulated "
        "[{elapsed}<{remaining}, {rate_fmt}]",
    ) as bar:
        yield bar.update


@contextmanager
def chunk_bar(
    chunks: int, members: int, *, label: str, quiet: bool = False
) -> Iterator[Callable[[int, int], None] | None]:
    """A ``tqdm`` bar over a study's chunks: chunks done, members per second, time left.

    Shown only if standard error is a terminal and not ``quiet``, as
    :func:`progress_bar`.

    Parameters
    ----------
    chunks : int
        Chunks to run.
    members : int
        Members in them.
    label : str
        Shown before the bar.
    quiet : bool
        ``--quiet``: no bar; default False.

    Yields
    ------
    callable or None
        ``update(chunks_done, members_done)``, or None when no bar is shown.
    """
    if quiet or not sys.stderr.isatty():
        yield None
        return
    import time

    from tqdm import tqdm

    start, done = time.monotonic(), [0]
    with tqdm(
        total=chunks,
        unit=" chunks",
        desc=label,
        leave=False,
        dynamic_ncols=True,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n}/{total} chunks "
        "[{elapsed}<{remaining}{postfix}]",
    ) as bar:

        def update(n_chunks: int, n_members: int) -> None:
            done[0] += n_members
            rate = done[0] / max(time.monotonic() - start, 1e-9)
            bar.set_postfix_str(f"{rate:.3g} members/s of {members}", refresh=False)
            bar.update(n_chunks)

        yield update
