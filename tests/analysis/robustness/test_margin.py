"""Noise margins of the point mass: zero on line M for the APF, positive and growing away
from it, falling with the search's budget; the HAF's away from zero on M."""

import numpy as np
import pytest

from analysis.robustness import band_starts, noise_margin, pointmass_loop, requirement

#: An arrival radius whose noise offset (0.5 / sqrt 2 m) lies above the margins measured.
ARRIVAL = 0.5


def _margin(law, across, *, budget=1, steps=6, upper=0.2, horizon=10.0):
    start = band_starts(f"pointmass-{law}", 4.0, across)[:2]
    loop = pointmass_loop(law, start, horizon=horizon)
    req = requirement("reach", source=(0.0, 0.0), center=loop.center, radius=loop.radius,
                      arrival=ARRIVAL)  # fmt: skip
    return noise_margin(loop, req, upper, steps=steps, budget=budget)


def test_the_apf_started_on_line_m_violates_without_noise():
    """On M the APF's flow runs into its saddle: a violation at every EPS >= 0."""
    margin = _margin("apf", 0.0)
    assert margin.high == 0.0 and margin.low == 0.0
    assert margin.certificate.violated


@pytest.mark.slow
def test_away_from_line_m_the_apf_margin_is_positive_and_grows():
    margins = [_margin("apf", across).high for across in (0.01, 0.03, 0.1)]
    assert 0.0 < margins[0] < margins[1] < margins[2]


@pytest.mark.slow
def test_the_found_margin_falls_with_the_budget():
    small, large = (_margin("apf", 0.03, budget=b).high for b in (1, 4))
    assert large <= small


@pytest.mark.slow
def test_the_haf_margin_on_line_m_is_away_from_zero():
    margin = _margin("haf", 0.0)
    assert margin.low > 0.0
    assert np.isfinite(margin.high) or margin.low == 0.2
