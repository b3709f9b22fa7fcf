"""Algorithm 1: every branch, the automaton's jumps against the law, switches on the guards."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybrid import simulate
from models.avoidance import (
    MODE_NAMES,
    HafParameters,
    ModeInputs,
    haf_automaton,
    haf_signal,
    mode_update,
    ratio_costs,
    ratio_margin,
)

PARAMS = HafParameters(kappa=3.0, mu=2.5, lam=0.5)  # mu - lambda = 2
IN, OUT = 4.0, 16.0  # z: within kappa = 3 (sqrt 4 = 2) and beyond it (sqrt 16 = 4)


def _inputs(z=IN, in1=True, in2=True, c1=1.0, c2=1.0, z1=1.0, z2=1.0):
    """The law's inputs; membership of O_q by the signed distance, d_q = 0 outside O_q."""
    return ModeInputs(
        z=z,
        z1=z1 if in1 else 0.0,
        z2=z2 if in2 else 0.0,
        signed1=0.5 if in1 else -0.5,
        signed2=0.5 if in2 else -0.5,
        c1=c1 if in1 else np.inf,
        c2=c2 if in2 else np.inf,
    )


# (branch of Algorithm 1, q, inputs, q+)
TABLE = [
    ("beyond kappa", 0, _inputs(z=OUT), 0),
    ("beyond kappa", 1, _inputs(z=OUT), 0),
    ("beyond kappa", 2, _inputs(z=OUT, in1=False), 0),
    ("r not in O1", 0, _inputs(in1=False), 2),
    ("r not in O1", 1, _inputs(in1=False), 2),
    ("r not in O1", 2, _inputs(in1=False), 2),
    ("r not in O1 nor O2 (box)", 1, _inputs(in1=False, in2=False), 2),
    ("r not in O2", 0, _inputs(in2=False), 1),
    ("r not in O2", 1, _inputs(in2=False), 1),
    ("r not in O2", 2, _inputs(in2=False), 1),
    ("q=1, J1 >= (mu-lambda) J2", 1, _inputs(c1=2.0, c2=1.0), 2),
    ("q=1, J1 < (mu-lambda) J2", 1, _inputs(c1=1.99, c2=1.0), 1),
    ("q=2, J2 >= (mu-lambda) J1", 2, _inputs(c1=1.0, c2=2.0), 1),
    ("q=2, J2 < (mu-lambda) J1", 2, _inputs(c1=1.0, c2=1.99), 2),
    ("q=2, J1 large does not matter", 2, _inputs(c1=50.0, c2=1.0), 2),
    ("q=0, z1 > z2", 0, _inputs(z1=1.5, z2=1.0), 1),
    ("q=0, z1 < z2", 0, _inputs(z1=1.0, z2=1.5), 2),
    ("q=0, z1 = z2", 0, _inputs(z1=1.0, z2=1.0), 2),
    ("on kappa counts as within", 0, _inputs(z=9.0, z1=1.5), 1),
]


@pytest.mark.parametrize(
    ("q", "inputs", "expected"), [row[1:] for row in TABLE], ids=[row[0] for row in TABLE]
)
def test_every_branch_of_algorithm_1(q, inputs, expected):
    assert int(mode_update(q, inputs, PARAMS)) == expected


def test_the_law_is_batched():
    qs = np.array([row[1] for row in TABLE])
    batch = ModeInputs(*(np.array([row[2][k] for row in TABLE]) for k in range(7)))
    np.testing.assert_array_equal(mode_update(qs, batch, PARAMS), [row[3] for row in TABLE])


def _law_in_state():
    """An automaton whose state *is* the law's inputs (they do not flow)."""
    still = [lambda x, t: np.zeros(7)] * 3
    return haf_automaton(still, lambda x, t: ModeInputs(*x), PARAMS)


@pytest.mark.parametrize(
    ("q", "inputs", "expected"), [row[1:] for row in TABLE], ids=[row[0] for row in TABLE]
)
def test_the_automaton_jumps_exactly_where_the_law_changes_q(q, inputs, expected):
    system = _law_in_state().system
    x = np.array([*inputs, q], dtype=float)
    assert system.D.contains(x) == (expected != q)
    if expected != q:
        assert system.g(x, 0.0, 0)[-1] == expected


