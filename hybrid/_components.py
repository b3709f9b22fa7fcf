"""Building blocks for sampled-data loops, as :class:`~hybrid.HybridSubsystem` factories.

Sampled blocks (:func:`PeriodicSampler`, :func:`ZeroOrderHold`,
:func:`MovingAverage`, :meth:`DiscreteLTI.from_control`) carry a timer ``tau``
as their first state component:

    tau' = 1 on C = {tau <= T},    tau+ = tau - T on D = {tau >= T}

so they sample when ``tau`` reaches the period ``T``. The reset subtracts the
period instead of setting ``tau`` to zero, so the error of locating each
sample (``event_tol``) does not accumulate: the ``k``-th sample is at
``first_sample + k T`` to within ``event_tol`` for every ``k``. The timer
starts at ``T - first_sample`` (default ``first_sample = 0``: a sample at
``t = 0``). At a sample the block reads its input and updates its memory;
its output is a function of the memory only, held until the next sample (no
feedthrough), which is what a zero-order hold does.

Samples of two blocks that coincide in exact arithmetic (a 100 Hz sensor and
a 40 Hz controller at ``t = 0.05``) may be located a rounding error apart, and
which comes first is then decided by rounding; when the order matters, offset
one block's ``first_sample`` (e.g. the controller by a microsecond, so it
always reads the sensor's fresh sample). Where they do coincide exactly, both
jump at once with the pre-jump inputs (the composite's rule).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from hybrid._interconnect import HybridSubsystem, _as_xut
from hybrid._sets import Inequalities

__all__ = [
    "ContinuousLTI",
    "DiscreteLTI",
    "Gain",
    "MovingAverage",
    "PeriodicSampler",
    "Saturation",
    "ZeroOrderHold",
]


def _positive(value: Any, name: str) -> float:
    v = float(value)
    if not (np.isfinite(v) and v > 0):
        raise ValueError(f"`{name}` must be a finite number > 0, got {value!r}")
    return v


def _count(value: Any, name: str) -> int:
    if not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"`{name}` must be an integer >= 1, got {value!r}")
    return int(value)


def PeriodicSampler(
    period: float,
    update: Callable[..., Any],
    memory: int,
    *,
    inputs: str | Sequence[str] | Mapping[str, int],
    outputs: str | Sequence[str] | Mapping[str, int],
    output_map: Callable[[np.ndarray], Any] | None = None,
    initial: Sequence[float] | np.ndarray | None = None,
    first_sample: float = 0.0,
    name: str = "sampler",
    memory_names: Sequence[str] | None = None,
) -> HybridSubsystem:
    """A block that updates a memory ``m`` every ``period`` and outputs ``h(m)``.

    State ``[tau, m]``; at each sample ``m+ = update(m, u)`` (or
    ``update(m, u, t)``); output ``y = output_map(m)`` (default ``m``), held
    between samples. The timer is described in :mod:`hybrid._components`.

    Parameters
    ----------
    period
        Sample period ``T > 0``.
    update
        ``m+ = update(m, u)`` or ``update(m, u, t)``.
    memory
        Size of ``m``.
    inputs, outputs
        Signal names and sizes, as for :class:`~hybrid.HybridSubsystem`.
    output_map
        ``y = output_map(m)``; ``None`` means ``y = m``.
    initial
        Initial memory (default zeros).
    first_sample
        Time of the first sample after ``t0``, in ``[0, period]``.
    name
        The block's name.
    memory_names
        Names of the memory components (default ``m0, m1, ...``).

    Examples
    --------
    A sample counter: ``m+ = m + 1`` every 0.1 s.

    >>> import numpy as np
    >>> from hybrid import PeriodicSampler, interconnect, simulate
    >>> counter = PeriodicSampler(0.1, lambda m, u: m + 1.0, 1, inputs={}, outputs="n")
    >>> loop = interconnect([counter])
    >>> arc = simulate(loop.system, loop.initial_state(), (0.0, 0.45), 100)
    >>> float(arc.x_final[1]), np.round(arc.jump_times, 9).tolist()
    (5.0, [0.0, 0.1, 0.2, 0.3, 0.4])
    """
    T = _positive(period, "period")
    memory = int(memory)
    if memory < 0:
        raise ValueError(f"`memory` must be >= 0, got {memory!r}")
    first_sample = float(first_sample)
    if not 0.0 <= first_sample <= T:
        raise ValueError(f"`first_sample` must lie in [0, period] = [0, {T}], got {first_sample}")
    upd, _ = _as_xut(update, f"update of {name!r}")
    m0 = np.zeros(memory) if initial is None else np.array(initial, dtype=float).reshape(-1)
    if m0.shape != (memory,):
        raise ValueError(f"`initial` of {name!r} has {m0.size} components; the memory has {memory}")
    rate = np.zeros(memory + 1)
    rate[0] = 1.0
    rate.flags.writeable = False

    def jump(x, u, t):
        out = np.empty(memory + 1)
        out[0] = x[0] - T
        out[1:] = upd(x[1:], u, t)
        return out

    h = (lambda x: x[1:]) if output_map is None else (lambda x: output_map(x[1:]))
    names = (
        tuple(memory_names) if memory_names is not None else tuple(f"m{k}" for k in range(memory))
    )
    return HybridSubsystem(
        lambda x: rate,
        jump,
        Inequalities(lambda x: T - x[0]),
        Inequalities(lambda x: x[0] - T),
        name=name,
        states=("tau", *names),
        inputs=inputs,
        outputs=outputs,
        output_map=h,
        initial=np.concatenate(([T - first_sample], m0)),
    )


def ZeroOrderHold(
    period: float,
    n: int = 1,
    *,
    name: str = "zoh",
    input: str = "u",
    output: str = "y",
    initial: Sequence[float] | np.ndarray | None = None,
    first_sample: float = 0.0,
) -> HybridSubsystem:
    """Sample an ``n``-vector every ``period`` and hold it: ``y(t) = u(t_k)`` on ``[t_k, t_{k+1})``.

    State ``[tau, held]``. A hold at a slower rate reading a faster block is a
    sample-rate converter (a 40 Hz controller reading a 100 Hz sensor).

    Parameters
    ----------
    period
        Sample period ``T > 0``.
    n
        Size of the held signal.
    name, input, output
        Names of the block and its signals.
    initial
        The held value before the first sample (default zeros).
    first_sample
        Time of the first sample after ``t0``, in ``[0, period]``.

    Examples
    --------
    A 40 Hz hold of ``sin(t)``:

    >>> import numpy as np
    >>> from hybrid import ZeroOrderHold, interconnect, simulate
    >>> zoh = ZeroOrderHold(0.025)
    >>> loop = interconnect([zoh], inputs={"zoh.u": lambda t: np.array([np.sin(t)])})
    >>> arc = simulate(loop.system, loop.initial_state(), (0.0, 0.06), 10)
    >>> held = loop.signal(arc, "zoh.y")[-1, 0]
    >>> bool(abs(held - np.sin(0.05)) < 1e-9)
    True
    """
    n = _count(n, "n")
    return PeriodicSampler(
        period,
        lambda m, u: u,
        n,
        inputs={input: n},
        outputs={output: n},
        initial=initial,
        first_sample=first_sample,
        name=name,
        memory_names=[f"held{k}" for k in range(n)] if n > 1 else ["held"],
    )


def MovingAverage(
    n_samples: int,
    period: float,
    n: int = 1,
    *,
    name: str = "average",
    input: str = "u",
    output: str = "y",
    initial: float | Sequence[float] | np.ndarray | None = None,
    first_sample: float = 0.0,
) -> HybridSubsystem:
    """The mean of the last ``n_samples`` samples of an ``n``-vector, sampled every ``period``.

    State ``[tau, buffer]`` with the buffer holding ``n_samples`` samples,
    oldest first; at each sample the oldest is dropped and ``u`` appended, and
    the output (held) is the buffer's mean. The thesis's ϕ low-pass filter.

    Parameters
    ----------
    n_samples
        Window length ``N``.
    period
        Sample period.
    n
        Size of the signal.
    initial
        The value the buffer is filled with before the first sample (default 0).
    first_sample
        Time of the first sample.
    name, input, output
        The block's name in a composite and the names of its input and output
        signals.

    Examples
    --------
    A step of height 1 through a 4-sample window reaches 1 after 4 samples:

    >>> import numpy as np
    >>> from hybrid import MovingAverage, interconnect, simulate
    >>> avg = MovingAverage(4, 0.1)
    >>> loop = interconnect([avg], inputs={"average.u": [1.0]})
    >>> arc = simulate(loop.system, loop.initial_state(), (0.0, 0.35), 100)
    >>> np.unique(loop.signal(arc, "average.y")).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    N = _count(n_samples, "n_samples")
    n = _count(n, "n")
    if initial is None:
        buffer0 = np.zeros(N * n)
    else:
        fill = np.broadcast_to(np.asarray(initial, dtype=float), (n,))
        buffer0 = np.tile(fill, N)
    return PeriodicSampler(
        period,
        lambda m, u: np.concatenate((m[n:], u)),
        N * n,
        inputs={input: n},
        outputs={output: n},
        output_map=lambda m: m.reshape(N, n).mean(axis=0),
        initial=buffer0,
        first_sample=first_sample,
        name=name,
        memory_names=[f"buf{k}_{i}" for k in range(N) for i in range(n)],
    )


