"""Invariants of HyEQ's solution concept, by hypothesis.

- ``simulate`` agrees with an exact, independent solver (``interval_reference``) on
  constant-rate flows between interval sets that overlap, share boundaries or lie
  apart, under each priority (the random one with the same coin sequence), from any
  ``t0`` and ``j0``.
- ``simulate`` is a function of its arguments: the random priority without ``rng``
  draws from the default seed 0, the same in every call.
- Every arc lives on a hybrid time domain: ``t`` and ``j`` never decrease, ``j`` grows
  by exactly one at each jump and nowhere else, each jump starts in D and maps by g,
  the flows' samples are in C, the dense interpolant passes through the samples, and
  the cause agrees with where the arc ends.
- An autonomous system's arc does not depend on ``t0`` or ``j0`` but by the shift.
- A ball between a floor and a ceiling (a union of jump sets, quadratic components)
  bounces at the roots of its parabolas, under jump and flow priority.
- A sampled linear loop gives python-control's ZOH closed loop at every sample, in
  the ensemble engine and in ``simulate`` of its hybrid form, from any ``t0``.
- Subsystems without connections, interconnected (HyEQ's composite: the composite
  flows in the intersection of the flow sets, and each subsystem in its jump set
  jumps), keep the jumps each has alone.
"""

import math

import control
import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from hybrid import (
    HybridSubsystem,
    HybridSystem,
    Inequalities,
    SampledDataSystem,
    TerminationCause,
    interconnect,
    simulate,
    simulate_ensemble,
)
from tests.hybrid.examples import GRAVITY, ball_in_a_box, bouncing_ball
from tests.hybrid.oracles import check_hybrid_time_domain, interval_reference

PROPERTY = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
CAUSES = {
    "t_end": TerminationCause.T_REACHED_END_OF_TSPAN,
    "j_end": TerminationCause.J_REACHED_END_OF_JSPAN,
    "outside": TerminationCause.STATE_NOT_IN_C_UNION_D,
    "cycle": TerminationCause.INSTANT_JUMP_CYCLE,
}

# positions on a grid of 1/8 and speeds that are powers of two make the sets touch,
# share boundaries and the jump land on them exactly; generic floats make them not
on_grid = st.integers(-16, 16).map(lambda k: k / 8)
grid_width = st.integers(0, 16).map(lambda k: k / 8)
grid_speed = st.sampled_from([-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0])
generic = st.floats(-2.0, 2.0)
generic_width = st.floats(0.0, 2.0)
# jump sets of measure zero (a point) as often as intervals: found within the solver's
# grazing tolerance, which every part of the jump (an automaton's edge, a composite's
# subsystems) must agree with
generic_d_width = st.one_of(st.just(0.0), generic_width)
generic_speed = st.one_of(st.just(0.0), st.floats(0.05, 3.0), st.floats(-3.0, -0.05))


def _interval_system(c, d, reset) -> HybridSystem:
    """p' = v, v' = 0 on C = [c0, c1]; (p, v)+ = (reset, -v) on D = [d0, d1]."""
    return HybridSystem(
        lambda x: np.array([x[1], 0.0]),
        lambda x: np.array([reset, -x[1]]),
        Inequalities(lambda x: np.array([x[0] - c[0], c[1] - x[0]])),
        Inequalities(lambda x: np.array([x[0] - d[0], d[1] - x[0]])),
    )


def _bounds_apart(points, bounds) -> bool:
    """Each point on a bound or more than 1e-6 from it: points within boundary_tol of a
    bound are classified by it (rule R1), which the exact solver does not model."""
    return all(q == b or abs(q - b) > 1e-6 for q in points for b in bounds)