finite = st.floats(0.0, 3.0)


@settings(max_examples=300, deadline=None)
@given(
    st.integers(0, 2),
    st.floats(0.0, 20.0),
    st.booleans(),
    st.booleans(),
    finite,
    finite,
    st.floats(1.0, 10.0),
    st.floats(1.0, 10.0),
)
def test_automaton_and_law_agree_on_random_inputs(q, z, in1, in2, z1, z2, c1, c2):
    inputs = _inputs(z=z, in1=in1, in2=in2, c1=c1, c2=c2, z1=z1 + 0.01, z2=z2 + 0.01)
    expected = int(mode_update(q, inputs, PARAMS))
    system = _law_in_state().system
    x = np.array([*inputs, q], dtype=float)
    ratio = c1 / c2 if q == 1 else c2 / c1
    if abs(np.sqrt(z) - 3.0) < 1e-9 or abs(ratio - 2.0) < 1e-9 or abs(z1 - z2) < 1e-9:
        return  # on a guard's boundary the closed guard and the strict test may differ
    assert system.D.contains(x) == (expected != q)
    if expected != q:
        assert system.g(x, 0.0, 0)[-1] == expected


def _line_automaton(params, inputs):
    """x = (s,): s' = +1 in modes 0 and 1, -1 in mode 2."""
    flows = [lambda x, t: np.ones(1), lambda x, t: np.ones(1), lambda x, t: -np.ones(1)]
    return haf_automaton(flows, inputs, params, state_names=("s",))


def test_switches_at_the_perimeter_from_both_sides():
    # a point at speed 1 along a chord at height 1: enters sqrt(z) = 3 at s = -sqrt 8 ...
    law = lambda x, t: _inputs(z=x[0] ** 2 + 1.0, z1=1.5)  # noqa: E731 - the test's layout
    haf = _line_automaton(PARAMS, law)
    arc = simulate(haf.system, haf.initial_state("0", [-4.0]), (0.0, 8.0), 10, max_step=0.05)
    assert haf.mode_sequence(arc) == ("0", "1", "0")
    # ... and leaves it at s = +sqrt 8
    np.testing.assert_allclose(arc.jump_times, 4.0 + np.array([-1, 1]) * np.sqrt(8), atol=1e-9)
    before, after = arc.x[arc.jump_indices, 0], arc.x[arc.jump_indices + 1, 0]
    assert before[0] ** 2 + 1 <= 9.0 and before[1] ** 2 + 1 > 9.0  # on the guard's side
    np.testing.assert_array_equal(before, after)  # the switch resets nothing


def test_switches_at_the_ratio_boundary_both_ways():
    # c1 = e^s, c2 = e^-s: mode 1 (s rising) leaves at 2 s = log 2, mode 2 (s falling)
    # at -2 s = log 2; so s bounces between +-log(2)/2, crossing in log 2 between switches
    law = lambda x, t: _inputs(c1=np.exp(x[0]), c2=np.exp(-x[0]))  # noqa: E731
    haf = _line_automaton(PARAMS, law)
    arc = simulate(haf.system, haf.initial_state("1", [0.0]), (0.0, 3.0), 10)
    half = np.log(2.0) / 2
    assert haf.mode_sequence(arc)[:4] == ("1", "2", "1", "2")
    np.testing.assert_allclose(
        arc.jump_times, half + np.log(2.0) * np.arange(len(arc.jump_times)), atol=1e-9
    )
    np.testing.assert_allclose(np.abs(arc.x[arc.jump_indices, 0]), half, atol=1e-9)


