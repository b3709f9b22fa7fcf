"""A preset's runs on the compiled seeker (``run_preset(..., backend="numba")``) against
the NumPy ensemble: the same table to the bit with the kernel's libm reading, the same
table to the chaos's spread with its SIMD reading; and ``"auto"`` without numba."""

import dataclasses
import functools
import sys

import numpy as np
import pytest

from analysis.metrics import ensemble_metrics
from analysis.seeking import resolve_run_backend, run_preset
from models.presets import get_preset


def _table(runs):
    m = ensemble_metrics(runs.runs, runs.source)
    return [(r.outcome, r.time_to_source, r.path_length, r.convergence) for r in m.runs], m


def test_with_libm_the_compiled_preset_gives_the_numpy_table_to_the_bit(monkeypatch):
    pytest.importorskip("numba", reason="the compiled backend is the optional extra")
    import models.seeker
    from models._seeker_kernel import run_kernel

    monkeypatch.setattr(models.seeker, "run_kernel", functools.partial(run_kernel, exact=True))
    preset = dataclasses.replace(get_preset("fig3-7"), t_final=100.0)  # fixed sensor, drive
    compiled, ours = run_preset(preset, backend="numba"), run_preset(preset, backend="numpy")
    assert (compiled.backend, ours.backend) == ("numba", "numpy")
    for (t_a, x_a), (t_b, x_b) in zip(compiled.runs, ours.runs, strict=True):
        np.testing.assert_array_equal(t_a, t_b)
        np.testing.assert_array_equal(x_a, x_b)
    assert _table(compiled)[0] == _table(ours)[0]


def test_the_compiled_preset_gives_the_numpy_characteristics():
    pytest.importorskip("numba", reason="the compiled backend is the optional extra")
    preset = get_preset("fig3-8")  # 10 runs of 300 s, oscillating sensor, ROSbot drive
    (rows_a, a), (rows_b, b) = (
        _table(run_preset(preset)),
        _table(run_preset(preset, backend="numpy")),
    )
    assert [r[0] for r in rows_a] == [r[0] for r in rows_b]  # the same outcomes
    # the loop is chaotic near the source: the runs part after seconds, the means do not
    assert a.time_to_source == pytest.approx(b.time_to_source, rel=0.03)
    assert a.path_length == pytest.approx(b.path_length, rel=0.03)
    assert a.convergence == pytest.approx(b.convergence, abs=0.03)


def test_auto_runs_numpy_without_numba_and_numba_is_refused(monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    preset = dataclasses.replace(get_preset("fig3-8"), n_runs=2, t_final=1.0)
    assert run_preset(preset).backend == "numpy"
    with pytest.raises(ImportError, match=r"pip install 'hybridkit\[numba\]'"):
        run_preset(preset, backend="numba")


def test_numba_is_refused_where_the_ensemble_does_not_run():
    preset = get_preset("fig3-8")
    assert resolve_run_backend(preset, "continuous", "simulate", "auto") == "numpy"
    with pytest.raises(ValueError, match="runs the ZOH model on the ensemble engine"):
        resolve_run_backend(preset, "zoh", "simulate", "numba")
    with pytest.raises(ValueError, match=r"backend must be one of \('auto', 'numpy', 'numba'\)"):
        resolve_run_backend(preset, "zoh", "ensemble", "cuda")
