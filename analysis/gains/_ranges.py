"""Admissible ranges of the gains and the leader speed, and the 2-D feasible region."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from analysis.gains._conditions import CONDITION_IDS, Reading, conditions
from analysis.gains._numeric import SEARCH_GRID, evaluate, index_of, runs
from analysis.gains._parameters import PARAMETER_NAMES, GainParameters

__all__ = [
    "AdmissibleRange",
    "FeasibleRegion",
    "admissible_maxima",
    "admissible_range",
    "feasible_region",
    "max_leader_speed",
]


@dataclass(frozen=True)
class AdmissibleRange:
    """Values of one parameter, others fixed, for which the conditions involving it hold.

    Conditions that do not involve the parameter cannot be changed by it and
    are left out; :func:`check` reports them.

    Attributes
    ----------
    parameter : str
    lower, upper : float or None
        The ends; ``None`` where no condition bounds the parameter on that
        side within the search (``lower=None`` means "down to 0").
    lower_by, upper_by : str or None
        The condition binding each end.
    degenerate : str or None
        Set (and the range empty) when a condition on this parameter is
        degenerate, e.g. C-1.2a for a bearing range reaching +-pi/2.
    """

    parameter: str
    lower: float | None
    upper: float | None
    lower_by: str | None
    upper_by: str | None
    degenerate: str | None = None

    @property
    def empty(self) -> bool:
        """Whether no value of the parameter satisfies all conditions."""
        return self.degenerate is not None or self.lower_by == self.upper_by == "empty"

    def __str__(self) -> str:
        if self.degenerate is not None:
            return f"{self.parameter}: none ({self.degenerate})"
        if self.empty:
            return f"{self.parameter}: none (the conditions on it contradict each other)"

        def closed(by: str | None) -> bool:
            return by is not None and not (by in CONDITION_IDS and conditions()[by].strict)

        lo = "0" if self.lower is None else f"{self.lower:.6g}"
        hi = "inf" if self.upper is None else f"{self.upper:.6g}"
        left = "[" if closed(self.lower_by) else "("
        right = "]" if closed(self.upper_by) else ")"
        by = ", ".join(
            f"{side} by {cid}"
            for side, cid in (("lower", self.lower_by), ("upper", self.upper_by))
            if cid
        )
        return f"{self.parameter} in {left}{lo}, {hi}{right}" + (f"  ({by})" if by else "")


def _applicable(params: GainParameters) -> list[str]:
    return [cid for cid in CONDITION_IDS if params.has_obstacle or cid != "C-2.1"]


def admissible_range(
    params: GainParameters, name: str, *, reading: Reading = "derived"
) -> AdmissibleRange:
    """Admissible values of parameter ``name`` with all others fixed.

    Only the applicable conditions that involve ``name`` are considered.

    Searches the fixed grid ``10**[-12, 12]`` (:data:`~analysis.gains._numeric.SEARCH_GRID`:
    the range does not depend on the value ``params`` holds) and refines the ends by
    root finding on the binding condition's margin. Where
    the feasible set has several pieces (it does not for the gains and
    ``v_L``: their conditions are monotone), the piece reaching highest is
    returned.

    Parameters
    ----------
    params : GainParameters
        The parameter set; every parameter but ``name`` stays fixed.
    name : str
        The parameter to vary, one of :data:`PARAMETER_NAMES` that appears in
        an applicable condition.
    reading : {"derived", "conservative", "literal"}, keyword-only
        How to read the misprinted formulas (see :func:`conditions`); default
        ``"derived"``.

    Returns
    -------
    AdmissibleRange

    Raises
    ------
    ValueError
        If no applicable condition involves ``name``.

    Examples
    --------
    >>> from analysis.gains import load_parameters
    >>> print(admissible_range(load_parameters("tableC-1"), "k_z"))
    k_z in (0.00668315, 0.0147296]  (lower by C-1.2c, upper by C-1.2a)
    """
    cs = conditions(reading)
    ids = [cid for cid in _applicable(params) if name in cs[cid].parameters]
    if not ids:
        raise ValueError(
            f"no applicable condition involves {name!r}; parameters that appear in one: "
            f"{', '.join(sorted({n for c in cs.conditions for n in c.parameters}))}"
        )
    ev = evaluate([params], reading)
    for cid in ids:
        reason = ev.degenerate[0, index_of(cid)]
        if reason:
            return AdmissibleRange(name, None, None, None, None, degenerate=f"{cid}: {reason}")
    found = runs(params, name, SEARCH_GRID, reading, ids)
    if not found:
        return AdmissibleRange(name, None, None, "empty", "empty")
    best = found[-1]
    return AdmissibleRange(name, best.lower, best.upper, best.lower_by, best.upper_by)


def admissible_maxima(
    params: GainParameters, *, reading: Reading = "derived"
) -> dict[str, AdmissibleRange]:
    """Admissible ranges of ``k_z``, ``k_psi`` and (with obstacle parameters) ``k_obs``.

    The largest admissible gain is each range's ``upper`` end.

    Parameters
    ----------
    params : GainParameters
        The parameter set; ``k_obs`` is included when it has obstacle parameters.
    reading : {"derived", "conservative", "literal"}, keyword-only
        How to read the misprinted formulas (see :func:`conditions`); default
        ``"derived"``.

    Returns
    -------
    dict of str to AdmissibleRange
        Keyed by gain name, as :func:`admissible_range` gives them.
    """
    names = ["k_z", "k_psi"] + (["k_obs"] if params.has_obstacle else [])
    return {name: admissible_range(params, name, reading=reading) for name in names}


def max_leader_speed(params: GainParameters, *, reading: Reading = "derived") -> AdmissibleRange:
    """The leader speeds ``v_L`` the gains tolerate; the largest is ``.upper``.

    In every reading only C-1.2a and C-1.2b involve ``v_L``:
    ``v_L <= v_F xi_z - k_z G_z`` and ``v_L <= omega_F z_min - v_F xi_psi - k_psi G_psi z_min``.

    Parameters
    ----------
    params : GainParameters
        The parameter set; all but ``v_L`` stay fixed.
    reading : {"derived", "conservative", "literal"}, keyword-only
        How to read the misprinted formulas (see :func:`conditions`); default
        ``"derived"``.

    Returns
    -------
    AdmissibleRange
        :func:`admissible_range` of ``v_L`` [m/s].
    """
    return admissible_range(params, "v_L", reading=reading)


@dataclass(frozen=True)
class FeasibleRegion:
    """The conditions over a grid of two parameters (others fixed).

    Attributes
    ----------
    x_name, y_name : str
    x, y : ndarray, shape (nx,), (ny,)
    margin : ndarray, shape (ny, nx, n_conditions)
        NaN where the parameter set is invalid or the condition is degenerate.
    holds : ndarray of bool, shape (ny, nx, n_conditions)
    feasible : ndarray of bool, shape (ny, nx)
        All applicable conditions hold (and none is degenerate).
    condition_ids : tuple of str
        Applicable conditions, in the last axis's order.
    point : tuple of float
        The parameter set's own ``(x, y)``.
    """

    x_name: str
    y_name: str
    x: NDArray
    y: NDArray
    margin: NDArray
    holds: NDArray
    feasible: NDArray
    condition_ids: tuple[str, ...]
    point: tuple[float, float]

    def plot(self, ax=None):
        """Draw the feasible region, each condition's boundary and the point; return the Axes.

        Each boundary (margin = 0) has its own colour and line style, drawn
        widest first, so boundaries that coincide stay visible one on top of
        the other, and the legend says which coincide. An axis spanning more
        than a factor 20 is logarithmic, with labels at the decades only.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; default None, a new 6 x 4.5 in figure.

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        import matplotlib.pyplot as plt
        from matplotlib.ticker import LogFormatterSciNotation, NullFormatter

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4.5))
        ax.contourf(
            self.x,
            self.y,
            self.feasible.astype(float),
            levels=[-0.5, 0.5, 1.5],
            colors=["#f2d7d5", "#d5f5e3"],
        )
        colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        styles = ("-", "--", ":", "-.")
        drawn = [
            k
            for k in range(len(self.condition_ids))
            if not (
                np.all(np.isnan(self.margin[:, :, k]))
                or np.nanmin(self.margin[:, :, k]) > 0
                or np.nanmax(self.margin[:, :, k]) < 0
            )
        ]
        signs = {k: np.sign(np.nan_to_num(self.margin[:, :, k], nan=-1.0)) for k in drawn}
        handles = []
        for rank, k in enumerate(drawn):
            cid = self.condition_ids[k]
            style = {
                "color": colors[k % len(colors)],
                "linestyle": styles[rank % len(styles)],
                "linewidth": max(3.0 - 0.8 * rank, 1.0),
            }
            ax.contour(
                self.x,
                self.y,
                self.margin[:, :, k],
                levels=[0.0],
                colors=[style["color"]],
                linestyles=[style["linestyle"]],
                linewidths=[style["linewidth"]],
            )
            same = [
                self.condition_ids[o] for o in drawn if o != k and _coincide(signs[k], signs[o])
            ]
            label = f"{cid} boundary" + (f" (= {', '.join(same)})" if same else "")
            handles.append(plt.Line2D([], [], label=label, **style))
        handles.append(
            ax.plot(*self.point, marker="*", color="k", markersize=12, ls="", label="given")[0]
        )
        for values, axis, setter in (
            (self.x, ax.xaxis, ax.set_xscale),
            (self.y, ax.yaxis, ax.set_yscale),
        ):
            if values.min() > 0 and values.max() / values.min() > 20:
                setter("log")
                axis.set_major_formatter(LogFormatterSciNotation())
                axis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(self.x_name)
        ax.set_ylabel(self.y_name)
        ax.set_title("feasible (green) / infeasible (red)")
        ax.legend(handles=handles, loc="best", fontsize="small")
        return ax


