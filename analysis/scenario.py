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
    """What the user asked for; ``None`` means the scenario's own default."""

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
    """Everything a run produced: the metrics.json content, a table, figure paths."""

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
    """A named, runnable scenario."""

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
    """NaN and inf become null (JSON has neither); numpy scalars become Python's."""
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
    """Write ``out / "metrics.json"`` (valid JSON: no NaN) and return its path."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / "metrics.json"
    path.write_text(json.dumps(jsonable(result.to_json_dict()), indent=2) + "\n")
    return path
