"""Evaluate the conditions of Appendix C for one parameter set."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from analysis.gains._conditions import CONDITION_IDS, Reading, conditions
from analysis.gains._numeric import SEARCH_GRID, evaluate, runs
from analysis.gains._parameters import PARAMETER_NAMES, GainParameters

__all__ = ["TUNABLE", "ConditionResult", "Fix", "GainReport", "check"]

#: Parameters a fix may propose to change (all positive, so searched on a log grid).
TUNABLE = (
    "k_z",
    "k_psi",
    "delta_z",
    "delta_psi",
    "beta_z",
    "beta_psi",
    "k_obs",
    "beta_obs",
    "psi_obs_d",
    "z_min",
    "z_max",
    "v_F",
    "omega_F",
    "v_L",
)

# Auxiliary quantities reported with the condition that defines them.
_SHOWN = {"C-1.1": ("xi_z", "G_z", "xi_psi", "G_psi"), "C-2.1": ("G_obs",)}


@dataclass(frozen=True)
class Fix:
    """A change of one parameter, others fixed, that makes one failing condition hold.

    The new value must satisfy ``value RELATION required``.

    Attributes
    ----------
    parameter : str
        Name of the parameter to change (one of :data:`TUNABLE`).
    current : float
        Its value in the parameter set checked.
    required : float
        The nearest value at which the condition holds (its boundary).
    relation : {">", ">=", "<", "<="}
        How the new value compares with ``required``: strict when the
        condition is strict, ``>``/``>=`` when the value must rise.
    """

    parameter: str
    current: float
    required: float
    relation: str

    @property
    def change(self) -> float:
        """``required - current``."""
        return self.required - self.current

    def __str__(self) -> str:
        verb = "raise" if self.required > self.current else "lower"
        ratio = self.change / self.current if self.current else None
        rel = (
            ""
            if ratio is None
            else f" ({ratio:+.1%})"
            if abs(ratio) < 10
            else f" (x{self.required / self.current:.3g})"
        )
        return (
            f"{verb} {self.parameter} from {self.current:.6g} to {self.relation} "
            f"{self.required:.6g}{rel}"
        )


@dataclass(frozen=True)
class ConditionResult:
    """One condition evaluated: two sides, margin, verdict, sensitivities, fixes.

    ``holds`` is ``None`` exactly when ``degenerate`` gives the reason; then
    ``lhs``/``rhs``/``margin`` are ``None`` when the condition is not
    applicable (C-2.1 without obstacle parameters) and never NaN.
    ``gradient`` maps each parameter the margin depends on to d(margin)/d(parameter).

    Attributes
    ----------
    id : str
        The thesis label, e.g. ``"C-1.2a"``.
    description : str
        What the inequality guarantees.
    formula : str
        The inequality in plain text, as implemented for the reading checked.
    relation : {"<=", "<", ">"}
        How ``lhs`` and ``rhs`` compare when the condition holds.
    lhs, rhs : float or None
        The two sides, evaluated.
    margin : float or None
        Positive when the condition holds.
    holds : bool or None
        The verdict; None when degenerate.
    degenerate : str or None
        Why no verdict is possible (or why the condition does not apply).
    applicable : bool
        False for C-2.1 when the set has no obstacle parameters.
    gradient : Mapping[str, float]
        d(margin)/d(parameter) per parameter the margin depends on.
    fixes : tuple of Fix
        For a failing condition, the single-parameter changes that make it hold.
    quantities : Mapping[str, float]
        Auxiliary quantities defined with this condition: ``xi_z``, ``G_z``,
        ``xi_psi``, ``G_psi`` with C-1.1 and ``G_obs`` with C-2.1; empty otherwise.
    """

    id: str
    description: str
    formula: str
    relation: str
    lhs: float | None
    rhs: float | None
    margin: float | None
    holds: bool | None
    degenerate: str | None
    applicable: bool
    gradient: Mapping[str, float]
    fixes: tuple[Fix, ...]
    quantities: Mapping[str, float]

    def to_dict(self) -> dict:
        """JSON-ready mapping (no NaN: absent numbers are ``None``)."""
        out = {
            "lhs": self.lhs,
            "rhs": self.rhs,
            "margin": self.margin,
            "holds": self.holds,
            "relation": self.relation,
            "formula": self.formula,
            "description": self.description,
        }
        if self.degenerate is not None:
            out["degenerate"] = self.degenerate
        if self.quantities:
            out["quantities"] = dict(self.quantities)
        if self.fixes:
            out["fixes"] = [
                {
                    "parameter": f.parameter,
                    "current": f.current,
                    "required": f.required,
                    "relation": f.relation,
                }
                for f in self.fixes
            ]
        return out


@dataclass(frozen=True)
class GainReport:
    """Every condition of Appendix C for one parameter set and reading.

    Made by :func:`check`; ``report["C-1.2a"]`` looks a condition up by id.

    Attributes
    ----------
    parameters : GainParameters
        The parameter set checked.
    reading : str
        The reading of the printed formulas (see :func:`conditions`).
    results : tuple of ConditionResult
        One per condition, in the order of :data:`CONDITION_IDS`.
    """

    parameters: GainParameters
    reading: str
    results: tuple[ConditionResult, ...]

    def __getitem__(self, condition_id: str) -> ConditionResult:
        for result in self.results:
            if result.id == condition_id:
                return result
        raise KeyError(f"unknown condition {condition_id!r}; known: {', '.join(CONDITION_IDS)}")

    @property
    def failing(self) -> tuple[str, ...]:
        """Ids of the conditions that do not hold (degenerate ones excluded)."""
        return tuple(r.id for r in self.results if r.holds is False)

    @property
    def degenerate(self) -> tuple[str, ...]:
        """Ids of the applicable conditions that are degenerate."""
        return tuple(r.id for r in self.results if r.applicable and r.holds is None)

    @property
    def all_hold(self) -> bool:
        """Every applicable condition holds (none fails, none is degenerate)."""
        return all(r.holds for r in self.results if r.applicable)

    def to_dict(self) -> dict[str, dict]:
        """Mapping condition id -> :meth:`ConditionResult.to_dict`."""
        return {r.id: r.to_dict() for r in self.results}


def _finite_or_none(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _fixes(params: GainParameters, condition_id: str, reading: str) -> tuple[Fix, ...]:
    condition = conditions(reading)[condition_id]
    found = []
    for name in (n for n in TUNABLE if n in condition.parameters):
        current = getattr(params, name)
        best = None
        for run in runs(params, name, SEARCH_GRID, reading, [condition_id]):
            for edge in (run.lower, run.upper):
                if edge is not None and (best is None or abs(edge - current) < abs(best - current)):
                    best = edge
        if best is not None:
            up = best > current
            relation = (">" if up else "<") if condition.strict else (">=" if up else "<=")
            found.append(Fix(name, current, best, relation))
    return tuple(found)


def check(params: GainParameters, *, reading: Reading = "derived") -> GainReport:
    """Evaluate every condition of Appendix C (Eq. C-1.1 to C-2.1).

    Parameters
    ----------
    params : GainParameters
        Shape, gains and limits.
    reading : {"derived", "conservative", "literal"}, keyword-only
        How to read the misprinted formulas (see :func:`conditions`).

    Returns
    -------
    GainReport
        ``lhs``, ``rhs``, ``margin`` (positive when it holds) and ``holds`` per
        condition; for a failing one, the single-parameter changes that fix it.

    Examples
    --------
    >>> from analysis.gains import load_parameters
    >>> report = check(load_parameters("tableC-1"))
    >>> report["C-1.2a"].holds, round(report["C-1.2a"].rhs, 6)
    (True, 0.01473)
    >>> report["C-2.1"].degenerate
    'not applicable: no obstacle parameters (k_obs, beta_obs, psi_obs_d)'
    """
    cs = conditions(reading)
    ev = evaluate([params], reading)
    quantities = {name: float(values[0]) for name, values in ev.quantities.items()}
    results = []
    for i, condition in enumerate(cs.conditions):
        reason = ev.degenerate[0, i] or None
        applicable = not (condition.id == "C-2.1" and not params.has_obstacle)
        holds = None if reason else bool(ev.holds[0, i])
        results.append(
            ConditionResult(
                id=condition.id,
                description=condition.description,
                formula=condition.formula,
                relation=condition.relation,
                lhs=_finite_or_none(ev.lhs[0, i]) if applicable else None,
                rhs=_finite_or_none(ev.rhs[0, i]) if applicable else None,
                margin=_finite_or_none(ev.margin[0, i]) if applicable else None,
                holds=holds,
                degenerate=reason,
                applicable=applicable,
                gradient={
                    n: float(ev.jacobian[0, i, PARAMETER_NAMES.index(n)])
                    for n in condition.parameters
                }
                if applicable
                else {},
                fixes=_fixes(params, condition.id, reading) if holds is False else (),
                quantities={n: quantities[n] for n in _SHOWN.get(condition.id, ())}
                if applicable
                else {},
            )
        )
    return GainReport(params, reading, tuple(results))
