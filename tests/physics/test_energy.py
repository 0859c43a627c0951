"""Energy accounting: eq 1 and 29 (consumption E/d) and eq 2-3 (battery energy
as discharged minus recharged energy, the out/in split).
"""

import math

import numpy as np
import pytest

from evsim.physics.energy import battery_energy_wh, consumption_wh_per_km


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


def test_eq2_out_in_split():
    # P = [10, 20, -5, 0, -15] kW held for 360 s = 0.1 h each:
    # out = (10 + 20) kW * 0.1 h = 3000 Wh; in = (5 + 15) kW * 0.1 h = 2000 Wh;
    # E_bat = 3000 - 2000 = 1000 Wh
    p = np.array([10000.0, 20000.0, -5000.0, 0.0, -15000.0])
    net, out, inn = battery_energy_wh(p, 360.0)
    # rel 1e-12: sums of exact integers and one scaling by 0.1
    assert out == pytest.approx(3000.0, rel=1e-12)
    assert inn == pytest.approx(2000.0, rel=1e-12)
    assert net == pytest.approx(1000.0, rel=1e-12)


def test_eq2_in_is_reported_positive():
    # pure regeneration: -3600 W for 1 s = 1 Wh returned; out 0, net -1 Wh
    net, out, inn = battery_energy_wh(np.array([-3600.0]), 1.0)
    assert out == 0.0
    assert inn == pytest.approx(1.0, rel=1e-15)  # rel 1e-15: 3600/3600
    assert net == pytest.approx(-1.0, rel=1e-15)


def test_eq2_accepts_list_and_empty():
    # a plain list: 2 * 1800 W * 1 s = 3600 W s = 1 Wh out, nothing in
    net, out, inn = battery_energy_wh([1800.0, 1800.0], 1.0)
    assert out == pytest.approx(1.0, rel=1e-15)  # rel 1e-15: 3600/3600
    assert net == pytest.approx(1.0, rel=1e-15)
    assert inn == 0.0
    assert battery_energy_wh(np.array([]), 1.0) == (0.0, 0.0, 0.0)


def test_eq1_from_eq2_nedc_like():
    # eq 2 then eq 1: 1439.9834 W held for 3600 s is 1439.9834 Wh; over the NEDC's
    # 11.02 km that is 1439.9834/11.02 = 130.67 Wh/km (as 130.67*11.02 = 1439.9834),
    # the paper's NEDC case-1 value.
    net, _, _ = battery_energy_wh(np.array([1439.9834]), 3600.0)
    # rel 1e-12: one product and two divisions, round off only
    assert consumption_wh_per_km(net, 11.02) == pytest.approx(130.67, rel=1e-12)
