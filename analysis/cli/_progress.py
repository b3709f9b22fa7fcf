"""Progress bars on a terminal only: runs' simulated time done, its rate, time left."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager

from analysis.scenarios import Progress, Workload

__all__ = ["progress_bar"]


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
