"""Solver invariants for random linear flows and affine jumps (hypothesis)."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hybrid import HybridSystem, Inequalities, simulate
from tests.hybrid.oracles import check_hybrid_time_domain, check_solution

entries = st.floats(-1.0, 1.0, allow_nan=False)


def _system(a, drift, m, b):
    A, M = np.array(a).reshape(2, 2), np.array(m).reshape(2, 2)
    c = np.array([1.0 + abs(drift), drift])  # x0 always increases
    return HybridSystem(
        flow_map=lambda x: np.array([c[0] + 0.1 * abs(A[0] @ x), c[1] + A[1] @ x]),
        # the jump lands x0 in [-1, 0] (inside C, outside D); x1 is an affine map
        jump_map=lambda x: np.array([-0.5 + 0.5 * np.tanh(M[0] @ x + b), M[1] @ x + b]),
        flow_set=Inequalities(lambda x: 1.0 - x[0]),
        jump_set=Inequalities(lambda x: x[0] - 1.0),
    )


#: The arguments of `_system` and an initial state, drawn by hypothesis.
LINEAR_SYSTEMS = {
    "a": st.lists(entries, min_size=4, max_size=4),
    "drift": entries,
    "m": st.lists(entries, min_size=4, max_size=4),
    "b": entries,
    "x0": st.tuples(st.floats(-1.0, 0.9), st.floats(-1.0, 1.0)),
}


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(**LINEAR_SYSTEMS, priority=st.sampled_from(["jump", "flow"]))
def test_random_linear_hybrid_systems_satisfy_the_domain_and_solution_oracles(
    a, drift, m, b, x0, priority
):
    system = _system(a, drift, m, b)
    arc = simulate(system, list(x0), (0.0, 3.0), 20, priority=priority, rtol=1e-9, atol=1e-12)
    assert np.all(np.diff(arc.t) >= 0)
    dj = np.diff(arc.j)
    assert set(np.unique(dj)) <= {0, 1}
    assert arc.n_jumps == len(arc.jump_times) >= 1
    check_hybrid_time_domain(arc, system, priority=priority)
    check_solution(arc, system, flow_rtol=1e-3)
    # every pre-jump point is in D (on the stop side: margin >= 0, exactly)
    for i in arc.jump_indices:
        assert system.jump_set.margin(arc.x[i]) >= 0.0 or priority == "flow"
        assert system.jump_set.contains(arc.x[i])


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(**LINEAR_SYSTEMS, held=st.floats(-1e3, 1e3), position=st.integers(0, 2))
def test_a_held_component_changes_no_bit_of_the_others(a, drift, m, b, x0, held, position):
    """A component declared in ``discrete_states`` (constant in flows, counted by the
    jumps), wherever it sits, leaves the arc of the others as it is without it."""
    bare = _system(a, drift, m, b)
    others = [k for k in range(3) if k != position]

    def flow(x):
        rate = np.zeros(3)
        rate[others] = bare.flow_map(x[others])
        return rate

    def jump(x):
        after = np.array(x)
        after[others] = bare.jump_map(x[others])
        after[position] += 1.0
        return after

    padded = HybridSystem(
        flow,
        jump,
        Inequalities(lambda x: bare.flow_set.margin(x[others])),
        Inequalities(lambda x: bare.jump_set.margin(x[others])),
        discrete_states=[position],
    )
    z0 = np.insert(np.array(x0), position, held)
    alone = simulate(bare, list(x0), (0.0, 3.0), 20)
    arc = simulate(padded, z0, (0.0, 3.0), 20)
    np.testing.assert_array_equal(arc.t, alone.t)
    np.testing.assert_array_equal(arc.x[:, others], alone.x)
    # the count is added one jump at a time: equal to held + j up to rounding of the sums
    np.testing.assert_allclose(arc.x[:, position], held + arc.j, rtol=1e-13, atol=1e-13)
