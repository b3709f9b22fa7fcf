"""simulate's options beyond the defaults: random priority, Jacobians for implicit methods,
and the one place that reads scipy's Runge-Kutta internals."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate

from hybrid import Everywhere, HybridSystem, Inequalities, Nowhere, simulate
from hybrid._steppers import _rk_offset_interpolant


def _overlap() -> HybridSystem:
    """x' = 1 on C = [0, 2], reset to 0 on D = [1, 2]: C ∩ D = [1, 2]."""
    return HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Inequalities(lambda x: np.array([x[0], 2.0 - x[0]])),
        Inequalities(lambda x: np.array([x[0] - 1.0, 2.0 - x[0]])),
    )


def test_random_priority_flips_a_fair_coin_at_each_entry_into_c_and_d():
    """Each flow lasts 1 s (jump chosen on entering D) or 2 s (flow chosen, then the
    jump at C's exit boundary, in D): over 400 flows the share of 1 s flows is 1/2
    within four standard deviations (0.1)."""
    arc = simulate(_overlap(), [0.0], (0.0, 1e4), 400, priority="random", rng=7)
    lengths = arc.flow_lengths[:-1]
    assert np.all(np.isclose(lengths, 1.0, atol=1e-9) | np.isclose(lengths, 2.0, atol=1e-9))
    share = np.mean(np.isclose(lengths, 1.0, atol=1e-9))
    assert abs(share - 0.5) < 4 * np.sqrt(0.25 / lengths.size)


def test_random_priority_is_determined_by_its_seed():
    runs = [
        simulate(_overlap(), [0.0], (0.0, 60.0), 100, priority="random", rng=s) for s in (3, 3, 4)
    ]
    np.testing.assert_array_equal(runs[0].jump_times, runs[1].jump_times)
    assert not np.array_equal(runs[0].jump_times, runs[2].jump_times)
    generator = np.random.default_rng(3)
    again = simulate(_overlap(), [0.0], (0.0, 60.0), 100, priority="random", rng=generator)
    np.testing.assert_array_equal(again.jump_times, runs[0].jump_times)


def test_random_priority_without_rng_uses_the_default_seed_0():
    """Regression: ``rng=None`` drew a fresh seed from the operating system, so two runs
    of the same call differed; the documented default is seed 0."""
    runs = [simulate(_overlap(), [0.0], (0.0, 60.0), 100, priority="random") for _ in range(3)]
    seeded = simulate(_overlap(), [0.0], (0.0, 60.0), 100, priority="random", rng=0)
    for run in runs:
        np.testing.assert_array_equal(run.jump_times, seeded.jump_times)


def test_rng_without_random_priority_is_refused():
    with pytest.raises(ValueError, match="`rng` is used only with priority='random'"):
        simulate(_overlap(), [0.0], (0.0, 1.0), 3, rng=1)


def _stiff(jac=None):
    a = np.array([[-1000.0, 1.0], [0.0, -0.5]])
    return a, HybridSystem(lambda x: a @ x, lambda x: x, Everywhere(), Nowhere())


@pytest.mark.parametrize("method", ["Radau", "BDF", "LSODA"])
def test_a_jacobian_is_passed_to_implicit_methods_and_changes_nothing_but_the_work(method):
    a, system = _stiff()
    calls = []

    def jac(x):
        calls.append(1)
        return a

    exact = scipy.linalg.expm(a * 2.0) @ np.array([1.0, 1.0])
    for option in (None, a, jac):
        arc = simulate(system, [1.0, 1.0], (0.0, 2.0), 0, method=method, jac=option, rtol=1e-8)
        np.testing.assert_allclose(arc.x_final, exact, rtol=1e-5, atol=1e-9)
    assert calls


def test_a_jacobian_of_the_wrong_shape_is_refused():
    _, system = _stiff()
    with pytest.raises(ValueError, match=r"`jac` must have shape \(2, 2\)"):
        simulate(system, [1.0, 1.0], (0.0, 1.0), 0, method="Radau", jac=np.eye(3))


@pytest.mark.parametrize("method", ["RK23", "RK45"])
def test_the_rk_interpolant_in_local_time_equals_scipys_dense_output(method):
    """The internals read for the local-time interpolant are those of the installed
    scipy: the two agree to rounding across the step (DOP853 and the implicit methods
    use ``dense_output()`` itself)."""
    solver = getattr(scipy.integrate, method)(
        lambda t, y: np.array([y[1], -y[0]]), 0.3, [1.0, 0.0], 10.0
    )
    solver.step()
    solver.step()
    local = _rk_offset_interpolant(solver)
    assert local is not None
    dense = solver.dense_output()
    for s in np.linspace(0.0, solver.t - solver.t_old, 7):
        np.testing.assert_allclose(local(s), dense(solver.t_old + s), rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("method", ["Radau", "BDF"])
def test_a_sparsity_pattern_gives_the_same_solution_with_fewer_rate_evaluations(method):
    """A chain of 30 decoupled stiff scalar ODEs: with the diagonal pattern the implicit
    methods estimate the Jacobian from one grouped difference instead of 30."""
    rates = -np.linspace(10.0, 1000.0, 30)
    calls = []

    def flow(x):
        calls.append(1)
        return rates * x

    system = HybridSystem(flow, lambda x: x, Everywhere(), Nowhere())
    runs = {}
    for pattern in (None, np.eye(30)):
        calls.clear()
        arc = simulate(system, np.ones(30), (0.0, 0.5), 0, method=method, jac_sparsity=pattern,
                       rtol=1e-8, atol=1e-12)  # fmt: skip
        runs[pattern is None] = (arc.x_final, len(calls))
    np.testing.assert_allclose(runs[False][0], np.exp(rates * 0.5), rtol=1e-5, atol=1e-12)
    np.testing.assert_allclose(runs[False][0], runs[True][0], rtol=1e-5, atol=1e-12)
    assert runs[False][1] < runs[True][1]


def test_a_sparsity_pattern_needs_an_implicit_method_and_the_state_size():
    system = HybridSystem(lambda x: -x, lambda x: x, Everywhere(), Nowhere())
    with pytest.raises(ValueError, match="`jac_sparsity` is used by the methods 'Radau' and 'BDF'"):
        simulate(system, [1.0, 1.0], (0.0, 1.0), 0, jac_sparsity=np.eye(2))
    with pytest.raises(ValueError, match=r"`jac_sparsity` must have shape \(2, 2\)"):
        simulate(system, [1.0, 1.0], (0.0, 1.0), 0, method="BDF", jac_sparsity=np.eye(3))
