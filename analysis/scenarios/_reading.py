"""Reading profiles: the interpretation choices of Chapters 3-5 as one frozen value.

Where the thesis leaves a detail open, or prints something that cannot be
meant literally, docs/thesis-mapping.md records the choice; every such choice
of Chapters 3-5 is a field of :class:`ReadingProfile`. Two profiles ship as
data (``analysis/presets/readings/*.toml``):

- ``printed``: the literal text (the thesis's values where it prints them,
  the printed equations where they can run);
- ``calibrated`` (the default): the readings chosen by the calibration
  studies (``docs/scripts/calibrate_chapter3.py``,
  ``docs/scripts/calibrate_chapters4_5.py``).

The models take the choices as plain parameters (``HafParameters``,
``ApfParameters``, ``FollowerParameters``, ``SourceSeekingParameters``, the
run's plant and sensing); a profile only writes them
(:meth:`ReadingProfile.avoidance`, :meth:`ReadingProfile.formation`,
:meth:`ReadingProfile.seeking`). A profile round-trips through TOML
(:meth:`ReadingProfile.to_toml`, :func:`reading_from_toml`), and two of them
can be compared field by field (:meth:`ReadingProfile.diff`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

from hybrid import validate

__all__ = [
    "DEFAULT_READING",
    "READINGS",
    "ReadingProfile",
    "load_reading",
    "reading_from_toml",
    "shipped_reading",
]

#: The shipped profiles, by name; ``calibrated`` is the default.
READINGS = ("calibrated", "printed")
DEFAULT_READING = "calibrated"

#: Allowed values of the fields that are choices (the models' own option names).
_CHOICES: dict[str, tuple[str, ...]] = {
    "discrete_filter_sign": ("c2d", "thesis-printed"),
    "seeking_plant": ("drive", "kinematic"),
    "avoidance_plant": ("kinematic", "drive"),
    "obstacle_sensing": ("perfect", "analytic", "raycast"),
    "barrier_at": ("sensor", "centre", "lidar"),
    "ratio_costs": ("positive", "printed", "barrier"),
    "haf_entry": ("nearer-cut", "mode-1"),
    "haf_rotate": ("lines", "figure"),
    "apf_potential": ("log-barrier", "printed"),
    "safe_front_speed": ("reverse", "forward"),
    "safe_front_turn": ("printed", "away"),
    "theta_dot_saturation": ("symmetric", "upper"),
    "obstacle_distance": ("surface", "centre"),
    "target_match": ("normalised", "bearing"),
}
#: Fields that are lengths or speeds, > 0.
_POSITIVE = ("z_obs_safe", "z_obs_range", "v_avoid", "r_thres", "z_col_safe", "v_col")


@dataclass(frozen=True, kw_only=True)
class ReadingProfile:
    """The readings of Chapters 3-5 the thesis leaves open (docs/thesis-mapping.md).

    Parameters
    ----------
    name : str
        The profile's name (``"printed"``, ``"calibrated"`` or a user's).
    discrete_filter_sign : {"c2d", "thesis-printed"}
        Eq. 3-2.1's difference equation (``SourceSeekingParameters``).
    seeking_plant : {"drive", "kinematic"}
        Chapter 3's vehicle: the ROSbot drive with bounded accelerations or
        Eq. 3-1.2's unicycle (``hybridkit run fig3-7 --plant``).
    avoidance_plant : {"kinematic", "drive"}
        Chapter 4's 40 Hz vehicle (``hybridkit run figB-3 --plant``).
    obstacle_sensing : {"perfect", "analytic", "raycast"}
        How Chapter 4's 40 Hz leaders see the obstacle (``--sensing``).
    obstacle_tracking : bool
        The obstacle_detector's Kalman tracker on those detections (``--tracking``).
    barrier_at : {"sensor", "centre", "lidar"}
        Where the APF's and the HAF's barrier is evaluated (``evaluate_at``):
        at the signal sensor, the centre, or the LiDAR 0.02 m ahead of it.
    sensor_fraction : float
        ``beta`` in ``[0, 1]``: with ``barrier_at="sensor"``, the barrier's
        point is ``r_c + beta (r_s - r_c)``.
    ratio_costs : {"positive", "printed", "barrier"}
        The costs Algorithm 1's ratio test compares (``HafParameters``).
    haf_entry : {"nearer-cut", "mode-1"}
        The mode entered from ``q = 0`` (Algorithm 1, or the paper's mode 1).
    haf_rotate : {"lines", "figure"}
        What the filtered ``phi`` turns (Fig. 4-8).
    apf_potential : {"log-barrier", "printed"}
        The APF's potential: Eq. 4-2.2's barrier or Eq. 4-1.1a as printed.
    safe_front_speed : {"reverse", "forward"}
        The speed's sign in Θ_SF (Algorithm 2 prints ``+v_avoid``; Appendix D says negative).
    safe_front_turn : {"printed", "away"}
        The turn's sign in Θ_SF: Algorithm 2's ``-theta_dot_avoid`` or ``+theta_dot_avoid``.
    theta_dot_saturation : {"symmetric", "upper"}
        Θ_TF's ``min{., theta_dot_sat}``: both sides or the printed upper bound.
    obstacle_distance : {"surface", "centre"}
        ``z_obs`` to the obstacle's surface or to its centre.
    target_match : {"normalised", "bearing"}
        Which robot a follower takes for its target (Section 5-5).
    z_obs_safe, z_obs_range : float
        Radii of Eq. 5-2.7's regions [m], ``0 < z_obs_safe < z_obs_range``.
    v_avoid : float
        Eq. 5-2.8a's speed [m/s], > 0.
    r_thres : float
        Objects larger than it are obstacles (Section 5-3) [m], > 0.
    z_col_safe, v_col : float
        Section 5-2-2's collision avoidance: radius [m] and speed bound [m/s], > 0.

    Examples
    --------
    >>> calibrated = shipped_reading("calibrated")
    >>> calibrated.ratio_costs, calibrated.z_obs_safe
    ('barrier', 0.1)
    >>> sorted(calibrated.diff(shipped_reading("printed")))[:3]
    ['apf_potential', 'barrier_at', 'discrete_filter_sign']
    >>> dataclasses.replace(calibrated, ratio_costs="cheapest")
    Traceback (most recent call last):
    ...
    ValueError: reading `ratio_costs` must be one of ('positive', 'printed', 'barrier'), ...
    """

    name: str
    discrete_filter_sign: str
    seeking_plant: str
    avoidance_plant: str
    obstacle_sensing: str
    obstacle_tracking: bool
    barrier_at: str
    sensor_fraction: float
    ratio_costs: str
    haf_entry: str
    haf_rotate: str
    apf_potential: str
    safe_front_speed: str
    safe_front_turn: str
    theta_dot_saturation: str
    obstacle_distance: str
    target_match: str
    z_obs_safe: float
    z_obs_range: float
    v_avoid: float
    r_thres: float
    z_col_safe: float
    v_col: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise validate.ParameterTypeError(
                f"reading `name` must be a non-empty string, got {self.name!r}"
            )
        for key, allowed in _CHOICES.items():
            value = getattr(self, key)
            if not isinstance(value, str):
                raise validate.ParameterTypeError(
                    f"reading `{key}` must be a string, one of {allowed}, "
                    f"got {value!r} ({type(value).__name__})"
                )
            if value not in allowed:
                raise ValueError(f"reading `{key}` must be one of {allowed}, got {value!r}")
        if not isinstance(self.obstacle_tracking, bool):
            raise validate.ParameterTypeError(
                f"reading `obstacle_tracking` must be true or false, got "
                f"{self.obstacle_tracking!r} ({type(self.obstacle_tracking).__name__})"
            )
        set_ = object.__setattr__
        for key in _POSITIVE:
            set_(self, key, validate.positive(f"reading `{key}`", getattr(self, key)))
        fraction = validate.in_range("reading `sensor_fraction`", self.sensor_fraction, 0.0, 1.0)
        set_(self, "sensor_fraction", fraction)
        if not self.z_obs_safe < self.z_obs_range:
            raise ValueError(
                f"reading `z_obs_safe` must be < z_obs_range, got z_obs_safe={self.z_obs_safe!r}"
                f" >= z_obs_range={self.z_obs_range!r}"
            )

    def values(self) -> dict[str, Any]:
        """Every field but the name, by name (what ``metrics.json`` records)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "name"}

    def record(self) -> dict[str, Any]:
        """``{"name": ..., "values": {...}}``, the ``reading`` of ``metrics.json``."""
        return {"name": self.name, "values": self.values()}

    def diff(self, other: ReadingProfile) -> dict[str, tuple[Any, Any]]:
        """The fields in which ``other`` differs: name to ``(self's, other's)``."""
        mine, theirs = self.values(), other.values()
        return {k: (v, theirs[k]) for k, v in mine.items() if v != theirs[k]}

    def to_toml(self) -> str:
        """The profile as a TOML document that :func:`reading_from_toml` reads back."""
        lines = [f"name = {_toml_value(self.name)}"]
        lines += [f"{key} = {_toml_value(value)}" for key, value in self.values().items()]
        return "\n".join(lines) + "\n"

    def seeking(self, params):
        """``SourceSeekingParameters`` with this profile's Eq. 3-2.1 reading."""
        return dataclasses.replace(params, discrete_filter_sign=self.discrete_filter_sign)

    def haf(self, params):
        """``HafParameters`` with this profile's Chapter 4 readings."""
        return dataclasses.replace(
            params,
            evaluate_at=self.barrier_at,
            sensor_fraction=self.sensor_fraction,
            ratio_costs=self.ratio_costs,
            entry=self.haf_entry,
            rotate=self.haf_rotate,
        )

    def apf(self, params):
        """``ApfParameters`` with this profile's Chapter 4 readings."""
        return dataclasses.replace(
            params,
            evaluate_at=self.barrier_at,
            sensor_fraction=self.sensor_fraction,
            potential=self.apf_potential,
        )

    def followers(self, params):
        """``FollowerParameters`` with this profile's Chapter 5 readings."""
        return dataclasses.replace(
            params,
            safe_front_speed=self.safe_front_speed,
            safe_front_turn=self.safe_front_turn,
            saturation=self.theta_dot_saturation,
            obstacle_distance=self.obstacle_distance,
            match=self.target_match,
            z_obs_safe=self.z_obs_safe,
            z_obs_range=self.z_obs_range,
            v_avoid=self.v_avoid,
            r_thres=self.r_thres,
            z_col_safe=self.z_col_safe,
            v_col=self.v_col,
        )

    def avoidance(self, preset):
        """An ``AvoidancePreset`` (Chapter 4) under this profile.

        The point mass of the thesis's reference [19] (``preset.plant ==
        "pointmass"``) is that paper's problem, not the thesis's ROSbot
        implementation: it keeps its own law, unchanged.
        """
        if preset.plant == "pointmass":
            return preset
        return dataclasses.replace(
            preset,
            seeking=self.seeking(preset.seeking),
            haf=None if preset.haf is None else self.haf(preset.haf),
            apf=None if preset.apf is None else self.apf(preset.apf),
        )

    def formation(self, preset):
        """A ``FormationPreset`` (Chapter 5): its leader's HAF and seeker, its followers."""
        return preset.replace(
            seeking=self.seeking(preset.seeking),
            haf=self.haf(preset.haf),
            followers=self.followers(preset.followers),
        )


