"""Single-speed transmission, eq 19-21 and the motor-speed relation omega = G*V/r_d.

2014 BMW i3: G = 9.7, eta_G = 0.97, r_d = 0.3638 m (Table 1, section 2.2.6).
"""

import math

import pytest

from evsim.physics.transmission import (
    motor_power_regen_w,
    motor_speed_radps,
    tractive_force_n,
    wheel_power_traction_w,
)

GEAR = 9.7
ETA_G = 0.97
R_D = 0.3638


def test_motor_speed_at_20_mps():
    # omega = 9.7 * 20 / 0.3638 = 194 / 0.3638 = 533.2600 rad/s
    # abs 1e-4 rad/s: hand value rounded to 4 decimals
    assert motor_speed_radps(20.0, GEAR, R_D) == pytest.approx(533.2600, abs=1e-4)


def test_top_speed_within_motor_range():
    # Table 1: top speed 150 km/h = 41.667 m/s -> 41.667*9.7/0.3638 = 1110.96 rad/s
    # = 10 609 rpm, inside the 0-11 400 rpm operating range.
    w = motor_speed_radps(150.0 / 3.6, GEAR, R_D)
    assert w * 30.0 / math.pi == pytest.approx(10609.0, abs=1.0)  # abs 1 rpm: rounded
    assert w * 30.0 / math.pi < 11400.0


def test_motor_speed_zero():
    assert motor_speed_radps(0.0, GEAR, R_D) == 0.0


def test_tractive_force_eq21():
    # F = 250 N m * 9.7 * 0.97 / 0.3638 = 2352.25 / 0.3638 = 6465.7779 N
    # abs 1e-4 N: hand value rounded to 4 decimals
    assert tractive_force_n(250.0, GEAR, ETA_G, R_D) == pytest.approx(6465.7779, abs=1e-4)


def test_tractive_power_is_motor_power_times_eta():
    # 100 N m at 20 m/s: omega = 533.26003 rad/s, shaft power 53 326.003 W;
    # F = 100*9.7*0.97/0.3638 = 940.9/0.3638 = 2586.3112 N, F*V = 51 726.22 W,
    # which is 53 326.003 W * 0.97 (eq 19: the wheels get eta_G of the shaft power).
    # abs 0.01 W: hand value rounded to 2 decimals
    assert tractive_force_n(100.0, GEAR, ETA_G, R_D) * 20.0 == pytest.approx(51726.22, abs=0.01)


def test_wheel_power_traction_eq19():
    # motor 100 N m at 500 rad/s (50 kW); eq 19, eta_G = P_w/P_m, gives the wheels
    # 0.97 * 50 000 = 48 500 W (e.g. T = 100*9.7*0.97 = 940.9 N m at 500/9.7 rad/s)
    # rel 1e-12: one product, round off only
    assert wheel_power_traction_w(50_000.0, 0.97) == pytest.approx(48_500.0, rel=1e-12)
    assert wheel_power_traction_w(50_000.0, 0.97) == pytest.approx(940.9 * 500.0 / 9.7, rel=1e-12)


def test_motor_power_regen_eq20():
    # regeneration: wheel 1000 N m at 50 rad/s = 50 000 W in; eq 20, eta_G = P_m/P_w,
    # gives the motor 0.97 * 50 000 = 48 500 W (e.g. 97 N m at 500 rad/s)
    assert motor_power_regen_w(50_000.0, 0.97) == pytest.approx(97.0 * 500.0, rel=1e-12)
