"""The point mass's CasADi flows against the NumPy models they rewrite."""

import casadi as ca
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from analysis.robustness._symbolic import apf_flow, cut_distance, haf_flows
from models.avoidance import (
    cut_clearance,
    get_avoidance_preset,
    line_m_axis,
    pointmass_apf,
    pointmass_haf,
)

HAF = get_avoidance_preset("pointmass-haf")
APF = get_avoidance_preset("pointmass-apf")
AXIS = line_m_axis(HAF.seeking.field.source, HAF.obstacle_center)
POINT = ca.SX.sym("p", 2)
DISTANCES = [
    ca.Function("d", [POINT], [cut_distance(POINT, HAF.obstacle_center, HAF.obstacle_radius,
                                            HAF.haf.h, AXIS, HAF.haf.kappa, q)])
    for q in (1, 2)
]  # fmt: skip
points = st.tuples(st.floats(-1.0, 8.0), st.floats(-1.0, 8.0))


@settings(max_examples=200, deadline=None)
@given(points, st.sampled_from([1, 2]))
def test_cut_distance_equals_the_models_d_q(p, q):
    expected = cut_clearance(p, HAF.obstacle_center, HAF.obstacle_radius, HAF.haf.h, AXIS,
                             HAF.haf.kappa, q).z  # fmt: skip
    assert abs(float(DISTANCES[q - 1](p)) - float(expected)) <= 1e-12 * (1.0 + expected)


@settings(max_examples=100, deadline=None)
@given(points, st.integers(0, 2))
def test_haf_flows_equal_the_automatons(p, q):
    numeric = pointmass_haf(HAF.seeking.field, HAF.obstacle_center, HAF.obstacle_radius, HAF.haf)
    expected = numeric.modes[q].flow_map(np.array(p), 0.0)
    if not np.all(np.isfinite(expected)):
        return  # inside the cut: the model refuses the step, the search never flows there
    flows = haf_flows(HAF.seeking.field, HAF.obstacle_center, HAF.obstacle_radius, HAF.haf)
    got = np.asarray(flows[q](p, [0.0, 0.0])).ravel()
    np.testing.assert_allclose(got, expected, rtol=1e-11, atol=1e-11)


@settings(max_examples=100, deadline=None)
@given(points, st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3)))
def test_the_apf_flow_reads_the_noisy_position(p, n):
    numeric = pointmass_apf(APF.seeking.field, APF.obstacle_center, APF.obstacle_radius, APF.apf)
    expected = numeric.modes[0].flow_map(np.array(p) + np.array(n), 0.0)
    if not np.all(np.isfinite(expected)):
        return
    flow = apf_flow(APF.seeking.field, APF.obstacle_center, APF.obstacle_radius, APF.apf)
    np.testing.assert_allclose(np.asarray(flow(p, n)).ravel(), expected, rtol=1e-11, atol=1e-11)
