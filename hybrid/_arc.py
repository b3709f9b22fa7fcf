"""Solutions on hybrid time domains."""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from hybrid._signature import as_xtj
from hybrid._termination import TerminationCause

if TYPE_CHECKING:  # pragma: no cover
    import pandas

__all__ = ["FlowPiece", "HybridArc"]


@dataclass(frozen=True)
class FlowPiece:
    """The dense interpolant of one solver step on flow interval ``j``, from ``t0`` to ``t1``."""

    j: int
    t0: float
    t1: float
    interpolant: Callable[[float], np.ndarray]


def _projected(
    interpolant: Callable[[float], np.ndarray], index: slice | np.ndarray
) -> Callable[[float], np.ndarray]:
    """``interpolant`` restricted to the components ``index``."""
    return lambda t: np.asarray(interpolant(t))[index]


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, copy=True)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class HybridArc:
    """A hybrid arc: samples ``(t[i], j[i], x[i])`` on a hybrid time domain.

    A jump appears as two consecutive samples with the same ``t``: the state
    before the jump (at ``j``) and after it (at ``j + 1``), as in the HyEQ
    Toolbox. Arrays are read-only; methods return new arcs.

    Attributes
    ----------
    t : ndarray, shape (n_points,)
    j : ndarray of int, shape (n_points,)
    x : ndarray, shape (n_points, n)
    termination_cause : TerminationCause
    message : str
        What happened and where (``t``, ``j``, ``x``), with what to try, for every
        cause but the horizons: the ODE solver's message (``SOLVER_FAILED``), the
        map that returned a NaN or inf and where, or the finite escape
        (``STATE_IS_NAN``, ``STATE_IS_INFINITE``), the point outside C ∪ D
        (``STATE_NOT_IN_C_UNION_D``), the run of jumps (``ZENO_SUSPECTED``) or
        the revisited state (``INSTANT_JUMP_CYCLE``); ``""`` for
        ``T_REACHED_END_OF_TSPAN`` and ``J_REACHED_END_OF_JSPAN``.
    state_names : tuple of str
    pieces : tuple of FlowPiece
        Dense interpolants, one per solver step (empty when simulated with
        ``dense_output=False``).
    warnings : tuple of str
        What :func:`~hybrid.simulate` could not rule out, with where and what to
        try: a solver step longer than its time ``resolution`` inside which a
        set's component changed direction (a visit to the set shorter than the
        resolution could have been missed there). Empty when there is none.
    """

    t: np.ndarray
    j: np.ndarray
    x: np.ndarray
    termination_cause: TerminationCause
    message: str = ""
    state_names: tuple[str, ...] = ()
    pieces: tuple[FlowPiece, ...] = field(default=(), repr=False)
    warnings: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        j = np.asarray(self.j, dtype=int)
        x = np.asarray(self.x, dtype=float)
        if t.ndim != 1 or j.shape != t.shape or x.ndim != 2 or x.shape[0] != t.shape[0]:
            raise ValueError(
                "`t` and `j` must be 1-D of equal length n_points and `x` of shape "
                f"(n_points, n); got t {t.shape}, j {j.shape}, x {x.shape}"
            )
        names = tuple(self.state_names) or tuple(f"x{i}" for i in range(x.shape[1]))
        if len(names) != x.shape[1]:
            raise ValueError(f"`state_names` has {len(names)} names for {x.shape[1]} components")
        object.__setattr__(self, "t", _readonly(t))
        object.__setattr__(self, "j", _readonly(j))
        object.__setattr__(self, "x", _readonly(x))
        object.__setattr__(self, "state_names", names)
        object.__setattr__(self, "pieces", tuple(self.pieces))
        object.__setattr__(self, "warnings", tuple(self.warnings))

    # -- the hybrid time domain -------------------------------------------------
    def __len__(self) -> int:
        return self.t.shape[0]

    @property
    def n_states(self) -> int:
        """Dimension ``n`` of the state."""
        return self.x.shape[1]

    @property
    def jump_indices(self) -> np.ndarray:
        """Indices ``i`` of the pre-jump samples (``j[i + 1] == j[i] + 1``)."""
        return np.flatnonzero(np.diff(self.j) > 0)

    @property
    def jump_times(self) -> np.ndarray:
        """Times of the jumps, in order (repeated for jumps at one instant)."""
        return self.t[self.jump_indices]

    @property
    def n_jumps(self) -> int:
        """Number of jumps in the arc."""
        return int(self.j[-1] - self.j[0]) if len(self) else 0

    @property
    def flow_lengths(self) -> np.ndarray:
        """Length in time of each flow interval, for ``j = j[0], ..., j[-1]``."""
        bounds = np.concatenate(([0], self.jump_indices + 1, [len(self)]))
        return np.array([self.t[b - 1] - self.t[a] for a, b in itertools.pairwise(bounds)])

    @property
    def x_final(self) -> np.ndarray:
        """The last state of the arc."""
        return self.x[-1]

    @property
    def t_final(self) -> float:
        return float(self.t[-1])

    @property
    def j_final(self) -> int:
        return int(self.j[-1])

    # -- selection -------------------------------------------------------------
    def __getitem__(self, index: slice) -> HybridArc:
        if not isinstance(index, slice):
            raise TypeError(f"a HybridArc is sliced with a slice, got {index!r}")
        t = self.t[index]
        kept = {int(v) for v in np.unique(self.j[index])}
        lo, hi = (t[0], t[-1]) if len(t) else (0.0, -1.0)
        pieces = tuple(p for p in self.pieces if p.j in kept and p.t1 >= lo and p.t0 <= hi)
        return replace(self, t=t, j=self.j[index], x=self.x[index], pieces=pieces)

    def select(
        self,
        columns: slice | Sequence[int | str],
        *,
        state_names: Sequence[str] | None = None,
        j: np.ndarray | None = None,
    ) -> HybridArc:
        """The arc of some of the state components, dense interpolants included.

        Parameters
        ----------
        columns
            A slice, or component indices or state names.
        state_names
            Names of the selected components (default: theirs).
        j
            A jump counter to use instead of this arc's, one per sample and
            constant on each of its flow intervals (a subsystem's own counter
            in a composite, say); the interpolants are relabelled with it.

        Examples
        --------
        >>> arc = HybridArc([0.0, 1.0], [0, 0], [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]],
        ...                 TerminationCause.T_REACHED_END_OF_TSPAN, state_names=("a", "b", "c"))
        >>> arc.select(["c", "a"]).x.tolist(), arc.select(slice(1, 3)).state_names
        ([[3.0, 1.0], [6.0, 4.0]], ('b', 'c'))
        """
        if isinstance(columns, slice):
            index: slice | np.ndarray = columns
        else:
            index = np.array(self.component_indices(columns), dtype=int)
        names = tuple(np.array(self.state_names, dtype=object)[index])
        relabel: dict[int, int] = {}
        if j is not None:
            j = np.asarray(j)
            if j.shape != self.j.shape:
                raise ValueError(f"`j` must have shape {self.j.shape}, got {j.shape}")
            pairs = np.unique(np.column_stack([self.j, j]), axis=0)  # (own j, new j)
            relabel = dict(pairs.tolist())
            if len(relabel) != len(pairs):
                raise ValueError("`j` must be constant on each flow interval of the arc")
        pieces = tuple(
            FlowPiece(relabel.get(p.j, p.j), p.t0, p.t1, _projected(p.interpolant, index))
            for p in self.pieces
        )
        return replace(
            self,
            j=self.j if j is None else j,
            x=self.x[:, index],
            state_names=names if state_names is None else tuple(state_names),
            pieces=pieces,
        )

    def component_indices(self, components: Sequence[int | str]) -> list[int]:
        """Indices in ``0 .. n - 1`` of ``components``.

        Parameters
        ----------
        components
            State names or indices (negative ones count from the end).

        Raises
        ------
        ValueError
            For an unknown name or an index out of range, naming it.
        """
        indices = []
        for c in components:
            if isinstance(c, str):
                if c not in self.state_names:
                    raise ValueError(f"unknown component {c!r}; the arc has {self.state_names}")
                indices.append(self.state_names.index(c))
            elif isinstance(c, (int, np.integer)) and -self.n_states <= c < self.n_states:
                indices.append(int(c) % self.n_states)
            else:
                raise ValueError(f"component {c!r} is out of range for {self.n_states} states")
        return indices

    def restrict(
        self, *, t: tuple[float, float] | None = None, j: tuple[int, int] | None = None
    ) -> HybridArc:
        """Return the samples with ``t`` in ``[t[0], t[1]]`` and ``j`` in ``[j[0], j[1]]``."""
        keep = np.ones(len(self), dtype=bool)
        if t is not None:
            keep &= (self.t >= t[0]) & (self.t <= t[1])
        if j is not None:
            keep &= (self.j >= j[0]) & (self.j <= j[1])
        if not keep.any():
            raise ValueError(f"no sample of the arc lies in t={t}, j={j}")
        pieces = tuple(
            p
            for p in self.pieces
            if (t is None or (p.t1 >= t[0] and p.t0 <= t[1])) and (j is None or j[0] <= p.j <= j[1])
        )
        return replace(self, t=self.t[keep], j=self.j[keep], x=self.x[keep], pieces=pieces)

    def refine(self, points_per_step: int = 16) -> HybridArc:
        """The arc with ``points_per_step - 1`` interpolated samples inside every
        solver step that has a dense interpolant (for smooth plots); an arc
        without interpolants is returned unchanged."""
        if points_per_step < 1:
            raise ValueError(f"points_per_step must be >= 1, got {points_per_step}")
        if not self.pieces or points_per_step == 1:
            return self
        ts, js, xs = [self.t], [self.j], [self.x]
        fractions = np.arange(1, points_per_step) / points_per_step
        for p in self.pieces:
            inner = p.t0 + fractions * (p.t1 - p.t0)
            ts.append(inner)
            js.append(np.full(inner.shape, p.j))
            xs.append(np.array([p.interpolant(s) for s in inner]).reshape(-1, self.n_states))
        t, j, x = np.concatenate(ts), np.concatenate(js), np.concatenate(xs)
        rank = np.arange(t.shape[0])  # ties (a jump's two samples) keep their order
        order = np.lexsort((rank, t, j))
        return replace(self, t=t[order], j=j[order], x=x[order])

    # -- evaluation ------------------------------------------------------------
    def interpolate(self, t: float | Sequence[float] | np.ndarray, j: Any = None) -> np.ndarray:
        """The state at time(s) ``t`` on flow interval ``j``.

        At a jump time the state is two-valued; ``j`` chooses the interval (the
        left limit is on the interval before the jump, the right limit on the
        one after). Without ``j``, the first interval containing ``t`` is used.
        Uses the solver's dense interpolant where the arc has one (the default of
        :func:`~hybrid.simulate`), else linear interpolation between samples.

        Parameters
        ----------
        t
            A time, or an array of times.
        j
            ``None``, one flow interval for all times, or one per time.

        Returns
        -------
        ndarray
            Shape ``(n,)`` for one time, ``(len(t), n)`` for an array of times.

        Raises
        ------
        ValueError
            If a time lies on no flow interval (of its ``j``), naming it.

        Examples
        --------
        >>> arc = HybridArc([0.0, 1.0, 1.0, 2.0], [0, 0, 1, 1], [[0.0], [1.0], [0.0], [1.0]],
        ...                 TerminationCause.T_REACHED_END_OF_TSPAN)
        >>> arc.interpolate([0.5, 1.0, 1.5]).ravel().tolist(), arc.interpolate(1.0, j=1).tolist()
        ([0.5, 1.0, 0.5], [0.0])
        """
        times = np.asarray(t, dtype=float)
        flat = times.reshape(-1)
        js = None if j is None else np.broadcast_to(np.asarray(j), times.shape).reshape(-1)
        out = np.empty((flat.shape[0], self.n_states))
        for i, ti in enumerate(flat):
            out[i] = self._state_at(float(ti), None if js is None else int(js[i]))
        return out[0] if times.ndim == 0 else out.reshape((*times.shape, self.n_states))

    @functools.cached_property
    def _piece_table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The pieces' ``j``, ``t0`` and ``t1`` as arrays, for look-up."""
        return (
            np.array([p.j for p in self.pieces], dtype=int),
            np.array([p.t0 for p in self.pieces], dtype=float),
            np.array([p.t1 for p in self.pieces], dtype=float),
        )

    def _state_at(self, t: float, j: int | None) -> np.ndarray:
        mask = self.j == j if j is not None else np.ones(len(self), dtype=bool)
        pj, p0, p1 = self._piece_table
        for jj in np.unique(self.j[mask & (self.t <= t)]):
            on = self.j == jj
            ts = self.t[on]
            if ts[0] <= t <= ts[-1]:
                hit = np.flatnonzero((pj == jj) & (p0 <= t) & (t <= p1))
                if hit.size:
                    return np.asarray(self.pieces[hit[0]].interpolant(t), dtype=float)
                xs = self.x[on]
                return np.array([np.interp(t, ts, xs[:, k]) for k in range(self.n_states)])
        where = f" on flow interval j={j}" if j is not None else ""
        raise ValueError(f"t={t} is not on the hybrid time domain{where}")

    def evaluate(self, fn: Callable[..., Any]) -> np.ndarray:
        """``fn`` (of ``x``, ``(x, t)`` or ``(x, t, j)``) at every sample, stacked."""
        f = as_xtj(fn, "fn")
        return np.array([f(x, t, j) for x, t, j in zip(self.x, self.t, self.j)])

    # -- export ----------------------------------------------------------------
    def to_dict(self) -> dict[str, np.ndarray]:
        """Columns ``t``, ``j`` and one per state component."""
        columns = {"t": self.t, "j": self.j}
        columns.update({name: self.x[:, k] for k, name in enumerate(self.state_names)})
        return columns

    def to_dataframe(self) -> pandas.DataFrame:
        """The arc as a :class:`pandas.DataFrame` with columns ``t``, ``j`` and the states."""
        import pandas

        return pandas.DataFrame(self.to_dict())

    def plot(self, components: Sequence[int | str] | None = None, **kwargs: Any) -> Any:
        """Shorthand for :func:`hybrid.plot_flows` on this arc."""
        from hybrid._plot import plot_flows

        return plot_flows(self, components, **kwargs)