def test_positive_costs_keep_the_ratio_test_meaningful_where_the_printed_costs_are_negative():
    # near the source J > 0 and the printed costs -J + B are negative where B < J: there
    # both "c1 >= 2 c2" and "c2 >= 2 c1" hold (for c1 = c2 = -0.9, -0.9 >= -1.8), so the
    # hysteresis turns into chattering between modes 1 and 2
    positive = HafParameters(kappa=3.0, mu=2.5, lam=0.5)
    printed = HafParameters(kappa=3.0, mu=2.5, lam=0.5, ratio_costs="printed")
    J, clear = 0.9, 0.8  # both modes beyond the barrier's range rho = 0.75
    c1, c2 = ratio_costs(J, clear, clear, printed)
    assert c1 < 0 and ratio_margin(c1, c2, printed) >= 0 and ratio_margin(c2, c1, printed) >= 0
    inputs = _inputs(c1=c1, c2=c2)
    assert int(mode_update(1, inputs, printed)) == 2 and int(mode_update(2, inputs, printed)) == 1
    # the positive costs |J| + 1 + B >= 1: at most one of the two tests can hold (mu - lambda > 1)
    c1, c2 = ratio_costs(J, clear, clear, positive)
    assert c1 >= 1 and ratio_margin(c1, c2, positive) < 0 and ratio_margin(c2, c1, positive) < 0
    inputs = _inputs(c1=c1, c2=c2)
    assert int(mode_update(1, inputs, positive)) == 1 and int(mode_update(2, inputs, positive)) == 2
    # where J <= 0 (all of the thesis's perimeter) the positive costs are -J + B + 1
    for J in (-17.0, -0.5, 0.0):
        got = np.array(ratio_costs(J, 0.3, 0.5, positive))
        want = np.array(ratio_costs(J, 0.3, 0.5, printed)) + 1.0
        np.testing.assert_allclose(got, want, rtol=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mu": 1.0, "lam": 0.1}, "`mu` must be > 1, got 1.0"),
        ({"mu": -3.0, "lam": 0.1}, "`mu` must be > 0, got -3.0"),
        ({"mu": 2.0, "lam": 0.0}, r"`lam` must be in \(0, mu - 1\) = \(0, 1.0\), got 0.0"),
        ({"mu": 2.0, "lam": 1.0}, r"`lam` must be in \(0, mu - 1\) = \(0, 1.0\), got 1.0"),
        ({"mu": 2.0, "lam": 0.5, "kappa": 0.0}, "`kappa` must be > 0, got 0.0"),
        ({"mu": 2.0, "lam": 0.5, "rho": -1.0}, "`rho` must be > 0, got -1.0"),
        ({"mu": 2.0, "lam": 0.5, "h": -0.1}, "`h` must be >= 0, got -0.1"),
        ({"mu": 2.0, "lam": 0.5, "phi_samples": 0}, "`phi_samples` must be an integer >= 1"),
        ({"mu": 2.0, "lam": 0.5, "ratio_costs": "raw"}, "`ratio_costs` must be one of"),
        ({"mu": 2.0, "lam": 0.5, "evaluate_at": "bumper"}, "`evaluate_at` must be one of"),
        ({"mu": 2.0, "lam": 0.5, "sensor_fraction": 1.5}, "`sensor_fraction` must be in"),
    ],
)
def test_bad_parameters_raise_clear_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        HafParameters(**{"kappa": 3.0, **kwargs})


def test_automaton_needs_three_flows():
    with pytest.raises(ValueError, match="`flows` must give modes 0, 1 and 2, got 2"):
        haf_automaton([lambda x, t: x] * 2, lambda x, t: _inputs(), PARAMS)
    assert MODE_NAMES == ("0", "1", "2")


