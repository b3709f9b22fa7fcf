"""Worst-case noise: falsification of requirements under bounded noise, and noise margins.

A requirement (:class:`Requirement`: :func:`clear`, :func:`reach`, their
conjunction, or a user's own margins of the plant's state) has a signed
robustness on a trajectory; :func:`falsify` searches the noise sequences with
``|n| <= EPS`` for the most negative one and returns the trajectory
:func:`hybrid.simulate` gives under it (:class:`Falsification`, the
certificate); :func:`noise_margin` bisects ``EPS`` for the smallest bound at
which a violation is found. Models: any sampled-data loop the lock-step
ensemble engine runs (:class:`SampledLoop`; the sampling search,
:class:`CrossEntropy`) and the point mass of Poveda et al.
(:class:`PointMassLoop`, :func:`pointmass_loop`; the gradient search by
multiple shooting with CasADi and IPOPT). :func:`falsification_model` builds
the shipped ones; :func:`run_falsification` runs ``hybridkit falsify``'s
study (:class:`FalsifyConfig`) into a resumable Parquet dataset, and
:func:`replay_member` replays a stored member's certificate; :func:`plot_map` and
:func:`plot_worst` draw its figures.
"""

from analysis.robustness._cross_entropy import CrossEntropy as CrossEntropy
from analysis.robustness._falsify import Margin as Margin
from analysis.robustness._falsify import falsify as falsify
from analysis.robustness._falsify import noise_margin as noise_margin
from analysis.robustness._models import CHANNELS as CHANNELS
from analysis.robustness._models import FAMILIES as FAMILIES
from analysis.robustness._models import MODELS as MODELS
from analysis.robustness._models import band_starts as band_starts
from analysis.robustness._models import falsification_model as falsification_model
from analysis.robustness._models import model_channels as model_channels
from analysis.robustness._plots import plot_map as plot_map
from analysis.robustness._plots import plot_worst as plot_worst
from analysis.robustness._pointmass import PointMassLoop as PointMassLoop
from analysis.robustness._pointmass import pointmass_loop as pointmass_loop
from analysis.robustness._requirements import REQUIREMENTS as REQUIREMENTS
from analysis.robustness._requirements import Requirement as Requirement
from analysis.robustness._requirements import clear as clear
from analysis.robustness._requirements import reach as reach
from analysis.robustness._requirements import requirement as requirement
from analysis.robustness._result import Falsification as Falsification
from analysis.robustness._sampled import SampledLoop as SampledLoop
from analysis.robustness._schedule import ScheduledNoise as ScheduledNoise
from analysis.robustness._study import FalsifyConfig as FalsifyConfig
from analysis.robustness._study import replay_member as replay_member
from analysis.robustness._study import run_falsification as run_falsification

__all__ = [
    "CHANNELS",
    "FAMILIES",
    "MODELS",
    "REQUIREMENTS",
    "CrossEntropy",
    "Falsification",
    "FalsifyConfig",
    "Margin",
    "PointMassLoop",
    "Requirement",
    "SampledLoop",
    "ScheduledNoise",
    "band_starts",
    "clear",
    "falsification_model",
    "falsify",
    "model_channels",
    "noise_margin",
    "plot_map",
    "plot_worst",
    "pointmass_loop",
    "reach",
    "replay_member",
    "requirement",
    "run_falsification",
]
