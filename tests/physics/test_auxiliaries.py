"""Auxiliary devices, eq 12: P_Dem = P_Ac/(eta_DC/DC * eta_12V_bat), with the
paper's eta_DC/DC = 0.90 (section 2.2.3), eta_12V_bat = 0.80 (section 2.2.5) and the
device powers of Table 3.
"""

import pytest

from evsim.physics.auxiliaries import aux_power_demand_w

ETA_DCDC = 0.90
ETA_LV = 0.80


def test_eq12_300_w():
    # 300 W / (0.9*0.8) = 300/0.72 = 416.67 W
    # abs 0.005 W: hand value rounded to 2 decimals
    assert aux_power_demand_w(300.0, ETA_DCDC, ETA_LV) == pytest.approx(416.67, abs=0.005)


def test_eq12_epa_day_time_devices():
    # Table 3: head and tail lamps 120 + driving control 150 + energy management 150 = 420 W
    # -> 420/0.72 = 583.33 W; abs 0.005 W: hand value rounded to 2 decimals
    assert aux_power_demand_w(420.0, ETA_DCDC, ETA_LV) == pytest.approx(583.33, abs=0.005)


def test_eq12_sc03_with_air_conditioning():
    # SC03 adds the 500 W air conditioner: 920/0.72 = 1277.78 W (abs 0.005: 2 decimals)
    assert aux_power_demand_w(920.0, ETA_DCDC, ETA_LV) == pytest.approx(1277.78, abs=0.005)


def test_eq12_no_devices():
    assert aux_power_demand_w(0.0, ETA_DCDC, ETA_LV) == 0.0


def test_eq12_lossless_chain():
    # with both efficiencies 1 the demand equals the device power
    assert aux_power_demand_w(150.0, 1.0, 1.0) == 150.0
