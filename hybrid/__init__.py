"""hybridkit's framework: hybrid systems ``H = (C, f, D, g)``, their solutions and plots.

This module is the public API; everything else in the package is private.
"""

from hybrid._arc import FlowPiece as FlowPiece
from hybrid._arc import HybridArc as HybridArc
from hybrid._automaton import Edge as Edge
from hybrid._automaton import HybridAutomaton as HybridAutomaton
from hybrid._automaton import Mode as Mode
from hybrid._automaton import plot_modes as plot_modes
from hybrid._components import ContinuousLTI as ContinuousLTI
from hybrid._components import DiscreteLTI as DiscreteLTI
from hybrid._components import Gain as Gain
from hybrid._components import MovingAverage as MovingAverage
from hybrid._components import PeriodicSampler as PeriodicSampler
from hybrid._components import Saturation as Saturation
from hybrid._components import ZeroOrderHold as ZeroOrderHold
from hybrid._ensemble import EnsembleResult as EnsembleResult
from hybrid._ensemble import simulate_ensemble as simulate_ensemble
from hybrid._interconnect import CompositeHybridSystem as CompositeHybridSystem
from hybrid._interconnect import HybridSubsystem as HybridSubsystem
from hybrid._interconnect import interconnect as interconnect
from hybrid._layout import as_component_major as as_component_major
from hybrid._layout import component_last as component_last
from hybrid._layout import stack_states as stack_states
from hybrid._plot import plot_flows as plot_flows
from hybrid._plot import plot_hybrid_time_domain as plot_hybrid_time_domain
from hybrid._plot import plot_jumps as plot_jumps
from hybrid._plot import plot_phase as plot_phase
from hybrid._replicate import replicate as replicate
from hybrid._replicate import split_replicas as split_replicas
from hybrid._sampled import SampledDataSystem as SampledDataSystem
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
from hybrid._version import __version__ as __version__

__all__ = [
    "Complement",
    "CompositeHybridSystem",
    "ContinuousLTI",
    "DiscreteLTI",
    "Edge",
    "EnsembleResult",
    "Everywhere",
    "FlowPiece",
    "Gain",
    "HybridArc",
    "HybridAutomaton",
    "HybridSet",
    "HybridSubsystem",
    "HybridSystem",
    "Indicator",
    "Inequalities",
    "Intersection",
    "Mode",
    "MovingAverage",
    "Nowhere",
    "PeriodicSampler",
    "SampledDataSystem",
    "Saturation",
    "TerminationCause",
    "Union",
    "ZenoGuard",
    "ZeroOrderHold",
    "as_component_major",
    "component_last",
    "interconnect",
    "plot_flows",
    "plot_hybrid_time_domain",
    "plot_jumps",
    "plot_modes",
    "plot_phase",
    "replicate",
    "simulate",
    "simulate_ensemble",
    "split_replicas",
    "stack_states",
]
