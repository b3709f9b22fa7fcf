"""Collection of the package modules' doctests: a module of an optional extra whose
dependency is not installed is not imported."""

try:
    import numba  # noqa: F401
except ImportError:
    collect_ignore = ["models/avoidance/_haf_compiled.py", "models/sensing/_compiled.py"]
