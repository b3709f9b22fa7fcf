"""The point mass of Poveda et al. under position noise: the law reads ``x + n(t)``.

The noise is piecewise constant over ``noise_period``. On each of its
intervals the noisy loop *is* the point mass of the public constructors
(:func:`models.avoidance.pointmass_apf`, :func:`~models.avoidance.pointmass_haf`)
with the field's source and the obstacle moved by ``-n_k``: the laws depend
on the position only through ``x - source`` and ``x - center`` (line M's
direction is unchanged), so ``f(x + n; s, c) = f(x; s - n, c - n)``, and
the same holds for Algorithm 1's sets. The replay (:meth:`PointMassLoop.replay`)
runs :func:`hybrid.simulate` interval by interval on these systems, the
state (with the mode ``q``) carried across, and joins the arcs: the
hybrid trajectory of the noisy loop, jumps included (a noise step that puts
the state in a jump set jumps at once: jump priority). The requirement is
scored on the true position.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from analysis.robustness._symbolic import apf_flow, haf_flows
from hybrid import HybridArc, simulate
from models.avoidance import get_avoidance_preset, line_m_axis, pointmass_apf, pointmass_haf

__all__ = ["LAWS", "PointMassLoop", "pointmass_loop"]

#: The laws of the point mass.
LAWS = ("apf", "haf")


@dataclass(frozen=True)
class PointMassLoop:
    """The point mass from one start, its position read with chosen noise.

    Parameters
    ----------
    law : {"apf", "haf"}
    field : models.fields.QuadraticField
    center : (float, float)
    radius : float
    params : ApfParameters or HafParameters
    start : (float, float)
    horizon : float
        Simulated time [s], > 0.
    noise_period : float
        How long each noise value is held [s], > 0; the horizon is a whole number of them.
    substeps : int
        RK4 steps per noise interval of the gradient search's model.
    max_step : float
        Largest ODE step of the replay [s].
    j_max : int
        Jumps the replay allows per interval.
    """

    law: str
    field: Any
    center: tuple[float, float]
    radius: float
    params: Any
    start: tuple[float, float]
    horizon: float = 10.0
    noise_period: float = 0.25
    substeps: int = 10
    max_step: float = 0.05
    j_max: int = 100

    def __post_init__(self) -> None:
        if self.law not in LAWS:
            raise ValueError(f"unknown law {self.law!r}; valid: {', '.join(LAWS)}")
        for name in ("horizon", "noise_period", "max_step"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"`{name}` must be finite and > 0, got {value!r}")
        ratio = self.horizon / self.noise_period
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(
                f"`horizon` {self.horizon:g} s must be a whole number of noise periods "
                f"({self.noise_period:g} s)"
            )

    @property
    def steps(self) -> int:
        """Noise intervals in the horizon."""
        return round(self.horizon / self.noise_period)

    @property
    def n_modes(self) -> int:
        return 1 if self.law == "apf" else 3

    def flows(self):
        """The CasADi flows ``(x, n) -> x'`` of each mode (:mod:`._symbolic`)."""
        build = apf_flow if self.law == "apf" else haf_flows
        flows = build(self.field, self.center, self.radius, self.params)
        return [flows] if self.law == "apf" else flows

    def system(self, n):
        """The hybrid automaton of the loop while the noise is ``n`` (module docstring)."""
        n = np.asarray(n, dtype=float)
        source = (self.field.source[0] - n[0], self.field.source[1] - n[1])
        field = dataclasses.replace(self.field, source=source)
        center = (self.center[0] - n[0], self.center[1] - n[1])
        build = pointmass_apf if self.law == "apf" else pointmass_haf
        return build(field, center, self.radius, self.params)

    def replay(self, noise: np.ndarray) -> HybridArc:
        """The hybrid arc under ``noise`` (shape ``(steps, 2)``): :func:`hybrid.simulate`
        on each interval's system, joined (module docstring)."""
        noise = np.asarray(noise, dtype=float)
        if noise.shape != (self.steps, 2):
            raise ValueError(f"`noise` must have shape ({self.steps}, 2), got {noise.shape}")
        return self._run(lambda k, x: noise[k])[1]

    def replay_on_line_m(self, bound: float) -> tuple[np.ndarray, HybridArc]:
        """The noise that makes the law read its position on line M, as far as ``|n| <=
        bound`` allows (each interval's ``n = -`` the offset across M at its start, clipped
        componentwise), and its arc: Poveda et al.'s adversary of a smooth feedback, a
        start of the gradient search.

        Returns
        -------
        noise : ndarray, shape (steps, 2)
        arc : hybrid.HybridArc
        """
        axis = line_m_axis(self.field.source, self.center)
        normal = np.array([-math.sin(axis), math.cos(axis)])
        center = np.asarray(self.center, dtype=float)

        def toward_m(k, x):
            offset = float((x[:2] - center) @ normal)
            return np.clip(-offset * normal, -bound, bound)

        return self._run(toward_m)

    def _run(self, noise_at) -> tuple[np.ndarray, HybridArc]:
        """Interval ``k`` under ``noise_at(k, x_k)``; the noise used and the joined arc."""
        mode = "apf" if self.law == "apf" else "0"
        x = self.system((0.0, 0.0)).initial_state(mode, np.asarray(self.start, dtype=float))
        ts, js, xs, used, j0 = [], [], [], np.zeros((self.steps, 2)), 0
        arc = None
        for k in range(self.steps):
            used[k] = noise_at(k, x)
            automaton = self.system(used[k])
            span = (k * self.noise_period, (k + 1) * self.noise_period)
            arc = simulate(automaton.system, x, span, self.j_max, max_step=self.max_step)
            ts.append(arc.t), js.append(arc.j + j0), xs.append(arc.x)
            j0 += int(arc.j[-1])
            x = arc.x[-1]
            if arc.t[-1] < span[1] - 1e-9 * max(1.0, span[1]):  # stopped early: the cause
                break
        joined = HybridArc(
            np.concatenate(ts),
            np.concatenate(js),
            np.concatenate(xs),
            arc.termination_cause,
            arc.message,
            arc.state_names,
        )
        return used, joined

    def modes(self, arc: HybridArc) -> np.ndarray:
        """The mode of each RK4 substep of the search's grid along ``arc``, shape
        ``(steps, substeps)``: the mode at the substep's midpoint."""
        h = self.noise_period / self.substeps
        mid = (np.arange(self.steps * self.substeps) + 0.5) * h
        if self.law == "apf":
            return np.zeros((self.steps, self.substeps), dtype=int)
        at = np.searchsorted(arc.t, mid, side="right") - 1
        q = np.rint(arc.x[np.clip(at, 0, len(arc.t) - 1), 2]).astype(int)
        return q.reshape(self.steps, self.substeps)


def pointmass_loop(law: str, start, **options) -> PointMassLoop:
    """The point mass of the preset ``pointmass-LAW`` (the field, obstacle and law's
    parameters of :func:`models.avoidance.get_avoidance_preset`) from ``start``.

    Parameters
    ----------
    law : {"apf", "haf"}
    start : (float, float)
    **options
        ``horizon``, ``noise_period``, ``substeps``, ``max_step``, ``j_max``.

    Returns
    -------
    PointMassLoop

    Examples
    --------
    >>> loop = pointmass_loop("apf", (6.0, 6.0), horizon=2.0, noise_period=0.5)
    >>> loop.steps, loop.center
    (4, (3.0, 3.0))
    """
    if law not in LAWS:
        raise ValueError(f"unknown law {law!r}; valid: {', '.join(LAWS)}")
    preset = get_avoidance_preset(f"pointmass-{law}")
    params = preset.apf if law == "apf" else preset.haf
    return PointMassLoop(
        law=law,
        field=preset.seeking.field,
        center=tuple(float(v) for v in preset.obstacle_center),
        radius=float(preset.obstacle_radius),
        params=params,
        start=(float(start[0]), float(start[1])),
        **options,
    )
