"""Jumps on a boundary that two jump sets share are never undone at the same instant.

For every automaton of Chapters 4 and 5 in continuous time (the collision flags
and regions of the formation group, Algorithm 2's regions of one follower,
Algorithm 1's modes), states are put on each shared boundary and a few ulps
either side of it, in every discrete state. From each, the jumps the solver
would take at that instant (while the state is within ``boundary_tol`` of D in
D's margin, rule R2 of :mod:`hybrid._simulate`) must end in a state outside D
within as many jumps as there are discrete components to switch, never
revisiting a state: what the last bit of ``hypot`` or ``arctan2`` gives on the
boundary decides at most which side a switch lands on, not whether the
solution ping-pongs until ``j_span`` runs out.
"""

import inspect
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybrid import simulate
from models._boundary import OPEN_SIDE
from models.avoidance import HafParameters, ModeInputs, haf_automaton
from models.formation import (
    TRIANGLE,
    FollowerParameters,
    FormationGroup,
    Region,
    region_automaton,
    straight_line_leader,
)
from tests.ulps import nudged

pytestmark = pytest.mark.boundary

#: ``simulate``'s default ``boundary_tol``: how far outside D a located point still jumps.
BOUNDARY_TOL = inspect.signature(simulate).parameters["boundary_tol"].default

P = FollowerParameters(psi_range=7 / 36 * math.pi)
OBSTACLE = (0.0, 0.0, 0.5)  # surface distance = centre distance - 0.5


def instant_jumps(system, x, t=0.0, limit=20):
    """The states visited by the jumps taken at one instant from ``x`` (``x`` first)."""
    seen = [np.asarray(x, dtype=float)]
    while system.D.margin(seen[-1], t, len(seen) - 1) >= -BOUNDARY_TOL and len(seen) <= limit:
        seen.append(np.asarray(system.g(seen[-1], t, len(seen) - 1), dtype=float))
    return seen


def assert_settles(system, x, switches: int):
    """At most ``switches`` jumps, no state visited twice, ending outside D's tolerance."""
    seen = instant_jumps(system, x)
    keys = [s.tobytes() for s in seen]
    assert len(set(keys)) == len(keys), f"a jump cycle at one instant: {[s.tolist() for s in seen]}"
    assert len(seen) - 1 <= switches, f"{len(seen) - 1} jumps from {x.tolist()}"


def test_the_open_side_is_far_beyond_the_solver_tolerance_and_below_any_sensor():
    assert 10 * BOUNDARY_TOL <= OPEN_SIDE <= 1e-6


# -- the formation group: collision flags and regions --------------------------------


def group_state(f2_x: float, flags, regions, f1=(0.0, 0.0, 0.0)):
    """Follower 1 at ``f1``, follower 2 on the x axis at ``f2_x`` heading +x, the leader
    far away; discrete states forced to ``regions`` and ``flags``."""
    group = FormationGroup(
        straight_line_leader((20.0, 20.0, 0.0), 0.1), TRIANGLE, P, obstacles=[OBSTACLE]
    )
    x = group.continuous_initial_state([list(f1), [f2_x, 0.0, 0.0]])
    x[-4:-2], x[-2:] = regions, flags
    return group.continuous(), x


