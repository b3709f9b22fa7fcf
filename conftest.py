"""Collection of the package modules' doctests: a module of an optional extra whose
dependency is not installed is not imported."""

import importlib.util

COMPILED = ["models/avoidance/_haf_compiled.py", "models/sensing/_compiled.py"]
collect_ignore = [] if importlib.util.find_spec("numba") else COMPILED
