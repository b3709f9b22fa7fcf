"""Parameter sets for the gain conditions of Appendix C: validation, TOML, overrides."""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from hybrid.validate import did_you_mean, parse_toml
from hybrid.validate import finite as _require_finite

__all__ = [
    "PARAMETER_NAMES",
    "GainParameters",
    "LeaderLimits",
    "list_presets",
    "load_parameters",
    "parse_value",
]

#: Names of the scalar parameters, in the order of the CasADi parameter vector.
PARAMETER_NAMES = (
    "z_d",
    "z_min",
    "z_max",
    "psi_d",
    "psi_min",
    "psi_max",
    "beta_z",
    "beta_psi",
    "k_z",
    "k_psi",
    "delta_z",
    "delta_psi",
    "k_obs",
    "beta_obs",
    "psi_obs_d",
    "v_F",
    "omega_F",
    "v_L",
)
_OBSTACLE_NAMES = ("k_obs", "beta_obs", "psi_obs_d")
_RANGE_KEYS = {"z_range": ("z_d", "z_min", "z_max"), "psi_range": ("psi_d", "psi_min", "psi_max")}
_LEADER_PREFIX = "leader."
_PRESET_DIR = ("presets", "gains")

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_PI_FORM = re.compile(rf"^\s*(?P<num>{_NUMBER})?\s*(?:/\s*(?P<den>{_NUMBER}))?\s*\*?\s*pi\s*$")


def parse_value(key: str, value: Any) -> float:
    """Convert a parameter value to ``float``.

    Accepts numbers and strings holding a number or a multiple of pi:
    ``"0.25pi"``, ``"7/36 pi"``, ``"pi"``, ``"-0.5*pi"``.

    Parameters
    ----------
    key : str
        Name of the parameter (or TOML key), used only in error messages.
    value : Any
        An ``int``, ``float`` or ``str`` (``bool`` is rejected).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``value`` is neither a number nor such a string, or divides by zero.

    Examples
    --------
    >>> parse_value("psi_range", "7/36pi") == 7 / 36 * math.pi
    True
    >>> parse_value("psi_range", "1/0pi")
    Traceback (most recent call last):
    ...
    ValueError: psi_range divides by zero in '1/0pi'
    """
    if isinstance(value, bool):
        raise ValueError(f"{key} must be a number, got {value!r} of type bool")
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            match = _PI_FORM.match(value)
            if match is None:
                raise ValueError(
                    f"{key} must be a number or a multiple of pi like '0.25pi' or '7/36pi', "
                    f"got {value!r}"
                ) from None
            num = float(match["num"]) if match["num"] else 1.0
            den = float(match["den"]) if match["den"] else 1.0
            if den == 0.0:
                raise ValueError(f"{key} divides by zero in {value!r}") from None
            return num / den * math.pi
    raise ValueError(f"{key} must be a number, got {value!r} of type {type(value).__name__}")


@dataclass(frozen=True)
class LeaderLimits:
    """The leader's source-seeking speed law and saturation, for deriving ``v_L``.

    The leader drives with ``v = V_c + b xi`` (Eq. 3-1.4b), saturated at
    ``|v| <= v_max`` (1.0 m/s on the ROSbot, Section 3-2). Its speed bound is
    ``v_L = min(|V_c| + |b| xi_max, v_max)``. The thesis gives no bound on the
    high-pass-filtered signal ``xi``; without ``xi_max`` a leader with
    ``b != 0`` is bounded only by its saturation, ``v_L = v_max``.

    Examples
    --------
    >>> LeaderLimits(V_c=0.1, b=0.0).speed_bound
    0.1
    >>> LeaderLimits(V_c=0.1, b=0.5).speed_bound
    1.0
    """

    V_c: float
    b: float
    v_max: float = 1.0
    xi_max: float | None = None

    def __post_init__(self) -> None:
        for name in ("V_c", "b", "v_max"):
            _require_finite(name, getattr(self, name))
        if not self.v_max > 0:
            raise ValueError(f"leader.v_max must be > 0, got {self.v_max!r}")
        if self.xi_max is not None:
            _require_finite("xi_max", self.xi_max)
            if not self.xi_max >= 0:
                raise ValueError(f"leader.xi_max must be >= 0, got {self.xi_max!r}")

    @property
    def speed_bound(self) -> float:
        """``v_L = min(|V_c| + |b| xi_max, v_max)``; ``v_max`` if ``b != 0`` and no ``xi_max``."""
        if self.b != 0 and self.xi_max is None:
            return self.v_max
        xi_term = 0.0 if self.b == 0 else abs(self.b) * self.xi_max
        return min(abs(self.V_c) + xi_term, self.v_max)

    def explain(self) -> str:
        """One line saying how :attr:`speed_bound` was obtained."""
        if self.b != 0 and self.xi_max is None:
            return (
                f"v_L = leader saturation v_max = {self.v_max:g} (b = {self.b:g} != 0 and no "
                "bound xi_max on the filtered signal)"
            )
        xi = "0" if self.b == 0 else f"{abs(self.b):g}*{self.xi_max:g}"
        return (
            f"v_L = min(|V_c| + |b|*xi_max, v_max) = min({abs(self.V_c):g} + {xi}, "
            f"{self.v_max:g}) = {self.speed_bound:g} (Eq. 3-1.4b with saturation)"
        )