@pytest.mark.parametrize("ulps", range(-4, 5))
@pytest.mark.parametrize("flags", [(0.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
def test_collision_flags_at_z_col_safe_settle(ulps, flags):
    # follower 1 far from the obstacle; the followers z_col,safe apart, a few ulps either side
    f1 = (10.0, 0.0, 0.0)
    system, x = group_state(nudged(10.0 + P.z_col_safe, ulps), flags, (0.0, 0.0), f1)
    assert_settles(system, x, switches=2)


# follower 2's position along the x axis (heading +x, obstacle at the origin) on each
# boundary of Eq. (5-2.7): z_obs = z_obs,safe, z_obs = z_obs,range; and x_obs = 0 above it
BOUNDARIES = {
    "z_obs_safe": (0.5 + P.z_obs_safe, 0.0),
    "z_obs_range": (0.5 + P.z_obs_range, 0.0),
}


@pytest.mark.parametrize("where", sorted(BOUNDARIES))
@pytest.mark.parametrize("ulps", range(-4, 5))
@pytest.mark.parametrize("region", list(Region))
def test_group_regions_settle_on_every_radius(where, ulps, region):
    x_pos, _ = BOUNDARIES[where]
    system, x = group_state(nudged(x_pos, ulps), (0.0, 0.0), (0.0, float(region)), (8.0, 8.0, 0))
    assert_settles(system, x, switches=2)


@settings(max_examples=150, deadline=None)
@given(
    distance=st.sampled_from([0.5 + P.z_obs_safe, 0.5 + P.z_obs_range]),
    ulps=st.integers(-8, 8),
    heading=st.sampled_from([math.pi / 2, -math.pi / 2, 0.0, math.pi]),
    heading_ulps=st.integers(-8, 8),
    region=st.sampled_from(list(Region)),
)
def test_one_follower_settles_on_every_boundary(distance, ulps, heading, heading_ulps, region):
    # one follower's region automaton: on a radius of Eq. (5-2.7), heading so that the
    # obstacle is ahead, behind, or exactly abeam (x_obs = 0, a rounding error either side)
    auto = region_automaton(
        P, straight_line_leader((20.0, 20.0, 0.0), 0.1), z_d=1.25, psi_d=0.0, obstacles=[OBSTACLE]
    )
    x = auto.initial_state(region.name, [20.0, 20.0, 0.0, 0.0, 0.0, 0.0])
    pose_at = len(x) - 4  # (target state, x, y, theta, mode)
    x[pose_at : pose_at + 3] = [0.0, nudged(distance, ulps), nudged(heading, heading_ulps)]
    assert_settles(auto.system, x, switches=2)


@settings(max_examples=100, deadline=None)
@given(
    gap_ulps=st.integers(-8, 8),
    safe_ulps=st.integers(-8, 8),
    flags=st.tuples(st.sampled_from([0.0, 1.0]), st.sampled_from([0.0, 1.0])),
    regions=st.tuples(st.sampled_from(list(Region)), st.sampled_from(list(Region))),
)
def test_group_settles_with_both_kinds_of_boundary_at_once(gap_ulps, safe_ulps, flags, regions):
    # follower 2 on the z_obs,safe circle and z_col,safe from follower 1, both regions due
    x2 = nudged(0.5 + P.z_obs_safe, safe_ulps)
    f1 = (x2, nudged(P.z_col_safe, gap_ulps), 0.0)
    system, x = group_state(x2, flags, tuple(float(r) for r in regions), f1)
    assert_settles(system, x, switches=6)  # per follower: FREE -> T -> S, and its flag


# -- Algorithm 1 ---------------------------------------------------------------------

HAF = HafParameters(kappa=1.0, mu=2.0, lam=0.5)


def _law(x, t):
    # the state is what Algorithm 1 reads: (sqrt z, signed1, signed2, c1, c2, z1, z2)
    return ModeInputs(z=x[0] ** 2, signed1=x[1], signed2=x[2], c1=x[3], c2=x[4], z1=x[5], z2=x[6])


HAF_AUTOMATON = haf_automaton([lambda x, t: np.zeros_like(x)] * 3, _law, HAF)


@settings(max_examples=300, deadline=None)
@given(
    q=st.sampled_from(["0", "1", "2"]),
    radius_ulps=st.integers(-8, 8),
    on_radius=st.booleans(),
    signed=st.tuples(*[st.sampled_from([0.0, 1e-3, -1e-3, 5e-324, -5e-324])] * 2),
    signed_ulps=st.tuples(st.integers(-8, 8), st.integers(-8, 8)),
    costs=st.tuples(*[st.sampled_from([1.0, 1.5, 3.0, 1e-300, np.inf])] * 2),
    z12=st.tuples(st.floats(0, 2), st.floats(0, 2)),
)
def test_algorithm_1_settles_on_the_perimeter_and_the_partition(
    q, radius_ulps, on_radius, signed, signed_ulps, costs, z12
):
    # on the perimeter kappa (or inside it) and on the boundaries of O_1 and O_2
    radius = nudged(HAF.kappa, radius_ulps) if on_radius else 0.5
    s1, s2 = (nudged(s, u) for s, u in zip(signed, signed_ulps))
    x = HAF_AUTOMATON.initial_state(q, [radius, s1, s2, *costs, *z12])
    assert_settles(HAF_AUTOMATON.system, x, switches=2)


def test_a_switch_on_the_boundary_of_o1_is_kept():
    # mode 1 exactly on O_1's boundary, outside O_2: q stays 1 (r in O_1, r not in O_2);
    # a rounding error outside O_1 switches to 2, and mode 2 does not switch straight back
    def modes(x):
        names = HAF_AUTOMATON.mode_names
        return [names[int(s[-1])] for s in instant_jumps(HAF_AUTOMATON.system, x)]

    x = HAF_AUTOMATON.initial_state("1", [0.5, 0.0, -1.0, 1.0, 1.0, 1.0, 1.0])
    assert modes(x) == ["1"]
    x[1] = -OPEN_SIDE
    assert modes(x) == ["1", "2"]
    assert modes(np.array([*x[:-1], 2.0])) == ["2"]