def _coincide(a: NDArray, b: NDArray) -> bool:
    """Two conditions' boundaries coincide on the grid: their margins change sign alike."""
    return bool(np.array_equal(a == 1, b == 1) or np.array_equal(a == 1, b != 1))


def feasible_region(
    params: GainParameters,
    x_name: str,
    x_values: ArrayLike,
    y_name: str,
    y_values: ArrayLike,
    *,
    reading: Reading = "derived",
) -> FeasibleRegion:
    """Evaluate every condition over the grid ``x_values`` x ``y_values``.

    Grid points where the parameter set is invalid (e.g. ``z_min > z_d``) get a
    NaN margin and count as infeasible.

    Parameters
    ----------
    params : GainParameters
        The parameter set; all parameters but the two varied stay fixed.
    x_name, y_name : str
        The two parameters varied, distinct names from :data:`PARAMETER_NAMES`.
    x_values, y_values : array_like, shape (nx,), (ny,)
        Their values on the grid.
    reading : {"derived", "conservative", "literal"}, keyword-only
        How to read the misprinted formulas (see :func:`conditions`); default
        ``"derived"``.

    Returns
    -------
    FeasibleRegion

    Raises
    ------
    ValueError
        If a name is unknown or both names are the same.

    Examples
    --------
    >>> from analysis.gains import load_parameters
    >>> region = feasible_region(load_parameters("tableC-1"), "k_z", np.geomspace(1e-3, 0.1, 5),
    ...                          "v_L", np.linspace(0.0, 0.2, 3))
    >>> region.feasible.astype(int)
    array([[0, 0, 1, 1, 0],
           [0, 0, 1, 0, 0],
           [0, 0, 0, 0, 0]])
    """
    for name in (x_name, y_name):
        if name not in PARAMETER_NAMES:
            raise ValueError(f"unknown parameter {name!r}; allowed: {', '.join(PARAMETER_NAMES)}")
    if x_name == y_name:
        raise ValueError(f"x_name and y_name must differ, got {x_name!r} twice")
    x = np.asarray(x_values, dtype=float)
    y = np.asarray(y_values, dtype=float)
    ids = tuple(_applicable(params))
    cols = [index_of(cid) for cid in ids]
    margin = np.full((y.size, x.size, len(ids)), np.nan)
    holds = np.zeros(margin.shape, dtype=bool)
    points, where = [], []
    for iy, yv in enumerate(y):
        for ix, xv in enumerate(x):
            try:
                points.append(params.replace(**{x_name: xv, y_name: yv}))
            except ValueError:
                continue
            where.append((iy, ix))
    if points:
        ev = evaluate(points, reading)
        rows, columns = np.array(where).T
        ok = ev.degenerate[:, cols] == ""
        margin[rows, columns] = np.where(ok, ev.margin[:, cols], np.nan)
        holds[rows, columns] = ev.holds[:, cols] & ok
    point = (float(getattr(params, x_name)), float(getattr(params, y_name)))
    return FeasibleRegion(x_name, y_name, x, y, margin, holds, holds.all(axis=2), ids, point)