@settings(max_examples=300, deadline=None)
@given(
    J=st.floats(-1e3, -0.545),
    rho=st.sampled_from([0.75, 1.25]),
    d1=st.floats(1e-300, 1.25),
    d2=st.floats(1e-300, 10.0),
    costs=st.sampled_from(["positive", "printed"]),
)
def test_the_ratio_test_cannot_fire_at_the_thesis_mu_within_the_perimeter(J, rho, d1, d2, costs):
    # within kappa of (3, 3) the field of Eq. 3-1.5 is J <= 1 - (sqrt 18 - 3)^2 = -0.545;
    # with both d_q > 0 (the robot in O_1 n O_2) the costs' ratio stays below
    # 1 + (1 + 1/|J|) rho^2 log(rho / d) < 1e4 for d >= 1e-300 (below about 1e-308,
    # rho / d overflows and the barrier is infinite: a robot within 1e-154 m of a cut)
    params = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5, rho=rho, ratio_costs=costs)
    c1, c2 = ratio_costs(J, d1, d2, params)
    bound = 1.0 + (1.0 + 1.0 / abs(J)) * rho**2 * max(0.0, np.log(rho / min(d1, d2)))
    assert max(c1 / c2, c2 / c1) <= bound * (1 + 1e-12) < params.ratio
    inputs = ModeInputs(z=IN, z1=d1, z2=d2, signed1=0.5, signed2=0.5, c1=c1, c2=c2)
    assert mode_update(1, inputs, params) == 1 and mode_update(2, inputs, params) == 2


ENTRY_ONE = HafParameters(kappa=3.0, mu=2.5, lam=0.5, entry="mode-1")


@pytest.mark.parametrize(
    ("q", "inputs", "expected"),
    [
        (0, _inputs(z1=0.5, z2=2.0), 1),  # mode 1's cut is the nearer: still mode 1
        (0, _inputs(z1=2.0, z2=0.5), 1),
        (0, _inputs(in1=False), 2),  # outside O_1 decides first, as in Algorithm 1
        (0, _inputs(in2=False), 1),
        (0, _inputs(z=OUT), 0),
        (1, _inputs(c1=5.0, c2=1.0), 2),  # the ratio test is unchanged
    ],
)
def test_the_papers_entry_rule_enters_mode_1_from_0_and_changes_nothing_else(q, inputs, expected):
    assert int(mode_update(q, inputs, ENTRY_ONE)) == expected
    system = haf_automaton(
        [lambda x, t: np.zeros(7)] * 3, lambda x, t: ModeInputs(*x), ENTRY_ONE
    ).system
    x = np.array([*inputs, q], dtype=float)
    assert system.D.contains(x) == (expected != q)
    if expected != q:
        assert system.g(x, 0.0, 0)[-1] == expected


def test_an_unknown_entry_rule_is_refused_by_name():
    with pytest.raises(ValueError, match=r"`entry` must be one of \('nearer-cut', 'mode-1'\)"):
        HafParameters(kappa=3.0, mu=2.5, lam=0.5, entry="tie")


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(["nearer-cut", "mode-1"]))
def test_one_vehicle_in_numbers_equals_its_row_of_the_batch(seed, entry):
    """Algorithm 1 and the mode signal on numbers (one vehicle, ``models._operands``)
    give the batch's values, with ties, zero clearances and infinite costs among them."""
    rng = np.random.default_rng(seed)
    n = 40
    z1, z2 = (rng.choice([0.0, 0.3, 0.9, 2.0], n) * rng.uniform(0.5, 1.5, n) for _ in "12")
    z2[:5] = z1[:5]  # ties
    signed1, signed2 = np.sqrt(z1) * rng.choice([-1, 1], n), np.sqrt(z2) * rng.choice([-1, 1], n)
    z, J, q = rng.uniform(0.0, 16.0, n), rng.normal(-10, 10, n), rng.integers(0, 3, n)
    p = HafParameters(kappa=3.0, mu=2.0, lam=0.5, entry=entry)
    c1, c2 = ratio_costs(J, z1, z2, p)
    batch = ModeInputs(z, z1, z2, signed1, signed2, c1, c2)
    q_next = mode_update(q, batch, p)
    signal = haf_signal(J, np.where(q_next == 1, z1, z2), q_next, p.rho)
    for i in range(n):
        c = ratio_costs(float(J[i]), float(z1[i]), float(z2[i]), p)
        assert c == (c1[i], c2[i])
        one = ModeInputs(*(float(v[i]) for v in (z, z1, z2, signed1, signed2)), *c)
        q_one = mode_update(int(q[i]), one, p)
        assert isinstance(q_one, int) and q_one == q_next[i]
        z_q = float(z1[i] if q_one == 1 else z2[i])
        assert haf_signal(float(J[i]), z_q, q_one, p.rho) == signal[i]