def _agrees_with_the_reference(c0, cw, d0, dw, reset, p, v, priority, max_step, t0, j0):
    c, d = (c0, c0 + cw), (d0, d0 + dw)
    # a span that ends off the event times (multiples of 1/16 on the grid)
    t_span, j_span = (t0, t0 + 4.0 + 1.0 / 32.0), (j0, j0 + 8)
    seed = 7 if priority == "random" else None
    arc = simulate(
        _interval_system(c, d, reset), [p, v], t_span, j_span, priority=priority,
        max_step=max_step, rng=seed,
    )  # fmt: skip
    rng = np.random.default_rng(seed) if seed is not None else None
    jumps, cause, t_final = interval_reference(c, d, reset, (p, v), t_span, j_span, priority, rng)
    assert arc.n_jumps == len(jumps)
    if jumps:
        times, counters, before = map(np.array, zip(*jumps))
        np.testing.assert_allclose(arc.jump_times, times, rtol=0, atol=1e-9)
        np.testing.assert_array_equal(arc.j[arc.jump_indices], counters)
        np.testing.assert_allclose(arc.x[arc.jump_indices, 0], before, rtol=0, atol=1e-9)
    assert arc.termination_cause is CAUSES[cause]
    assert abs(arc.t_final - t_final) <= 1e-9


SPANS = {
    "priority": st.sampled_from(["jump", "flow", "random"]),
    "max_step": st.sampled_from([np.inf, 0.3, 0.05]),
    "t0": st.sampled_from([0.0, 1.0, -3.5]),
    "j0": st.integers(0, 3),
}


@PROPERTY
@given(
    c0=on_grid,
    cw=grid_width,
    d0=on_grid,
    dw=grid_width,
    reset=on_grid,
    p=on_grid,
    v=grid_speed,
    **SPANS,
)
def test_interval_sets_that_touch_agree_with_the_exact_solver(**case):
    _agrees_with_the_reference(**case)


@PROPERTY
@given(
    c0=generic,
    cw=generic_width,
    d0=generic,
    dw=generic_d_width,
    reset=generic,
    p=generic,
    v=generic_speed,
    **SPANS,
)
def test_generic_interval_sets_agree_with_the_exact_solver(c0, cw, d0, dw, reset, p, **rest):
    assume(_bounds_apart((p, reset, c0, c0 + cw), (c0, c0 + cw, d0, d0 + dw)))
    _agrees_with_the_reference(c0, cw, d0, dw, reset, p, **rest)


@PROPERTY
@given(
    c0=generic,
    cw=generic_width,
    d0=generic,
    dw=generic_width,
    reset=generic,
    p=generic,
    v=generic_speed,
)
def test_random_priority_without_rng_is_the_same_in_every_call(c0, cw, d0, dw, reset, p, v):
    system = _interval_system((c0, c0 + cw), (d0, d0 + dw), reset)
    runs = [
        simulate(system, [p, v], (0.0, 4.0), 12, priority="random", rng=rng)
        for rng in (None, None, 0)
    ]
    for run in runs[1:]:
        np.testing.assert_array_equal(run.t, runs[0].t)
        np.testing.assert_array_equal(run.x, runs[0].x)
        np.testing.assert_array_equal(run.j, runs[0].j)


