"""Mode switches split into 0 <-> q (the perimeter) and 1 <-> 2 (Fig. 4-13b's switching)."""

import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from analysis.avoidance import avoidance_metrics, mode_switch_split, mode_switches, summary
from models.avoidance import get_avoidance_preset


def test_hand_counted_sequence():
    q = [0, 1, 2, 1, 2, 2, 0, 0, 2, 0]
    # 0->1, 2->0, 0->2, 2->0 at the perimeter; 1->2, 2->1, 1->2 between the cuts
    assert mode_switch_split(q) == (4, 3)
    assert mode_switch_split([1]) == (0, 0) and mode_switch_split([2, 2, 2]) == (0, 0)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from([0, 1, 2]), min_size=1, max_size=60))
def test_the_parts_add_up_to_every_switch_and_the_perimeter_part_is_even_between_zeros(q):
    perimeter, cross = mode_switch_split(q)
    assert perimeter + cross == mode_switches(q)
    if q[0] == 0 and q[-1] == 0:
        assert perimeter % 2 == 0  # every entry into the perimeter is followed by an exit
    # a second count by run-length encoding: change pairs between non-zero modes
    changes = [(a, b) for a, b in itertools.pairwise(q) if a != b]
    assert cross == sum(a != 0 and b != 0 for a, b in changes)


def test_metrics_and_summary_carry_the_split():
    preset = get_avoidance_preset("figB-5")
    t = np.arange(5) * 0.025
    poses = np.c_[np.full(5, 6.0), np.full(5, 6.0), np.zeros(5)]
    m = avoidance_metrics(preset, t, poses, [0, 1, 2, 1, 0])
    assert (m.mode_switches, m.perimeter_switches, m.cross_switches) == (4, 2, 2)
    s = summary(preset, [m, m])
    assert s["mean_perimeter_switches"] == 2.0 and s["mean_cross_switches"] == 2.0
    assert s["max_cross_switches"] == 2
