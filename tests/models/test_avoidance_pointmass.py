"""The point mass of Poveda et al. 2018: the APF keeps line M, the HAF leaves it."""

import numpy as np
import pytest
from scipy.optimize import brentq

from hybrid import TerminationCause, simulate
from models.avoidance import (
    ApfParameters,
    HafParameters,
    cut_clearance,
    line_m_axis,
    log_barrier,
    pointmass_apf,
    pointmass_line_m,
)
from models.fields import QuadraticField

SCENARIO = pointmass_line_m()
HORIZON = (0.0, 12.0)


def _run(automaton, x0):
    return simulate(automaton.system, x0, HORIZON, 50, max_step=0.05)


def _saddle_on_m(params=None, radius=0.5):
    """The APF's critical point on M, from the 1-D cost along M (an independent formula)."""
    params = ApfParameters() if params is None else params
    offset = np.hypot(3.0, 3.0)  # source to centre
    safety = radius + params.h

    def cost(s):  # s: distance from the centre along M
        J = 1.0 - (offset + s) ** 2
        return -J + log_barrier((s - safety) ** 2, J, params.rho)

    slope = lambda s: (cost(s + 1e-7) - cost(s - 1e-7)) / 2e-7  # noqa: E731
    s = brentq(slope, safety + 1e-3, safety + np.sqrt(params.rho) - 1e-9, xtol=1e-13)
    return np.array([3.0, 3.0]) + s / np.sqrt(2) * np.ones(2)


def test_the_start_is_on_line_m_beyond_the_perimeter():
    assert np.allclose(SCENARIO.start, [6.0, 6.0], atol=1e-12)
    assert line_m_axis((0.0, 0.0), (3.0, 3.0)) == pytest.approx(np.pi / 4, abs=1e-15)


def test_apf_from_line_m_converges_to_the_saddle_in_front_of_the_obstacle():
    x0, _ = SCENARIO.initial_states()
    arc = _run(SCENARIO.apf, x0)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert np.all(arc.x[:, 0] == arc.x[:, 1])  # M is invariant, to the bit
    np.testing.assert_allclose(arc.x[-1, :2], _saddle_on_m(), atol=1e-6)
    assert np.hypot(*arc.x[-1, :2]) > 5.0  # stuck, 5 m from the source


def test_haf_from_the_same_start_leaves_line_m_and_reaches_the_source():
    _, x0 = SCENARIO.initial_states()
    arc = _run(SCENARIO.haf, x0)
    assert np.hypot(*arc.x[-1, :2]) < 1e-3
    assert np.max(np.abs(arc.x[:, 0] - arc.x[:, 1])) > 1.0  # it went round, off M
    modes = SCENARIO.haf.mode_sequence(arc)
    assert modes[0] == "0" and modes[1] in ("1", "2") and modes[-1] == "0"
    # it never entered the cut of a mode it was in (the barrier held)
    q = np.rint(arc.x[:, -1]).astype(int)
    for mode in (1, 2):
        points = arc.x[q == mode, :2]
        c = cut_clearance(points, [3.0, 3.0], 0.5, 0.5, np.pi / 4, 3.0, mode)
        assert np.all(c.signed > 0)


@pytest.mark.parametrize("start", [(6.0, 5.0), (5.0, 6.5)], ids=["below-M", "above-M"])
def test_both_reach_the_source_from_starts_off_line_m(start):
    apf0, haf0 = SCENARIO.initial_states(start)
    for automaton, x0 in ((SCENARIO.apf, apf0), (SCENARIO.haf, haf0)):
        arc = _run(automaton, x0)
        assert np.hypot(*arc.x[-1, :2]) < 1e-3
        assert np.min(np.hypot(arc.x[:, 0] - 3.0, arc.x[:, 1] - 3.0)) > 0.5 + 0.5  # clear


def test_the_haf_takes_the_side_of_m_it_starts_on():
    # below M (y < x) the cut of mode 2 is nearer, so the law picks mode 1, which keeps
    # the robot off the cut above M: it passes below
    _, x0 = SCENARIO.initial_states((6.0, 5.0))
    arc = _run(SCENARIO.haf, x0)
    assert SCENARIO.haf.mode_sequence(arc)[1] == "1"
    assert np.all(arc.x[:, 1] - arc.x[:, 0] < 0.1)


def test_the_haf_switch_into_the_perimeter_is_on_it():
    _, x0 = SCENARIO.initial_states()
    arc = _run(SCENARIO.haf, x0)
    k = arc.jump_indices[0]
    assert np.hypot(arc.x[k, 0] - 3.0, arc.x[k, 1] - 3.0) == pytest.approx(3.0, abs=1e-9)


def test_bad_point_mass_arguments_raise_clear_errors():
    field = QuadraticField()
    with pytest.raises(ValueError, match=r"`radius` must be > 0, got 0\.0"):
        pointmass_apf(field, (3.0, 3.0), 0.0, ApfParameters())
    with pytest.raises(ValueError, match=r"`gain` must be > 0, got -1\.0"):
        pointmass_apf(field, (3.0, 3.0), 0.5, ApfParameters(), gain=-1.0)
    with pytest.raises(ValueError, match="needs shape='circle', got 'diamond'"):
        pointmass_apf(field, (3.0, 3.0), 0.5, ApfParameters(shape="diamond"))
    with pytest.raises(ValueError, match="`start_distance` must be > 0"):
        pointmass_line_m(start_distance=0.0)
    with pytest.raises(ValueError, match="`mu` must be > 1"):
        pointmass_line_m(haf=HafParameters(kappa=3.0, mu=1.0, lam=0.5))
