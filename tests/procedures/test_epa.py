"""EPA 5-cycle consumption, eq 30-34, checked against the paper's own Table 4.

The paper prints the cycle values and the derived values to 2 decimals (the
combined value to 1 decimal). Tolerances: half a unit of the printed last decimal
(0.005, or 0.05 for combined) plus the propagation of the inputs' own +-0.005
rounding, sum_i |d out/d in_i| * 0.005 <= 1.39 * 0.005 = 0.007 (largest sensitivity
sum, highway FC, 1.38) -> abs 0.012 for 2-decimal values and abs 0.056 for combined.
"""

import pytest

from evsim.procedures.epa import (
    city_fc,
    city_running_fe,
    combined_fc,
    five_cycle,
    highway_fc,
    highway_running_fe,
)

TOL2 = 0.012  # 2-decimal paper values, see module docstring
TOL1 = 0.056  # 1-decimal paper value (combined), see module docstring

CASE1 = {"ftp": 114.58, "sc03": 111.69, "us06": 191.69, "hwfet": 139.99}
CASE2 = {"ftp": 130.95, "sc03": 147.42, "us06": 201.93, "hwfet": 146.28}
# Table 4: 1/CityRunning FE, City FC, 1/HighwayRunning FE, Highway FC, Combined FC
EXPECTED1 = (118.44, 130.87, 176.30, 194.81, 159.6)
EXPECTED2 = (137.52, 151.96, 187.18, 206.83, 176.6)


@pytest.mark.parametrize(
    ("cycles", "expected"), [(CASE1, EXPECTED1), (CASE2, EXPECTED2)], ids=["case1", "case2"]
)
def test_individual_equations_reproduce_table4(cycles, expected):
    crf = city_running_fe(cycles["ftp"], cycles["us06"], cycles["sc03"])
    hrf = highway_running_fe(cycles["us06"], cycles["hwfet"], cycles["sc03"], cycles["ftp"])
    assert 1.0 / crf == pytest.approx(expected[0], abs=TOL2)  # eq 30
    assert city_fc(crf) == pytest.approx(expected[1], abs=TOL2)  # eq 31
    assert 1.0 / hrf == pytest.approx(expected[2], abs=TOL2)  # eq 32
    assert highway_fc(hrf) == pytest.approx(expected[3], abs=TOL2)  # eq 33
    assert combined_fc(city_fc(crf), highway_fc(hrf)) == pytest.approx(
        expected[4], abs=TOL1
    )  # eq 34


@pytest.mark.parametrize(
    ("cycles", "expected"), [(CASE1, EXPECTED1), (CASE2, EXPECTED2)], ids=["case1", "case2"]
)
def test_five_cycle_reproduces_table4(cycles, expected):
    r = five_cycle(cycles["ftp"], cycles["us06"], cycles["sc03"], cycles["hwfet"])
    assert r["city_running"] == pytest.approx(expected[0], abs=TOL2)
    assert r["city_fc"] == pytest.approx(expected[1], abs=TOL2)
    assert r["highway_running"] == pytest.approx(expected[2], abs=TOL2)
    assert r["highway_fc"] == pytest.approx(expected[3], abs=TOL2)
    assert r["combined_fc"] == pytest.approx(expected[4], abs=TOL1)


def test_eq31_eq33_from_paper_running_values():
    # 118.44/0.905 = 130.8729 (paper: 130.87); 176.30/0.905 = 194.8066 (paper: 194.81)
    # abs 1e-4: hand values rounded to 4 decimals
    assert city_fc(1.0 / 118.44) == pytest.approx(130.8729, abs=1e-4)
    assert highway_fc(1.0 / 176.30) == pytest.approx(194.8066, abs=1e-4)


def test_eq34_weights():
    # 0.55*130.87 + 0.45*194.81 = 71.9785 + 87.6645 = 159.643 (paper: 159.6)
    # rel 1e-12: two products and a sum
    assert combined_fc(130.87, 194.81) == pytest.approx(159.643, rel=1e-12)


def test_equal_cycles():
    # all four cycles at 100 Wh/km: eq 30 weights 0.82*(0.89 + 0.11) + 0.18 = 1, SC03 term 0
    # -> 1/CityRunning = 100, City FC = 100/0.905 = 110.4972;
    # eq 32: 1.007*(0.79 + 0.21)/100 -> 1/HighwayRunning = 100/1.007 = 99.3049,
    # Highway FC = 99.3049/0.905 = 109.7291; combined 0.55*110.4972 + 0.45*109.7291
    # = 60.7735 + 49.3781 = 110.1516
    r = five_cycle(100.0, 100.0, 100.0, 100.0)
    # abs 1e-4 (5e-4 for combined, built from rounded intermediates): hand values to 4 d.p.
    assert r["city_running"] == pytest.approx(100.0, abs=1e-4)
    assert r["city_fc"] == pytest.approx(110.4972, abs=1e-4)
    assert r["highway_running"] == pytest.approx(99.3049, abs=1e-4)
    assert r["highway_fc"] == pytest.approx(109.7291, abs=1e-4)
    assert r["combined_fc"] == pytest.approx(110.1516, abs=5e-4)


def test_air_conditioning_raises_city_consumption():
    # a higher SC03 consumption (1/SC03 smaller) lowers both running FEs
    base = five_cycle(114.58, 191.69, 111.69, 139.99)
    hot = five_cycle(114.58, 191.69, 147.42, 139.99)
    assert hot["city_fc"] > base["city_fc"]
    assert hot["highway_fc"] > base["highway_fc"]
