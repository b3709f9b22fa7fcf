"""Numeric evaluation of the conditions, shared by the checker, the ranges and the map."""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from analysis.gains._conditions import CONDITION_IDS, conditions
from analysis.gains._parameters import PARAMETER_NAMES, GainParameters

#: Relative tolerance deciding a comparison at equality (rounding in lhs/rhs).
HOLD_TOLERANCE = 1e-12

_QUANTITY_NAMES = ("xi_z", "G_z", "xi_psi", "G_psi", "G_obs")
_INDEX = {cid: i for i, cid in enumerate(CONDITION_IDS)}


@dataclass(frozen=True)
class Evaluation:
    """Conditions evaluated at ``N`` parameter points (arrays with leading axis ``N``).

    ``holds`` is ``True``/``False`` where the condition is decided and the
    condition is flagged in ``degenerate`` (a reason string, ``""`` when not
    degenerate) otherwise.
    """

    lhs: NDArray
    rhs: NDArray
    margin: NDArray
    jacobian: NDArray
    quantities: dict[str, NDArray]
    holds: NDArray
    degenerate: NDArray


def parameter_vector(params: GainParameters) -> NDArray:
    """The parameters in :data:`PARAMETER_NAMES` order; absent obstacle values as 1.0.

    The placeholder keeps the CasADi evaluation finite; C-2.1 is flagged not
    applicable for such parameters and its numbers are never reported.
    """
    return np.array([1.0 if v is None else v for v in params.values().values()])


def evaluate(points: Sequence[GainParameters], reading: str) -> Evaluation:
    """Evaluate every condition at each parameter set in ``points``."""
    cs = conditions(reading)
    matrix = np.stack([parameter_vector(p) for p in points], axis=1)
    out = cs.function.map(matrix.shape[1])(matrix)
    lhs, rhs, margin, quantities = (out[i].full().T for i in (0, 1, 2, 4))
    jacobian = out[3].full().reshape(len(CONDITION_IDS), len(points), len(PARAMETER_NAMES))
    jacobian = jacobian.transpose(1, 0, 2)
    strict = np.array([c.strict for c in cs.conditions])
    scale = HOLD_TOLERANCE * np.maximum(1.0, np.maximum(np.abs(lhs), np.abs(rhs)))
    holds = np.where(strict, margin > scale, margin >= -scale)
    degenerate = np.full(lhs.shape, "", dtype=object)
    xi_z = quantities[:, 0]
    bearing_pole = xi_z <= HOLD_TOLERANCE
    for n, params in enumerate(points):
        if bearing_pole[n]:
            degenerate[n, _INDEX["C-1.2a"]] = (
                f"xi_z = {xi_z[n]:.3g} <= 0: the bearing range [{params.psi_min:.6g}, "
                f"{params.psi_max:.6g}] rad reaches +-pi/2, where 1/cos(psi) in (5-2.5a) is "
                "unbounded; no k_z satisfies it (narrow the bearing range, C-1.1)"
            )
        if not params.has_obstacle:
            degenerate[n, _INDEX["C-2.1"]] = (
                "not applicable: no obstacle parameters (k_obs, beta_obs, psi_obs_d)"
            )
    finite = np.isfinite(lhs) & np.isfinite(rhs) & np.isfinite(margin)
    degenerate = np.where((degenerate == "") & ~finite, "non-finite value", degenerate)
    return Evaluation(
        lhs=lhs,
        rhs=rhs,
        margin=margin,
        jacobian=jacobian,
        quantities={name: quantities[:, i] for i, name in enumerate(_QUANTITY_NAMES)},
        holds=holds,
        degenerate=degenerate,
    )


def index_of(condition_id: str) -> int:
    """Row of ``condition_id`` in an :class:`Evaluation`."""
    return _INDEX[condition_id]


def _valid(params: GainParameters, name: str, value: float) -> GainParameters | None:
    try:
        return params.replace(**{name: float(value)})
    except ValueError:
        return None


