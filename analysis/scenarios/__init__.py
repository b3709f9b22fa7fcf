"""The ``hybridkit run`` scenarios, one registry of them, and the contract they keep.

:data:`SCENARIOS` is the explicit list (``_registry.py``): every scenario
module exposes a constructor of its :class:`Scenario` values and nothing
registers itself on import. A scenario returns records and figures; the
command line (:mod:`analysis.cli`) writes them.
"""

from analysis.scenarios._contract import Progress as Progress
from analysis.scenarios._contract import RunOptions as RunOptions
from analysis.scenarios._contract import Scenario as Scenario
from analysis.scenarios._contract import ScenarioResult as ScenarioResult
from analysis.scenarios._contract import Workload as Workload
from analysis.scenarios._registry import SCENARIOS as SCENARIOS
from analysis.scenarios._registry import natural_key as natural_key

__all__ = [
    "SCENARIOS",
    "Progress",
    "RunOptions",
    "Scenario",
    "ScenarioResult",
    "Workload",
    "natural_key",
]
