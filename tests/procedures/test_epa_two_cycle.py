"""The EPA 2-cycle formulas for BEVs (40 CFR 600.116-12(a), 600.210-12, 600.002).

Reference figures are the 2014 BMW i3 BEV label (fueleconomy.gov): 124 MPGe
combined, 137 city, 111 highway, 27 kWh/100 mi, 81 mi. The label prints whole
MPGe and kWh/100 mi, so a check against it carries half a unit of rounding.
"""

import pytest

from evsim.procedures.epa import (
    KWH_PER_GALLON_EQUIVALENT,
    adjusted_consumption,
    adjusted_range,
    combined,
    mpge,
)


def test_mpge_of_the_i3_label():
    # 27 kWh/100 mi -> 33.705 / 0.27 = 124.83 MPGe; the label's 124 comes from the
    # unrounded consumption, 33.705/124 = 0.2718 kWh/mi, which rounds to 27.
    assert mpge(0.27) == pytest.approx(124.833, abs=1e-3)
    assert mpge(KWH_PER_GALLON_EQUIVALENT / 124.0) == pytest.approx(124.0, rel=1e-12)


def test_the_0p7_adjustment_of_consumption_and_range():
    # Raw 196 MPGe city -> label 0.7 x 196 = 137.2 (the i3's 137); in consumption the
    # raw figure is divided by 0.7.
    raw = KWH_PER_GALLON_EQUIVALENT / 196.0
    assert mpge(adjusted_consumption(raw)) == pytest.approx(137.2, rel=1e-12)
    assert adjusted_range(116.0) == pytest.approx(81.2, rel=1e-12)


def test_combined_weights_consumption_not_mpge():
    # City 137, highway 111 MPGe: 0.55/137 + 0.45/111 = 0.0080687 gal/mi -> 123.93 MPGe,
    # the label's 124 (a plain 55/45 mean of MPGe would give 125.3).
    c = KWH_PER_GALLON_EQUIVALENT / 137.0
    h = KWH_PER_GALLON_EQUIVALENT / 111.0
    assert mpge(combined(c, h)) == pytest.approx(123.93, abs=0.01)
    assert combined(90.0, 70.0) == pytest.approx(81.0, rel=1e-12)  # ranges: 49.5 + 31.5
