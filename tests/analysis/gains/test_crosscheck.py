"""Empirical cross-check: worst-case leader at the speed bound vs the admissible range."""

import pytest

from analysis.gains import (
    admissible_range,
    check,
    load_parameters,
    max_leader_speed,
    simulate_tracking,
)


@pytest.fixture(scope="module")
def params():
    base = load_parameters("tableC-1")
    return base.replace(v_L=max_leader_speed(base).upper)  # leader at the tolerated bound


def test_just_inside_k_z_range_z_stays_within_bounds(params):
    k_lo = admissible_range(params, "k_z").lower
    inside = params.replace(k_z=1.02 * k_lo)
    assert check(inside).all_hold
    run = simulate_tracking(inside, attack="z", duration=120.0)
    assert run.stayed_inside
    assert params.z_min < run.z.min() and run.z.max() < params.z_max
    # The Lyapunov ultimate bound (rhs of C-1.2d) is respected by the simulation.
    assert run.z.max() <= check(inside)["C-1.2d"].rhs + 1e-6


def test_well_outside_k_z_range_z_leaves_through_z_max(params):
    outside = params.replace(k_z=admissible_range(params, "k_z").lower / 10)
    assert check(outside).failing == ("C-1.2c", "C-1.2d")
    run = simulate_tracking(outside, attack="z", duration=120.0)
    bound, time = run.first_exit
    assert bound == "z_max" and 5.0 < time < 60.0


def test_psi_inside_stays_and_outside_leaves_through_psi_max(params):
    slow = params.replace(k_psi=1.02 * admissible_range(params, "k_psi").lower)
    assert check(slow).all_hold
    inside = simulate_tracking(slow, attack="psi", duration=60.0)
    assert inside.stayed_inside and inside.psi.max() < params.psi_max
    # delta_psi / k_psi ten times its admissible ratio: the tanh term no longer
    # cancels the leader and psi is pushed out.
    loose = slow.replace(delta_psi=1.0)
    assert check(loose).failing == ("C-1.2e", "C-1.2f")
    bound, time = simulate_tracking(loose, attack="psi", duration=60.0).first_exit
    assert bound == "psi_max" and 1.0 < time < 30.0


def test_attack_is_validated(params):
    with pytest.raises(ValueError, match="attack must be 'z' or 'psi', got 'x'"):
        simulate_tracking(params, attack="x")
