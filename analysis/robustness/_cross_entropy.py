"""The cross-entropy method over a box: the sampling search of the 40 Hz loops.

Each generation draws ``population`` candidates from independent Gaussians
per coordinate (mean ``m``, standard deviation ``s``) and evaluates them
clipped to the box ``[-1, 1]^d``; the ``elite`` lowest-scoring draws (before
clipping) set the next ``m`` and ``s`` (smoothed by ``smoothing``), as in
Rubinstein and Kroese, *The Cross-Entropy Method* (2004), Ch. 5. The mean
may leave the box, so a coordinate whose best value is a bound ends there
exactly (bang-bang noise) instead of approaching it as the spread shrinks.
The covariance is diagonal: a noise sequence has thousands of coordinates,
where a full covariance (CMA-ES) would cost ``d^2`` memory and ``d^3`` time
per generation.

The caller evaluates a whole generation at once (one lock-step batch):
:meth:`CrossEntropy.ask` returns it, :meth:`CrossEntropy.tell` takes its scores.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["CrossEntropy"]


class CrossEntropy:
    """Minimise a function on ``[-1, 1]^dimension`` by the cross-entropy method.

    Parameters
    ----------
    dimension : int
        Coordinates of a candidate, >= 1.
    population : int
        Candidates per generation, >= 2.
    rng : numpy.random.Generator
        Every draw comes from it (seed it for reproducible searches).
    elite : float
        Fraction of a generation that updates the distribution, in (0, 1); at least 1 candidate.
    smoothing : float
        Weight of the new estimate in each update, in (0, 1].
    sigma0 : float
        Initial standard deviation of every coordinate, > 0 (mean 0).
    sigma_min : float
        Floor of every standard deviation, >= 0: the search keeps exploring instead
        of freezing short of a bound (the method's known premature convergence).
    mean0 : array_like, optional
        Initial mean, shape ``(dimension,)``, in the box; default 0 (a warm start:
        the best candidate of an earlier search).

    Examples
    --------
    The corner ``(1, -1, 1)`` minimises ``-x0 + x1 - x2``:

    >>> search = CrossEntropy(3, 40, np.random.default_rng(0))
    >>> for _ in range(30):
    ...     x = search.ask()
    ...     search.tell(-x[:, 0] + x[:, 1] - x[:, 2])
    >>> search.best.round(6).tolist(), round(search.best_value, 6)
    ([1.0, -1.0, 1.0], -3.0)
    """

    def __init__(
        self,
        dimension: int,
        population: int,
        rng: np.random.Generator,
        *,
        elite: float = 0.1,
        smoothing: float = 0.7,
        sigma0: float = 0.5,
        sigma_min: float = 0.05,
        mean0=None,
    ) -> None:
        if isinstance(dimension, bool) or not isinstance(dimension, (int, np.integer)):
            raise ValueError(f"`dimension` must be an integer >= 1, got {dimension!r}")
        if dimension < 1:
            raise ValueError(f"`dimension` must be an integer >= 1, got {dimension!r}")
        if isinstance(population, bool) or not isinstance(population, (int, np.integer)):
            raise ValueError(f"`population` must be an integer >= 2, got {population!r}")
        if population < 2:
            raise ValueError(f"`population` must be an integer >= 2, got {population!r}")
        if not 0.0 < elite < 1.0:
            raise ValueError(f"`elite` must be in (0, 1), got {elite!r}")
        if not 0.0 < smoothing <= 1.0:
            raise ValueError(f"`smoothing` must be in (0, 1], got {smoothing!r}")
        if not (math.isfinite(sigma0) and sigma0 > 0):
            raise ValueError(f"`sigma0` must be > 0, got {sigma0!r}")
        if not (math.isfinite(sigma_min) and sigma_min >= 0):
            raise ValueError(f"`sigma_min` must be >= 0, got {sigma_min!r}")
        self.sigma_min = float(sigma_min)
        self.rng = rng
        self.population = int(population)
        self.n_elite = max(1, round(elite * population))
        self.smoothing = float(smoothing)
        mean = np.zeros(dimension) if mean0 is None else np.asarray(mean0, dtype=float)
        if mean.shape != (dimension,) or np.any(np.abs(mean) > 1.0):
            raise ValueError(f"`mean0` must have shape ({dimension},) and lie in [-1, 1]")
        self.mean = mean.copy()
        self.sigma = np.full(dimension, float(sigma0))
        self.best = self.mean.copy()
        self.best_value = math.inf
        self._draws: np.ndarray | None = None

    def ask(self) -> np.ndarray:
        """The next generation, shape ``(population, dimension)``, in the box."""
        noise = self.rng.standard_normal((self.population, self.mean.size))
        self._draws = self.mean + self.sigma * noise
        return np.clip(self._draws, -1.0, 1.0)

    def tell(self, scores) -> None:
        """Update the distribution from the scores of the last :meth:`ask`'s generation
        (lower is better; NaN is worst) and keep the best candidate seen."""
        if self._draws is None:
            raise RuntimeError("CrossEntropy.tell needs a generation: call ask() first")
        scores = np.asarray(scores, dtype=float)
        if scores.shape != (self.population,):
            raise ValueError(f"`scores` must have shape ({self.population},), got {scores.shape}")
        scores = np.where(np.isnan(scores), np.inf, scores)
        order = np.argsort(scores, kind="stable")
        if scores[order[0]] < self.best_value:
            self.best_value = float(scores[order[0]])
            self.best = np.clip(self._draws[order[0]], -1.0, 1.0)
        elite = self._draws[order[: self.n_elite]]
        self._draws = None
        a = self.smoothing
        self.mean = a * elite.mean(axis=0) + (1.0 - a) * self.mean
        spread = a * elite.std(axis=0) + (1.0 - a) * self.sigma
        self.sigma = np.maximum(spread, self.sigma_min)
