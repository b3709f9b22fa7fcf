"""Chosen noise in place of random noise: the streams a model draws from, replayed.

A model that draws its measurement noise from a :class:`hybrid.MemberStreams`
(``rng.normal(loc, scale, size)``, ``rng.standard_normal(shape)`` through
:class:`models.avoidance` 's per-member adapter) draws from a
:class:`ScheduledNoise` instead: every draw at controller sample ``k``
returns each member's schedule value ``u[member, k // hold]`` in ``[-1, 1]``
(the same value for all of a draw's numbers: one bias per draw), so the
noise is ``loc + scale * u``, bounded by ``|scale|``, piecewise constant over
``hold`` samples. :func:`stepped` tells the schedule the sample index by
wrapping the system's controller; the same wrapped system runs in
:func:`hybrid.simulate_ensemble` (members selected by the engine) and, one
member, in :func:`hybrid.simulate` (the certificate's replay).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from hybrid import MemberStreams, SampledDataSystem

__all__ = ["ScheduledNoise", "stepped"]


class ScheduledNoise(MemberStreams):
    """Per-member noise schedules, drawn as a model draws from :class:`hybrid.MemberStreams`.

    Parameters
    ----------
    values : array_like, shape (members, steps)
        Each member's schedule, in ``[-1, 1]``.
    hold : int
        Controller samples each value is held, >= 1.

    Examples
    --------
    >>> noise = ScheduledNoise([[0.5, -1.0], [1.0, 0.0]], hold=2)
    >>> noise.select([0, 1]).at(3)
    >>> noise.normal(0.0, 0.1, size=2).tolist()   # sample 3: the second value
    [-0.1, 0.0]
    """

    def __init__(self, values, *, hold: int = 1) -> None:
        super().__init__(0)
        values = np.asarray(values, dtype=float)
        if values.ndim != 2 or values.shape[1] < 1:
            raise ValueError(f"`values` must have shape (members, steps), got {values.shape}")
        if not np.all(np.abs(values) <= 1.0):
            raise ValueError("`values` must lie in [-1, 1]")
        if isinstance(hold, bool) or not isinstance(hold, (int, np.integer)) or hold < 1:
            raise ValueError(f"`hold` must be an integer >= 1, got {hold!r}")
        self.values = values
        self.hold = int(hold)
        self.step = 0

    def at(self, k: int) -> None:
        """Draw sample ``k``'s values from now on."""
        self.step = min(int(k) // self.hold, self.values.shape[1] - 1)

    def _draw(self, dist: str, size: Any) -> Any:
        shape = () if size is None else tuple(int(n) for n in np.atleast_1d(size))
        values = self.values[self._members, self.step]
        n = values.shape[0]
        if len(shape) > 1 and shape[0] == n:  # each member's next m values: one bias
            return np.broadcast_to(values.reshape(n, *([1] * (len(shape) - 1))), shape).copy()
        if shape == () and n == 1:
            return float(values[0])
        if math.prod(shape) != n:
            raise ValueError(
                f"the model drew values of shape {shape} for {n} selected members; "
                "draw one value per member, or shape (members, ...)"
            )
        return values.reshape(shape)


def stepped(system: SampledDataSystem, noise: ScheduledNoise) -> SampledDataSystem:
    """``system`` whose controller first tells ``noise`` the sample index ``k``.

    Parameters
    ----------
    system : hybrid.SampledDataSystem
        A loop that draws its noise from ``noise``.
    noise : ScheduledNoise

    Returns
    -------
    hybrid.SampledDataSystem
    """
    controller = system.controller

    def scheduled(xc, y, t, k, *parameters):
        noise.at(k)
        return controller(xc, y, t, k, *parameters)

    return dataclasses.replace(system, controller=scheduled)
