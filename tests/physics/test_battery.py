"""Thevenin battery, eq 13-18: terminal voltage (13), the exact RC step (14),
pack voltage/current (15, 16), current from power (17) and its inverse, the
cut-off power limits, the coulombic efficiency, the SoC step (18) and the
per-step current bounds that keep eq 18 within 0..1.

Cell numbers close to evsim's i3 60 Ah cell table at mid SoC: V_OC = 3.7 V,
R0 = 0.5 mOhm, R1 = 0.7 mOhm, C1 = 45 000 F (tau = R1*C1 = 31.5 s), window
2.7-4.15 V; 96 cells in series, 60 Ah (paper Table 1), eta = 0.95 (section 2.2.5).
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from evsim.physics.battery import (
    cell_current_from_power_a,
    cell_power_limits_w,
    charge_limited_currents_a,
    effective_current_a,
    pack_current_a,
    pack_voltage_v,
    polarisation_voltage_step_v,
    soc_step,
    terminal_power_w,
    terminal_voltage_v,
)

VOC = 3.7
R0 = 0.0005
R1 = 0.0007
C1 = 45000.0
TAU = R1 * C1  # 0.0007 * 45 000 = 31.5 s
V_MIN = 2.7
V_MAX = 4.15

# rel 1e-12 unless stated: a few float operations, no approximation.
REL = 1e-12


def test_terminal_voltage_eq13():
    # V_t = 3.7 - 0.0005*100 - 0.05 = 3.7 - 0.05 - 0.05 = 3.6 V
    assert terminal_voltage_v(VOC, R0, 100.0, 0.05) == pytest.approx(3.6, rel=REL)
    # charging -100 A, V1 = -0.05: 3.7 + 0.05 + 0.05 = 3.8 V
    assert terminal_voltage_v(VOC, R0, -100.0, -0.05) == pytest.approx(3.8, rel=REL)


def analytic_v1(v1_0, current, t):
    # Solution of dV1/dt = -V1/(R1*C1) + I/C1 for constant I
    return v1_0 * math.exp(-t / TAU) + R1 * current * (1.0 - math.exp(-t / TAU))


def test_rc_step_one_time_constant():
    # from rest, 100 A for one tau: V1 = R1*I*(1 - e^-1) = 0.07 * 0.6321206 = 0.0442484 V
    v1 = polarisation_voltage_step_v(0.0, 100.0, R1, C1, TAU)
    assert v1 == pytest.approx(0.0442484, abs=1e-7)  # abs 1e-7 V: hand value to 7 decimals
    assert v1 == pytest.approx(analytic_v1(0.0, 100.0, TAU), rel=REL)


@pytest.mark.parametrize(
    ("v1_0", "current", "dt"),
    [(0.0, 100.0, 1.0), (0.03, -200.0, 5.0), (-0.02, 50.0, 100.0), (0.05, 0.0, 10.0)],
)
def test_rc_step_matches_analytic_solution(v1_0, current, dt):
    # rel 1e-12: the same closed form, evaluated in a different order (round off only)
    assert polarisation_voltage_step_v(v1_0, current, R1, C1, dt) == pytest.approx(
        analytic_v1(v1_0, current, dt), rel=REL, abs=1e-15
    )


def test_rc_step_satisfies_ode_for_small_step():
    # eq 14 at V1 = 0.02 V, I = 100 A: dV1/dt = -0.02/31.5 + 100/45 000
    #   = -6.3492e-4 + 2.2222e-3 = 1.5873e-3 V/s
    dt = 1e-3
    v1 = polarisation_voltage_step_v(0.02, 100.0, R1, C1, dt)
    # rel 1e-4: finite difference error ~ dt/(2*tau) = 1.6e-5 of the slope, plus the
    # hand value's 5 significant digits (3e-5)
    assert (v1 - 0.02) / dt == pytest.approx(1.5873e-3, rel=1e-4)


def test_rc_step_composes():
    # exact solution: two steps of 5 s equal one of 10 s (no integration error)
    two = polarisation_voltage_step_v(
        polarisation_voltage_step_v(0.01, 80.0, R1, C1, 5.0), 80.0, R1, C1, 5.0
    )
    one = polarisation_voltage_step_v(0.01, 80.0, R1, C1, 10.0)
    assert two == pytest.approx(one, rel=REL)  # rel 1e-12: round off only


def test_rc_step_steady_state_is_r1_times_i():
    # after 100 tau: V1 -> R1*I = 0.0007 * 100 = 0.07 V (e^-100 ~ 4e-44, invisible)
    v1 = polarisation_voltage_step_v(0.0, 100.0, R1, C1, 100.0 * TAU)
    assert v1 == pytest.approx(0.07, rel=REL)
    # a huge step stays bounded (stable for any dt)
    assert polarisation_voltage_step_v(0.5, 100.0, R1, C1, 1e9) == pytest.approx(0.07, rel=REL)


def test_pack_voltage_eq15():
    # 3.7 V * 96 cells = 355.2 V, the paper's nominal pack voltage (Table 1)
    assert pack_voltage_v(3.7, 96.0) == pytest.approx(355.2, rel=REL)


def test_pack_current_eq16():
    # 100 A * 1 string = 100 A (the i3 pack: 96s1p); 2 strings -> 200 A
    assert pack_current_a(100.0, 1.0) == 100.0
    assert pack_current_a(100.0, 2.0) == 200.0


def test_cell_current_discharge_eq17():
    # P = 365 W: disc = 3.7^2 - 4*0.0005*365 = 13.69 - 0.73 = 12.96 = 3.6^2
    # I = (3.7 - 3.6)/(2*0.0005) = 0.1/0.001 = 100 A; check (3.7 - 0.05)*100 = 365 W.
    # (pack: 365 W * 96 = 35.04 kW)
    i = cell_current_from_power_a(VOC, R0, 365.0)
    assert i == pytest.approx(100.0, rel=1e-12)  # rel 1e-12: sqrt of an exact square


def test_cell_current_charge_eq17():
    # P = -375 W: disc = 13.69 + 0.75 = 14.44 = 3.8^2; I = (3.7 - 3.8)/0.001 = -100 A;
    # check (3.7 + 0.05)*(-100) = -375 W
    i = cell_current_from_power_a(VOC, R0, -375.0)
    assert i == pytest.approx(-100.0, rel=1e-12)  # rel 1e-12: sqrt of an exact square


def test_cell_current_eq17_root_is_consistent_and_smaller():
    i = cell_current_from_power_a(VOC, R0, 365.0)
    # P = (V - R0*I)*I holds for the returned current
    assert (VOC - R0 * i) * i == pytest.approx(365.0, rel=1e-12)  # rel 1e-12: round off
    # the other root is (3.7 + 3.6)/0.001 = 7300 A; the smaller (100 A) is chosen, so
    # the terminal voltage 3.65 V is above V_OC/2 = 1.85 V
    assert i < 7300.0
    assert VOC - R0 * i > VOC / 2.0


def test_cell_current_zero_power():
    assert cell_current_from_power_a(VOC, R0, 0.0) == 0.0


def test_cell_current_beyond_max_transfer():
    # max transferable V^2/(4*R0) = 13.69/0.002 = 6845 W; beyond it the current at
    # the maximum, V/(2*R0) = 3.7/0.001 = 3700 A, is returned
    # abs 1e-4 A at exactly 6845 W: the discriminant 13.69 - 13.69 keeps a round-off
    # residue ~ eps*V^2 = 3e-15 V^2, whose sqrt (5.5e-8 V) / 0.001 ohm is 5.5e-5 A
    assert cell_current_from_power_a(VOC, R0, 6845.0) == pytest.approx(3700.0, abs=1e-4)
    # rel 1e-12 beyond it: the discriminant is clamped to 0, so I = V/(2*R0) exactly
    assert cell_current_from_power_a(VOC, R0, 10000.0) == pytest.approx(3700.0, rel=1e-12)


@given(st.floats(3.0, 4.2), st.floats(2e-4, 3e-3), st.floats(-1.0, 1.0))
def test_property_eq17_round_trip(voc, r0, fraction):
    # admissible powers: from a charge of the same magnitude up to the max transfer
    p_max = voc * voc / (4.0 * r0)
    p = fraction * p_max
    i = cell_current_from_power_a(voc, r0, p)
    # abs 1e-9*p_max (both checks): the round-off error of the quadratic formula is a few ulps of
    # V^2 (cancellation in V - sqrt(.), and sqrt near the vertex), i.e. ~1e-15 of p_max;
    # 1e-9 leaves ample margin
    assert (voc - r0 * i) * i == pytest.approx(p, abs=1e-9 * p_max)
    assert terminal_power_w(voc, r0, i) == pytest.approx(p, abs=1e-9 * p_max)
    # smaller root: never beyond the vertex V/(2*R0)
    assert i <= voc / (2.0 * r0) * (1.0 + 1e-12)


def test_cell_power_limits_hand_values():
    # P_max = 2.7*(3.7 - 2.7)/0.0005 = 2.7/0.0005 = 5400 W
    # P_min = 4.15*(3.7 - 4.15)/0.0005 = 4.15*(-0.45)/0.0005 = -1.8675/0.0005 = -3735 W
    p_max, p_min = cell_power_limits_w(VOC, R0, V_MIN, V_MAX)
    # rel 1e-12: 3.7 - 2.7 etc. are not exact in binary; round off only
    assert p_max == pytest.approx(5400.0, rel=REL)
    assert p_min == pytest.approx(-3735.0, rel=REL)


def test_terminal_voltage_at_power_limits_equals_cutoff():
    # at P_max: disc = 13.69 - 0.002*5400 = 2.89 = 1.7^2, I = (3.7 - 1.7)/0.001 = 2000 A,
    # V_t = 3.7 - 0.0005*2000 = 2.7 V = V_min
    # at P_min: disc = 13.69 + 0.002*3735 = 21.16 = 4.6^2, I = (3.7 - 4.6)/0.001 = -900 A,
    # V_t = 3.7 + 0.45 = 4.15 V = V_max
    p_max, p_min = cell_power_limits_w(VOC, R0, V_MIN, V_MAX)
    i_max = cell_current_from_power_a(VOC, R0, p_max)
    i_min = cell_current_from_power_a(VOC, R0, p_min)
    # rel 1e-9 on the currents: sqrt(2.89) from a difference 13.69 - 10.8 loses ~1 digit
    assert i_max == pytest.approx(2000.0, rel=1e-9)
    assert i_min == pytest.approx(-900.0, rel=1e-9)
    # abs 1e-9 V: the currents' 1e-9 relative error times R0*I (<= 1 V)
    assert terminal_voltage_v(VOC, R0, i_max, 0.0) == pytest.approx(V_MIN, abs=1e-9)
    assert terminal_voltage_v(VOC, R0, i_min, 0.0) == pytest.approx(V_MAX, abs=1e-9)


def test_cell_power_limits_clamped_outside_window():
    # V_OC = 2.6 V below V_min: 2.7*(2.6 - 2.7) < 0 -> no discharge (0)
    p_max, _ = cell_power_limits_w(2.6, R0, V_MIN, V_MAX)
    assert p_max == 0.0
    # V_OC = 4.2 V above V_max: 4.15*(4.2 - 4.15) > 0 -> no charge (0)
    _, p_min = cell_power_limits_w(4.2, R0, V_MIN, V_MAX)
    assert p_min == 0.0


def test_coulombic_efficiency_discharge():
    # 100 A / 0.95 = 105.263158 A drawn from the charge
    # abs 1e-6 A: hand value to 6 decimals
    assert effective_current_a(100.0, 0.95) == pytest.approx(105.263158, abs=1e-6)


def test_coulombic_efficiency_charge():
    # -100 A * 0.95 = -95 A stored; rel 1e-15: a single product
    assert effective_current_a(-100.0, 0.95) == pytest.approx(-95.0, rel=1e-15)


def test_coulombic_efficiency_zero():
    assert effective_current_a(0.0, 0.95) == 0.0


def test_soc_step_full_capacity_hour():
    # 60 A for 3600 s on a 60 Ah cell: 60*3600/(3600*60) = 1.0 -> SoC 1.0 -> 0.0
    # abs 1e-15: exact products of small integers, one division
    assert soc_step(1.0, 60.0, 60.0, 3600.0) == pytest.approx(0.0, abs=1e-15)


def test_soc_step_with_efficiency():
    # discharge: 60/0.95 = 63.157895 A for 36 s: 63.157895*36/216 000 = 0.0105263
    # charge: -60*0.95 = -57 A for 36 s: SoC rises 57*36/216 000 = 0.0095
    d = soc_step(0.5, effective_current_a(60.0, 0.95), 60.0, 36.0)
    c = soc_step(0.5, effective_current_a(-60.0, 0.95), 60.0, 36.0)
    assert d == pytest.approx(0.5 - 0.0105263, abs=1e-7)  # abs 1e-7: hand value to 7 d.p.
    assert c == pytest.approx(0.5 + 0.0095, rel=REL)


def test_terminal_power_inverse_of_eq17():
    # P = (V - R0*I)*I: 100 A -> (3.7 - 0.05)*100 = 365 W; -100 A -> 3.75*(-100) = -375 W
    # rel 1e-12: two float operations
    assert terminal_power_w(VOC, R0, 100.0) == pytest.approx(365.0, rel=REL)
    assert terminal_power_w(VOC, R0, -100.0) == pytest.approx(-375.0, rel=REL)
    assert terminal_power_w(VOC, R0, 0.0) == 0.0


def test_terminal_power_held_at_max_power_point():
    # beyond I = V/(2*R0) = 3700 A the current is held there:
    # (3.7 - 0.0005*3700)*3700 = 1.85*3700 = 6845 W = V^2/(4*R0)
    assert terminal_power_w(VOC, R0, 3700.0) == pytest.approx(6845.0, rel=REL)
    assert terminal_power_w(VOC, R0, 5000.0) == pytest.approx(6845.0, rel=REL)


def test_charge_limited_currents_hand_values():
    # SoC 0.5, 60 Ah, eta 0.95, dt 1 s: charge left 0.5*60 Ah = 30 Ah = 108 000 A s
    # discharge: 108 000 A * 0.95 = 102 600 A (draws 102 600/0.95 = 108 000 A of charge)
    # charge: -108 000 A / 0.95 = -113 684.21 A (stores 113 684.21*0.95 = 108 000 A)
    i_dis, i_chg = charge_limited_currents_a(0.5, 60.0, 0.95, 1.0)
    assert i_dis == pytest.approx(102600.0, rel=REL)
    assert i_chg == pytest.approx(-113684.21, abs=0.005)  # abs 0.005 A: 2 decimals


def test_charge_limited_currents_empty_and_fill_exactly():
    # eq 18 with these currents ends exactly at SoC 0 and 1 (the round trip
    # I*eta/eta); abs 1e-12: round off of a few operations on numbers of order 1
    i_dis, i_chg = charge_limited_currents_a(0.3, 60.0, 0.95, 0.1)
    assert soc_step(0.3, effective_current_a(i_dis, 0.95), 60.0, 0.1) == pytest.approx(
        0.0, abs=1e-12
    )
    assert soc_step(0.3, effective_current_a(i_chg, 0.95), 60.0, 0.1) == pytest.approx(
        1.0, abs=1e-12
    )


def test_charge_limited_currents_at_and_beyond_bounds():
    # full cell: no charge current; empty cell: no discharge current
    assert charge_limited_currents_a(1.0, 60.0, 0.95, 1.0)[1] == 0.0
    assert charge_limited_currents_a(0.0, 60.0, 0.95, 1.0)[0] == 0.0
    # SoC outside 0..1 is treated as the bound, never as a reversed current
    assert charge_limited_currents_a(1.2, 60.0, 0.95, 1.0)[1] == 0.0
    assert charge_limited_currents_a(-0.1, 60.0, 0.95, 1.0)[0] == 0.0


def test_resistance_temperature_factor_piecewise_arrhenius():
    from evsim.physics.battery import resistance_temperature_factor

    t = np.array([5.0, 15.0, 25.0, 35.0])
    f = np.array([2.0, 1.3, 1.0, 0.8])
    # At the table points: the table.
    assert resistance_temperature_factor(t, t, f) == pytest.approx(f, rel=1e-12)
    # Between 15 and 25 degC, ln f is linear in 1/T. At 20 degC (293.15 K):
    # w = (1/293.15 - 1/298.15) / (1/288.15 - 1/298.15) = 0.491472, f = 1.3**w = 1.137627.
    assert resistance_temperature_factor(20.0, t, f) == pytest.approx(1.137627, rel=1e-6)
    # Below 5 degC the 5-15 degC activation energy carries on. At -15 degC (258.15 K):
    # slope = ln(2/1.3) / (1/278.15 - 1/288.15) = 3452.6 K;
    # f = 2 * exp(3452.68 * (1/258.15 - 1/278.15)) = 5.2322.
    assert resistance_temperature_factor(-15.0, t, f) == pytest.approx(5.2322, rel=1e-4)
    # Above 35 degC, the 25-35 degC segment: falling further.
    assert resistance_temperature_factor(45.0, t, f) < 0.8


def test_preset_cell_resistance_rises_in_the_cold():
    import evsim

    cv = evsim.load_vehicle("bmw-i3-2014-bev").compile()
    # Normalised at the cell table's 25 degC; the Samsung data at 50 % SoC give
    # 2.301/1.147 = 2.0 at 5 degC, so the SoC-mean factor is of that size (+-15 %).
    assert float(cv.resistance_factor_at(25.0)) == pytest.approx(1.0, abs=1e-12)
    assert float(cv.resistance_factor_at(5.0)) == pytest.approx(2.0, rel=0.15)
    f = cv.resistance_factor_at(np.array([-20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0]))
    assert np.all(np.diff(f) < 0.0)