def _toml_value(value: Any) -> str:
    """One TOML value: a boolean, a basic string or a float.

    A string escapes ``"``, ``\\`` and the control characters TOML forbids
    unescaped (U+0000-U+001F, U+007F); every other character is written as it is.
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        escaped = "".join(
            f"\\{c}" if c in '"\\' else f"\\u{ord(c):04x}" if ord(c) < 0x20 or c == "\x7f" else c
            for c in value
        )
        return f'"{escaped}"'
    return repr(float(value))


def reading_from_toml(text: str, source: str) -> ReadingProfile:
    """The profile of a TOML document; errors name ``source`` and the field.

    Parameters
    ----------
    text : str
        The document: ``name`` and every field of :class:`ReadingProfile`.
    source : str
        Where it comes from, for the messages.

    Raises
    ------
    ValueError
        For invalid TOML, an unknown or missing field (with the nearest known
        name), a wrong type or a value out of range.

    Examples
    --------
    >>> p = shipped_reading("printed")
    >>> reading_from_toml(p.to_toml(), "printed.toml") == p
    True
    >>> reading_from_toml(p.to_toml() + "z_obs_sfe = 0.2\\n", "mine.toml")
    Traceback (most recent call last):
    ...
    ValueError: mine.toml: unknown reading field `z_obs_sfe` (did you mean 'z_obs_safe'?); ...
    """
    data = validate.parse_toml(text, source)
    known = [f.name for f in dataclasses.fields(ReadingProfile)]
    for key in data:
        if key not in known:
            raise ValueError(
                f"{source}: unknown reading field `{key}`{validate.did_you_mean(key, known)}; "
                f"the fields are {', '.join(known)}"
            )
    missing = [k for k in known if k not in data]
    if missing:
        raise ValueError(f"{source}: reading fields missing: {', '.join(missing)}")
    try:
        return ReadingProfile(**data)
    except (TypeError, ValueError) as error:
        raise type(error)(f"{source}: {error}") from None


@cache
def shipped_reading(name: str) -> ReadingProfile:
    """The shipped profile ``name`` (one of :data:`READINGS`).

    Examples
    --------
    >>> shipped_reading("printed").safe_front_speed
    'forward'
    """
    validate.named("reading profile", name, dict.fromkeys(READINGS))
    from importlib import resources

    path = resources.files("analysis").joinpath("presets", "readings", f"{name}.toml")
    return reading_from_toml(path.read_text(encoding="utf-8"), f"{name}.toml")


def load_reading(spec: str | ReadingProfile | None) -> ReadingProfile:
    """A profile from a shipped name, a TOML file's path, a profile, or None (the default).

    Parameters
    ----------
    spec : str, ReadingProfile or None
        ``"printed"``, ``"calibrated"``, a path ending in ``.toml``, a profile, or
        None for :data:`DEFAULT_READING`.

    Raises
    ------
    ValueError
        For an unknown name, a file that cannot be read, or an invalid profile.

    Examples
    --------
    >>> load_reading(None).name
    'calibrated'
    >>> load_reading("calibratd")
    Traceback (most recent call last):
    ...
    ValueError: unknown reading 'calibratd' (did you mean 'calibrated'?); ...
    """
    if isinstance(spec, ReadingProfile):
        return spec
    if spec is None:
        return shipped_reading(DEFAULT_READING)
    if not isinstance(spec, str):
        raise validate.ParameterTypeError(
            f"`reading` must be a name, a .toml path or a ReadingProfile, got {type(spec).__name__}"
        )
    if spec in READINGS:
        return shipped_reading(spec)
    if not spec.endswith(".toml"):
        raise ValueError(
            f"unknown reading {spec!r}{validate.did_you_mean(spec, READINGS)}; choose "
            f"{' or '.join(READINGS)}, or give a FILE.toml"
        )
    path = Path(spec)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise ValueError(f"--reading {spec}: cannot read the file ({error})") from None
    return reading_from_toml(text, str(path))
