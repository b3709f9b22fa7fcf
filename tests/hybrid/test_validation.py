"""Bad input gets a clear error naming the argument, before any integration."""

import numpy as np
import pytest

from hybrid import Everywhere, HybridSystem, Inequalities, Nowhere, ZenoGuard, simulate
from tests.hybrid.examples import bouncing_ball, timer


def _never_called(*args):
    raise AssertionError("integration started")


@pytest.mark.parametrize(
    ("x0", "match"),
    [([[1.0], [0.0]], "`x0` must be 1-dimensional"), ([np.nan, 0.0], "must be finite")],
)
def test_bad_initial_state(x0, match):
    with pytest.raises(ValueError, match=match):
        simulate(bouncing_ball(), x0, (0, 1), 1)


@pytest.mark.parametrize(
    ("t_span", "match"),
    [((1.0, 0.0), r"t_end >= t0"), ((0.0, np.inf), "finite"), ((0.0,), r"pair")],
)
def test_bad_t_span(t_span, match):
    with pytest.raises(ValueError, match=match):
        simulate(timer(0.1), [0.0], t_span, 1)


@pytest.mark.parametrize("j_span", [-1, (3, 2), 1.5, (0, 1, 2)])
def test_bad_j_span(j_span):
    with pytest.raises(ValueError, match="`j_span`"):
        simulate(timer(0.1), [0.0], (0, 1), j_span)


def test_flow_map_of_wrong_shape_is_caught_before_integration():
    system = HybridSystem(lambda x: np.ones(3), lambda x: x, Everywhere(), Nowhere())
    match = r"`flow_map` returned shape \(3,\) at t=0.0, j=0, x=\[0.0, 0.0\], for a state"
    with pytest.raises(ValueError, match=match):
        simulate(system, [0.0, 0.0], (0, 1), 1)


def test_jump_map_of_wrong_shape_is_caught():
    system = HybridSystem(
        lambda x: np.ones(1), lambda x: np.zeros(2), Everywhere(), Inequalities(lambda x: x[0])
    )
    with pytest.raises(ValueError, match=r"`jump_map` returned shape \(2,\)"):
        simulate(system, [0.0], (0, 1), 1)


@pytest.mark.parametrize("field", ["flow_set", "jump_set"])
def test_non_callable_set_is_rejected(field):
    kwargs = {
        "flow_map": _never_called,
        "jump_map": _never_called,
        "flow_set": Everywhere(),
        "jump_set": Nowhere(),
    }
    kwargs[field] = 3.0
    with pytest.raises(TypeError, match=f"`{field}` must be a hybrid set"):
        HybridSystem(**kwargs)


def test_non_callable_map_is_rejected():
    with pytest.raises(TypeError, match="`flow_map` must be callable"):
        HybridSystem("f", _never_called, Everywhere(), Nowhere())


def test_map_with_too_many_arguments_is_rejected():
    with pytest.raises(TypeError, match=r"`jump_map` must take \(x\), \(x, t\) or \(x, t, j\)"):
        HybridSystem(_never_called, lambda x, t, j, k: x, Everywhere(), Nowhere())


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"priority": "jumps"}, "`priority` must be 'jump', 'flow' or 'random'"),
        ({"method": "Euler"}, "`method` must be one of"),
        ({"rtol": 0.0}, "`rtol` must be > 0"),
        ({"atol": -1.0}, "`atol` must be >= 0"),
        ({"max_step": -1.0}, "`max_step` must be > 0"),
        ({"event_tol": 0.0}, "`event_tol` must be > 0"),
    ],
)
def test_bad_options(kwargs, match):
    system = HybridSystem(_never_called, _never_called, Everywhere(), Nowhere())
    with pytest.raises(ValueError, match=match):
        simulate(system, [0.0], (0, 1), 1, **kwargs)


def test_bad_zeno_guard():
    with pytest.raises(ValueError, match="`max_jumps` must be an integer >= 1"):
        ZenoGuard(max_jumps=0)


def test_system_must_be_a_hybrid_system():
    with pytest.raises(TypeError, match="`system` must be a HybridSystem"):
        simulate(lambda x: x, [0.0], (0, 1), 1)


def test_duplicate_state_names_are_rejected():
    with pytest.raises(ValueError, match="`state_names` must be distinct"):
        HybridSystem(_never_called, _never_called, Everywhere(), Nowhere(), state_names=("a", "a"))