@dataclass(frozen=True)
class GainParameters:
    """A formation shape, the follower's gains and the robots' limits (Appendix C).

    Validated at construction; "editing" returns a copy (:meth:`replace`,
    :meth:`with_overrides`). Angles in radians, lengths in metres.

    Parameters
    ----------
    z_d, z_min, z_max : float
        Desired distance to the leader and its bounds, ``0 < z_min < z_d < z_max``.
    psi_d, psi_min, psi_max : float
        Desired bearing and its bounds, ``-pi <= psi_min < psi_d < psi_max <= pi``.
    beta_z, beta_psi : float
        Barrier parameters of Eq. (5-2.4), > 0.
    k_z, k_psi, delta_z, delta_psi : float
        Tracking gains of Eq. (5-2.5), > 0.
    v_F, omega_F : float
        The follower's forward and angular velocity limits, > 0.
    v_L : float
        The leader's forward speed bound, >= 0.
    k_obs, beta_obs, psi_obs_d : float or None
        Obstacle avoidance gain (5-2.8b), barrier parameter and critical angle
        (5-2.6); all three or none (then C-2.1 is not applicable).
    leader : LeaderLimits or None
        Where ``v_L`` was derived from, if it was.
    name : str
        Label for reports (the preset name or file).
    v_L_source : str
        How ``v_L`` was obtained.

    Examples
    --------
    >>> p = load_parameters("tableC-1")
    >>> round(p.psi_max / math.pi, 12), p.v_L
    (0.444444444444, 0.1)
    >>> p.replace(k_z=0.02).k_z
    0.02
    """

    z_d: float
    z_min: float
    z_max: float
    psi_d: float
    psi_min: float
    psi_max: float
    beta_z: float
    beta_psi: float
    k_z: float
    k_psi: float
    delta_z: float
    delta_psi: float
    v_F: float
    omega_F: float
    v_L: float
    k_obs: float | None = None
    beta_obs: float | None = None
    psi_obs_d: float | None = None
    leader: LeaderLimits | None = None
    name: str = field(default="", compare=False)
    v_L_source: str = field(default="given", compare=False)

    def __post_init__(self) -> None:
        for name in PARAMETER_NAMES:
            value = getattr(self, name)
            if not (name in _OBSTACLE_NAMES and value is None):
                _require_finite(name, value)
        given = [getattr(self, name) is not None for name in _OBSTACLE_NAMES]
        if any(given) and not all(given):
            missing = [n for n, g in zip(_OBSTACLE_NAMES, given, strict=True) if not g]
            raise ValueError(
                f"obstacle parameters k_obs, beta_obs, psi_obs_d go together; missing {missing}"
            )
        if not self.z_min > 0:
            raise ValueError(f"z_min must be > 0, got {self.z_min!r}")
        if not self.z_min < self.z_d < self.z_max:
            raise ValueError(
                "need z_min < z_d < z_max, got "
                f"z_min={self.z_min!r}, z_d={self.z_d!r}, z_max={self.z_max!r}"
            )
        if not -math.pi <= self.psi_min < self.psi_d < self.psi_max <= math.pi:
            raise ValueError(
                "need -pi <= psi_min < psi_d < psi_max <= pi, got "
                f"psi_min={self.psi_min!r}, psi_d={self.psi_d!r}, psi_max={self.psi_max!r}"
            )
        positive = ["beta_z", "beta_psi", "k_z", "k_psi", "delta_z", "delta_psi", "v_F", "omega_F"]
        if self.has_obstacle:
            positive += ["k_obs", "beta_obs"]
            if not 0 < self.psi_obs_d <= math.pi:
                raise ValueError(f"psi_obs_d must be in (0, pi], got {self.psi_obs_d!r}")
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")
        if not self.v_L >= 0:
            raise ValueError(f"v_L must be >= 0, got {self.v_L!r}")

    @property
    def has_obstacle(self) -> bool:
        """Whether the obstacle-avoidance parameters (C-2) are given."""
        return self.k_obs is not None

    def values(self) -> dict[str, float | None]:
        """The scalar parameters by name (:data:`PARAMETER_NAMES`)."""
        return {name: getattr(self, name) for name in PARAMETER_NAMES}

    def replace(self, **changes: Any) -> GainParameters:
        """Return a copy with some parameters changed.

        Besides the fields, accepts ``z_range`` / ``psi_range`` (set the bounds
        symmetrically about the current ``z_d`` / ``psi_d``; bounds are sensor
        limits and do not move when only ``z_d`` / ``psi_d`` changes) and the
        leader keys ``leader.V_c``, ``leader.b``, ``leader.v_max``,
        ``leader.xi_max`` (re-deriving ``v_L`` from them). Setting ``v_L``
        directly records it as given.
        """
        allowed = allowed_keys()
        unknown = sorted(set(changes) - set(allowed))
        if unknown:
            raise ValueError(f"unknown parameter {unknown[0]!r}; allowed: {', '.join(allowed)}")
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        leader_changes = {}
        for key, value in changes.items():
            if key.startswith(_LEADER_PREFIX):
                leader_changes[key.removeprefix(_LEADER_PREFIX)] = value
            elif key in _RANGE_KEYS:
                centre, low, high = _RANGE_KEYS[key]
                half = parse_value(key, value)
                if not half > 0:
                    raise ValueError(f"{key} must be > 0, got {half!r}")
                c = parse_value(centre, changes.get(centre, fields[centre]))
                fields[low], fields[high] = c - half, c + half
            else:
                fields[key] = None if value is None else parse_value(key, value)
        if leader_changes:
            if self.leader is None and not {"V_c", "b"} <= set(leader_changes):
                raise ValueError(
                    f"{self.name or 'these parameters'} have no leader table; "
                    "set leader.V_c and leader.b together"
                )
            leader = _leader_from(
                {**(dataclasses.asdict(self.leader) if self.leader else {}), **leader_changes}
            )
            fields["leader"] = leader
            if "v_L" not in changes:
                fields["v_L"], fields["v_L_source"] = leader.speed_bound, leader.explain()
        if "v_L" in changes:
            fields["v_L_source"] = "given"
        return GainParameters(**fields)

    def with_overrides(self, assignments: Iterable[str]) -> GainParameters:
        """Apply ``KEY=VALUE`` strings in order (the CLI's ``--set``); a key given twice is
        refused (the second would silently win).

        Examples
        --------
        >>> load_parameters("tableC-1").with_overrides(["k_z=0.02", "v_F=0.8"]).v_F
        0.8
        """
        params, given = self, {}
        for assignment in assignments:
            key, sep, value = assignment.partition("=")
            key = key.strip()
            if not sep or not key:
                raise ValueError(f"--set expects KEY=VALUE, got {assignment!r}")
            if key in given:
                raise ValueError(
                    f"--set {key} is given twice ({given[key]}, then {value.strip()}): "
                    "give each key once"
                )
            given[key] = value.strip()
            params = params.replace(**{key: value.strip()})
        return params

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], *, name: str = "") -> GainParameters:
        """Build from a mapping shaped like a parameter file (see ``docs/gains.md``).

        Ranges may be given as ``z_range`` / ``psi_range`` (half-widths about
        ``z_d`` / ``psi_d``) or explicitly as ``z_min``/``z_max`` and
        ``psi_min``/``psi_max``. ``v_L`` may be given, or derived from a
        ``[leader]`` table with ``V_c``, ``b`` and optionally ``v_max``,
        ``xi_max``.
        """
        data = dict(data)
        data.pop("title", None)
        leader_table = data.pop("leader", None)
        allowed = set(PARAMETER_NAMES) | set(_RANGE_KEYS)
        unknown = sorted(set(data) - allowed)
        if unknown:
            raise ValueError(
                f"{name or 'parameters'}: unknown key {unknown[0]!r}; allowed: "
                f"{', '.join(sorted(allowed | {'title', 'leader'}))}"
            )
        values = {k: parse_value(k, v) for k, v in data.items()}
        label = name or "parameters"
        for key, (centre, low, high) in _RANGE_KEYS.items():
            if key in values:
                if low in values or high in values:
                    raise ValueError(f"{label}: give {key} or {low}/{high}, not both")
                if centre not in values:
                    raise ValueError(f"{label}: {key} needs {centre}")
                half = values.pop(key)
                if not half > 0:
                    raise ValueError(f"{key} must be > 0, got {half!r}")
                values[low], values[high] = values[centre] - half, values[centre] + half
        leader = None if leader_table is None else _leader_from(leader_table)
        if "v_L" in values:
            source = "given"
        elif leader is not None:
            values["v_L"], source = leader.speed_bound, leader.explain()
        else:
            raise ValueError(f"{name or 'parameters'}: give v_L or a [leader] table to derive it")
        missing = [n for n in PARAMETER_NAMES if n not in values and n not in _OBSTACLE_NAMES]
        if missing:
            raise ValueError(f"{name or 'parameters'}: missing {', '.join(missing)}")
        return cls(**values, leader=leader, name=name, v_L_source=source)