def _check_arc(arc, system, priority, t_span, j_span, boundary_tol=1e-10):
    """The hybrid time domain and the cause; pre-jump states in D (within the grazing
    tolerance of a jump set entered at a located crossing); flow samples and the dense
    flow between them in C within what an exit located to event_tol allows; the
    interpolant through every sample."""
    check_hybrid_time_domain(arc, system, priority=priority, jump_tol=boundary_tol)
    t, j, x = arc.t, arc.j, arc.x
    assert t[0] == t_span[0] and j[0] == j_span[0]
    assert np.array_equal(arc.jump_indices, np.flatnonzero(np.diff(j) == 1))
    np.testing.assert_array_equal(arc.jump_times, t[arc.jump_indices])
    assert np.all(np.diff(t)[arc.jump_indices] == 0.0)
    C, D = system.flow_set, system.jump_set
    for i in arc.jump_indices:
        np.testing.assert_array_equal(x[i + 1], system.g(x[i], t[i], j[i]))
    flowing = np.flatnonzero(np.diff(t) > 0)
    for i in np.concatenate((flowing, flowing + 1)):
        assert C.margin(x[i], t[i], j[i]) >= -1e-8, f"sample {i} outside C"
    for i in range(len(arc)):
        np.testing.assert_allclose(arc.interpolate(t[i], j[i]), x[i], rtol=1e-9, atol=1e-9)
    for piece in arc.pieces:  # between the samples, the dense flow stays in C too
        for s in np.linspace(piece.t0, piece.t1, 7)[1:-1]:
            x_s = piece.interpolant(s)
            assert C.margin(x_s, s, piece.j) >= -1e-8, f"the flow at t={s} is outside C"
    cause = arc.termination_cause
    assert t[-1] <= t_span[1] and j[-1] <= j_span[1]
    if cause is TerminationCause.T_REACHED_END_OF_TSPAN:
        assert t[-1] == t_span[1]
    elif cause is TerminationCause.J_REACHED_END_OF_JSPAN:
        assert j[-1] == j_span[1] and D.margin(x[-1], t[-1], j[-1]) >= -boundary_tol
    elif cause is TerminationCause.STATE_NOT_IN_C_UNION_D:
        assert C.margin(x[-1], t[-1], j[-1]) < 0.0 and not D.contains(x[-1], t[-1], j[-1])


@PROPERTY
@given(
    h0=st.floats(0.0, 3.0),
    v0=st.floats(-4.0, 4.0),
    restitution=st.floats(0.3, 0.95),
    priority=st.sampled_from(["jump", "flow", "random"]),
    j_span=st.tuples(st.integers(0, 5), st.integers(0, 30)).map(lambda s: (s[0], s[0] + s[1])),
)
def test_bouncing_balls_live_on_hybrid_time_domains(h0, v0, restitution, priority, j_span):
    system = bouncing_ball(restitution)
    t_span = (0.0, 3.0)
    seed = 3 if priority == "random" else None
    arc = simulate(system, [h0, v0], t_span, j_span, priority=priority, rng=seed)
    _check_arc(arc, system, priority, t_span, j_span)


@PROPERTY
@given(
    lo=st.floats(0.0, 1.0),
    width=st.floats(0.05, 1.0),
    overlap=st.floats(0.0, 1.0),
    rate=st.floats(0.2, 5.0),
    priority=st.sampled_from(["jump", "flow", "random"]),
    max_step=st.sampled_from([np.inf, 0.1]),
)
def test_timers_with_overlapping_sets_live_on_hybrid_time_domains(
    lo, width, overlap, rate, priority, max_step
):
    """τ' = rate on C = [0, lo + width], τ+ = 0 on D = [lo + (1 - overlap) width, lo + width]
    within a time-varying band: D also needs t mod 1 < 0.8."""
    hi, d_lo = lo + width, lo + (1.0 - overlap) * width
    system = HybridSystem(
        lambda x: np.array([rate]),
        lambda x: np.zeros(1),
        Inequalities(lambda x: np.array([x[0], hi - x[0]])),
        Inequalities(lambda x, t: np.array([x[0] - d_lo, hi - x[0], 0.8 - t % 1.0])),
    )
    t_span, j_span = (0.0, 2.5), (0, 40)
    seed = 5 if priority == "random" else None
    arc = simulate(system, [0.0], t_span, j_span, priority=priority, max_step=max_step, rng=seed)
    _check_arc(arc, system, priority, t_span, j_span)