def Saturation(
    limits: tuple[Any, Any],
    n: int = 1,
    *,
    name: str = "saturation",
    input: str = "u",
    output: str = "y",
) -> HybridSubsystem:
    """``y = clip(u, lower, upper)``: a static, feedthrough block.

    Parameters
    ----------
    limits
        ``(lower, upper)``, each a number or an ``n``-vector, ``lower <= upper``.
    n
        Size of the signal.
    name, input, output
        The block's name in a composite and the names of its input and output
        signals.

    Examples
    --------
    The ROSbot's speed and turn-rate limits:

    >>> import numpy as np
    >>> from hybrid import Saturation
    >>> sat = Saturation(([-1.0, -7.33], [1.0, 7.33]), 2)
    >>> sat.h(np.zeros(0), np.array([2.0, -9.0]), 0.0).tolist()
    [1.0, -7.33]
    """
    n = _count(n, "n")
    try:
        lower, upper = (np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy() for v in limits)
    except (TypeError, ValueError):
        raise ValueError(
            f"`limits` must be (lower, upper), each a number or a vector of size {n}, "
            f"got {limits!r}"
        ) from None
    if np.any(lower > upper):
        raise ValueError(f"`limits` must have lower <= upper, got {lower} and {upper}")
    clip_below, clip_above = np.maximum, np.minimum  # local names: a hot path in flow maps
    return HybridSubsystem(
        name=name,
        inputs={input: n},
        outputs={output: n},
        output_map=lambda x, u: clip_above(clip_below(u, lower), upper),
        feedthrough=True,
    )


