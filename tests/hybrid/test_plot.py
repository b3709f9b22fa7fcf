"""Plots draw flows solid and each jump as one dashed segment."""

import numpy as np
import pytest

from hybrid import plot_flows, plot_hybrid_time_domain, plot_jumps, plot_phase, simulate
from tests.hybrid.examples import bouncing_ball


@pytest.fixture
def arc():
    return simulate(bouncing_ball(0.8), [1.0, 0.0], (0.0, 3.0), 5)


def _dashed(ax):
    return [line for line in ax.get_lines() if line.get_linestyle() == "--"]


def test_flows_one_dashed_segment_per_jump_and_component(arc):
    import matplotlib.pyplot as plt

    ax = plot_flows(arc, ax=plt.figure().add_subplot())
    assert len(_dashed(ax)) == 2 * arc.n_jumps
    assert ax.get_xlabel() == "t"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["height", "velocity"]


def test_flows_default_to_one_subplot_per_component_as_hyeq_draws_them(arc):
    axes = plot_flows(arc)
    assert [a.get_ylabel() for a in axes] == ["height", "velocity"]
    assert axes[-1].get_xlabel() == "t"
    assert all(len(_dashed(a)) == arc.n_jumps for a in axes)


def test_default_arcs_plot_the_parabola_between_bounces(arc):
    """The flows are drawn through the interpolants: the apex of the first bounce, at
    the analytic 0.8^2 m, is on the curve although no solver step ends there."""
    (ax,) = plot_flows(arc, ["height"])
    t = np.concatenate([line.get_xdata() for line in ax.get_lines()])
    height = np.concatenate([line.get_ydata() for line in ax.get_lines()])
    t1, t2 = arc.jump_times[:2]
    assert height[(t > t1) & (t < t2)].max() == pytest.approx(0.64, abs=1e-3)


def test_flow_segments_end_at_the_pre_jump_state(arc):
    (ax,) = plot_flows(arc, ["velocity"])
    jump = _dashed(ax)[0]
    i = arc.jump_indices[0]
    np.testing.assert_array_equal(jump.get_ydata(), arc.x[i : i + 2, 1])


def test_jumps_domain_and_phase(arc):
    assert plot_jumps(arc, [0])[-1].get_xlabel() == "j"
    dom = plot_hybrid_time_domain(arc)
    assert dom.get_ylabel() == "j" and len(_dashed(dom)) == arc.n_jumps
    phase = plot_phase(arc, ("height", "velocity"))
    assert phase.get_xlabel() == "height" and len(_dashed(phase)) == arc.n_jumps


def test_unknown_component_is_named(arc):
    with pytest.raises(ValueError, match="unknown component 'speed'"):
        plot_flows(arc, ["speed"])
