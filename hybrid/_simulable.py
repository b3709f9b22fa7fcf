"""What can be simulated: a :class:`~hybrid.HybridSystem`, or an object that compiles to one.

The protocol is one method: ``obj.__hybrid_system__()`` returns the
:class:`~hybrid.HybridSystem` ``(C, f, D, g)`` that stands for ``obj``.
:class:`~hybrid.HybridAutomaton`, :class:`~hybrid.CompositeHybridSystem` and
:class:`~hybrid.SampledDataSystem` implement it (a model class may too), so
:func:`~hybrid.simulate` takes any of them as it is, and each also builds its
own initial state with a method named ``initial_state``.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from hybrid._system import HybridSystem

__all__ = ["Simulable", "as_hybrid_system"]


@runtime_checkable
class Simulable(Protocol):
    """An object that stands for a :class:`~hybrid.HybridSystem`."""

    def __hybrid_system__(self) -> HybridSystem: ...  # pragma: no cover


def as_hybrid_system(obj: Any, name: str = "system") -> HybridSystem:
    """The :class:`~hybrid.HybridSystem` that ``obj`` stands for.

    ``obj`` itself if it is one, else ``obj.__hybrid_system__()``.

    Parameters
    ----------
    obj
        A :class:`~hybrid.HybridSystem`, :class:`~hybrid.HybridAutomaton`,
        :class:`~hybrid.CompositeHybridSystem`, :class:`~hybrid.SampledDataSystem`
        or any object with a ``__hybrid_system__()`` method.
    name
        The argument's name, for the error message.

    Raises
    ------
    TypeError
        Naming ``obj``'s type, if it is neither, or if ``__hybrid_system__``
        returns something else than a :class:`~hybrid.HybridSystem`.

    Examples
    --------
    >>> import numpy as np
    >>> from hybrid import HybridAutomaton, HybridSystem, Mode, as_hybrid_system
    >>> blink = HybridAutomaton([Mode("on", lambda x: np.ones(1))])
    >>> isinstance(as_hybrid_system(blink), HybridSystem)
    True
    """
    if isinstance(obj, HybridSystem):
        return obj
    method = getattr(type(obj), "__hybrid_system__", None)
    if method is None:
        raise TypeError(
            f"`{name}` must be a HybridSystem or have a __hybrid_system__() method (a "
            f"HybridAutomaton, CompositeHybridSystem or SampledDataSystem), got "
            f"{type(obj).__name__}"
        )
    system = method(obj)
    if not isinstance(system, HybridSystem):
        raise TypeError(
            f"`{name}`.__hybrid_system__() must return a HybridSystem, got {type(system).__name__}"
        )
    return system
