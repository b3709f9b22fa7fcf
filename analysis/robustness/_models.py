"""The shipped models ``hybridkit falsify`` searches, their noise channels and their starts.

* ``pointmass-apf``, ``pointmass-haf``: :func:`~analysis.robustness.pointmass_loop`,
  the ``position`` channel (the law reads ``x + n``), 10 s, noise held 0.25 s;
  the gradient search.
* ``fig4-12`` (APF), ``fig4-13`` (HAF): the 40 Hz leaders of the basin models of
  the same names (:func:`analysis.studies.get_basin_model`: the avoidance
  presets' parameters, the LiDAR at 10 Hz through the analytic scan and the
  tracker), built through their public constructors; the ``signal`` channel
  (the measured ``J`` plus ``n``, at 40 Hz; the LiDAR's range noise off) or
  the ``distance`` channel (every range of a scan plus the scan's ``n``, at
  10 Hz; the measurement noise off); the sampling search.

Starts lie in Fig. 4-14's band: ``along`` metres from the obstacle's centre
along line M (away from the source) and ``across`` metres across it (to its
left), :func:`band_starts`; the leaders start heading at the source.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from analysis.avoidance import DEFAULT_TRACKING
from analysis.robustness._pointmass import pointmass_loop
from analysis.robustness._sampled import SampledLoop
from analysis.studies import get_basin_model
from models.avoidance import get_avoidance_preset, line_m_axis
from models.sensing import RPLIDAR_A2, CircleTracker, Sensing

__all__ = [
    "CHANNELS",
    "FAMILIES",
    "MODELS",
    "band_starts",
    "falsification_model",
    "model_channels",
]

#: Where the noise enters.
CHANNELS = ("signal", "distance", "position")
#: Each shipped model's channels, the default first.
MODELS: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {
        "pointmass-apf": ("position",),
        "pointmass-haf": ("position",),
        "fig4-12": ("signal", "distance"),
        "fig4-13": ("signal", "distance"),
    }
)
#: Names that run two laws side by side (APF first).
FAMILIES: Mapping[str, tuple[str, str]] = MappingProxyType(
    {"pointmass": ("pointmass-apf", "pointmass-haf"), "leaders": ("fig4-12", "fig4-13")}
)
#: The point mass's noise period [s] (it has no controller of its own).
POINTMASS_NOISE_PERIOD = 0.25


def model_channels(name: str) -> tuple[str, ...]:
    """The channels of the shipped model ``name``, the default first.

    Examples
    --------
    >>> model_channels("fig4-13")
    ('signal', 'distance')
    """
    if name not in MODELS:
        raise ValueError(f"unknown model {name!r}; valid: {', '.join([*MODELS, *FAMILIES])}")
    return MODELS[name]


def default_horizon(name: str) -> float:
    """The horizon [s] a model is falsified over unless told: 10 s for the point mass
    (the basin models'), the avoidance preset's for the leaders."""
    model_channels(name)
    if name.startswith("pointmass"):
        return 10.0
    return float(get_basin_model(name).t_final)


def band_starts(name: str, along, across) -> np.ndarray:
    """Starts at ``along`` / ``across`` metres in line M's frame (module docstring), as
    ``(x, y, theta)`` with the heading at the source.

    Parameters
    ----------
    name : str
        A shipped model.
    along, across : array_like
        Broadcast against each other.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> band_starts("pointmass-apf", 4.0, 0.0).round(6).tolist()   # on M, 4 m out
    [5.828427, 5.828427, -2.356194]
    """
    model_channels(name)
    preset = get_avoidance_preset("fig4-14")
    center, source = np.asarray(preset.obstacle_center), np.asarray(preset.source)
    axis = line_m_axis(source, center)
    u = np.array([math.cos(axis), math.sin(axis)])
    n = np.array([-u[1], u[0]])
    along, across = np.broadcast_arrays(np.asarray(along, float), np.asarray(across, float))
    xy = center + along[..., None] * u + across[..., None] * n
    heading = np.arctan2(source[1] - xy[..., 1], source[0] - xy[..., 0])
    return np.concatenate([xy, heading[..., None]], axis=-1)


def band(name: str) -> tuple[tuple[float, float], tuple[float, float]]:
    """Fig. 4-14's band ``((along_min, along_max), (across_min, across_max))`` [m]."""
    model_channels(name)
    area = get_avoidance_preset("fig4-14").start_area
    return tuple(map(float, area["along"])), tuple(map(float, area["across"]))


def _sensing(channel: str, backend: str, bound: float) -> Sensing:
    """The leaders' sensing with the LiDAR's noise amplitude ``bound`` on ``distance``
    and none on ``signal`` (its mean offset kept)."""
    lidar = dataclasses.replace(RPLIDAR_A2, noise_std=bound if channel == "distance" else 0.0)
    tracking = CircleTracker() if DEFAULT_TRACKING else None
    return Sensing(lidar=lidar, model="analytic", backend=backend, tracking=tracking)


def falsification_model(
    name: str, start, *, channel: str | None = None, horizon: float | None = None,
    backend: str = "numpy",
):  # fmt: skip
    """The shipped model ``name`` from ``start`` (``(x, y[, theta])``), ready for
    :func:`~analysis.robustness.falsify`.

    Parameters
    ----------
    name : str
        One of :data:`MODELS`.
    start : array_like
        ``(x, y, theta)`` (the point mass ignores ``theta``).
    channel : str, optional
        One of the model's channels (:func:`model_channels`); default its first.
    horizon : float, optional
        Default :func:`default_horizon`.
    backend : {"numpy", "numba"}
        The leaders' law and scan.

    Returns
    -------
    PointMassLoop or SampledLoop
    """
    channels = model_channels(name)
    channel = channels[0] if channel is None else channel
    if channel not in CHANNELS:
        raise ValueError(f"unknown channel {channel!r}; valid: {', '.join(CHANNELS)}")
    if channel not in channels:
        raise ValueError(f"{name} has no {channel!r} channel; it has {', '.join(channels)}")
    horizon = default_horizon(name) if horizon is None else horizon
    start = np.asarray(start, dtype=float)
    if name.startswith("pointmass"):
        law = name.split("-")[1]
        return pointmass_loop(law, start[:2], horizon=horizon, noise_period=POINTMASS_NOISE_PERIOD)
    model = get_basin_model(name)
    if backend not in model.backends:
        raise ValueError(f"{name} has no {backend!r} backend; it has {', '.join(model.backends)}")
    sensing0 = _sensing(channel, backend, 0.0)

    def build(noise, bound):
        values = {"noise_std": bound if channel == "signal" else 0.0}
        sensing = _sensing(channel, backend, bound)
        return model.build(values, noise, backend, sensing)

    system = build(None, 0.0)
    plant0, controller0 = model.initial(system, start[None, :3], {"noise_std": 0.0}, sensing0)
    hold = 1 if channel == "signal" else round(1.0 / (RPLIDAR_A2.rate * system.period))
    return SampledLoop(build, plant0[0], controller0[0], horizon, hold=hold)