@PROPERTY
@given(
    h0=st.floats(0.1, 3.0),
    v0=st.floats(-4.0, 4.0),
    shift=st.sampled_from([-7.25, 2.5, 100.0]),
    j0=st.integers(1, 50),
)
def test_an_autonomous_arc_moves_with_t0_and_j0(h0, v0, shift, j0):
    system = bouncing_ball(0.8)
    base = simulate(system, [h0, v0], (0.0, 2.0), 20)
    moved = simulate(system, [h0, v0], (shift, shift + 2.0), (j0, j0 + 20))
    assert moved.n_jumps == base.n_jumps
    np.testing.assert_array_equal(moved.j, base.j + j0)
    # each jump is located to event_tol (1e-12) on steps that the shift rounds
    # differently: the times agree to a few event tolerances per jump
    np.testing.assert_allclose(moved.jump_times - shift, base.jump_times, rtol=0, atol=1e-10)
    np.testing.assert_allclose(
        moved.x[moved.jump_indices], base.x[base.jump_indices], rtol=0, atol=1e-9
    )


INTERVAL_CASES = st.tuples(generic, generic_width, generic, generic_d_width, generic, generic)


@PROPERTY
@given(
    cases=st.lists(st.tuples(INTERVAL_CASES, generic_speed), min_size=2, max_size=2),
    max_step=st.sampled_from([np.inf, 0.1]),
)
def test_unconnected_subsystems_keep_the_jumps_they_have_alone(cases, max_step):
    subsystems, alone = [], []
    for name, ((c0, cw, d0, dw, reset, p), v) in zip("ab", cases):
        c, d = (c0, c0 + cw), (d0, d0 + dw)
        assume(_bounds_apart((p, reset, *c), (*c, *d)))
        system = _interval_system(c, d, reset)
        subsystems.append(
            HybridSubsystem(
                system.flow_map,
                system.jump_map,
                system.flow_set,
                system.jump_set,
                name=name,
                states=2,
                initial=[p, v],
            )
        )
        alone.append(simulate(system, [p, v], (0.0, 3.0), 30, max_step=max_step))
    composite = interconnect(subsystems)
    arc = simulate(composite, composite.initial_state(), (0.0, 3.0), 60, max_step=max_step)
    # a subsystem that cycles at one instant (R9) is seen to by the composite only when
    # the whole state repeats, so it counts its jumps there differently
    assume(
        arc.termination_cause
        not in (TerminationCause.J_REACHED_END_OF_JSPAN, TerminationCause.INSTANT_JUMP_CYCLE)
    )
    for (name, own), single in zip(composite.split(arc).items(), alone):
        # the composite ends where either subsystem ends: compare up to its end
        expected = single.jump_times[single.jump_times <= arc.t_final + 1e-9]
        at_end = np.abs(expected - arc.t_final) < 1e-9
        n = own.n_jumps
        assert n == expected.size or (at_end.any() and n >= expected.size - at_end.sum()), name
        np.testing.assert_allclose(own.jump_times, expected[:n], rtol=0, atol=1e-9)


def _zoh_samples(A, B, K, period, x0, n):
    """x(kT) from python-control: x+ = (Ad - Bd K) x with (Ad, Bd) = c2d(A, B, T, "zoh")."""
    d = control.c2d(control.ss(A, B, np.eye(2), np.zeros((2, 1))), period, "zoh")
    closed = np.asarray(d.A) - np.asarray(d.B) @ K
    xs = [np.asarray(x0, dtype=float)]
    for _ in range(n):
        xs.append(closed @ xs[-1])
    return np.array(xs)