def Gain(
    K: Any, n: int | None = None, *, name: str = "gain", input: str = "u", output: str = "y"
) -> HybridSubsystem:
    """``y = K u``: a static, feedthrough block.

    Parameters
    ----------
    K
        A matrix ``(p, m)``, or a number (then ``n`` gives the signal size).
    name, input, output
        The block's name in a composite and the names of its input and output
        signals.

    Examples
    --------
    >>> import numpy as np
    >>> from hybrid import Gain
    >>> Gain([[1.0, 2.0]]).h(np.zeros(0), np.array([1.0, 1.0]), 0.0).tolist()
    [3.0]
    """
    K = np.asarray(K, dtype=float)
    if K.ndim == 0:
        K = K * np.eye(1 if n is None else _count(n, "n"))
    if K.ndim != 2:
        raise ValueError(f"`K` must be a number or a 2-D matrix, got shape {K.shape}")
    K.flags.writeable = False
    p, m = K.shape
    return HybridSubsystem(
        name=name,
        inputs={input: m},
        outputs={output: p},
        output_map=lambda x, u: K @ u,
        feedthrough=True,
    )


def _state_space(sys: Any, where: str):
    import control

    if isinstance(sys, control.TransferFunction):
        sys = control.ss(sys)
    if not isinstance(sys, control.StateSpace):
        raise TypeError(
            f"{where} needs a python-control StateSpace or TransferFunction, got "
            f"{type(sys).__name__}"
        )
    return sys


