"""Rule R10: time stamps at large ``t0`` carry no accumulated rounding.

Regression: a 1 kHz sampler for 1 s from ``t0 = 1e6`` drifted by +4.7e-8 s (408 ulp)
and from ``t0 = 1.7e9`` by -7.25e-5 s, linearly in the sample number: each flow's
length was rounded to the float grid of ``t`` and the errors added up. The reference
is exact rational arithmetic: the ``k``-th sample is at ``t0 + k T``.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hybrid import HybridSubsystem, Inequalities, interconnect, periodic_sampler, simulate


def _ulps_from_exact(stamps: np.ndarray, t0: float, period: float) -> np.ndarray:
    """Each stamp's distance from ``t0 + k T`` (exact), in ulps of that time."""
    out = []
    for k, stamp in enumerate(stamps.tolist()):
        exact = Fraction(t0) + k * Fraction(period)
        out.append(float(abs(Fraction(stamp) - exact) / Fraction(math.ulp(float(exact)))))
    return np.array(out)


def _counter(period: float, clock: bool = False):
    """A sampler counting its samples; with ``clock``, beside it a clock ``c' = 1`` from 0
    (a time offset from ``t0``, as clocks at large ``t0`` should be kept)."""
    blocks = [periodic_sampler(period, lambda m, u: m + 1.0, 1, inputs={}, outputs="n")]
    if clock:
        blocks.append(
            HybridSubsystem(
                lambda x: np.ones(1), lambda x: x, name="clock", states=("c",), initial=[0.0]
            )
        )
    return interconnect(blocks)


def _location_allowance(period: float, k: np.ndarray, t0: float) -> np.ndarray:
    """One ulp of ``t0 + k T``, plus the sampler's own arithmetic at the scale of its
    period, in those ulps: each sample is located, and its timer adds and subtracts,
    to a few float spacings of ``T`` (16 per sample allowed). That matters only where
    ``t`` is within some thousand periods of 0; at ``t0 = 1e6`` it is 3e-15 s after
    1000 samples, against an ulp of 1.2e-10 s."""
    times = t0 + k * period
    return 1.0 + 16.0 * (k + 1) * np.spacing(period) / np.spacing(np.maximum(times, period))


@pytest.mark.parametrize("t0", [0.0, 1e6, 1.7e9])
def test_a_1_khz_sampler_keeps_every_stamp_within_an_ulp_of_t0_plus_k_t(t0):
    period = 1e-3
    loop = _counter(period, clock=True)
    arc = simulate(loop, loop.initial_state(), (t0, t0 + 1.0 - period / 2), 2000)
    stamps = arc.jump_times
    assert stamps.size == 1000
    k = np.arange(stamps.size)
    assert np.all(_ulps_from_exact(stamps, t0, period) <= _location_allowance(period, k, t0))
    # the clock, integrated from 0, agrees with the stamp to an ulp of t
    clock = arc.x[arc.jump_indices, loop.state_slice("clock")][:, 0]
    np.testing.assert_array_less(np.abs(t0 + clock - stamps), 1.01 * np.spacing(stamps) + 1e-15)
    # and the samples counted are the samples stamped
    np.testing.assert_array_equal(arc.x[arc.jump_indices + 1, 1], k + 1)


def test_a_timer_reset_to_zero_keeps_its_stamps_within_an_ulp_too():
    """A user's timer that resets to 0 (not tau - T) at t0 = 1e6."""
    t0, period = 1e6, 1e-3
    timer = HybridSubsystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Inequalities(lambda x: period - x[0]),
        Inequalities(lambda x: x[0] - period),
        name="timer",
        states=("tau",),
        initial=[period],
    )
    loop = interconnect([timer])
    arc = simulate(loop, loop.initial_state(), (t0, t0 + 0.5 - period / 2), 1000)
    assert arc.n_jumps == 500
    assert np.all(_ulps_from_exact(arc.jump_times, t0, period) <= 1.0)


@settings(max_examples=25, deadline=None)
@given(
    t0=st.floats(0.0, 1e10),
    period=st.floats(1e-3, 0.5),
    samples=st.integers(50, 300),
)
def test_property_periodic_samplers_keep_stamps_within_an_ulp_at_any_t0(t0, period, samples):
    # periods of at least 1e4 float spacings of t (a sampler faster than the float grid
    # of t can resolve has no meaningful stamps)
    assume(period >= 1e4 * np.spacing(t0 + samples * period))
    loop = _counter(period)
    arc = simulate(loop, loop.initial_state(), (t0, t0 + (samples - 0.5) * period), 10 * samples)
    stamps = arc.jump_times
    assert stamps.size == samples
    k = np.arange(samples)
    assert np.all(_ulps_from_exact(stamps, t0, period) <= _location_allowance(period, k, t0))


@pytest.mark.parametrize("method", ["RK23", "DOP853", "Radau", "BDF"])
def test_every_method_keeps_the_stamps_within_an_ulp(method):
    """The methods whose interpolant is scipy's ``dense_output()`` in absolute time
    stamp a located point at the offset that the interpolant evaluated, so their
    samples stay within an ulp too. (LSODA advances its own time step by step, in
    Fortran, and drifts by a fraction of an ulp more; BDF cannot start a step at
    t = 1.7e9, where ``Required step size is less than spacing between numbers``.)"""
    t0, period = 1e6, 1e-3
    loop = _counter(period)
    arc = simulate(loop, loop.initial_state(), (t0, t0 + 0.3 - period / 2), 1000, method=method)
    k = np.arange(arc.n_jumps)
    assert arc.n_jumps == 300
    errors = _ulps_from_exact(arc.jump_times, t0, period)
    assert np.all(errors <= _location_allowance(period, k, t0))
