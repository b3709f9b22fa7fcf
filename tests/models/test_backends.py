"""``models._backends.compiled``: the compiled modules are imported on request, and a
machine without numba is told what to install."""

import sys

import pytest

from models._backends import compiled

COMPILED = [
    ("models.sensing._compiled", "group_ends"),
    ("models.sensing._tracking_compiled", "tracked_memory"),
    ("models.avoidance._haf_compiled", "mode_and_signal"),
    ("models.avoidance._haf_compiled", "sensed_mode_signal_function"),
    ("models._seeker_compiled", "advance"),
]


@pytest.mark.parametrize(("module", "name"), COMPILED)
def test_without_numba_the_error_says_how_to_install_it(monkeypatch, module, name):
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    monkeypatch.delitem(sys.modules, module, raising=False)
    with pytest.raises(ImportError, match=r"needs numba: pip install 'hybridkit\[numba\]'"):
        compiled(module, name)


@pytest.mark.parametrize(("module", "name"), COMPILED)
def test_with_numba_the_function_is_returned(module, name):
    pytest.importorskip("numba", reason="the compiled backend is the optional extra")
    assert callable(compiled(module, name))


def test_another_missing_module_is_not_reported_as_numba():
    with pytest.raises(ModuleNotFoundError, match="no_such_module"):
        compiled("models.no_such_module", "f")


def test_auto_is_numba_where_installed_and_the_model_has_it(monkeypatch):
    from models.backends import resolve_backend

    monkeypatch.setitem(sys.modules, "numba", object())  # imported: installed
    assert resolve_backend("auto") == "numba"
    assert resolve_backend("auto", ("numpy",)) == "numpy"
    assert resolve_backend("numpy") == "numpy"
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    assert resolve_backend("auto") == "numpy"
    with pytest.raises(ImportError, match=r"needs numba: pip install 'hybridkit\[numba\]'"):
        resolve_backend("numba")


def test_an_unknown_backend_is_refused_naming_the_choices():
    from models.backends import resolve_backend

    with pytest.raises(ValueError, match=r"must be one of \('auto', 'numpy', 'numba'\), got 'gpu'"):
        resolve_backend("gpu")