class ContinuousLTI:
    """Continuous-time LTI blocks ``x' = A x + B u, y = C x + D u`` from python-control.

    Use :meth:`from_control`; the block is a :class:`~hybrid.HybridSubsystem`
    with no jumps, feedthrough exactly when ``D`` is nonzero.
    """

    def __init__(self) -> None:
        raise TypeError("build a continuous LTI block with ContinuousLTI.from_control(sys)")

    @staticmethod
    def from_control(
        sys: Any,
        *,
        name: str = "plant",
        input: str = "u",
        output: str = "y",
        initial: Sequence[float] | np.ndarray | None = None,
    ) -> HybridSubsystem:
        """The block of a continuous-time ``control.ss`` or ``control.tf``.

        Raises
        ------
        ValueError
            If ``sys`` is discrete-time (use :meth:`DiscreteLTI.from_control`).

        Examples
        --------
        >>> import control
        >>> from hybrid import ContinuousLTI
        >>> plant = ContinuousLTI.from_control(control.ss([[0, 1], [0, 0]], [[0], [1]],
        ...                                               [[1, 0]], 0), name="cart")
        >>> plant.n_states, dict(plant.inputs), dict(plant.outputs), plant.feedthrough
        (2, {'u': 1}, {'y': 1}, False)
        """
        sys = _state_space(sys, "ContinuousLTI.from_control")
        if sys.dt not in (0, None):
            raise ValueError(
                f"ContinuousLTI.from_control needs a continuous-time system (dt=0), got "
                f"dt={sys.dt!r}; use DiscreteLTI.from_control for discrete-time blocks"
            )
        A, B, C, D = (np.array(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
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
            initial=initial,
        )


class DiscreteLTI:
    """Sampled discrete-time LTI blocks ``x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]``.

    Use :meth:`from_control`. The block samples its input every ``dt`` (a
    timer, see :mod:`hybrid._components`), and at each sample computes the
    output ``y[k]`` from the pre-update state and the fresh input, holds it
    until the next sample, and advances the state. So a controller
    ``control.ss([], [], [], -K, dt)`` in front of a plant is exactly state
    feedback through a zero-order hold, and the loop matches
    ``control.c2d(plant, dt, 'zoh')`` at the samples.
    """

    def __init__(self) -> None:
        raise TypeError("build a discrete LTI block with DiscreteLTI.from_control(sys_d)")

    @staticmethod
    def from_control(
        sys: Any,
        *,
        name: str = "controller",
        input: str = "u",
        output: str = "y",
        initial: Sequence[float] | np.ndarray | None = None,
        initial_output: Sequence[float] | np.ndarray | None = None,
        first_sample: float = 0.0,
    ) -> HybridSubsystem:
        """The sampled block of a discrete-time ``control.ss`` or ``control.tf`` (``dt > 0``).

        State ``[tau, x_d, y_held]``. ``initial`` is ``x_d`` before the first
        sample (default zeros), ``initial_output`` the held output before it
        (default zeros).

        Raises
        ------
        ValueError
            If ``sys`` is continuous-time or its ``dt`` is unspecified (``True``).

        Examples
        --------
        A discrete integrator at 40 Hz, ``y[k] = 0.025 sum_{i<k} u[i]``:

        >>> import control
        >>> from hybrid import DiscreteLTI, interconnect, simulate
        >>> integ = DiscreteLTI.from_control(control.tf([0.025], [1, -1], 0.025))
        >>> loop = interconnect([integ], inputs={"controller.u": [1.0]})
        >>> arc = simulate(loop.system, loop.initial_state(), (0.0, 0.11), 100)
        >>> round(float(loop.signal(arc, "controller.y")[-1, 0]), 12)
        0.1
        """
        sys = _state_space(sys, "DiscreteLTI.from_control")
        dt = sys.dt
        if dt is True:
            raise ValueError(
                "DiscreteLTI.from_control needs the sampling period: the system's dt is True "
                "(unspecified); build it with dt=T, e.g. control.ss(A, B, C, D, T)"
            )
        if dt in (0, None):
            raise ValueError(
                f"DiscreteLTI.from_control needs a discrete-time system, got dt={dt!r}; "
                "discretise it first, e.g. control.c2d(sys, T, 'zoh')"
            )
        A, B, C, D = (np.array(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
        n, m, p = A.shape[0], B.shape[1], C.shape[0]
        x0 = np.zeros(n) if initial is None else np.array(initial, dtype=float).reshape(-1)
        y0 = (
            np.zeros(p) if initial_output is None else np.array(initial_output, dtype=float)
        ).reshape(-1)
        if x0.shape != (n,) or y0.shape != (p,):
            raise ValueError(
                f"`initial` must have {n} and `initial_output` {p} components for {name!r}, got "
                f"{x0.size} and {y0.size}"
            )

        def update(z, u):
            xd = z[:n]
            return np.concatenate((A @ xd + B @ u, C @ xd + D @ u))

        return PeriodicSampler(
            float(dt),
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
