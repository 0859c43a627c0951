"""Cabin climate control (evsim.physics.hvac, eq H1-H7)."""

from __future__ import annotations

import numpy as np
import pytest

from evsim.physics.hvac import (
    cabin_heat_loss_w,
    cabin_temperature_step_c,
    heater_core_heat_w,
    heater_power_w,
    hvac_electric_power_w,
    hvac_heat_request_w,
    hvac_power_trace_w,
    loop_target_temperature_c,
)

# The preset's parameters (bmw-i3-2014-rex.yaml, hvac section).
UA, C_CAB, TAU, QMAX, QCOOL, COP_C, BLOWER = 90.0, 60_000.0, 300.0, 5500.0, 4000.0, 2.0, 150.0
C_LOOP, UA_CORE, LOOP_MAX, TAU_LOOP = 23_000.0, 100.0, 85.0, 60.0


def _trace(
    ambient_c: float,
    setpoint_c: float,
    n: int,
    dt: float = 1.0,
    cabin0=None,
    solar=0.0,
    occupant=0.0,
):
    amb = np.full(n, ambient_c)
    p, cab = np.empty(n), np.empty(n)
    hvac_power_trace_w(
        amb,
        np.ones(n),
        setpoint_c,
        ambient_c if cabin0 is None else cabin0,
        dt,
        UA,
        C_CAB,
        solar,
        occupant,
        TAU,
        QMAX,
        1.0,
        QCOOL,
        COP_C,
        BLOWER,
        C_LOOP,
        UA_CORE,
        LOOP_MAX,
        TAU_LOOP,
        p,
        cab,
    )
    return p, cab


def test_heat_loss_and_request_by_hand():
    # UA (T_cab - T_amb) = 90 * (22 - (-10)) = 2880 W.
    assert cabin_heat_loss_w(22.0, -10.0, UA) == pytest.approx(2880.0)
    # At the set point the request is the steady loss minus the gains:
    # 90 * 32 - 300 - 100 = 2480 W; 2 K below it adds 60000 * 2 / 300 = 400 W.
    assert hvac_heat_request_w(22.0, 22.0, -10.0, UA, 300.0, 100.0, C_CAB, TAU) == pytest.approx(
        2480.0
    )
    assert hvac_heat_request_w(22.0, 20.0, -10.0, UA, 300.0, 100.0, C_CAB, TAU) == pytest.approx(
        2880.0
    )


def test_loop_and_core_by_hand():
    # 2000 W asked with the cabin at 10 degC: loop target 10 + 2000/100 = 30 degC;
    # capped at 85 degC for 20 kW.
    assert loop_target_temperature_c(10.0, 2000.0, UA_CORE, LOOP_MAX) == pytest.approx(30.0)
    assert loop_target_temperature_c(10.0, 20_000.0, UA_CORE, LOOP_MAX) == 85.0
    # A loop at 40 degC and cabin at 10: the core could give 3000 W; it gives the 2000 asked.
    assert heater_core_heat_w(40.0, 10.0, UA_CORE, 2000.0) == pytest.approx(2000.0)
    assert heater_core_heat_w(5.0, 10.0, UA_CORE, 2000.0) == 0.0  # a colder loop gives none
    # Heater: core heat plus C_loop (target - T)/tau = 2000 + 23000 * 20 / 60 = 9667 W,
    # limited to 5500 W.
    assert heater_power_w(2000.0, 10.0, 30.0, C_LOOP, TAU_LOOP, QMAX) == QMAX
    assert heater_power_w(2000.0, 29.0, 30.0, C_LOOP, TAU_LOOP, QMAX) == pytest.approx(
        2000.0 + 23000.0 / 60.0
    )


def test_electric_power_by_hand():
    # PTC heater: 3000 W of heat is 3000 W; cooling 1000 W at COP 2 is 500 W; + blower.
    assert hvac_electric_power_w(3000.0, 1.0, COP_C, BLOWER) == pytest.approx(3150.0)
    assert hvac_electric_power_w(-1000.0, 1.0, COP_C, BLOWER) == pytest.approx(650.0)


def test_cabin_step_by_hand():
    # 1000 W net into 60 kJ/K for 6 s: +0.1 K.
    assert cabin_temperature_step_c(20.0, 20.0, 1000.0, 0.0, 0.0, UA, C_CAB, 6.0) == pytest.approx(
        20.1
    )


def test_soaked_cold_car_heats_at_full_power_then_settles():
    p, cab = _trace(-17.0, 22.2, 4 * 3600)
    # The first minutes: the heater at its 5.5 kW limit (plus the blower).
    assert p[0] == pytest.approx(QMAX + BLOWER)
    assert np.all(p[:300] == pytest.approx(QMAX + BLOWER))
    # After hours: the steady loss UA (T_set - T_amb) = 90 * 39.2 = 3528 W (+ blower),
    # the cabin at the set point. 1 % covers what is left of the approach.
    assert p[-1] == pytest.approx(90.0 * 39.2 + BLOWER, rel=0.01)
    assert cab[-1] == pytest.approx(22.2, abs=0.05)


def test_hot_car_cools_within_capacity():
    p, cab = _trace(35.0, 22.2, 3 * 3600, cabin0=50.0)
    # Start: cooling asked far beyond 4 kW: 4000 / COP 2 = 2000 W (+ blower).
    assert p[0] == pytest.approx(QCOOL / COP_C + BLOWER)
    # Steady: UA (35 - 22.2) = 1152 W of heat removed at COP 2 = 576 W (+ blower).
    assert p[-1] == pytest.approx(1152.0 / COP_C + BLOWER, rel=0.01)
    assert cab[-1] == pytest.approx(22.2, abs=0.05)


def test_more_cold_more_power():
    e = [_trace(t, 22.0, 1800)[0].sum() for t in (20.0, 5.0, -10.0)]
    assert e[0] < e[1] < e[2]
