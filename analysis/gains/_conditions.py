"""The gain conditions of Appendix C as symbolic CasADi expressions.

Each condition is ``lhs REL rhs`` with ``REL`` one of ``<=``, ``<``, ``>``
exactly as printed in the thesis, and a margin that is positive when it holds
(``rhs - lhs`` for ``<=``/``<``, ``lhs - rhs`` for ``>``). All expressions are
functions of the parameter vector ordered as :data:`PARAMETER_NAMES`.

Readings of the printed formulas (see docs/thesis-mapping.md):

``"derived"`` (default)
    What the Lyapunov argument behind Eq. (5-2.4)/(5-2.5) gives:
    ``xi_psi = max |sin psi|`` over the bearing range, and the factor
    ``sqrt(kappa delta / k)`` in C-1.2c-f, with ``kappa = 0.2785`` the constant
    of the tanh inequality ``|x| - x tanh(x/eps) <= kappa eps``; the printed
    ``sqrt(k_z delta_z / k_z)`` is read as ``sqrt(kappa_z delta_z / k_z)``.
``"conservative"``
    As ``"derived"`` but without ``kappa``: ``sqrt(delta / k)`` (a larger,
    sufficient bound).
``"literal"``
    The formulas as printed: ``xi_psi = min{sin psi_min, sin psi_max}`` and
    ``sqrt(k delta / k)``, which equals ``sqrt(delta)``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import scipy.special

from analysis.gains._parameters import PARAMETER_NAMES

__all__ = [
    "CONDITION_IDS",
    "READINGS",
    "TANH_KAPPA",
    "Condition",
    "ConditionSet",
    "Reading",
    "conditions",
]

Reading = Literal["derived", "conservative", "literal"]
READINGS: tuple[str, ...] = ("derived", "conservative", "literal")

#: ``kappa`` with ``kappa = exp(-(kappa + 1))`` (= 0.2785); ``|x| - x tanh(x/eps) <= kappa eps``.
TANH_KAPPA = float(scipy.special.lambertw(math.exp(-1.0)).real)

CONDITION_IDS = (
    "C-1.1",
    "C-1.2a",
    "C-1.2b",
    "C-1.2c",
    "C-1.2d",
    "C-1.2e",
    "C-1.2f",
    "C-2.1",
)


@dataclass(frozen=True)
class Condition:
    """One inequality of Appendix C, symbolic in the parameters.

    Attributes
    ----------
    id : str
        The thesis label, e.g. ``"C-1.2a"``.
    description : str
        What the inequality guarantees.
    formula : str
        The inequality in plain text, as implemented for the chosen reading.
    lhs, rhs : casadi.SX
        The two sides.
    relation : {"<=", "<", ">"}
        How they compare when the condition holds.
    parameters : tuple of str
        Parameters the margin depends on.
    """

    id: str
    description: str
    formula: str
    lhs: ca.SX
    relation: str
    rhs: ca.SX
    parameters: tuple[str, ...]

    @property
    def strict(self) -> bool:
        """Whether equality violates the condition."""
        return self.relation != "<="

    @property
    def margin(self) -> ca.SX:
        """``rhs - lhs`` (``<=``, ``<``) or ``lhs - rhs`` (``>``): positive when it holds."""
        return self.lhs - self.rhs if self.relation == ">" else self.rhs - self.lhs


@dataclass(frozen=True)
class ConditionSet:
    """All conditions of one reading and a compiled CasADi function evaluating them.

    ``function(p)`` returns ``lhs``, ``rhs``, ``margin`` (8 x 1 each), the
    Jacobian of the margins w.r.t. ``p`` (8 x 18) and the auxiliary quantities
    (``xi_z, G_z, xi_psi, G_psi, G_obs``).

    Attributes
    ----------
    reading : str
        The reading of the printed formulas.
    conditions : tuple of Condition
        In the order of :data:`CONDITION_IDS`.
    quantities : dict of str to casadi.SX
        The auxiliary quantities ``xi_z``, ``G_z``, ``xi_psi``, ``G_psi``, ``G_obs``.
    symbols : casadi.SX
        The parameter vector ``p`` (18 x 1), one symbol per name of
        :data:`PARAMETER_NAMES`, in that order.
    function : casadi.Function
        ``p`` -> ``lhs``, ``rhs``, ``margin``, ``jacobian``, ``quantities``.
    """

    reading: str
    conditions: tuple[Condition, ...]
    quantities: dict[str, ca.SX]
    symbols: ca.SX
    function: ca.Function

    def __getitem__(self, condition_id: str) -> Condition:
        for condition in self.conditions:
            if condition.id == condition_id:
                return condition
        raise KeyError(f"unknown condition {condition_id!r}; known: {', '.join(CONDITION_IDS)}")


def _max_abs_sin(low: ca.SX, high: ca.SX) -> ca.SX:
    """``max |sin psi|`` over ``[low, high]`` (1 when the range contains +-pi/2)."""
    contains_pole = ca.logic_or(
        ca.logic_and(low <= math.pi / 2, high >= math.pi / 2),
        ca.logic_and(low <= -math.pi / 2, high >= -math.pi / 2),
    )
    return ca.if_else(contains_pole, 1.0, ca.fmax(ca.fabs(ca.sin(low)), ca.fabs(ca.sin(high))))


@functools.cache
def conditions(reading: Reading = "derived") -> ConditionSet:
    """Build the conditions of Appendix C for one reading.

    Parameters
    ----------
    reading : {"derived", "conservative", "literal"}
        How to read the apparent typos; see the module docstring.

    Returns
    -------
    ConditionSet

    Examples
    --------
    >>> cs = conditions("derived")
    >>> [c.id for c in cs.conditions][:3]
    ['C-1.1', 'C-1.2a', 'C-1.2b']
    >>> cs["C-1.2a"].relation
    '<='
    """
    if reading not in READINGS:
        raise ValueError(f"reading must be one of {', '.join(READINGS)}, got {reading!r}")
    s = {name: ca.SX.sym(name) for name in PARAMETER_NAMES}
    p = ca.vertcat(*s.values())

    # Eq. (C-1.1): xi_z bounds cos(psi) from below, G_z / G_psi are the largest
    # barrier gradients |dB/dx| on the ranges (Eq. 5-2.4).
    xi_z = ca.fmin(ca.cos(s["psi_min"]), ca.cos(s["psi_max"]))
    g_z = ca.fmax(
        2 * s["beta_z"] / (s["z_max"] - s["z_d"]), 2 * s["beta_z"] / (s["z_d"] - s["z_min"])
    )
    g_psi = ca.fmax(
        2 * s["beta_psi"] / (s["psi_max"] - s["psi_d"]),
        2 * s["beta_psi"] / (s["psi_d"] - s["psi_min"]),
    )
    if reading == "literal":
        xi_psi = ca.fmin(ca.sin(s["psi_min"]), ca.sin(s["psi_max"]))
        xi_psi_text = "min{sin psi_min, sin psi_max}"
    else:
        xi_psi = _max_abs_sin(s["psi_min"], s["psi_max"])
        xi_psi_text = "max |sin psi| on [psi_min, psi_max]"
    # Eq. (C-2.1): the largest |dB_obs/dpsi_obs| of Eq. (5-2.6), at psi_obs = 0.
    g_obs = 2 * s["beta_obs"] / s["psi_obs_d"]

    def spread(k: ca.SX, delta: ca.SX, k_name: str) -> tuple[ca.SX, str]:
        """The factor of C-1.2c-f: the ultimate bound on |dB/dx| for one reading."""
        suffix = k_name.removeprefix("k_")
        if reading == "derived":
            return ca.sqrt(TANH_KAPPA * delta / k), f"sqrt(kappa delta_{suffix} / {k_name})"
        if reading == "conservative":
            return ca.sqrt(delta / k), f"sqrt(delta_{suffix} / {k_name})"
        return ca.sqrt(k * delta / k), f"sqrt({k_name} delta_{suffix} / {k_name})"

    r_z, r_z_text = spread(s["k_z"], s["delta_z"], "k_z")
    r_psi, r_psi_text = spread(s["k_psi"], s["delta_psi"], "k_psi")

    def band(side: str, var: str, beta: str, r: ca.SX) -> ca.SX:
        bound = s[f"{var}_{side}"]
        return (bound - s[f"{var}_d"]) ** 2 / (2 * s[beta]) * r

    specs = [
        (
            "C-1.1",
            "bearing range inside (-pi/2, pi/2): the cosine bound xi_z of (C-1.1a) is positive",
            "xi_z = min{cos psi_min, cos psi_max} > 0",
            xi_z,
            ">",
            ca.SX(0),
        ),
        (
            "C-1.2a",
            "forward command (5-2.5a) within the follower's limit v_F",
            "k_z <= (v_F xi_z - v_L) / G_z",
            s["k_z"],
            "<=",
            (s["v_F"] * xi_z - s["v_L"]) / g_z,
        ),
        (
            "C-1.2b",
            "angular command (5-2.5b) within the follower's limit omega_F",
            f"k_psi <= (omega_F z_min - v_L - v_F xi_psi) / (G_psi z_min), xi_psi = {xi_psi_text}",
            s["k_psi"],
            "<=",
            (s["omega_F"] * s["z_min"] - s["v_L"] - s["v_F"] * xi_psi) / (g_psi * s["z_min"]),
        ),
        (
            "C-1.2c",
            "ultimate bound on z stays above z_min",
            f"z_min < z_d - (z_min - z_d)^2 / (2 beta_z) {r_z_text}",
            s["z_min"],
            "<",
            s["z_d"] - band("min", "z", "beta_z", r_z),
        ),
        (
            "C-1.2d",
            "ultimate bound on z stays below z_max",
            f"z_max > z_d + (z_max - z_d)^2 / (2 beta_z) {r_z_text}",
            s["z_max"],
            ">",
            s["z_d"] + band("max", "z", "beta_z", r_z),
        ),
        (
            "C-1.2e",
            "ultimate bound on psi stays above psi_min",
            f"psi_min < psi_d - (psi_min - psi_d)^2 / (2 beta_psi) {r_psi_text}",
            s["psi_min"],
            "<",
            s["psi_d"] - band("min", "psi", "beta_psi", r_psi),
        ),
        (
            "C-1.2f",
            "ultimate bound on psi stays below psi_max",
            f"psi_max > psi_d + (psi_max - psi_d)^2 / (2 beta_psi) {r_psi_text}",
            s["psi_max"],
            ">",
            s["psi_d"] + band("max", "psi", "beta_psi", r_psi),
        ),
        (
            "C-2.1",
            "obstacle-avoidance turn rate (5-2.8b) within omega_F",
            "k_obs <= omega_F / G_obs, G_obs = 2 beta_obs / psi_obs_d",
            s["k_obs"],
            "<=",
            s["omega_F"] / g_obs,
        ),
    ]
    built = []
    for spec in specs:
        condition = Condition(*spec, parameters=())
        used = tuple(n for n in PARAMETER_NAMES if ca.depends_on(condition.margin, s[n]))
        built.append(dataclasses.replace(condition, parameters=used))
    quantities = {"xi_z": xi_z, "G_z": g_z, "xi_psi": xi_psi, "G_psi": g_psi, "G_obs": g_obs}
    margins = ca.vertcat(*(c.margin for c in built))
    function = ca.Function(
        f"appendix_c_{reading}",
        [p],
        [
            ca.vertcat(*(c.lhs for c in built)),
            ca.vertcat(*(c.rhs for c in built)),
            margins,
            ca.jacobian(margins, p),
            ca.vertcat(*quantities.values()),
        ],
        ["p"],
        ["lhs", "rhs", "margin", "jacobian", "quantities"],
    )
    return ConditionSet(reading, tuple(built), quantities, p, function)
