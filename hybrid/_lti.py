"""Linear time-invariant blocks from python-control systems: one entry, :func:`lti`."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from hybrid._components import periodic_sampler
from hybrid._subsystem import HybridSubsystem

__all__ = ["lti"]


def _state_space(sys: Any) -> Any:
    import control

    if isinstance(sys, control.TransferFunction):
        sys = control.ss(sys)
    if not isinstance(sys, control.StateSpace):
        raise TypeError(
            f"`sys` must be a python-control StateSpace or TransferFunction, got "
            f"{type(sys).__name__}"
        )
    return sys


def lti(
    sys: Any,
    *,
    name: str | None = None,
    input: str = "u",
    output: str = "y",
    initial: Sequence[float] | np.ndarray | None = None,
    initial_output: Sequence[float] | np.ndarray | None = None,
    first_sample: float | None = None,
) -> HybridSubsystem:
    """The block ``x' = A x + B u`` or ``x[k+1] = A x[k] + B u[k]``, ``y = C x + D u``,
    of a python-control ``ss`` or ``tf``; its ``dt`` picks which.

    With python-control's convention for ``sys.dt``:

    - ``0`` (or ``None``): a continuous-time block, state ``x``, no jumps,
      feedthrough exactly when ``D`` is nonzero.
    - ``dt > 0``: a sampled block, state ``[tau, x_d, y_held]``, that samples
      its input every ``dt`` (a timer, see :mod:`hybrid._components`) and at
      each sample computes the output ``y[k]`` from the pre-update state and
      the fresh input, holds it until the next sample, and advances the
      state. So a controller ``control.ss([], [], [], -K, dt)`` in front of a
      plant is state feedback through a zero-order hold, and the loop matches
      ``control.c2d(plant, dt, 'zoh')`` at the samples.

    Parameters
    ----------
    sys
        A ``control.StateSpace`` or ``control.TransferFunction``.
    name
        The block's name (default ``"plant"`` for a continuous block,
        ``"controller"`` for a sampled one).
    input, output
        Names of its input and output signals.
    initial
        The initial state (sampled: ``x_d`` before the first sample); default zeros.
    initial_output
        Sampled blocks only: the held output before the first sample (default zeros).
    first_sample
        Sampled blocks only: the time of the first sample, in ``[0, dt]`` (default 0).

    Returns
    -------
    HybridSubsystem

    Raises
    ------
    TypeError
        If ``sys`` is not a python-control system.
    ValueError
        If its ``dt`` is ``True`` (discrete with an unspecified period), or a
        sampled-only option is given for a continuous system.

    Examples
    --------
    A continuous double integrator, and a discrete integrator at 40 Hz
    (``y[k] = 0.025 sum_{i<k} u[i]``):

    >>> import control
    >>> from hybrid import interconnect, lti, simulate
    >>> cart = lti(control.ss([[0, 1], [0, 0]], [[0], [1]], [[1, 0]], 0), name="cart")
    >>> cart.n_states, dict(cart.inputs), dict(cart.outputs), cart.feedthrough
    (2, {'u': 1}, {'y': 1}, False)
    >>> integ = lti(control.tf([0.025], [1, -1], 0.025))
    >>> loop = interconnect([integ], inputs={"controller.u": [1.0]})
    >>> arc = simulate(loop, loop.initial_state(), (0.0, 0.11), 100)
    >>> round(float(loop.signal(arc, "controller.y")[-1, 0]), 12)
    0.1
    """
    sys = _state_space(sys)
    dt = sys.dt
    if dt is True:
        raise ValueError(
            "`sys.dt` is True (discrete, period unspecified): build the system with its "
            "period, e.g. control.ss(A, B, C, D, T), or discretise it with control.c2d(sys, T)"
        )
    A, B, C, D = (np.array(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
    if dt in (0, None):
        if initial_output is not None or first_sample is not None:
            raise ValueError(
                f"`initial_output` and `first_sample` apply to sampled systems (dt > 0); "
                f"this one is continuous (dt={dt!r})"
            )
        return _continuous(A, B, C, D, name or "plant", input, output, initial)
    return _sampled(
        A,
        B,
        C,
        D,
        float(dt),
        name or "controller",
        input,
        output,
        initial,
        initial_output,
        0.0 if first_sample is None else first_sample,
    )


def _continuous(A, B, C, D, name, input, output, initial) -> HybridSubsystem:
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    feedthrough = bool(np.any(D != 0))
    h = (lambda x, u: C @ x + D @ u) if feedthrough else (lambda x: C @ x)
    return HybridSubsystem(
        (lambda x, u: A @ x + B @ u) if n else None,
        None,
        name=name,
        states=n,
        inputs={input: m} if m else {},
        outputs={output: p} if p else {},
        output_map=h if p else None,
        feedthrough=feedthrough,
        initial=np.zeros(n) if initial is None else initial,
    )


def _sampled(
    A, B, C, D, dt, name, input, output, initial, initial_output, first_sample
) -> HybridSubsystem:
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    x0 = np.zeros(n) if initial is None else np.array(initial, dtype=float).reshape(-1)
    y0 = (np.zeros(p) if initial_output is None else np.array(initial_output, dtype=float)).reshape(
        -1
    )
    if x0.shape != (n,) or y0.shape != (p,):
        raise ValueError(
            f"`initial` must have {n} and `initial_output` {p} components for {name!r}, got "
            f"{x0.size} and {y0.size}"
        )

    def update(z, u):
        xd = z[:n]
        return np.concatenate((A @ xd + B @ u, C @ xd + D @ u))

    return periodic_sampler(
        dt,
        update,
        n + p,
        inputs={input: m} if m else {},
        outputs={output: p},
        output_map=lambda z: z[n:],
        initial=np.concatenate((x0, y0)),
        first_sample=first_sample,
        name=name,
        memory_names=[f"xd{k}" for k in range(n)] + [f"y{k}" for k in range(p)],
    )
