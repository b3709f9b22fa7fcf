"""Memory a run will need, refused before the run when the machine does not have it."""

from __future__ import annotations

import os
from pathlib import Path

from analysis.scenarios import Workload

__all__ = ["MEMORY_FRACTION", "available_memory", "check_memory", "format_bytes"]

#: Largest share of the available memory a run may plan to use.
MEMORY_FRACTION = 0.5


def available_memory(meminfo: Path = Path("/proc/meminfo")) -> int:
    """Memory available to a new process [bytes]: Linux's ``MemAvailable``, else physical memory.

    Parameters
    ----------
    meminfo : pathlib.Path
        Linux's memory report; default ``/proc/meminfo``.

    Returns
    -------
    int
        Bytes.

    Examples
    --------
    >>> available_memory() > 0
    True
    """
    try:
        for line in meminfo.read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def format_bytes(n: float) -> str:
    """``n`` bytes in the largest binary unit below it, e.g. ``"4.8 TiB"``; beyond
    1024 EiB in EiB with three significant digits.

    Examples
    --------
    >>> format_bytes(15361280)
    '14.6 MiB'
    >>> format_bytes(1e300)
    '8.67e+281 EiB'
    """
    units = ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB")
    for unit in units[:-1]:
        if n < 1024:
            return f"{n:.1f} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    return f"{n:.1f} EiB" if n < 1024 else f"{n:.3g} EiB"


def check_memory(
    workload: Workload,
    asked: str,
    *,
    available: int | None = None,
    advice: str = "use fewer --runs or a shorter --t-final",
) -> None:
    """Refuse a run planned to use more than :data:`MEMORY_FRACTION` of the available memory.

    Parameters
    ----------
    workload : Workload
        The scenario's estimate.
    asked : str
        The options that set the size, for the message (``"--runs 1000000000"``).
    available : int, optional
        Available memory [bytes]; default :func:`available_memory`.
    advice : str
        What to change, ending the message; default fewer ``--runs`` or a
        shorter ``--t-final``.

    Raises
    ------
    ValueError
        Saying how much the run needs, why, and how much there is.

    Examples
    --------
    >>> w = Workload(total=1.0, unit="s", memory=2**40, memory_basis="10 runs x 1e9 samples")
    >>> check_memory(w, "--runs 10", available=2**34)
    Traceback (most recent call last):
    ...
    ValueError: --runs 10 would need about 1.0 TiB of memory (10 runs x 1e9 samples), ...
    """
    available = available_memory() if available is None else available
    if workload.memory > MEMORY_FRACTION * available:
        raise ValueError(
            f"{asked or 'this run'} would need about {format_bytes(workload.memory)} of memory "
            f"({workload.memory_basis}), more than half of the {format_bytes(available)} "
            f"available; {advice}"
        )
