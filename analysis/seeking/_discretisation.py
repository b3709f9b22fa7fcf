"""Continuous model vs 40 Hz ZOH vs faster sampling, for one preset (Section 3-2).

The thesis implements the continuous scheme of Fig. 3-2 as a 40 Hz sampled
controller (Fig. 3-4). :func:`compare_discretisation` runs a preset in the
continuous model and in the ZOH model at several periods, and reports how far
the trajectories drift from the continuous ones (on a common time grid) and
how the Section 3-3 metrics change.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from analysis.metrics import EnsembleMetrics, ensemble_metrics
from analysis.seeking._runs import SeekingRuns, run_preset
from models.presets import Preset

__all__ = ["DiscretisationComparison", "compare_discretisation"]

DEFAULT_PERIODS = (1 / 40, 1 / 100, 1 / 400)


@dataclass(frozen=True)
class DiscretisationComparison:
    """Results per model: label -> runs and metrics, and the drift from the continuous model.

    Attributes
    ----------
    preset : Preset
        The preset compared (a copy).
    labels : tuple of str
        ``"continuous"`` first, then ``"zoh T=..."`` per period.
    runs, metrics : dict
        Per label.
    grid : ndarray
        Common time grid of the drift.
    drift : dict
        Per ZOH label, shape ``(n_runs, len(grid))``: distance between the
        ZOH and continuous positions of each run at each grid time [m].
    """

    preset: Preset
    labels: tuple[str, ...]
    runs: dict[str, SeekingRuns]
    metrics: dict[str, EnsembleMetrics]
    grid: np.ndarray
    drift: dict[str, np.ndarray]

    def table(self) -> str:
        """Metrics and drift per model, as aligned text."""
        head = (
            f"{'model':<16} {'time':>8} {'path':>8} {'consist.':>9} {'converg.':>9} "
            f"{'final d':>8} {'drift@10s':>10} {'drift max':>10}"
        )
        rows = [
            f"{self.preset.name}: continuous vs ZOH ({len(self.runs['continuous'].runs)} "
            f"runs, {self.preset.t_final:g} s)",
            "",
            head,
        ]

        def fmt(v: Any, w: int) -> str:
            return f"{'—':>{w}}" if v is None else f"{v:>{w}.3f}"

        at10 = np.searchsorted(self.grid, 10.0)
        for label in self.labels:
            m = self.metrics[label]
            d = self.drift.get(label)
            rows.append(
                f"{label:<16} {fmt(m.time_to_source, 8)} {fmt(m.path_length, 8)} "
                f"{fmt(m.path_consistency, 9)} {fmt(m.convergence, 9)} {fmt(m.final_distance, 8)} "
                f"{fmt(None if d is None else d[:, min(at10, d.shape[1] - 1)].max(), 10)} "
                f"{fmt(None if d is None else d.max(), 10)}"
            )
        return "\n".join(rows)

    def plot(self, ax: Any = None) -> Any:
        """Drift from the continuous model versus time (max over runs), log scale."""
        if ax is None:
            import matplotlib.pyplot as plt

            ax = plt.figure().add_subplot()
        for label, d in self.drift.items():
            # from the first grid time after the start, where all models share the state
            ax.semilogy(self.grid[1:], np.maximum(d.max(axis=0)[1:], 1e-16), label=label)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("max over runs of |r_zoh - r_cont| [m]")
        ax.set_title(f"{self.preset.name}: drift of the ZOH model from the continuous one")
        ax.legend()
        return ax


def _positions_on(grid: np.ndarray, t: np.ndarray, poses: np.ndarray) -> np.ndarray:
    return np.stack([np.interp(grid, t, poses[:, k]) for k in (0, 1)], axis=-1)


def compare_discretisation(
    preset: Preset,
    periods: Sequence[float] = DEFAULT_PERIODS,
    *,
    n_grid: int = 601,
    progress: Callable[[float], None] | None = None,
) -> DiscretisationComparison:
    """Run ``preset`` continuously and with a ZOH at each of ``periods``; compare.

    Parameters
    ----------
    preset : Preset
        The scenario: parameters, initial poses, horizon ``t_final`` and seed.
    periods : sequence of float
        Controller periods [s] of the ZOH runs, each > 0; default
        ``(1/40, 1/100, 1/400)`` (the thesis's 40 Hz and two faster rates).
    n_grid : int
        Number of points of the common time grid on ``[0, preset.t_final]``
        on which the drift is measured; default 601.
    progress : callable, optional
        Passed to each :func:`~analysis.seeking.run_preset`: called with the
        simulated time just completed, summed over runs and models (the
        total is ``(1 + len(periods)) * n_runs * t_final``); default None.

    Returns
    -------
    DiscretisationComparison
        Runs and Section 3-3 metrics per model, and the drift of each ZOH
        model from the continuous one.

    Raises
    ------
    ValueError
        If a period is not a finite number > 0, or there is none.

    Examples
    --------
    >>> import dataclasses
    >>> from models.presets import get_preset
    >>> preset = dataclasses.replace(get_preset("figA-13"), n_runs=1, t_final=1.0)
    >>> compare_discretisation(preset, [1 / 40]).labels
    ('continuous', 'zoh T=0.025')
    """
    if len(periods) == 0:
        raise ValueError("periods must name at least one period, got none")
    for T in periods:
        if not (T > 0 and math.isfinite(T)):
            raise ValueError(f"periods must be finite numbers > 0 s, got {T!r}")
    runs = {"continuous": run_preset(preset, model="continuous", progress=progress)}
    for T in periods:
        runs[f"zoh T={T:.4g}"] = run_preset(preset, model="zoh", period=T, progress=progress)
    labels = tuple(runs)
    metrics = {label: ensemble_metrics(r.runs, r.source) for label, r in runs.items()}
    grid = np.linspace(0.0, preset.t_final, n_grid)
    reference = [_positions_on(grid, t, p) for t, p in runs["continuous"].runs]
    drift = {
        label: np.array(
            [
                np.linalg.norm(_positions_on(grid, t, p) - ref, axis=-1)
                for (t, p), ref in zip(runs[label].runs, reference)
            ]
        )
        for label in labels[1:]
    }
    return DiscretisationComparison(dataclasses.replace(preset), labels, runs, metrics, grid, drift)
