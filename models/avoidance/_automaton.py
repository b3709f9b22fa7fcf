"""Algorithm 1 as a :class:`hybrid.HybridAutomaton` whose jumps are the mode switches.

The modes are ``"0"``, ``"1"``, ``"2"`` (index = ``q``). The edges leaving a
mode, in order, and their guards (``K = {sqrt(z) <= kappa}``, ``O_q`` by its
signed distance, ``R_pq = {c_p >= (mu - lambda) c_q}``)::

    0 -> 2   K n (not O1  U  {z1 <= z2})     (entry="mode-1": K n not O1)
    0 -> 1   K
    1 -> 0   not K
    1 -> 2   K n (not O1  U  (O2 n R_12))
    2 -> 0   not K
    2 -> 1   K n O1 n (not O2  U  R_21)

which is Algorithm 1 branch by branch (:func:`~models.avoidance.mode_update`):
a jump is taken exactly where the law would change ``q``, to the mode it
would choose. Every guard is a closed set given by continuous margins, so
:func:`hybrid.simulate` locates each switch on its boundary. ``K`` and
``O_q`` are closed, as the algorithm tests them (``sqrt(z) <= kappa``,
``r in O_q``); their complements, where the algorithm's test is strict, begin
:data:`~models._boundary.OPEN_SIDE` beyond the boundary (``not K`` is
``sqrt(z) >= kappa + OPEN_SIDE``, ``not O_q`` a signed distance
``<= -OPEN_SIDE``), so a state that enters the perimeter or an ``O_q``
exactly on its boundary is not sent straight back, and a switch on a shared
boundary is never undone at the same instant (the ratio tests need no such
split: ``mu - lambda > 1`` keeps ``R_12`` and ``R_21`` apart). Sampled
implementations call :func:`~models.avoidance.mode_update` at their samples
on the same :class:`~models.avoidance.ModeInputs`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from hybrid import Edge, HybridAutomaton, Inequalities, Mode
from models._boundary import OPEN_SIDE

from ._haf import HafParameters, ModeInputs

__all__ = ["MODE_NAMES", "haf_automaton", "ratio_margin"]

#: Mode names of the HAF automaton; ``q`` is the index.
MODE_NAMES = ("0", "1", "2")


def ratio_margin(c_num, c_den, params: HafParameters):
    """Continuous margin of the ratio test ``c_num >= (mu - lambda) c_den`` of Algorithm 1.

    ``log c_num - log c_den - log(mu - lambda)`` for the positive costs (scale-free),
    ``c_num - (mu - lambda) c_den`` for the printed ones and the barriers alone
    (zero where both barriers are: the test holds); ``-inf`` where both
    costs are infinite (both points in their cuts: no ratio).

    Parameters
    ----------
    c_num, c_den : array_like
        The two costs (:func:`~models.avoidance.ratio_costs`).
    params : HafParameters

    Returns
    -------
    ndarray

    Examples
    --------
    >>> p = HafParameters(kappa=3.0, mu=2.5, lam=0.5)
    >>> float(ratio_margin(4.0, 2.0, p)), float(ratio_margin(np.inf, np.inf, p))
    (0.0, -inf)
    """
    c_num, c_den = np.asarray(c_num, dtype=float), np.asarray(c_den, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        if params.ratio_costs == "positive":
            value = np.log(c_num) - np.log(c_den) - np.log(params.ratio)
        else:
            value = c_num - params.ratio * c_den
    return np.where(np.isnan(value), -np.inf, value)


def _memo(inputs: Callable[[np.ndarray, float], ModeInputs]):
    """``inputs`` remembering its last evaluation (the guards of a mode share it)."""
    last: list = [None, None, None]

    def cached(x, t):
        key = x.tobytes()
        if last[0] != t or last[1] != key:
            last[:] = [t, key, inputs(x, t)]
        return last[2]

    return cached


def haf_automaton(
    flows: Sequence[Callable[[np.ndarray, float], np.ndarray]],
    inputs: Callable[[np.ndarray, float], ModeInputs],
    params: HafParameters,
    *,
    state_names: Sequence[str] | None = None,
) -> HybridAutomaton:
    """Algorithm 1 over a continuous plant, as a hybrid automaton (module docstring).

    Parameters
    ----------
    flows
        The flow maps ``(x, t) -> x'`` of modes 0, 1 and 2 (the plant driven by
        the mode's signal).
    inputs
        ``(x, t) -> ModeInputs`` of one state ``x`` (1-D): what the law reads.
    params : HafParameters
        ``kappa``, ``mu``, ``lam`` and ``ratio_costs``.
    state_names
        Names of the components of ``x``.

    Returns
    -------
    HybridAutomaton
        Modes ``"0"``, ``"1"``, ``"2"``; its ``system`` runs under :func:`hybrid.simulate`.

    Examples
    --------
    A point moving along x through a perimeter of 1 about the origin, with
    mode 2's cut always farther (so the law picks mode 1):

    >>> from hybrid import simulate
    >>> p = HafParameters(kappa=1.0, mu=2.0, lam=0.5)
    >>> def law(x, t):
    ...     return ModeInputs(z=x[0] ** 2, z1=1.0, z2=0.5, signed1=1.0, signed2=1.0,
    ...                       c1=1.0, c2=1.0)
    >>> move = lambda x, t: np.array([1.0])
    >>> haf = haf_automaton([move] * 3, law, p)
    >>> x0 = haf.initial_state("0", [-2.0])
    >>> arc = simulate(haf.system, x0, (0.0, 4.0), 10, max_step=0.1)  # the disc: two crossings
    >>> haf.mode_sequence(arc), np.round(arc.jump_times, 6).tolist()
    (('0', '1', '0'), [1.0, 3.0])
    """
    if len(flows) != 3:
        raise ValueError(f"`flows` must give modes 0, 1 and 2, got {len(flows)} flow maps")
    law = _memo(inputs)
    kappa = params.kappa

    def inside(x, t):
        return kappa - np.sqrt(law(x, t).z)

    def outside(x, t):
        return -inside(x, t) - OPEN_SIDE

    def zero_to_two(x, t):
        v = law(x, t)
        if params.entry == "mode-1":
            return min(inside(x, t), -v.signed1 - OPEN_SIDE)
        return min(inside(x, t), max(-v.signed1 - OPEN_SIDE, v.z2 - v.z1))

    def one_to_two(x, t):
        v = law(x, t)
        ratio = ratio_margin(v.c1, v.c2, params)
        return min(inside(x, t), max(-v.signed1 - OPEN_SIDE, min(v.signed2, ratio)))

    def two_to_one(x, t):
        v = law(x, t)
        ratio = ratio_margin(v.c2, v.c1, params)
        return min(inside(x, t), v.signed1, max(-v.signed2 - OPEN_SIDE, ratio))

    edges = [
        Edge("0", "2", Inequalities(zero_to_two)),
        Edge("0", "1", Inequalities(inside)),
        Edge("1", "0", Inequalities(outside)),
        Edge("1", "2", Inequalities(one_to_two)),
        Edge("2", "0", Inequalities(outside)),
        Edge("2", "1", Inequalities(two_to_one)),
    ]
    modes = [Mode(name, flow) for name, flow in zip(MODE_NAMES, flows)]
    return HybridAutomaton(modes, edges, initial_mode="0", state_names=state_names)
