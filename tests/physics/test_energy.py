"""Energy accounting: eq 1 and 29 (consumption E/d) and eq 2-3 (battery energy
as discharged minus recharged energy, the out/in split).
"""

import math

import pytest

from evsim.physics.energy import (
    battery_energy_wh,
    battery_power_split_w,
    consumption_wh_per_km,
)


def test_eq1_consumption():
    # 1306.7 Wh over 10 km = 130.67 Wh/km (the paper's NEDC case-1 value, Table 4)
    # rel 1e-15: one division
    assert consumption_wh_per_km(1306.7, 10.0) == pytest.approx(130.67, rel=1e-15)


def test_eq29_nedc_distance():
    # NEDC distance 11.02 km (Table 2); 1440 Wh / 11.02 km = 130.6715 Wh/km
    # abs 1e-4: hand value rounded to 4 decimals
    assert consumption_wh_per_km(1440.0, 11.02) == pytest.approx(130.6715, abs=1e-4)


def test_consumption_zero_or_negative_distance_is_nan():
    assert math.isnan(consumption_wh_per_km(100.0, 0.0))
    assert math.isnan(consumption_wh_per_km(100.0, -1.0))


def test_eq3_out_in_split():
    # P_b-out is the power while it is positive, P_b-in while it is negative (reported
    # positive): exact, no arithmetic beyond a sign change
    assert battery_power_split_w(10000.0) == (10000.0, 0.0)
    assert battery_power_split_w(-5000.0) == (0.0, 5000.0)
    assert battery_power_split_w(0.0) == (0.0, 0.0)


def test_eq2_net_of_out_and_in():
    # P = [10, 20, -5, 0, -15] kW held for 0.1 h each: out = (10 + 20) kW * 0.1 h =
    # 3000 Wh; in = (5 + 15) kW * 0.1 h = 2000 Wh; E_bat = 3000 - 2000 = 1000 Wh
    out = sum(battery_power_split_w(p)[0] for p in (10e3, 20e3, -5e3, 0.0, -15e3)) * 0.1
    inn = sum(battery_power_split_w(p)[1] for p in (10e3, 20e3, -5e3, 0.0, -15e3)) * 0.1
    # rel 1e-12: sums of exact integers and one scaling by 0.1
    assert out == pytest.approx(3000.0, rel=1e-12)
    assert inn == pytest.approx(2000.0, rel=1e-12)
    assert battery_energy_wh(out, inn) == pytest.approx(1000.0, rel=1e-12)
    # pure regeneration: 1 Wh returned, nothing out: net -1 Wh (exact)
    assert battery_energy_wh(0.0, 1.0) == -1.0


def test_eq1_from_eq2_nedc_like():
    # eq 2 then eq 1: 1439.9834 Wh out over the NEDC's 11.02 km is 130.67 Wh/km
    # (as 130.67*11.02 = 1439.9834), the paper's NEDC case-1 value.
    net = battery_energy_wh(1439.9834, 0.0)
    # rel 1e-12: one division, round off only
    assert consumption_wh_per_km(net, 11.02) == pytest.approx(130.67, rel=1e-12)
