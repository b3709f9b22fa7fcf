"""The APF leader: the seeker fed J - B; where the barrier is evaluated decides everything."""

import numpy as np
import pytest

from hybrid import simulate, simulate_ensemble
from models.avoidance import (
    ApfParameters,
    HafParameters,
    apf_leader,
    apf_zoh_leader,
    haf_zoh_controller_state,
    haf_zoh_leader,
)
from models.seeker import continuous_seeker, zoh_controller_state, zoh_seeker
from models.source_seeking import SourceSeekingParameters, initial_filter_state

SEEKING = SourceSeekingParameters(
    sensor="oscillating", omega=20, h=1, c=80, alpha=1.8, R=0.1, b=0.0, V_c=0.1
)
CENTER = (3.0, 3.0)
START = np.array([6.0, 6.0, -3 * np.pi / 4])
HEADINGS = -3 * np.pi / 4 + np.array([-0.05, 0.0, 0.04])  # a few starts off the exact line
POSES = np.column_stack([np.full(3, 6.0), np.full(3, 6.0), HEADINGS])
CRASH = 0.5 + 0.235 / 2  # the obstacle's radius plus half the ROSbot's length


def test_beyond_the_barrier_range_the_zoh_apf_leader_is_the_zoh_seeker():
    n = 400  # 10 s, 2.5 m from the safety disc
    run = simulate_ensemble(
        apf_zoh_leader(SEEKING, ApfParameters(), CENTER, 0.5), POSES, np.zeros((3, 2)), n_samples=n
    )
    plain = simulate_ensemble(
        zoh_seeker(SEEKING), POSES, zoh_controller_state(POSES, SEEKING), n_samples=n
    )
    np.testing.assert_array_equal(run.plant, plain.plant)


def test_beyond_the_barrier_range_the_continuous_apf_leader_is_the_continuous_seeker():
    x0 = [*START, initial_filter_state(START, SEEKING)]
    tol = {"rtol": 1e-8, "atol": 1e-10}
    arc = simulate(apf_leader(SEEKING, ApfParameters(), CENTER, 0.5), x0, (0.0, 10.0), 0, **tol)
    plain = simulate(continuous_seeker(SEEKING), x0, (0.0, 10.0), 0, **tol)
    np.testing.assert_allclose(arc.x[-1], plain.x[-1], atol=1e-9)  # the same ODE, same steps


def _min_clearance(loop, xc0, seconds=50.0):
    run = simulate_ensemble(loop, POSES, xc0, n_samples=round(seconds / SEEKING.T), record_every=2)
    return np.hypot(run.plant[:, :, 0] - 3.0, run.plant[:, :, 1] - 3.0).min(axis=0)


@pytest.mark.parametrize("law", ["apf", "haf"])
def test_a_barrier_at_the_centre_is_not_felt_by_the_seeker_one_at_the_sensor_is(law):
    # the oscillating sensor's dither only probes the signal where the sensor is: a barrier
    # evaluated at the centre (the LiDAR) barely moves with it, and the robot drives on
    clearance = {}
    for where in ("sensor", "centre"):
        if law == "apf":
            loop, xc0 = (
                apf_zoh_leader(SEEKING, ApfParameters(evaluate_at=where), CENTER, 0.5),
                (np.zeros((3, 2))),
            )
        else:
            haf = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5, evaluate_at=where)
            loop = haf_zoh_leader(SEEKING, haf, CENTER, 0.5)
            xc0 = haf_zoh_controller_state(POSES, SEEKING, haf, CENTER)
        clearance[where] = _min_clearance(loop, xc0)
    assert np.all(clearance["sensor"] > 1.0 + 0.5)  # beyond the safety region and then some
    assert np.all(clearance["centre"] < CRASH)  # every run hits the obstacle


def test_apf_leader_arguments_are_checked():
    noisy = SourceSeekingParameters(
        sensor="oscillating", omega=20, h=1, c=80, alpha=1.8, R=0.1, b=0.0, V_c=0.1, noise_std=0.1
    )
    with pytest.raises(ValueError, match="`noise_std` must be 0"):
        apf_leader(noisy, ApfParameters(), CENTER, 0.5)
    with pytest.raises(ValueError, match=r"pass rng=numpy\.random\.default_rng"):
        apf_zoh_leader(noisy, ApfParameters(), CENTER, 0.5)
    apf_zoh_leader(noisy, ApfParameters(), CENTER, 0.5, rng=np.random.default_rng(1))
