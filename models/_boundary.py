"""The open side of a boundary that two jump sets share.

The continuous-time automata of Chapters 4 and 5 switch between sets that
share a boundary: the collision flag of Section 5-2-2 is raised at
``z_col <= z_col,safe`` and dropped beyond it, the regions of Eq. (5-2.7) meet
at ``z_obs = z_obs,safe``, ``z_obs = z_obs,range`` and ``x_obs = 0``, and
Algorithm 1's ``r not in O_q`` is the open complement of the closed ``O_q``.
Written as two closed sets (:class:`hybrid.Inequalities`), both hold on the
boundary, a jump's post-state lies in the reverse jump set and the solution
switches back and forth at one instant; which of the two a computed point on
the boundary falls in is then decided by the last bit of a transcendental
function. Each such pair keeps the closed side as the thesis states it and
realises the open side as the closed set moved :data:`OPEN_SIDE` beyond the
boundary: a post-state on the boundary (or a rounding error either side of
it) is then :data:`OPEN_SIDE` away from the reverse jump set.
"""

from __future__ import annotations

__all__ = ["OPEN_SIDE"]

#: How far beyond a shared boundary its open side begins [in the margin's unit,
#: metres for every automaton of the thesis]: 100 times :func:`hybrid.simulate`'s
#: default ``boundary_tol`` (1e-10), so a point the solver locates within that
#: tolerance of one side is never within it of the other, and far below anything
#: the robots resolve (the LiDAR's noise is 0.01 m).
OPEN_SIDE = 1e-8
