"""hybridkit's framework: hybrid systems ``H = (C, f, D, g)``, their solutions and plots.

This module is the public API; everything else in the package is private.
"""

from hybrid._arc import FlowPiece as FlowPiece
from hybrid._arc import HybridArc as HybridArc
from hybrid._plot import plot_flows as plot_flows
from hybrid._plot import plot_hybrid_time_domain as plot_hybrid_time_domain
from hybrid._plot import plot_jumps as plot_jumps
from hybrid._plot import plot_phase as plot_phase
from hybrid._sets import Complement as Complement
from hybrid._sets import Everywhere as Everywhere
from hybrid._sets import HybridSet as HybridSet
from hybrid._sets import Indicator as Indicator
from hybrid._sets import Inequalities as Inequalities
from hybrid._sets import Intersection as Intersection
from hybrid._sets import Nowhere as Nowhere
from hybrid._sets import Union as Union
from hybrid._simulate import ZenoGuard as ZenoGuard
from hybrid._simulate import simulate as simulate
from hybrid._system import HybridSystem as HybridSystem
from hybrid._termination import TerminationCause as TerminationCause

__all__ = [
    "Complement",
    "Everywhere",
    "FlowPiece",
    "HybridArc",
    "HybridSet",
    "HybridSystem",
    "Indicator",
    "Inequalities",
    "Intersection",
    "Nowhere",
    "TerminationCause",
    "Union",
    "ZenoGuard",
    "plot_flows",
    "plot_hybrid_time_domain",
    "plot_jumps",
    "plot_phase",
    "simulate",
]
