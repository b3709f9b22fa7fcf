"""Many copies of a pure-flow system integrated as one ODE."""

from __future__ import annotations

import numpy as np

from hybrid._arc import HybridArc
from hybrid._sets import Everywhere, Nowhere
from hybrid._system import HybridSystem

__all__ = ["replicate", "split_replicas"]


def replicate(system: HybridSystem, n: int) -> HybridSystem:
    """``n`` independent copies of a pure-flow system as one system of ``n`` times the state.

    The copies share the solver's steps, so one integration costs about what
    one copy does when the flow map's cost is per call rather than per
    element (NumPy on small arrays); each copy still meets the tolerances.
    The flow map must broadcast over a leading batch axis (state last), as
    hybridkit's models do. Only systems that never jump can be replicated:
    with jumps, the copies' hybrid time domains differ.

    Parameters
    ----------
    system
        A system with ``flow_set = Everywhere()`` and ``jump_set = Nowhere()``.
    n
        Number of copies; the state is the copies' states concatenated.

    Examples
    --------
    >>> import numpy as np
    >>> from hybrid import Everywhere, HybridSystem, Nowhere, simulate
    >>> decay = HybridSystem(lambda x: -x, lambda x: x, Everywhere(), Nowhere())
    >>> arc = simulate(replicate(decay, 3), [1.0, 2.0, 3.0], (0.0, 1.0), 0, rtol=1e-10)
    >>> np.round(split_replicas(arc, 3)[2].x_final, 6)
    array([1.103638])
    """
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    if not (system.flow_set.is_everywhere and system.jump_set.is_nowhere):
        raise ValueError(
            "only a pure-flow system (flow_set Everywhere, jump_set Nowhere) can be replicated"
        )
    f = system.f
    names, discrete = None, ()
    if system.state_names is not None:
        names = tuple(f"{name}[{i}]" for i in range(n) for name in system.state_names)
    if system.discrete_states:
        if system.state_names is None:
            raise ValueError(
                "a system with discrete_states needs state_names to be replicated: "
                "they give the size of one copy"
            )
        size = len(system.state_names)
        discrete = tuple(k * size + i % size for k in range(n) for i in system.discrete_states)

    def flow_map(z, t, j):
        # one copy is the system itself: its flow map gets the one state, as under simulate
        copies = z.reshape(n, -1) if n > 1 else z
        try:
            rates = np.asarray(f(copies, t, j))
        except (ValueError, IndexError, TypeError) as error:
            raise _not_broadcasting(copies.shape, f"it failed with: {error}") from error
        if rates.shape != copies.shape:
            raise _not_broadcasting(copies.shape, f"it returned shape {rates.shape}")
        return rates.reshape(-1)

    return HybridSystem(
        flow_map=flow_map,
        jump_map=lambda z: z,
        flow_set=Everywhere(),
        jump_set=Nowhere(),
        state_names=names,
        discrete_states=discrete,
    )


def _not_broadcasting(shape: tuple[int, int], what: str) -> ValueError:
    return ValueError(
        f"the flow map of a replicated system is called with the copies' states as rows of "
        f"a {shape} array and must broadcast over them (state last, as hybridkit's models "
        f"do); {what}"
    )


def split_replicas(arc: HybridArc, n: int) -> list[HybridArc]:
    """The arcs of the ``n`` copies in a solution of :func:`replicate` (same ``t``)."""
    if arc.n_states % n:
        raise ValueError(f"an arc of {arc.n_states} states does not split into {n} copies")
    size = arc.n_states // n
    return [
        arc.select(
            slice(i * size, (i + 1) * size),
            state_names=[s.rsplit("[", 1)[0] for s in arc.state_names[i * size : (i + 1) * size]],
        )
        for i in range(n)
    ]
