"""Batched states with contiguous components (public as :mod:`hybrid.batch`), and index helpers.

A batch of states has the canonical shape ``(..., n)`` (state last). Stored
the usual way (C order), component ``k`` of a batch, ``x[..., k]``, is a
strided view, and NumPy's vectorised loops (SIMD ``sin``/``cos`` among them)
do not apply to strided operands. :func:`stack_states` builds the same
``(..., n)`` array with each component contiguous in memory (component-major,
a transposed view), so model code written as ``x[..., k]`` runs on
contiguous data; the ensemble engine keeps its batches in this layout.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["as_component_major", "as_index", "component_last", "stack_states"]


def stack_states(components: Sequence[np.ndarray]) -> np.ndarray:
    """Stack ``n`` arrays of shape ``(...)`` into one of shape ``(..., n)`` whose
    components are contiguous.

    Equal in value to ``np.stack(components, axis=-1)``; numbers (one state) give
    a plain array of shape ``(n,)``.

    Examples
    --------
    >>> import numpy as np
    >>> from hybrid.batch import stack_states
    >>> x = stack_states([np.zeros(4), np.ones(4)])
    >>> x.shape, x[:, 1].flags.c_contiguous
    ((4, 2), True)
    """
    if all(isinstance(c, float) for c in components):  # one state, NumPy scalars included
        return np.array(components)
    shapes = {np.shape(c) for c in components}
    shape = shapes.pop() if len(shapes) == 1 else np.broadcast_shapes(*shapes)
    stacked = np.empty((len(components), *shape))
    for k, c in enumerate(components):
        stacked[k] = c
    return component_last(stacked)


def component_last(stacked: np.ndarray) -> np.ndarray:
    """The ``(..., n)`` view of ``stacked``, a component-major array of shape ``(n, ...)``."""
    # .T is the cheap spelling of moveaxis(stacked, 0, -1) for one batch axis
    return stacked.T if stacked.ndim <= 2 else np.moveaxis(stacked, 0, -1)


def as_component_major(x: np.ndarray) -> np.ndarray:
    """A copy of ``x`` (shape ``(..., n)``) laid out with contiguous components."""
    x = np.asarray(x, dtype=float)
    return component_last(np.ascontiguousarray(np.moveaxis(x, -1, 0)))


def as_index(indices: Sequence[int]) -> slice | np.ndarray:
    """Components ``indices`` as a slice where they are contiguous (a view, no copy),
    else as an index array."""
    indices = list(indices)
    if indices and indices == list(range(indices[0], indices[-1] + 1)):
        return slice(indices[0], indices[-1] + 1)
    return np.array(indices, dtype=int)
