"""Batch layouts for fast model code: an advanced module, not needed to build or simulate models.

A batch of states has the canonical shape ``(..., n)`` (state last). Stored
the usual way (C order), component ``k`` of a batch, ``x[..., k]``, is a
strided view, and NumPy's vectorised loops (SIMD ``sin``/``cos`` among them)
do not apply to strided operands. :func:`stack_states` builds the same
``(..., n)`` array with each component contiguous in memory (component-major,
a transposed view), so model code written as ``x[..., k]`` runs on
contiguous data; :func:`~hybrid.simulate_ensemble` keeps its batches in this
layout. The values are those of the plain layout: these functions change
speed, never results.

Examples
--------
>>> import numpy as np
>>> from hybrid.batch import as_component_major, component_last, stack_states
>>> x = as_component_major(np.arange(6.0).reshape(3, 2))
>>> x.tolist(), x[:, 0].flags.c_contiguous
([[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]], True)
"""

from hybrid._layout import as_component_major as as_component_major
from hybrid._layout import component_last as component_last
from hybrid._layout import stack_states as stack_states

__all__ = ["as_component_major", "component_last", "stack_states"]