def _valid_span(params: GainParameters, name: str, values: NDArray) -> tuple[int, int]:
    """``(first, stop)``: the valid values among ascending ``values``, ``values[first:stop]``.

    Every constraint of :class:`GainParameters` is linear in any one parameter, so its
    valid values form one interval: a valid point is found on a coarse subset (else
    every value is tried), and each end by bisection.
    """
    step = max(1, len(values) // 64)
    coarse = [*range(0, len(values), step), len(values) - 1]
    inside = next((k for k in coarse if _valid(params, name, values[k])), None)
    if inside is None:
        kept = [k for k in range(len(values)) if _valid(params, name, values[k])]
        return (kept[0], kept[-1] + 1) if kept else (0, 0)
    low, high = -1, inside  # values[high] valid; values[low] invalid (or before the start)
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (low, middle) if _valid(params, name, values[middle]) else (middle, high)
    first = high
    low, high = inside, len(values)  # values[low] valid; values[high] invalid (or past the end)
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (middle, high) if _valid(params, name, values[middle]) else (low, middle)
    return first, high


def along(params: GainParameters, name: str, values: NDArray) -> tuple[NDArray, list]:
    """Copies of ``params`` with ``name`` set to each of the ascending ``values``; invalid
    ones dropped. Only the valid interval's ends are built through
    :meth:`GainParameters.replace` (:func:`_valid_span`); the points between take the
    first one's validated fields with ``name`` changed.

    Returns the kept values and the parameter sets.
    """
    values = np.asarray(values, dtype=float)
    if np.any(np.diff(values) <= 0):
        raise ValueError(f"along needs ascending values, got {values!r}")
    first, stop = _valid_span(params, name, values)
    if first == stop:
        return np.array([]), []
    base = params.replace(**{name: float(values[first])})
    points = []
    for value in values[first:stop]:
        point = copy.copy(base)
        object.__setattr__(point, name, float(value))
        points.append(point)
    return values[first:stop], points


@dataclass(frozen=True)
class Run:
    """A maximal interval of values of one parameter where chosen conditions hold.

    ``lower``/``upper`` is ``None`` where the run reaches the end of the search
    grid; ``lower_by``/``upper_by`` names the condition that binds there
    (``"parameter domain"`` where the parameter set stops being valid).
    """

    lower: float | None
    upper: float | None
    lower_by: str | None
    upper_by: str | None


#: Where an admissible range is searched: ``10**[-12, 12]``, 50 points per decade, the
#: same grid whatever value the parameter starts from (so the range does not depend on it).
SEARCH_GRID = np.logspace(-12.0, 12.0, 1201)


def runs(
    params: GainParameters, name: str, grid: NDArray, reading: str, ids: Sequence[str]
) -> list[Run]:
    """Where along ``grid`` all of ``ids`` hold (decided, not degenerate), edges refined."""
    values, points = along(params, name, grid)
    if not points:
        return []
    cols = [index_of(cid) for cid in ids]
    ev = evaluate(points, reading)
    ok = ev.holds[:, cols].all(axis=1) & (ev.degenerate[:, cols] == "").all(axis=1)
    found: list[Run] = []
    start = None
    for k in range(len(values)):
        if ok[k] and start is None:
            start = k
        if ok[k] and (k == len(values) - 1 or not ok[k + 1]):
            lower, lower_by = _edge(params, name, values, ev, cols, start - 1, start, reading)
            upper, upper_by = _edge(params, name, values, ev, cols, k + 1, k, reading)
            found.append(Run(lower, upper, lower_by, upper_by))
            start = None
    return found


def _edge(params, name, values, ev, cols, outside, inside, reading):
    """Refine the boundary between grid points ``inside`` (holds) and ``outside``."""
    if outside < 0 or outside >= len(values):
        return None, None
    flipped = [c for c in cols if ev.holds[inside, c] and not ev.holds[outside, c]]
    flipped = [c for c in flipped if ev.degenerate[outside, c] == ""]
    if not flipped:
        return values[inside], "parameter domain"
    c = flipped[0]

    def margin(x: float) -> float:
        return float(evaluate([params.replace(**{name: x})], reading).margin[0, c])

    a, b = sorted((values[inside], values[outside]))
    ends = margin(a), margin(b)
    if not (np.isfinite(ends).all() and ends[0] * ends[1] < 0):
        # decided within the tolerance of equality, or at magnitudes where the margin
        # rounds to 0 or overflows: no sign change to refine, the grid point is the end
        return float(values[inside]), CONDITION_IDS[c]
    root = brentq(margin, a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
    return float(root), CONDITION_IDS[c]
