"""The ``hybridkit run`` scenarios, one registry of them, and the contract they keep.

:data:`SCENARIOS` is the explicit list (``_registry.py``): every scenario
module exposes a constructor of its :class:`Scenario` values and nothing
registers itself on import. A scenario returns records and figures; the
command line (:mod:`analysis.cli`) writes them. Every scenario of Chapters
3-5 runs under a reading profile (:class:`ReadingProfile`: ``printed`` or
``calibrated``, the default, or a user's TOML file; ``RunOptions.reading``).
"""

from analysis.scenarios._contract import Progress as Progress
from analysis.scenarios._contract import RunOptions as RunOptions
from analysis.scenarios._contract import Scenario as Scenario
from analysis.scenarios._contract import ScenarioResult as ScenarioResult
from analysis.scenarios._contract import Workload as Workload
from analysis.scenarios._reading import DEFAULT_READING as DEFAULT_READING
from analysis.scenarios._reading import READINGS as READINGS
from analysis.scenarios._reading import ReadingProfile as ReadingProfile
from analysis.scenarios._reading import load_reading as load_reading
from analysis.scenarios._reading import reading_from_toml as reading_from_toml
from analysis.scenarios._reading import shipped_reading as shipped_reading
from analysis.scenarios._registry import SCENARIOS as SCENARIOS
from analysis.scenarios._registry import natural_key as natural_key

__all__ = [
    "DEFAULT_READING",
    "READINGS",
    "SCENARIOS",
    "Progress",
    "ReadingProfile",
    "RunOptions",
    "Scenario",
    "ScenarioResult",
    "Workload",
    "load_reading",
    "natural_key",
    "reading_from_toml",
    "shipped_reading",
]
