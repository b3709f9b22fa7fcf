"""The models a basin study runs, one explicit registry of them.

A :class:`BasinModel` says how to build the closed loop for one sweep point
and how to start a batch of members from ``(x0, y0, theta0)``; the chunk
runner (:mod:`analysis.studies._chunks`) does the rest the same way for
every model. Sampled-data loops (the 40 Hz implementations) run a chunk as
one batch of the lock-step ensemble engine; continuous ones run member by
member under :func:`hybrid.simulate`.

Registered here (:func:`basin_models`):

* every Chapter 3 preset of :mod:`models.presets` (the 40 Hz seeker with the
  preset's drive, no obstacle: ``min_clearance`` and ``mode_switches`` are
  NaN), under the preset's name;
* ``fig4-12`` (APF) and ``fig4-13`` (HAF): the 40 Hz leaders of
  :mod:`models.avoidance` with the parameters, obstacle and horizon of the
  avoidance presets of the same names (:func:`models.avoidance.get_avoidance_preset`:
  the oscillating sensor, the tables of Figs. 4-12 and 4-13), fed the obstacle
  by the RPLIDAR A2 at 10 Hz through a sensing model (``sensing``: the
  analytic scan and circle fit by default, as ``hybridkit run``; ray casting
  and extraction; or perfect detection), the ROSbot's footprint
  (:data:`analysis.metrics.ROSBOT_FOOTPRINT`), starts around (6, 6) on line
  M; the same with the barrier at the robot's centre, ``fig4-12-centre`` and
  ``fig4-13-centre``;
* ``fig4-14``: ``fig4-13`` from random starts in Fig. 4-14's green region,
  the avoidance preset's (the band 3.25-4.75 m along line M from the
  obstacle's centre, +-1 m across; ``region`` and ``frame`` in M's frame),
  with headings uniform in ``[-pi, pi)``;
* ``pointmass-apf`` and ``pointmass-haf``: the point masses of Poveda et al.
  (:func:`models.avoidance.pointmass_apf`, :func:`~models.avoidance.pointmass_haf`)
  with the presets' parameters, continuous, under ``simulate`` (``max_step``
  0.05 s), 10 s, stuck window 5 s.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cache
from types import MappingProxyType
from typing import Any

import numpy as np

from analysis.avoidance import DEFAULT_SENSING, DEFAULT_TRACKING, SENSING_MODELS
from analysis.metrics import ROSBOT_FOOTPRINT
from hybrid import MemberStreams, validate
from models.avoidance import (
    apf_zoh_leader,
    get_avoidance_preset,
    haf_zoh_controller_state,
    haf_zoh_leader,
    line_m_axis,
    pointmass_apf,
    pointmass_haf,
)
from models.backends import resolve_backend
from models.presets import get_preset, list_presets
from models.seeker import zoh_controller_state, zoh_seeker
from models.sensing import RPLIDAR_A2, CircleTracker, Sensing

__all__ = [
    "ENGINES",
    "BasinModel",
    "Obstacle",
    "basin_models",
    "get_basin_model",
    "sensing_model",
    "with_default_sensing",
]

#: How a model's chunks run: one lock-step batch, or one ``simulate`` per member.
ENGINES = ("ensemble", "simulate")

#: Values of one sweep point: ``noise_std`` and the swept parameters.
Values = Mapping[str, float]


@dataclass(frozen=True)
class Obstacle:
    """A circular obstacle.

    Parameters
    ----------
    center : (float, float)
        Centre ``(cx, cy)`` [m].
    radius : float
        Radius [m], finite and > 0.

    Examples
    --------
    >>> Obstacle((3.0, 3.0), 0.5).radius
    0.5
    """

    center: tuple[float, float]
    radius: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", validate.point("center", self.center))
        object.__setattr__(self, "radius", validate.positive("radius", self.radius))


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
        Default region of the starts, ``(x_min, x_max, y_min, y_max)`` in ``frame``.
    frame : (float, float, float)
        The region's frame ``(ox, oy, angle)`` (:class:`~analysis.studies.StudyConfig`);
        default the world's.
    t_final : float
        Default horizon [s], finite and > 0.
    parameters : Mapping[str, float]
        The parameters a study may sweep, with their values in this model.
    build : callable
        ``build(values, streams, backend, sensing) -> system``: ``values`` holds
        ``noise_std`` and the swept parameters (the others keep their
        defaults); ``streams`` is the :class:`hybrid.MemberStreams` of the
        noise (None without noise); ``backend`` one of ``backends``;
        ``sensing`` the :class:`models.sensing.Sensing` of the study
        (:func:`sensing_model`), or None for a model that senses nothing.
    initial : callable
        ``initial(system, starts, values, sensing)``, ``starts`` of shape ``(B, 3)``.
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
    sampling : {"grid", "random"}
        The sampling a study uses unless told otherwise.
    max_step : float
        Largest ODE step of a ``simulate`` run [s] (bounded jump sets need one).
    line_m : bool
        Whether the model has a line M (an obstacle between starts and source).
    backends : tuple of str
        The backends ``build`` takes.
    sensings : tuple of str
        The sensing models ``build`` takes, the default first; empty: the
        model senses nothing.
    read : callable or None
        ``read(profile) -> BasinModel``: the same model under a reading profile
        (:class:`analysis.scenarios.ReadingProfile`: the laws' readings of
        Chapter 4; the model's own barrier point stays); None: no reading
        applies (Chapter 3's seekers and [19]'s point mass keep their parameters).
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
    frame: tuple[float, float, float] = (0.0, 0.0, 0.0)
    heading: bool = True
    mode_index: int | None = None
    obstacle: Obstacle | None = None
    footprint: tuple[float, float] | None = None
    noisy: bool = True
    j_max: int = 10_000
    stuck_window: float = 30.0
    sampling: str = "grid"
    max_step: float = float("inf")
    line_m: bool = field(default=False)
    backends: tuple[str, ...] = ("numpy",)
    sensings: tuple[str, ...] = ()
    read: Callable[[Any], BasinModel] | None = None

    def __post_init__(self) -> None:
        if self.engine not in ENGINES:
            raise ValueError(f"engine must be one of {ENGINES}, got {self.engine!r}")
        object.__setattr__(self, "t_final", validate.positive("t_final", self.t_final))

    @property
    def default_sensing(self) -> str | None:
        """The sensing a study uses unless told otherwise (None: senses nothing)."""
        return self.sensings[0] if self.sensings else None

    def sensing_noise(self, sensing: str | None) -> bool:
        """Whether ``sensing`` draws range noise (then the members need noise streams
        even without measurement noise)."""
        return sensing in ("analytic", "raycast") and RPLIDAR_A2.noise_std > 0


def sensing_model(config) -> Sensing | None:
    """The :class:`models.sensing.Sensing` of a study (a :class:`StudyConfig` with its
    model's defaults filled in, :func:`with_default_sensing`): the RPLIDAR A2, as
    ``hybridkit run`` feeds the leaders, the analytic scan on the study's backend, the
    Kalman tracker if ``config.tracking``; None for a study that senses nothing."""
    if config.sensing is None:
        return None
    tracker = CircleTracker() if config.tracking else None
    return Sensing(lidar=RPLIDAR_A2, model=config.sensing, backend=config.backend,
                   tracking=tracker)  # fmt: skip


def _seeker(name: str) -> BasinModel:
    preset = get_preset(name)
    sweepable = ("omega", "h", "c", "alpha", "R", "b", "V_c")

    def params(values: Values):
        return dataclasses.replace(preset.params, **values)

    def build(values: Values, streams: MemberStreams | None, backend="numpy", sensing=None):
        return zoh_seeker(params(values), drive=preset.drive, rng=streams)

    def initial(system, starts: np.ndarray, values: Values, sensing=None):
        return starts, zoh_controller_state(starts, params(values), drive=preset.drive)

    return BasinModel(
        name=name,
        description=f"{preset.figure}: {preset.description} (40 Hz seeker, {preset.model}, "
        "no obstacle)",
        engine="ensemble",
        source=preset.params.field.source,
        region=(-5.0, 5.0, -5.0, 5.0),
        t_final=preset.t_final,
        parameters=MappingProxyType({k: getattr(preset.params, k) for k in sweepable}),
        build=build,
        initial=initial,
    )


_SEEKING = ("omega", "c", "alpha", "b", "V_c")


def _leader(name: str, base: str, evaluate_at: str, profile=None, **changes) -> BasinModel:
    """The 40 Hz leader of the avoidance preset ``base``, its barrier evaluated at
    ``evaluate_at``, fed the obstacle by a sensing model; under the reading
    ``profile`` (:class:`analysis.scenarios.ReadingProfile`) if one is given."""
    preset = get_avoidance_preset(base)
    if profile is not None:
        preset = profile.avoidance(preset)
    center, radius, law = preset.obstacle_center, preset.obstacle_radius, preset.law
    if law == "apf":
        default = dataclasses.replace(preset.apf, evaluate_at=evaluate_at)
        swept = ("rho",)
    else:
        default = dataclasses.replace(preset.haf, evaluate_at=evaluate_at)
        swept = ("rho", "kappa", "mu")

    def split(values: Values):
        seeking = {k: v for k, v in values.items() if k in (*_SEEKING, "noise_std")}
        own = {k: v for k, v in values.items() if k in swept}
        return dataclasses.replace(preset.seeking, **seeking), dataclasses.replace(default, **own)

    def build(values: Values, streams: MemberStreams | None, backend="numpy", sensing=None):
        seeking, params = split(values)
        if law == "apf":
            return apf_zoh_leader(seeking, params, center, radius, rng=streams, sensing=sensing)
        return haf_zoh_leader(
            seeking, params, center, radius, rng=streams, backend=backend, sensing=sensing
        )

    def initial(system, starts: np.ndarray, values: Values, sensing=None):
        if law == "apf":
            return starts, np.zeros((len(starts), system.n_controller))
        seeking, params = split(values)
        return starts, haf_zoh_controller_state(starts, seeking, params, center, sensing=sensing)

    label = "APF (Fig. 4-12)" if law == "apf" else "HAF (Fig. 4-13)"
    where = "at the sensor" if evaluate_at == "sensor" else "at the robot's centre"
    parameters = {k: getattr(preset.seeking, k) for k in _SEEKING}
    parameters.update({k: getattr(default, k) for k in swept})
    fields = {
        "name": name,
        "description": f"{label}, 40 Hz leader, LiDAR at 10 Hz, barrier {where}",
        "engine": "ensemble",
        "source": preset.source,
        "region": (4.5, 7.5, 4.5, 7.5),
        "t_final": preset.t_final,
        "parameters": MappingProxyType(parameters),
        "build": build,
        "initial": initial,
        "mode_index": 2 if law == "haf" else None,
        "obstacle": Obstacle(center, radius),
        "footprint": ROSBOT_FOOTPRINT,
        "line_m": True,
        "backends": ("numpy",) if law == "apf" else ("numpy", "numba"),
        "sensings": (DEFAULT_SENSING, *(m for m in SENSING_MODELS if m != DEFAULT_SENSING)),
        "read": lambda reading: _leader(name, base, evaluate_at, reading, **changes),
    }
    fields.update(changes)
    return BasinModel(**fields)


def _pointmass(law: str) -> BasinModel:
    preset = get_avoidance_preset(f"pointmass-{law}")
    field, center, radius = preset.seeking.field, preset.obstacle_center, preset.obstacle_radius
    if law == "apf":
        automaton, mode = pointmass_apf(field, center, radius, preset.apf), "apf"
    else:
        automaton, mode = pointmass_haf(field, center, radius, preset.haf), "0"

    def build(values: Values, streams: MemberStreams | None, backend="numpy", sensing=None):
        return automaton

    def initial(system, starts: np.ndarray, values: Values, sensing=None):
        return np.array([system.initial_state(mode, start[:2]) for start in starts])

    return BasinModel(
        name=f"pointmass-{law}",
        description=f"point mass of Poveda et al. under the {law.upper()}, obstacle at (3, 3)",
        engine="simulate",
        source=preset.source,
        region=(4.5, 7.5, 4.5, 7.5),
        t_final=10.0,
        parameters=MappingProxyType({}),
        build=build,
        initial=initial,
        heading=False,
        mode_index=2 if law == "haf" else None,
        obstacle=Obstacle(center, radius),
        noisy=False,
        j_max=100,
        stuck_window=5.0,
        max_step=0.05,
        line_m=True,
    )


def with_default_sensing(config, model: BasinModel):
    """``config`` with its model's default sensing and tracking where it names none (what
    a study folder stores, so a resumed study cannot change them unseen): the sensing of
    ``hybridkit run``, and the tracker on (:data:`analysis.avoidance.DEFAULT_TRACKING`);
    and with the backend ``"auto"`` resolved (:func:`models.backends.resolve_backend`:
    ``"numba"`` where numba is installed and the model has it).

    Parameters
    ----------
    config : StudyConfig
        The study.
    model : BasinModel
        Its model.

    Returns
    -------
    StudyConfig

    Examples
    --------
    >>> from analysis.studies import StudyConfig
    >>> config = StudyConfig("fig4-13", region=(5, 6, 5, 6))
    >>> with_default_sensing(config, get_basin_model("fig4-13")).sensing
    'analytic'
    """
    if config.sensing is None and model.default_sensing is not None:
        config = dataclasses.replace(config, sensing=model.default_sensing)
    if config.tracking is None and config.sensing is not None:
        config = dataclasses.replace(config, tracking=DEFAULT_TRACKING)
    if config.backend == "auto":
        config = dataclasses.replace(config, backend=resolve_backend("auto", model.backends))
    return config


def _green_region(model: BasinModel) -> BasinModel:
    """``model`` from random starts and headings in Fig. 4-14's green region: the
    avoidance preset's ``start_area`` (along and across line M from the obstacle's
    centre, :meth:`models.avoidance.AvoidancePreset.initial_poses`)."""
    preset = get_avoidance_preset("fig4-14")
    along, across = preset.start_area["along"], preset.start_area["across"]
    axis = line_m_axis(preset.source, preset.obstacle_center)
    return dataclasses.replace(
        model,
        read=lambda reading: _green_region(model.read(reading)),
        region=(*map(float, along), *map(float, across)),
        frame=(*preset.obstacle_center, axis),
        sampling="random",
        description="HAF (Fig. 4-13) from random starts and headings in Fig. 4-14's green "
        f"region: {along[0]:g} to {along[1]:g} m along line M from the obstacle's centre, "
        f"{across[0]:g} to {across[1]:g} m across",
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
    models = [
        *(_seeker(name) for name in list_presets()),
        _leader("fig4-12", "fig4-12", "sensor"),
        _leader("fig4-12-centre", "fig4-12", "centre"),
        _leader("fig4-13", "fig4-13", "sensor"),
        _leader("fig4-13-centre", "fig4-13", "centre"),
        _green_region(_leader("fig4-14", "fig4-14", "sensor")),
        _pointmass("apf"),
        _pointmass("haf"),
    ]
    return MappingProxyType({m.name: m for m in models})


def get_basin_model(
    name: str, models: Mapping[str, BasinModel] | None = None, reading=None
) -> BasinModel:
    """The basin model ``name``, from ``models`` (default :func:`basin_models`).

    With a ``reading`` (:class:`analysis.scenarios.ReadingProfile`), the model
    under it (:attr:`BasinModel.read`; unchanged for a model no reading applies to).

    Raises
    ------
    ValueError
        For an unknown name; the message lists the known ones.

    Examples
    --------
    >>> get_basin_model("fig9-9")
    Traceback (most recent call last):
    ...
    ValueError: unknown basin model 'fig9-9' (did you mean 'figA-9'?); valid: fig3-7, ...
    """
    model = validate.named("basin model", name, basin_models() if models is None else models)
    return model if reading is None or model.read is None else model.read(reading)