entry = st.floats(-1.5, 1.5)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    a=st.lists(entry, min_size=4, max_size=4),
    b=st.lists(entry, min_size=2, max_size=2),
    k=st.lists(entry, min_size=2, max_size=2),
    period=st.floats(0.01, 0.3),
    x0=st.lists(entry, min_size=2, max_size=2),
    t0=st.sampled_from([0.0, 2.5, 1e6]),
    closed_form=st.booleans(),
)
def test_sampled_linear_loops_give_the_zoh_closed_loop_in_both_engines(
    a, b, k, period, x0, t0, closed_form
):
    A, B, K = np.reshape(a, (2, 2)), np.reshape(b, (2, 1)), np.reshape(k, (1, 2))

    def exact_flow(x, u, t, dt):  # the held-input flow from the augmented exponential
        m = np.zeros((3, 3))
        m[:2, :2], m[:2, 2:] = A, B
        e = expm(m * dt)
        return x @ e[:2, :2].T + u @ e[:2, 2:].T

    loop = SampledDataSystem(
        plant_flow=lambda x, u, t: x @ A.T + u @ B.T,
        controller=lambda xc, y, t, k: (xc, -(y @ K.T)),
        period=period,
        n_plant=2,
        n_controller=0,
        n_input=1,
        plant_solution=exact_flow if closed_form else None,
        substeps=32,
    )
    n = 20
    exact = _zoh_samples(A, B, K, period, x0, n)
    scale = 1.0 + np.abs(exact).max()
    run = simulate_ensemble(loop, np.array([x0]), np.zeros((1, 0)), n_samples=n, t0=t0)
    # closed form: rounding; RK4 with 32 sub-steps of at most 9.4 ms on |λ| <= 3/s:
    # a relative error below (h λ)^5 / 120 < 1.5e-10 per sub-step, 640 of them
    tol = (1e-9 if closed_form else 1e-7) * scale
    np.testing.assert_allclose(run.plant[:, 0], exact, rtol=0, atol=tol)
    arc = simulate(
        loop.hybrid_system(t0, closed_form=closed_form), loop.initial_state(x0, []),
        (t0, t0 + (n - 0.5) * period), 1000, rtol=1e-11, atol=1e-13,
    )  # fmt: skip
    np.testing.assert_allclose(arc.x[arc.jump_indices, :2], exact[:n], rtol=0, atol=1e-8 * scale)
    instants = t0 + period * np.arange(n)
    np.testing.assert_allclose(arc.jump_times, instants, rtol=0, atol=1e-9 + 4 * np.spacing(t0 + 1))


def _box_impacts(h, v, ceiling, restitution, t_end, n):
    """The first ``n`` impacts before ``t_end`` of ``p = h + v s - g s²/2`` with the
    floor (p = 0, falling) and the ceiling (p = ceiling, rising), by the roots."""
    t, impacts = 0.0, []
    while len(impacts) < n:
        roots = [((v + math.sqrt(v * v + 2.0 * GRAVITY * h)) / GRAVITY, 0.0)]
        rise = v * v - 2.0 * GRAVITY * (ceiling - h)
        if v > 0.0 and rise >= 0.0:
            roots.append(((v - math.sqrt(rise)) / GRAVITY, ceiling))
        s, h = min(r for r in roots if r[0] > 1e-12)
        if t + s > t_end:
            break
        t, v = t + s, -restitution * (v - GRAVITY * s)
        impacts.append(t)
    return np.array(impacts)


@PROPERTY
@given(
    ceiling=st.floats(0.5, 3.0),
    start=st.floats(0.05, 0.95),
    v0=st.floats(-5.0, 10.0),
    restitution=st.floats(0.3, 0.9),
    priority=st.sampled_from(["jump", "flow"]),
    max_step=st.sampled_from([np.inf, 0.05]),
)
def test_a_ball_in_a_box_bounces_at_the_roots_of_its_parabolas(
    ceiling, start, v0, restitution, priority, max_step
):
    e = restitution
    system = ball_in_a_box(ceiling, e)
    expected = _box_impacts(start * ceiling, v0, ceiling, e, 2.0, 12)
    assume(expected.size == 0 or abs(expected[-1] - 2.0) > 1e-6)
    arc = simulate(
        system, [start * ceiling, v0], (0.0, 2.0), 12, priority=priority, max_step=max_step,
        rtol=1e-10, atol=1e-12,
    )  # fmt: skip
    np.testing.assert_allclose(arc.jump_times, expected, rtol=0, atol=1e-8)
