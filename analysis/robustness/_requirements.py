"""Requirements as signed robustness values of a trajectory (negative: violated).

A :class:`Requirement` is built from pointwise margins ``g(t, xp)`` of the
plant's state: an *always* part (the robustness is the smallest margin over
the trajectory's points) and a *final* part (the margin at its last point);
``a & b`` requires both (the smaller of the two values), as in signal
temporal logic's robustness semantics (PSY-TaLiRo, S-TaLiRo). The shipped
ones (:func:`clear`, :func:`reach`):

* ``clear``: always ``clearance - margin``, the clearance to the obstacle
  (of the ROSbot's footprint where given,
  :func:`analysis.studies.clearance`) minus a safety margin;
* ``reach``: finally ``0.1 m - |p(T) - source|``: the arrival radius of
  Section 3-3 minus the distance to the source at the horizon (positive
  inside the disc);
* ``both``: ``clear & reach``.

Margins broadcast over leading batch axes (``xp`` of shape ``(..., n_plant)``),
so one requirement scores a lock-step batch at every sample and one arc.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from analysis.metrics import RADIUS
from analysis.studies import clearance

__all__ = ["REQUIREMENTS", "Requirement", "clear", "reach", "requirement"]

#: The shipped requirements of ``hybridkit falsify --requirement``.
REQUIREMENTS = ("reach", "clear", "both")

#: A pointwise margin ``g(t, xp) -> (...)``: ``xp`` of shape ``(..., n_plant)``, ``t`` a
#: float or an array of the batch shape.
Margin = Callable[[float, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Requirement:
    """A requirement on a trajectory, scored by a signed robustness value.

    Parameters
    ----------
    name : str
        Shown in tables and figures.
    always : callable, optional
        ``g(t, xp)``: must be >= 0 at every point (the robustness is its minimum).
    final : callable, optional
        ``g(t, xp)``: must be >= 0 at the last point.
    symbolic : callable, optional
        The same margin of one state as a CasADi expression, ``g(xp)`` (for the
        gradient search of :func:`~analysis.robustness.falsify`; the sampling
        search needs none).
    parts : tuple of Requirement
        The requirements this one is the conjunction of (``a & b`` builds it).

    Examples
    --------
    >>> stay_low = Requirement("y <= 1", always=lambda t, xp: 1.0 - xp[..., 1])
    >>> end_right = Requirement("x(T) >= 0", final=lambda t, xp: xp[..., 0])
    >>> both = stay_low & end_right
    >>> t, xp = np.array([0.0, 1.0]), np.array([[0.0, 0.5], [2.0, 1.5]])
    >>> stay_low.robustness(t, xp), end_right.robustness(t, xp), both.robustness(t, xp)
    (-0.5, 2.0, -0.5)
    """

    name: str
    always: Margin | None = None
    final: Margin | None = None
    symbolic: Callable | None = None
    parts: tuple[Requirement, ...] = ()

    def __post_init__(self) -> None:
        if not self.parts and (self.always is None) == (self.final is None):
            raise ValueError(
                f"requirement {self.name!r} needs exactly one of `always` and `final`; "
                "combine two with `&`"
            )

    def __and__(self, other: Requirement) -> Requirement:
        if not isinstance(other, Requirement):
            return NotImplemented
        return Requirement(f"{self.name} & {other.name}", parts=(*self.leaves, *other.leaves))

    @property
    def leaves(self) -> tuple[Requirement, ...]:
        """The single-margin requirements this one is the conjunction of."""
        return self.parts or (self,)

    def robustness(self, t, xp) -> float:
        """The robustness of one trajectory: points ``t`` (shape ``(n,)``), states ``xp``
        (shape ``(n, n_plant)``).

        Parameters
        ----------
        t : array_like, shape (n,)
        xp : array_like, shape (n, n_plant)

        Returns
        -------
        float
        """
        t, xp = np.asarray(t, dtype=float), np.asarray(xp, dtype=float)
        values = []
        for leaf in self.leaves:
            if leaf.always is not None:
                values.append(float(np.min(leaf.always(t, xp))))
            else:
                values.append(float(leaf.final(t[-1], xp[-1])))
        return min(values)

    def running(self, n: int) -> RunningRobustness:
        """A running evaluation over a batch of ``n`` members (:class:`RunningRobustness`)."""
        return RunningRobustness(self, n)


class RunningRobustness:
    """The robustness of a batch, updated sample by sample (an ensemble's ``observe``).

    Parameters
    ----------
    requirement : Requirement
    n : int
        Members of the batch.
    """

    def __init__(self, requirement: Requirement, n: int) -> None:
        self.leaves = requirement.leaves
        self.lowest = np.full((len(self.leaves), n), np.inf)
        self.last = np.full((len(self.leaves), n), np.nan)

    def update(self, t: float, xp: np.ndarray, members: np.ndarray) -> None:
        """Score the states ``xp`` of the running ``members`` at time ``t``."""
        for i, leaf in enumerate(self.leaves):
            if leaf.always is not None:
                value = np.broadcast_to(leaf.always(t, xp), members.shape)
                self.lowest[i, members] = np.minimum(self.lowest[i, members], value)
            else:
                self.last[i, members] = np.broadcast_to(leaf.final(t, xp), members.shape)

    def values(self) -> np.ndarray:
        """Each member's robustness, shape ``(n,)``."""
        parts = [
            self.lowest[i] if leaf.always is not None else self.last[i]
            for i, leaf in enumerate(self.leaves)
        ]
        return np.min(parts, axis=0)


def clear(center, radius: float, *, margin: float = 0.0, footprint=None) -> Requirement:
    """Always ``clearance - margin >= 0``: the vehicle never comes within ``margin`` of the
    obstacle (``footprint`` as for :func:`analysis.studies.clearance`; a pose's heading is
    ``xp[..., 2]``).

    Parameters
    ----------
    center : (float, float)
        Obstacle centre [m].
    radius : float
        Obstacle radius [m], > 0.
    margin : float
        Safety margin [m], >= 0; default 0 (touching the obstacle violates).
    footprint : (float, float), optional
        Vehicle length and width [m]; default a point.

    Returns
    -------
    Requirement

    Examples
    --------
    >>> r = clear((3.0, 3.0), 0.5, margin=0.1)
    >>> r.robustness([0.0, 1.0], [[6.0, 3.0], [4.0, 3.0]])
    0.4
    """
    if not (np.isfinite(radius) and radius > 0):
        raise ValueError(f"`radius` must be > 0 m, got {radius!r}")
    if not (np.isfinite(margin) and margin >= 0):
        raise ValueError(f"`margin` must be >= 0 m, got {margin!r}")
    center = (float(center[0]), float(center[1]))
    size = 3 if footprint is not None else 2

    def g(t, xp):
        return clearance(xp[..., :size], center, radius, footprint) - margin

    def symbolic(xp):
        if footprint is not None:
            raise ValueError("the gradient search scores a point vehicle (no footprint)")
        import casadi as ca

        return ca.norm_2(xp[:2] - ca.DM(center)) - radius - margin

    return Requirement("clear", always=g, symbolic=symbolic)


def reach(source, *, radius: float = RADIUS) -> Requirement:
    """Finally ``radius - |p(T) - source| >= 0``: within ``radius`` of the source at the
    horizon (Section 3-3's 0.1 m by default).

    Parameters
    ----------
    source : (float, float)
        The source [m].
    radius : float
        Arrival radius [m], > 0.

    Returns
    -------
    Requirement

    Examples
    --------
    >>> round(reach((0.0, 0.0)).robustness([0.0, 9.0], [[6.0, 6.0], [0.06, 0.0]]), 12)
    0.04
    """
    if not (np.isfinite(radius) and radius > 0):
        raise ValueError(f"`radius` must be > 0 m, got {radius!r}")
    sx, sy = float(source[0]), float(source[1])

    def g(t, xp):
        return radius - np.hypot(xp[..., 0] - sx, xp[..., 1] - sy)

    def symbolic(xp):
        import casadi as ca

        return radius - ca.norm_2(xp[:2] - ca.DM([sx, sy]))

    return Requirement("reach", final=g, symbolic=symbolic)


def requirement(
    name: str, *, source, center, radius: float, footprint=None, margin=0.0, arrival=RADIUS
):
    """The shipped requirement ``name`` (one of :data:`REQUIREMENTS`) for a layout.

    Parameters
    ----------
    name : {"reach", "clear", "both"}
    source, center : (float, float)
    radius : float
        The obstacle's radius [m].
    footprint : (float, float), optional
    margin : float
        The safety margin of ``clear`` [m].
    arrival : float
        The arrival radius of ``reach`` [m] (Section 3-3's 0.1 m by default).

    Returns
    -------
    Requirement

    Examples
    --------
    >>> requirement("both", source=(0, 0), center=(3, 3), radius=0.5).name
    'clear & reach'
    """
    if name not in REQUIREMENTS:
        raise ValueError(f"unknown requirement {name!r}; valid: {', '.join(REQUIREMENTS)}")
    parts = {
        "clear": lambda: clear(center, radius, margin=margin, footprint=footprint),
        "reach": lambda: reach(source, radius=arrival),
    }
    if name == "both":
        return parts["clear"]() & parts["reach"]()
    return parts[name]()
