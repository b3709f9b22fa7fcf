"""The point mass under position noise: its replay, an analytic equilibrium, the gradient
search's certificates, and the APF's failure on line M."""

import numpy as np
import pytest

from analysis.robustness import band_starts, falsify, pointmass_loop, requirement
from hybrid import simulate


def _both(loop):
    return requirement("both", source=(0.0, 0.0), center=loop.center, radius=loop.radius)


@pytest.mark.parametrize("law", ["apf", "haf"])
def test_the_replay_without_noise_is_the_models_own_arc(law):
    loop = pointmass_loop(law, (6.0, 6.4), horizon=2.0, noise_period=0.5)
    arc = loop.replay(np.zeros((loop.steps, 2)))
    automaton = loop.system((0.0, 0.0))
    x0 = automaton.initial_state("apf" if law == "apf" else "0", [6.0, 6.4])
    plain = simulate(automaton.system, x0, (0.0, 2.0), 100, max_step=loop.max_step)
    # the same system, restarted at each noise step: equal within the solver's tolerances
    np.testing.assert_allclose(arc.x[-1], plain.x[-1], rtol=0, atol=1e-5)
    assert arc.x[-1, -1] == plain.x[-1, -1]  # the same final mode


def test_constant_noise_moves_the_equilibrium_to_the_source_minus_the_noise():
    """Far from the obstacle the flow is ``x' = grad J(x + n)``, ``J`` quadratic: it settles
    at ``x = -n``, so reach's robustness is ``0.1 - |n|``."""
    n = np.array([0.03, -0.04])
    loop = pointmass_loop("apf", (1.0, -1.0), horizon=10.0, noise_period=2.5)
    arc = loop.replay(np.tile(n, (loop.steps, 1)))
    np.testing.assert_allclose(arc.x[-1, :2], -n, atol=1e-6)
    reach = requirement("reach", source=(0.0, 0.0), center=loop.center, radius=loop.radius)
    assert reach.robustness(arc.t, arc.x[:, :2]) == pytest.approx(0.1 - 0.05, abs=1e-6)


def test_the_apf_on_line_m_is_violated_at_a_small_bound():
    start = band_starts("pointmass-apf", 4.0, 0.0)
    loop = pointmass_loop("apf", start[:2], horizon=5.0, noise_period=0.5, substeps=5)
    result = falsify(loop, _both(loop), 1e-3, budget=1)
    assert result.violated
    assert result.method == "multiple-shooting"
    assert np.all(np.abs(result.noise) <= 1e-3)


def test_the_gradient_certificate_replays_to_its_reported_robustness():
    loop = pointmass_loop("apf", (5.0, 6.4), horizon=3.0, noise_period=0.5, substeps=5)
    req = _both(loop)
    result = falsify(loop, req, 0.05, budget=1)
    arc = loop.replay(result.noise)
    assert req.robustness(arc.t, arc.x[:, :2]) == pytest.approx(result.robustness, abs=1e-9)
    np.testing.assert_array_equal(arc.x, result.arc.x)


def test_the_search_does_no_better_than_the_worst_constant_corner():
    """The searched noise is at least as bad as the best of the four constant corners."""
    loop = pointmass_loop("apf", (1.0, -1.0), horizon=2.0, noise_period=0.5, substeps=5)
    req = requirement("reach", source=(0.0, 0.0), center=loop.center, radius=loop.radius)
    bound = 0.05
    corners = [
        req.robustness((arc := loop.replay(np.tile(c, (loop.steps, 1)))).t, arc.x[:, :2])
        for c in bound * np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]])
    ]
    result = falsify(loop, req, bound, budget=2)
    assert result.robustness <= min(corners) + 1e-6


def test_a_horizon_of_broken_noise_periods_is_refused():
    with pytest.raises(ValueError, match=r"whole number of noise periods"):
        pointmass_loop("apf", (6.0, 6.0), horizon=1.1, noise_period=0.25)
