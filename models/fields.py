"""Scalar signal fields J(x, y) emitted by the source (thesis Eq. 3-1.5, Assumption 3-1.1).

Each field is a frozen dataclass with ``value(x, y)`` and ``gradient(x, y)``
that broadcast over arrays, and a ``source`` property (the maximiser
``(x*, y*)``).  Every field here satisfies Assumption 3-1.1: smooth, a strict
global maximum at ``source``, compact superlevel sets ``{J >= gamma}`` for every
``gamma``, and no critical point other than the source.

Measurement noise is not a property of the field; it is added by the sensor
(:func:`models.source_seeking.measure`) with an explicit
``numpy.random.Generator``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from hybrid import validate

from ._operands import operand

__all__ = ["GaussianField", "QuadraticField", "RotatedQuadraticField", "SignalField"]


def _offsets(x, y, source):
    """``x - x*`` and ``y - y*``."""
    return operand(x) - source[0], operand(y) - source[1]


def _stack(gx, gy):
    """Gradient components as one array with the (x, y) axis last."""
    return np.stack(np.broadcast_arrays(gx, gy), axis=-1)


@dataclass(frozen=True)
class QuadraticField:
    """The thesis's quadratic field, Eq. 3-1.5: ``J = f* - q_x (x-x*)^2 - q_y (y-y*)^2``.

    Parameters
    ----------
    f_star : float
        Maximum value ``f*`` at the source.  Thesis Section 3-3: 1.
    q_x, q_y : float
        Curvatures, > 0.  Thesis Section 3-3: 1 and 1.
    source : (float, float)
        Maximiser ``(x*, y*)``.  Thesis Section 3-3: ``(0, 0)``.

    Examples
    --------
    >>> f = QuadraticField()
    >>> float(f.value(3.0, 3.0)), f.gradient(1.0, 2.0).tolist()
    (-17.0, [-2.0, -4.0])
    """

    f_star: float = 1.0
    q_x: float = 1.0
    q_y: float = 1.0
    source: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "f_star", validate.finite("f_star", self.f_star))
        object.__setattr__(self, "q_x", validate.positive("q_x", self.q_x))
        object.__setattr__(self, "q_y", validate.positive("q_y", self.q_y))
        object.__setattr__(self, "source", validate.point("source", self.source))

    def value(self, x, y):
        """Field value ``J(x, y)`` (Eq. 3-1.5), broadcast over ``x`` and ``y``."""
        dx, dy = _offsets(x, y, self.source)
        return self.f_star - dx * dx * self.q_x - dy * dy * self.q_y

    def gradient(self, x, y):
        """Gradient ``(dJ/dx, dJ/dy)``, shape ``broadcast(x, y).shape + (2,)``."""
        dx, dy = _offsets(x, y, self.source)
        return _stack(-2.0 * self.q_x * dx, -2.0 * self.q_y * dy)


@dataclass(frozen=True)
class RotatedQuadraticField:
    """Elongated quadratic field with principal axes rotated by ``angle``.

    ``J = f* - q_major u^2 - q_minor w^2`` with ``(u, w)`` the offset from the
    source in axes rotated by ``angle`` (``u`` along ``(cos angle, sin angle)``).
    ``angle = 0`` gives :class:`QuadraticField` with ``q_x = q_major``,
    ``q_y = q_minor``.  Not in the thesis; it satisfies Assumption 3-1.1 and
    tests that nothing relies on the isotropic field.

    Parameters
    ----------
    f_star : float
        Maximum value at the source.
    q_major, q_minor : float
        Curvatures along the rotated axes, > 0 (``q_major != q_minor`` elongates).
    angle : float
        Rotation of the first principal axis from the x axis [rad].
    source : (float, float)
        Maximiser.

    Examples
    --------
    >>> f = RotatedQuadraticField(q_major=4.0, q_minor=1.0, angle=np.pi / 2)
    >>> float(f.value(0.0, 1.0)), float(f.value(1.0, 0.0))
    (-3.0, 0.0)
    """

    f_star: float = 1.0
    q_major: float = 4.0
    q_minor: float = 1.0
    angle: float = math.pi / 6
    source: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "f_star", validate.finite("f_star", self.f_star))
        object.__setattr__(self, "q_major", validate.positive("q_major", self.q_major))
        object.__setattr__(self, "q_minor", validate.positive("q_minor", self.q_minor))
        object.__setattr__(self, "angle", validate.finite("angle", self.angle))
        object.__setattr__(self, "source", validate.point("source", self.source))

    def _rotated(self, x, y):
        dx, dy = _offsets(x, y, self.source)
        c, s = math.cos(self.angle), math.sin(self.angle)
        return c * dx + s * dy, c * dy - s * dx, c, s

    def value(self, x, y):
        """Field value ``J(x, y)``, broadcast over ``x`` and ``y``."""
        u, w, _, _ = self._rotated(x, y)
        return self.f_star - self.q_major * u * u - self.q_minor * w * w

    def gradient(self, x, y):
        """Gradient ``(dJ/dx, dJ/dy)``, shape ``broadcast(x, y).shape + (2,)``."""
        u, w, c, s = self._rotated(x, y)
        gu, gw = -2.0 * self.q_major * u, -2.0 * self.q_minor * w
        return _stack(c * gu - s * gw, s * gu + c * gw)


@dataclass(frozen=True)
class GaussianField:
    """Gaussian bump on a weak quadratic bowl: ``J = f* exp(-d^2 / (2 sigma^2)) - tail d^2``.

    ``d`` is the distance to the source.  A pure Gaussian (``tail = 0``) violates
    the compactness clause of Assumption 3-1.1 (for ``gamma <= 0`` the set
    ``{J >= gamma}`` is the whole plane) and its gradient vanishes at infinity;
    the default ``tail = 0.01`` restores the assumption while leaving the field
    Gaussian within a few ``sigma`` of the source.  ``tail = 0`` is allowed for
    users who want the pure bump.  Not in the thesis.

    Parameters
    ----------
    f_star : float
        Peak height, > 0 (the maximum value is ``f_star``).
    sigma : float
        Width [m], > 0.
    tail : float
        Curvature of the quadratic bowl, >= 0.
    source : (float, float)
        Maximiser.

    Examples
    --------
    >>> f = GaussianField(sigma=2.0)
    >>> float(f.value(0.0, 0.0))
    1.0
    """

    f_star: float = 1.0
    sigma: float = 2.0
    tail: float = 0.01
    source: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "f_star", validate.positive("f_star", self.f_star))
        object.__setattr__(self, "sigma", validate.positive("sigma", self.sigma))
        object.__setattr__(self, "tail", validate.nonnegative("tail", self.tail))
        object.__setattr__(self, "source", validate.point("source", self.source))

    def _bump(self, dx, dy):
        d2 = dx * dx + dy * dy
        return d2, self.f_star * np.exp(d2 * (-0.5 / self.sigma**2))

    def value(self, x, y):
        """Field value ``J(x, y)``, broadcast over ``x`` and ``y``."""
        d2, bump = self._bump(*_offsets(x, y, self.source))
        return bump - self.tail * d2

    def gradient(self, x, y):
        """Gradient ``(dJ/dx, dJ/dy)``, shape ``broadcast(x, y).shape + (2,)``."""
        dx, dy = _offsets(x, y, self.source)
        _, bump = self._bump(dx, dy)
        radial = -(bump / self.sigma**2 + 2.0 * self.tail)  # dJ/dr divided by r
        return _stack(radial * dx, radial * dy)


@runtime_checkable
class SignalField(Protocol):
    """What the sensor needs from a field: ``value``, ``gradient`` and ``source``.

    A :class:`typing.Protocol`, checked with ``isinstance`` (it is
    runtime-checkable); it is never instantiated, and the ``*args, **kwargs``
    of its signature are the placeholder constructor that ``typing`` gives
    every protocol (calling it raises ``TypeError``).  Any object with
    ``value(x, y)``, ``gradient(x, y)`` and a ``source`` attribute conforms,
    e.g. :class:`QuadraticField`.

    Examples
    --------
    >>> isinstance(QuadraticField(), SignalField)
    True
    """

    @property
    def source(self) -> tuple[float, float]: ...

    def value(self, x, y): ...

    def gradient(self, x, y): ...
