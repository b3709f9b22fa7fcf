"""Range readings and the thesis's leaders side by side (analysis.gains.compare_readings)."""

import math

import pytest

from analysis.gains import THESIS_LEADERS, compare_readings, load_parameters, with_range_reading


def test_full_width_reading_halves_the_bounds_distance_from_the_centre():
    half = load_parameters("tableC-1")  # z_d 1.414, z_range 1; psi_d pi/4, psi_range 7/36 pi
    full = with_range_reading(half, "full-width")
    assert (full.z_min, full.z_max) == pytest.approx((1.414 - 0.5, 1.414 + 0.5), abs=1e-12)
    psi = (math.pi / 4 - 7 / 72 * math.pi, math.pi / 4 + 7 / 72 * math.pi)
    assert (full.psi_min, full.psi_max) == pytest.approx(psi, abs=1e-12)
    assert with_range_reading(half, "half-width") is half
    with pytest.raises(ValueError, match="reading must be one of"):
        with_range_reading(half, "quarter")


def test_leader_speed_bounds_come_from_each_leaders_law():
    # fixed sensor: b = 0.5 != 0 and no bound on xi -> the 1 m/s saturation; oscillating: V_c
    assert THESIS_LEADERS["fixed"].speed_bound == 1.0
    assert THESIS_LEADERS["oscillating"].speed_bound == pytest.approx(0.1)
    verdicts = compare_readings(load_parameters("tableC-2"))
    assert [v for _, _, v in verdicts.columns] == pytest.approx([1.0, 0.1, 1.0, 0.1])


@pytest.mark.parametrize("name", ["table5-1", "tableC-1", "tableC-2", "tableC-3", "tableC-4"])
def test_thesis_tables_hold_only_read_as_full_widths_with_the_oscillating_leader(name):
    v = compare_readings(load_parameters(name))
    assert v.all_hold == (False, name in ("tableC-1", "tableC-2", "tableC-4"), False, True)
    # with the fixed-sensor leader (v_L = 1) C-1.2a bounds |v| <= (k_z G_z + v_L)/xi_z > v_F
    assert v.verdicts["C-1.2a"][2] is False
    assert "C-1.2a" in v.table() and "full/fixed v_L=1" in v.table()
