"""The models a basin study runs, one explicit registry of them.

A :class:`BasinModel` says how to build the closed loop for one sweep point
and how to start a batch of members from ``(x0, y0, theta0)``; the chunk
runner (:mod:`analysis.studies._chunks`) does the rest the same way for
every model. Sampled-data loops (the 40 Hz implementations) run a chunk as
one batch of the lock-step ensemble engine; continuous ones run member by
member under :func:`hybrid.simulate`.

Registered here (:func:`basin_models`): every Chapter 3 preset of
:mod:`models.presets` (the 40 Hz seeker, no obstacle: ``min_clearance``
and ``mode_switches`` are NaN), under the preset's name.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cache
from types import MappingProxyType
from typing import Any

import numpy as np

from hybrid import MemberStreams
from models.presets import get_preset, list_presets
from models.seeker import zoh_controller_state, zoh_seeker

__all__ = ["ENGINES", "BasinModel", "Obstacle", "basin_models", "get_basin_model"]

#: How a model's chunks run: one lock-step batch, or one ``simulate`` per member.
ENGINES = ("ensemble", "simulate")

#: Values of one sweep point: ``noise_std`` and the swept parameters.
Values = Mapping[str, float]


@dataclass(frozen=True)
class Obstacle:
    """A circular obstacle: centre ``(cx, cy)`` [m] and radius [m] > 0."""

    center: tuple[float, float]
    radius: float

    def __post_init__(self) -> None:
        if not self.radius > 0:
            raise ValueError(f"radius must be > 0 m, got {self.radius!r}")


@dataclass(frozen=True)
class BasinModel:
    """A closed loop a basin study can run from many starts.

    Parameters
    ----------
    name : str
        Name given to ``hybridkit basin``.
    description : str
        One line, printed by ``hybridkit basin --help``.
    engine : {"ensemble", "simulate"}
        ``"ensemble"``: ``build`` returns a :class:`hybrid.SampledDataSystem`
        and ``initial`` the batch's ``(plant0, controller0)``; ``"simulate"``:
        ``build`` returns anything :func:`hybrid.simulate` runs and
        ``initial`` one initial state per start, shape ``(B, n)``.
    source : (float, float)
        Where the signal peaks (arrival within 0.1 m is ``reached``).
    region : (float, float, float, float)
        Default region of the starts, ``(x_min, x_max, y_min, y_max)``.
    t_final : float
        Default horizon [s].
    parameters : Mapping[str, float]
        The parameters a study may sweep, with their values in this model.
    build : callable
        ``build(values, streams) -> system``: ``values`` holds ``noise_std``
        and the swept parameters (the others keep their defaults); ``streams``
        is the :class:`hybrid.MemberStreams` of the noise (None without noise).
    initial : callable
        ``initial(system, starts, values)``, ``starts`` of shape ``(B, 3)``.
    heading : bool
        Whether the state holds a heading (third plant component); a point
        mass has none, and its ``theta0`` and ``theta_final`` are NaN.
    mode_index : int or None
        Where the discrete mode ``q`` is: a controller component
        (``"ensemble"``) or a state component (``"simulate"``); None: no modes.
    obstacle : Obstacle or None
        The obstacle the clearance is measured from.
    footprint : (float, float) or None
        Vehicle length and width [m] (a rectangle centred on the pose,
        length along the heading); None: a point.
    noisy : bool
        Whether the model takes measurement noise (a continuous model does not).
    j_max : int
        Jump budget of one ``simulate`` run (``"simulate"`` only).
    stuck_window : float
        Final window [s] of the stuck test (:func:`analysis.metrics.classify_outcome`).
    line_m : bool
        Whether the model has a line M (an obstacle between starts and source).
    """

    name: str
    description: str
    engine: str
    source: tuple[float, float]
    region: tuple[float, float, float, float]
    t_final: float
    parameters: Mapping[str, float]
    build: Callable[[Values, MemberStreams | None], Any]
    initial: Callable[[Any, np.ndarray, Values], Any]
    heading: bool = True
    mode_index: int | None = None
    obstacle: Obstacle | None = None
    footprint: tuple[float, float] | None = None
    noisy: bool = True
    j_max: int = 10_000
    stuck_window: float = 30.0
    reported: str = ""
    line_m: bool = field(default=False)

    def __post_init__(self) -> None:
        if self.engine not in ENGINES:
            raise ValueError(f"engine must be one of {ENGINES}, got {self.engine!r}")


def _seeker(name: str) -> BasinModel:
    preset = get_preset(name)
    sweepable = ("omega", "h", "c", "alpha", "R", "b", "V_c")

    def params(values: Values):
        return dataclasses.replace(preset.params, **values)

    def build(values: Values, streams: MemberStreams | None):
        return zoh_seeker(params(values), rng=streams)

    def initial(system, starts: np.ndarray, values: Values):
        return starts, zoh_controller_state(starts, params(values))

    return BasinModel(
        name=name,
        description=f"{preset.figure}: {preset.description} (40 Hz seeker, no obstacle)",
        engine="ensemble",
        source=preset.params.field.source,
        region=(-5.0, 5.0, -5.0, 5.0),
        t_final=preset.t_final,
        parameters=MappingProxyType({k: getattr(preset.params, k) for k in sweepable}),
        build=build,
        initial=initial,
    )


@cache
def basin_models() -> Mapping[str, BasinModel]:
    """Every registered basin model by name (the Chapter 3 presets, in the thesis's order).

    Returns
    -------
    Mapping[str, BasinModel]

    Examples
    --------
    >>> basin_models()["fig3-8"].engine
    'ensemble'
    """
    models = [_seeker(name) for name in list_presets()]
    return MappingProxyType({m.name: m for m in models})


def get_basin_model(name: str, models: Mapping[str, BasinModel] | None = None) -> BasinModel:
    """The basin model ``name``, from ``models`` (default :func:`basin_models`).

    Raises
    ------
    ValueError
        For an unknown name; the message lists the known ones.

    Examples
    --------
    >>> get_basin_model("fig9-9")
    Traceback (most recent call last):
    ...
    ValueError: unknown basin model 'fig9-9'; choose from fig3-7, ...
    """
    models = basin_models() if models is None else models
    try:
        return models[name]
    except KeyError:
        raise ValueError(f"unknown basin model {name!r}; choose from {', '.join(models)}") from None