def _leader_from(table: Any) -> LeaderLimits:
    if not isinstance(table, Mapping):
        raise ValueError(f"leader must be a table, got {table!r}")
    allowed = [f.name for f in dataclasses.fields(LeaderLimits)]
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise ValueError(f"unknown leader key {unknown[0]!r}; allowed: {', '.join(allowed)}")
    missing = [k for k in ("V_c", "b") if k not in table]
    if missing:
        raise ValueError(f"leader table needs {', '.join(missing)}")
    return LeaderLimits(
        **{k: None if v is None else parse_value(f"leader.{k}", v) for k, v in table.items()}
    )


def allowed_keys() -> tuple[str, ...]:
    """Keys accepted by :meth:`GainParameters.replace` and ``--set``."""
    leader = tuple(_LEADER_PREFIX + f.name for f in dataclasses.fields(LeaderLimits))
    return PARAMETER_NAMES + tuple(_RANGE_KEYS) + leader


def _preset_root():
    return resources.files("analysis").joinpath(*_PRESET_DIR)


def list_presets() -> tuple[str, ...]:
    """Names of the bundled presets (``table5-1``, ``tableC-1`` ... ``tableC-4``)."""
    names = (p.name for p in _preset_root().iterdir())
    return tuple(sorted(n.removesuffix(".toml") for n in names if n.endswith(".toml")))


def load_parameters(source: str | Path) -> GainParameters:
    """Load a bundled preset by name or a TOML parameter file by path.

    Raises
    ------
    ValueError
        If ``source`` is neither a preset nor an existing file, or the file is invalid.
    """
    presets = list_presets()
    if str(source) in presets:
        text = _preset_root().joinpath(f"{source}.toml").read_text(encoding="utf-8")
        name = str(source)
    else:
        path = Path(source)
        if not path.is_file():
            raise ValueError(
                f"{str(source)!r} is neither a preset ({', '.join(presets)}) nor a file"
                f"{did_you_mean(str(source), presets)}"
            )
        try:
            text, name = path.read_text(encoding="utf-8"), str(path)
        except (OSError, UnicodeDecodeError) as error:  # unreadable, or not UTF-8 text
            raise ValueError(f"{path}: cannot be read as a TOML file ({error})") from None
    data = parse_toml(text, name)
    return GainParameters.from_mapping(data, name=name)
