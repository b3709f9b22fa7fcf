"""Collection of the package modules' doctests: without numba, the compiled modules
(``_compiled.py``, ``_*_compiled.py``, the ones :func:`models._backends.compiled`
imports) are not imported."""

try:
    import numba  # noqa: F401
except ImportError:
    collect_ignore_glob = [
        "models/_*_compiled.py",
        "models/*/_compiled.py",
        "models/*/_*_compiled.py",
    ]
