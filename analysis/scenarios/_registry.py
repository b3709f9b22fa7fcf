"""The one list of ``hybridkit run`` scenarios, in the thesis's order."""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from types import MappingProxyType

from analysis.scenarios import avoidance, bouncing_ball, formation, source_seeking
from analysis.scenarios._contract import Scenario

__all__ = ["SCENARIOS", "natural_key"]


def natural_key(name: str) -> tuple:
    """Sort key reading digit runs as numbers, so ``figA-2`` sorts before ``figA-10``.

    Parameters
    ----------
    name : str
        A scenario name.

    Returns
    -------
    tuple
        Alternating text and integer parts.

    Examples
    --------
    >>> sorted(["figA-10", "figA-2", "fig3-8", "fig3-7"], key=natural_key)
    ['fig3-7', 'fig3-8', 'figA-2', 'figA-10']
    """
    return tuple(int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name))


def _index(scenarios: Iterable[Scenario]) -> Mapping[str, Scenario]:
    by_name: dict[str, Scenario] = {}
    for scenario in scenarios:
        if scenario.name in by_name:
            raise ValueError(f"scenario {scenario.name!r} is listed twice")
        by_name[scenario.name] = scenario
    return MappingProxyType({n: by_name[n] for n in sorted(by_name, key=natural_key)})


#: Every scenario by name, in natural order (the thesis's: Chapter 3 before
#: Chapter 4 and Appendix A, ``figA-2`` before ``figA-10``). A new scenario
#: module is added here.
SCENARIOS: Mapping[str, Scenario] = _index(
    [
        *source_seeking.scenarios(),
        *avoidance.scenarios(),
        *formation.scenarios(),
        bouncing_ball.scenario(),
    ]
)
