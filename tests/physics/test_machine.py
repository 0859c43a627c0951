"""Electric machine and inverter: torque envelope (Figure 2C), eq 11 and the
motoring/generating electrical power.

2014 BMW i3 (Table 1): 250 N m, 125 kW, 0-11 400 rpm. The base speed is
125 000 W / 250 N m = 500 rad/s = 500*30/pi = 4774.65 rpm (Table 1: 4775 rpm).
"""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from evsim.physics.machine import (
    electrical_power_w,
    motor_torque_demand_nm,
    rpm_from_radps,
    torque_envelope_nm,
)

T_MAX = 250.0
P_MAX = 125000.0
W_MAX = 11400.0 * math.pi / 30.0  # 11 400 rpm = 1193.81 rad/s


def rpm(n):
    return n * math.pi / 30.0


def test_rpm_from_radps_base_speed():
    # 500 rad/s * 30/pi = 4774.648 rpm, the paper's "125 kW at 4775 rpm"
    # abs 1e-3 rpm: hand value rounded to 3 decimals
    assert rpm_from_radps(500.0) == pytest.approx(4774.648, abs=1e-3)
    # 2*pi rad/s is exactly 60 rpm; rel 1e-15: one product and quotient by pi
    assert rpm_from_radps(2.0 * math.pi) == pytest.approx(60.0, rel=1e-15)


@pytest.mark.parametrize("n_rpm", [0.0, 1000.0, 4000.0, 4474.0])
def test_envelope_constant_torque_below_base_speed(n_rpm):
    assert torque_envelope_nm(rpm(n_rpm), T_MAX, P_MAX, W_MAX) == 250.0  # exact: T_max returned


def test_envelope_at_base_speed_is_max_torque():
    # omega = 500 rad/s: omega*T_max = 125 000 W = P_max -> still the torque branch
    assert torque_envelope_nm(500.0, T_MAX, P_MAX, W_MAX) == 250.0


@pytest.mark.parametrize(
    ("n_rpm", "expected"),
    [
        # T = P*30/(n*pi)
        (4775.0, 249.9816),  # 125000*30/(4775*pi) = 785.34/pi = 249.9816 (just above base)
        (8000.0, 149.2078),  # 125000*30/(8000*pi) = 468.75/pi = 149.2078
        (11000.0, 108.5147),  # 125000*30/(11000*pi) = 340.909/pi = 108.5147
    ],
)
def test_envelope_constant_power_above_base_speed(n_rpm, expected):
    # abs 1e-4 N m: hand values rounded to 4 decimals
    assert torque_envelope_nm(rpm(n_rpm), T_MAX, P_MAX, W_MAX) == pytest.approx(expected, abs=1e-4)


def test_envelope_power_is_125kw_above_base_speed():
    # omega * T = 125 000 W anywhere between base and maximum speed
    w = rpm(9000.0)
    # rel 1e-12: (P/w)*w round trip
    assert torque_envelope_nm(w, T_MAX, P_MAX, W_MAX) * w == pytest.approx(P_MAX, rel=1e-12)


@pytest.mark.parametrize("n_rpm", [11400.0, 11401.0, 15000.0])
def test_envelope_zero_at_and_above_max_speed(n_rpm):
    assert torque_envelope_nm(rpm(n_rpm), T_MAX, P_MAX, W_MAX) == 0.0


def test_envelope_uses_speed_magnitude():
    # -8000 rpm gives the same 149.2078 N m as +8000 rpm (abs 1e-4: rounded hand value)
    assert torque_envelope_nm(-rpm(8000.0), T_MAX, P_MAX, W_MAX) == pytest.approx(
        149.2078, abs=1e-4
    )


def test_torque_demand_eq11():
    # T_Dem = T_Max * D_A = 250 N m * 0.4 = 100 N m; rel 1e-15: a single product
    assert motor_torque_demand_nm(250.0, 0.4) == pytest.approx(100.0, rel=1e-15)
    assert motor_torque_demand_nm(250.0, 0.0) == 0.0
    assert motor_torque_demand_nm(250.0, 1.0) == 250.0


def test_electrical_power_motoring():
    # eta = 0.90 * 0.95 = 0.855; 10 kW shaft / 0.855 = 11 695.906 W drawn
    # abs 1e-3 W: hand value rounded to 3 decimals
    assert electrical_power_w(10000.0, 0.855) == pytest.approx(11695.906, abs=1e-3)


def test_electrical_power_generating():
    # -10 kW shaft * 0.855 = -8550 W returned; rel 1e-15: one product
    assert electrical_power_w(-10000.0, 0.855) == pytest.approx(-8550.0, rel=1e-15)


def test_electrical_power_zero():
    assert electrical_power_w(0.0, 0.855) == 0.0


@given(st.floats(-2e5, 2e5, allow_nan=False), st.floats(0.5, 1.0))
def test_property_losses_are_never_negative(p_mech, eta):
    # Both motoring and generating: the DC side sees at least the shaft power
    # (more drawn, less returned), i.e. the machine never creates energy.
    assert electrical_power_w(p_mech, eta) >= p_mech


def test_load_dependent_power_subtracts_the_no_load_loss():
    from evsim.physics.machine import load_dependent_electrical_power_w

    # Motoring 10 kW at eta 0.8: the map says 12.5 kW, a loss of 2.5 kW. With 1.5 kW of
    # that already in the coast-down road load, 10 + (2.5 - 1.5) = 11 kW is drawn.
    assert load_dependent_electrical_power_w(10_000.0, 0.8, 1500.0) == pytest.approx(11_000.0)
    # Generating 10 kW at eta 0.8: the map gives 8 kW back, a loss of 2 kW; with 1.5 kW
    # of it in the road load, 10 - (2 - 1.5) = 9.5 kW comes back.
    assert load_dependent_electrical_power_w(-10_000.0, 0.8, 1500.0) == pytest.approx(-9500.0)
    # A no-load loss larger than the map's loss at the point: never less than lossless.
    assert load_dependent_electrical_power_w(1000.0, 0.9, 5000.0) == pytest.approx(1000.0)
    assert load_dependent_electrical_power_w(-1000.0, 0.9, 5000.0) == pytest.approx(-1000.0)
    # No no-load loss: the map's power, as eq 11's electrical side.
    assert load_dependent_electrical_power_w(10_000.0, 0.8, 0.0) == pytest.approx(12_500.0)
