"""Building blocks for sampled-data loops: lowercase factories of :class:`~hybrid.HybridSubsystem`.

Each block is a plain subsystem (python-control's ``ss``/``tf``/``interconnect``
are factories in the same way): it composes, prints and is inspected like any
other, and there is no class per block to learn.

Sampled blocks (:func:`periodic_sampler`, :func:`zero_order_hold`,
:func:`moving_average`, and :func:`~hybrid.lti` of a discrete-time system) carry a timer ``tau``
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

from hybrid import validate
from hybrid._sets import Inequalities
from hybrid._signature import as_xutj
from hybrid._subsystem import HybridSubsystem

__all__ = ["gain", "moving_average", "periodic_sampler", "saturation", "zero_order_hold"]


def periodic_sampler(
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
    ``update(m, u, t)``, or ``update(m, u, t, j)`` with ``j`` the block's
    sample count); output ``y = output_map(m)`` (default ``m``), held
    between samples. The timer is described in :mod:`hybrid._components`.

    Parameters
    ----------
    period
        Sample period ``T > 0``.
    update
        ``m+ = update(m, u)``, ``update(m, u, t)`` or ``update(m, u, t, j)``.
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
    >>> from hybrid import periodic_sampler, interconnect, simulate
    >>> counter = periodic_sampler(0.1, lambda m, u: m + 1.0, 1, inputs={}, outputs="n")
    >>> loop = interconnect([counter])
    >>> arc = simulate(loop, loop.initial_state(), (0.0, 0.45), 100)
    >>> float(arc.x_final[1]), np.round(arc.jump_times, 9).tolist()
    (5.0, [0.0, 0.1, 0.2, 0.3, 0.4])
    """
    T = validate.positive("period", period)
    memory = validate.count("memory", memory, minimum=0)
    first_sample = validate.in_range("first_sample", first_sample, 0.0, T)
    upd, _ = as_xutj(update, f"update of {name!r}")
    m0 = np.zeros(memory) if initial is None else np.array(initial, dtype=float).reshape(-1)
    if m0.shape != (memory,):
        raise ValueError(f"`initial` of {name!r} has {m0.size} components; the memory has {memory}")
    rate = np.zeros(memory + 1)
    rate[0] = 1.0
    rate.flags.writeable = False

    def jump(x, u, t, j):
        out = np.empty(memory + 1)
        out[0] = x[0] - T
        out[1:] = upd(x[1:], u, t, j)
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


def zero_order_hold(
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
    >>> from hybrid import zero_order_hold, interconnect, simulate
    >>> zoh = zero_order_hold(0.025)
    >>> loop = interconnect([zoh], inputs={"zoh.u": lambda t: np.array([np.sin(t)])})
    >>> arc = simulate(loop, loop.initial_state(), (0.0, 0.06), 10)
    >>> held = loop.signal(arc, "zoh.y")[-1, 0]
    >>> bool(abs(held - np.sin(0.05)) < 1e-9)
    True
    """
    n = validate.count("n", n)
    return periodic_sampler(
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


def moving_average(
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
    >>> from hybrid import moving_average, interconnect, simulate
    >>> avg = moving_average(4, 0.1)
    >>> loop = interconnect([avg], inputs={"average.u": [1.0]})
    >>> arc = simulate(loop, loop.initial_state(), (0.0, 0.35), 100)
    >>> np.unique(loop.signal(arc, "average.y")).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    N = validate.count("n_samples", n_samples)
    n = validate.count("n", n)
    if initial is None:
        buffer0 = np.zeros(N * n)
    else:
        fill = np.broadcast_to(np.asarray(initial, dtype=float), (n,))
        buffer0 = np.tile(fill, N)
    return periodic_sampler(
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


def saturation(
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
    >>> from hybrid import saturation
    >>> sat = saturation(([-1.0, -7.33], [1.0, 7.33]), 2)
    >>> sat.h(np.zeros(0), np.array([2.0, -9.0]), 0.0).tolist()
    [1.0, -7.33]
    """
    n = validate.count("n", n)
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


def gain(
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
    >>> from hybrid import gain
    >>> gain([[1.0, 2.0]]).h(np.zeros(0), np.array([1.0, 1.0]), 0.0).tolist()
    [3.0]
    """
    K = np.asarray(K, dtype=float)
    if K.ndim == 0:
        K = K * np.eye(1 if n is None else validate.count("n", n))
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
