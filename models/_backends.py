"""The two backends of the batched models: NumPy, and loops compiled with numba.

``"numba"`` is the optional extra ``hybridkit[numba]``; its modules are
imported only when asked for, through :func:`compiled`, so a machine without
numba runs everything on ``"numpy"`` and is told what to install otherwise.
The compiled modules, the only ones that import numba, are named
``_compiled.py`` or ``_*_compiled.py``. ``"auto"`` (:func:`resolve_backend`)
is ``"numba"`` where numba is installed and ``"numpy"`` elsewhere.
"""

from __future__ import annotations

import importlib
import importlib.util

__all__ = ["BACKENDS", "BACKEND_CHOICES", "compiled", "numba_installed", "resolve_backend"]

#: The backends a model runs on.
BACKENDS = ("numpy", "numba")
#: What ``backend=`` accepts where the choice may be left to the installation.
BACKEND_CHOICES = ("auto", *BACKENDS)


def numba_installed() -> bool:
    """Whether numba can be imported (without importing it)."""
    return importlib.util.find_spec("numba") is not None


def resolve_backend(backend: str, available: tuple[str, ...] = BACKENDS) -> str:
    """The backend that runs: ``backend`` itself, or for ``"auto"`` ``"numba"`` when
    numba is installed and ``available`` has it, else ``"numpy"``.

    Raises
    ------
    ValueError
        For a name outside :data:`BACKEND_CHOICES`.
    """
    if backend not in BACKEND_CHOICES:
        raise ValueError(f"`backend` must be one of {BACKEND_CHOICES}, got {backend!r}")
    if backend != "auto":
        return backend
    return "numba" if "numba" in available and numba_installed() else "numpy"


def compiled(module: str, name: str):
    """``name`` from the compiled ``module`` (a module path such as
    ``"models.sensing._compiled"``), or an ImportError saying how to install numba."""
    try:
        return getattr(importlib.import_module(module), name)
    except ModuleNotFoundError as error:
        if error.name != "numba":
            raise
        raise ImportError(
            "backend='numba' needs numba: pip install 'hybridkit[numba]' (or pip install numba)"
        ) from error
