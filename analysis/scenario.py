"""The contract every ``hybridkit run`` scenario keeps.

A scenario turns :class:`RunOptions` into a :class:`ScenarioResult`; the CLI
prints its table, and :func:`write_metrics` writes ``metrics.json``::

    {"preset": name, "parameters": {...},
     "runs": [{"seed": ..., "outcome": ..., ...}, ...],
     "summary": {...}, "thesis": {...} or null, "figures": [...]}

Per-run records share their keys across scenarios where the quantity exists
(``outcome``, ``time_to_source``, ``path_length``, ``convergence``, ...);
later scenarios add keys, never rename them.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "SCENARIOS",
    "RunOptions",
    "Scenario",
    "ScenarioResult",
    "jsonable",
    "register",
    "write_metrics",
]


@dataclass(frozen=True)
class RunOptions:
    """What the user asked for; ``None`` means the scenario's own default.

    The options of ``hybridkit run``; a scenario ignores those that do not
    apply to it.

    Parameters
    ----------
    out : pathlib.Path
        Output directory of ``metrics.json`` and the figures (created if needed).
    runs : int or None
        Number of runs, >= 1.
    seed : int or None
        Seed of the run-to-run variation.
    model : str or None
        ``"zoh"`` or ``"continuous"`` (see :func:`analysis.seeking_runs.run_preset`).
    engine : str or None
        ``"ensemble"`` or ``"simulate"`` (see :func:`analysis.seeking_runs.run_preset`).
    t_final : float or None
        Horizon of each run [s], > 0.

    Raises
    ------
    ValueError
        If ``runs < 1`` or ``t_final <= 0``.
    """

    out: Path
    runs: int | None = None
    seed: int | None = None
    model: str | None = None
    engine: str | None = None
    t_final: float | None = None

    def __post_init__(self) -> None:
        if self.runs is not None and self.runs < 1:
            raise ValueError(f"runs must be >= 1, got {self.runs}")
        if self.t_final is not None and not self.t_final > 0:
            raise ValueError(f"t_final must be > 0 s, got {self.t_final}")


@dataclass(frozen=True)
class ScenarioResult:
    """Everything a run produced: the metrics.json content, a table, figure paths.

    Parameters
    ----------
    preset : str
        Name of the scenario or preset that ran (``"preset"`` in ``metrics.json``).
    parameters : Mapping[str, Any]
        The parameters the runs used.
    runs : list of dict
        One record per run (``seed``, ``outcome``, ...; see the module docstring).
    summary : Mapping[str, Any]
        Aggregates over the runs.
    table : str
        Aligned text that the command line prints.
    thesis : Mapping[str, Any] or None
        The values the thesis reports for the same configuration; default None
        (none reported).
    figures : list of pathlib.Path
        Paths of the figures written; default empty.
    """

    preset: str
    parameters: Mapping[str, Any]
    runs: list[dict[str, Any]]
    summary: Mapping[str, Any]
    table: str
    thesis: Mapping[str, Any] | None = None
    figures: list[Path] = field(default_factory=list)

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "preset": self.preset,
            "parameters": dict(self.parameters),
            "runs": self.runs,
            "summary": dict(self.summary),
            "thesis": dict(self.thesis) if self.thesis is not None else None,
            "figures": [str(p) for p in self.figures],
        }


@dataclass(frozen=True)
class Scenario:
    """A named, runnable scenario.

    Parameters
    ----------
    name : str
        Name given to ``hybridkit run``, unique in :data:`SCENARIOS`.
    description : str
        One-line description, printed by ``hybridkit list``.
    run : Callable[[RunOptions], ScenarioResult]
        Runs the scenario with the user's options.
    """

    name: str
    description: str
    run: Callable[[RunOptions], ScenarioResult]


SCENARIOS: dict[str, Scenario] = {}


def register(scenario: Scenario) -> Scenario:
    """Add a scenario to :data:`SCENARIOS` (names are unique)."""
    if scenario.name in SCENARIOS:
        raise ValueError(f"scenario {scenario.name!r} is registered twice")
    SCENARIOS[scenario.name] = scenario
    return scenario


def jsonable(value: Any) -> Any:
    """NaN and inf become null (JSON has neither); numpy scalars become Python's.

    Parameters
    ----------
    value : Any
        Converted recursively: mappings become dicts with ``str`` keys; lists,
        tuples and numpy arrays become lists; other values pass unchanged.

    Returns
    -------
    Any
        ``value`` in a form ``json.dumps`` writes as valid JSON.

    Examples
    --------
    >>> jsonable({"d": np.float64(0.5), 1: [np.int64(2), math.nan, np.inf]})
    {'d': 0.5, '1': [2, None, None]}
    """
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [jsonable(v) for v in value]
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def write_metrics(result: ScenarioResult, out: Path) -> Path:
    """Write ``out / "metrics.json"`` (valid JSON: no NaN) and return its path.

    Parameters
    ----------
    result : ScenarioResult
        What the scenario produced; its :meth:`ScenarioResult.to_json_dict`
        content is written, through :func:`jsonable`.
    out : pathlib.Path
        Output directory, created if needed.

    Returns
    -------
    pathlib.Path
        ``out / "metrics.json"``.
    """
    out.mkdir(parents=True, exist_ok=True)
    path = out / "metrics.json"
    path.write_text(json.dumps(jsonable(result.to_json_dict()), indent=2) + "\n")
    return path
