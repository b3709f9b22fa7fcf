"""What a study's table says: outcome fractions with Wilson intervals, and line M.

Line M (Section 4-1-1, Fig. 4-2) is the half-line from the obstacle's centre
away from the source: a smooth potential field's flow keeps a start on it
on it, and drives it to the saddle in front of the obstacle. A study
estimates the set of starts from which a law *fails* (any outcome but
``reached``) and compares it with that geometric line: each start is placed
by its distance ``along`` M from the centre and its signed distance
``across`` it (positive to the left, looking from the source), and the
failures behind the obstacle (``along > 0``) give

* ``offset``: their mean ``across`` [m] (0 for a failure set centred on M);
* ``width``: the extent of ``across`` they span [m], ``max - min`` (0 for a
  single row of failures; the grid spacing bounds the resolution);
* ``spread``: the standard deviation of their ``across`` [m], less
  sensitive than ``width`` to a few outlying failures;
* ``angle_error``: the direction of their mean position from the centre
  minus M's direction [rad];
* ``far``: how many lie more than ``far`` metres (default 0.5) from M.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from analysis.metrics import Outcome
from hybrid import validate

__all__ = ["line_m_estimate", "outcome_fractions", "wilson_interval"]

#: The outcome classes in the order tables and plots show them.
OUTCOMES = tuple(
    o.value for o in (Outcome.REACHED, Outcome.STUCK, Outcome.TIMEOUT, Outcome.CRASHED)
)


def wilson_interval(successes: int, n: int, *, z: float = 1.959963984540054):
    """Wilson score interval of a binomial fraction ``successes / n``.

    ``(p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)``, with
    ``p = successes / n``; ``z`` defaults to the two-sided 95 % quantile.

    Parameters
    ----------
    successes : int
        Count, ``0 <= successes <= n``.
    n : int
        Trials, >= 1.
    z : float
        Standard-normal quantile of the confidence level, finite and > 0.

    Returns
    -------
    (float, float)
        Lower and upper bound.

    Examples
    --------
    >>> [round(v, 4) for v in wilson_interval(0, 10)]
    [0.0, 0.2775]
    >>> [round(v, 4) for v in wilson_interval(5, 10)]
    [0.2366, 0.7634]
    """
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    if not 0 <= successes <= n:
        raise ValueError(f"successes must be in [0, n = {n}], got {successes!r}")
    z = validate.positive("z", z)
    p = successes / n
    scale = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / scale
    half = z / scale * math.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n))
    # at k = 0 (k = n) the lower (upper) limit is exactly 0 (1): no rounding below it
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return low, high


def outcome_fractions(table: pd.DataFrame, by: Sequence[str] = ("point",)) -> pd.DataFrame:
    """Fraction of each outcome per group, with its 95 % Wilson interval.

    Parameters
    ----------
    table : pandas.DataFrame
        A study's table (columns ``outcome`` and ``by``).
    by : sequence of str
        Grouping columns; default the sweep point.

    Returns
    -------
    pandas.DataFrame
        Columns ``by``, ``outcome``, ``count``, ``n``, ``fraction``, ``low``,
        ``high``; every outcome class in every group (zero counts included).

    Raises
    ------
    ValueError
        If an outcome is none of ``reached``, ``stuck``, ``timeout``, ``crashed``
        (its rows would be left out, and the fractions not sum to 1).

    Examples
    --------
    >>> t = pd.DataFrame({"point": [0, 0, 0, 0], "outcome": ["reached"] * 3 + ["stuck"]})
    >>> outcome_fractions(t)[["outcome", "count", "fraction"]]
       outcome  count  fraction
    0  reached      3      0.75
    1    stuck      1      0.25
    2  timeout      0      0.00
    3  crashed      0      0.00
    """
    unknown = sorted(set(table["outcome"]) - set(OUTCOMES), key=str)
    if unknown:
        raise ValueError(
            f"outcome must be one of {', '.join(OUTCOMES)}, got {unknown[0]!r} "
            f"({int(table['outcome'].isin(unknown).sum())} rows)"
        )
    rows = []
    for key, group in table.groupby(list(by), sort=True):
        key = key if isinstance(key, tuple) else (key,)
        counts = group["outcome"].value_counts()
        n = len(group)
        for outcome in OUTCOMES:
            k = int(counts.get(outcome, 0))
            low, high = wilson_interval(k, n)
            rows.append((*key, outcome, k, n, k / n, low, high))
    return pd.DataFrame(rows, columns=[*by, "outcome", "count", "n", "fraction", "low", "high"])


def line_m_frame(table: pd.DataFrame, source, center) -> pd.DataFrame:
    """``table`` with the starts' ``along`` and ``across`` coordinates of line M."""
    axis = np.arctan2(center[1] - source[1], center[0] - source[0])
    u = np.array([np.cos(axis), np.sin(axis)])
    dx, dy = table["x0"].to_numpy() - center[0], table["y0"].to_numpy() - center[1]
    return table.assign(along=dx * u[0] + dy * u[1], across=-dx * u[1] + dy * u[0])


def line_m_estimate(
    table: pd.DataFrame, source, center, *, by: Sequence[str] = ("point",), far: float = 0.5
) -> pd.DataFrame:
    """The failure set behind the obstacle against line M, per group (module docstring).

    Parameters
    ----------
    table : pandas.DataFrame
        A study's table (``x0``, ``y0``, ``outcome`` and ``by``).
    source, center : (float, float)
        The source and the obstacle's centre, which fix M.
    by : sequence of str
        Grouping columns; default the sweep point.
    far : float
        Distance from M [m] beyond which a failure counts as far, >= 0; default 0.5.

    Returns
    -------
    pandas.DataFrame
        Columns ``by``, ``n`` (starts behind the obstacle), ``failures``,
        ``offset``, ``width``, ``spread``, ``angle_error`` (NaN without failures)
        and ``far``.

    Examples
    --------
    >>> t = pd.DataFrame({"point": 0, "x0": [6.0, 6.0, 5.0], "y0": [6.0, 5.0, 6.0],
    ...                   "outcome": ["stuck", "reached", "reached"]})
    >>> line_m_estimate(t, (0.0, 0.0), (3.0, 3.0))[["failures", "offset", "width", "far"]].round(9)
       failures  offset  width  far
    0         1     0.0    0.0    0
    """
    validate.distinct_points(("source", "center"), source, center)
    validate.nonnegative("far", far)
    frame = line_m_frame(table, source, center)
    frame = frame[frame["along"] > 0]
    rows = []
    for key, group in frame.groupby(list(by), sort=True):
        key = key if isinstance(key, tuple) else (key,)
        failed = group[group["outcome"] != Outcome.REACHED.value]
        if len(failed):
            across = failed["across"].to_numpy()
            mean = failed[["along", "across"]].mean()
            row = (
                float(across.mean()),
                float(across.max() - across.min()),
                float(across.std()),
                float(math.atan2(mean["across"], mean["along"])),
            )
        else:
            row = (math.nan, math.nan, math.nan, math.nan)
        far_count = int((failed["across"].abs() > far).sum())
        rows.append((*key, len(group), len(failed), *row, far_count))
    columns = [*by, "n", "failures", "offset", "width", "spread", "angle_error", "far"]
    return pd.DataFrame(rows, columns=columns)
