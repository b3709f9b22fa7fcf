"""hybridkit's framework: hybrid systems ``H = (C, f, D, g)``, their solutions and plots.

This module is the public API; the modules named with a leading underscore
are private. Two public modules sit beside it: :mod:`hybrid.validate`
(argument checks with one message format, for code built on the framework)
and :mod:`hybrid.batch` (batch layouts for fast model code).
"""

from hybrid._arc import FlowPiece as FlowPiece
from hybrid._arc import HybridArc as HybridArc
from hybrid._automaton import Edge as Edge
from hybrid._automaton import HybridAutomaton as HybridAutomaton
from hybrid._automaton import Mode as Mode
from hybrid._components import gain as gain
from hybrid._components import moving_average as moving_average
from hybrid._components import periodic_sampler as periodic_sampler
from hybrid._components import saturation as saturation
from hybrid._components import zero_order_hold as zero_order_hold
from hybrid._composite import CompositeHybridSystem as CompositeHybridSystem
from hybrid._composite import interconnect as interconnect
from hybrid._ensemble import EnsembleResult as EnsembleResult
from hybrid._ensemble import simulate_ensemble as simulate_ensemble
from hybrid._lti import lti as lti
from hybrid._plot import plot_flows as plot_flows
from hybrid._plot import plot_hybrid_time_domain as plot_hybrid_time_domain
from hybrid._plot import plot_jumps as plot_jumps
from hybrid._plot import plot_modes as plot_modes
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
from hybrid._sets import SetValueError as SetValueError
from hybrid._sets import Union as Union
from hybrid._simulable import as_hybrid_system as as_hybrid_system
from hybrid._simulate import ZenoGuard as ZenoGuard
from hybrid._simulate import simulate as simulate
from hybrid._streams import MemberStreams as MemberStreams
from hybrid._subsystem import HybridSubsystem as HybridSubsystem
from hybrid._system import HybridSystem as HybridSystem
from hybrid._termination import TerminationCause as TerminationCause
from hybrid._version import __version__ as __version__

__all__ = [
    "Complement",
    "CompositeHybridSystem",
    "Edge",
    "EnsembleResult",
    "Everywhere",
    "FlowPiece",
    "HybridArc",
    "HybridAutomaton",
    "HybridSet",
    "HybridSubsystem",
    "HybridSystem",
    "Indicator",
    "Inequalities",
    "Intersection",
    "MemberStreams",
    "Mode",
    "Nowhere",
    "SampledDataSystem",
    "SetValueError",
    "TerminationCause",
    "Union",
    "ZenoGuard",
    "as_hybrid_system",
    "gain",
    "interconnect",
    "lti",
    "moving_average",
    "periodic_sampler",
    "plot_flows",
    "plot_hybrid_time_domain",
    "plot_jumps",
    "plot_modes",
    "plot_phase",
    "replicate",
    "saturation",
    "simulate",
    "simulate_ensemble",
    "split_replicas",
    "zero_order_hold",
]
