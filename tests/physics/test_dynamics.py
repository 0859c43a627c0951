"""Longitudinal dynamics, eq 22-28 (grade, rolling, drag with wind, inertia,
transmission resistance, wheel power) and the EPA coast-down road load.

2014 BMW i3 (Table 1 and section 2.2.7): M = 1390 kg, C_d = 0.3, A_F = 2.38 m2,
delta = 1.15, eta_G = 0.97; rho = 1.2 kg/m3 and g = 9.81 m/s2 (evsim's vehicle
file). M*g = 1390 * 9.81 = 13 635.9 N.
"""

import math

import pytest

from evsim.physics.dynamics import (
    aerodynamic_drag_n,
    coastdown_force_n,
    grade_angle_rad,
    grade_resistance_n,
    inertia_resistance_n,
    rolling_resistance_coefficient,
    rolling_resistance_n,
    transmission_resistance_n,
    wheel_power_w,
)
from evsim.units import coastdown_si_from_lbf

MASS = 1390.0
G_ACC = 9.81
CD = 0.3
AREA = 2.38
RHO = 1.2
DELTA = 1.15
ETA_G = 0.97

# rel 1e-12 unless stated: a few float operations, no approximation.
REL = 1e-12


def test_grade_angle():
    assert grade_angle_rad(0.0) == 0.0
    # 100 % grade: rise = run, 45 degrees = pi/4; rel 1e-15: atan(1) to 1 ulp
    assert grade_angle_rad(100.0) == pytest.approx(math.pi / 4.0, rel=1e-15)
    # -5 %: atan(-0.05) = -0.0499583957 (series x - x^3/3 + x^5/5 = -0.05 + 4.1667e-5 - 6.25e-8)
    # abs 1e-10: hand value rounded to 10 decimals
    assert grade_angle_rad(-5.0) == pytest.approx(-0.0499583957, abs=1e-10)


def test_grade_resistance_eq23_uphill_and_downhill():
    # 5 % grade: sin(atan(0.05)) = 0.05/sqrt(1.0025) = 0.05/1.00124922 = 0.04993762
    # R = 13 635.9 N * 0.04993762 = 680.944 N; abs 1e-3 N: hand value rounded to 3 decimals
    up = grade_resistance_n(MASS, G_ACC, grade_angle_rad(5.0))
    down = grade_resistance_n(MASS, G_ACC, grade_angle_rad(-5.0))
    assert up == pytest.approx(680.944, abs=1e-3)
    assert down == pytest.approx(-680.944, abs=1e-3)  # downhill: the grade helps
    assert grade_resistance_n(MASS, G_ACC, 0.0) == 0.0


@pytest.mark.parametrize(
    ("speed", "expected"),
    [
        (0.0, 0.01),  # 0.01 * (1 + 0/100)
        (20.0, 0.012),  # 0.01 * (1 + 20/100) = 0.01 * 1.2
        (-20.0, 0.012),  # magnitude of the speed
        (35.0, 0.0135),  # 0.01 * 1.35 (128 km/h, the paper's validity limit, is 35.6 m/s)
    ],
)
def test_rolling_coefficient_eq28(speed, expected):
    # rel 1e-15: 1 + V/100 and one product, at most a couple of ulps
    assert rolling_resistance_coefficient(speed, 0.01, 100.0) == pytest.approx(expected, rel=1e-15)


def test_rolling_coefficient_constant_with_infinite_scale():
    # V_s = inf: V/inf = 0, so C_RR = c0 exactly
    assert rolling_resistance_coefficient(30.0, 0.01, math.inf) == 0.01


def test_rolling_resistance_eq24():
    # flat: 0.012 * 13 635.9 N * cos(0) = 163.6308 N
    assert rolling_resistance_n(0.012, MASS, G_ACC, 0.0) == pytest.approx(163.6308, rel=REL)
    # 5 %: cos(atan(0.05)) = 1/1.00124922 -> 163.6308/1.00124922 = 163.4266 N
    # abs 1e-4 N: hand value rounded to 4 decimals
    assert rolling_resistance_n(0.012, MASS, G_ACC, grade_angle_rad(5.0)) == pytest.approx(
        163.4266, abs=1e-4
    )


def drag(v, wind):
    return aerodynamic_drag_n(RHO, AREA, CD, v, wind)


def test_aero_drag_eq25_still_air():
    # 0.5 * 1.2 * 2.38 * 0.3 = 0.4284 N/(m/s)^2; * 20^2 = 171.36 N
    assert drag(20.0, 0.0) == pytest.approx(171.36, rel=REL)


def test_aero_drag_tailwind_reduces_drag():
    # tailwind +5 m/s: relative 15 m/s -> 0.4284 * 225 = 96.39 N (< 171.36 N)
    assert drag(20.0, 5.0) == pytest.approx(96.39, rel=REL)


def test_aero_drag_headwind_increases_drag():
    # headwind (negative V_wind) -5 m/s: relative 25 m/s -> 0.4284 * 625 = 267.75 N
    assert drag(20.0, -5.0) == pytest.approx(267.75, rel=REL)


def test_aero_drag_tailwind_faster_than_car_pushes():
    # tailwind 25 m/s on a 20 m/s car: relative -5 m/s -> -0.4284 * 25 = -10.71 N
    assert drag(20.0, 25.0) == pytest.approx(-10.71, rel=REL)


def test_aero_drag_zero_relative_speed():
    assert drag(10.0, 10.0) == 0.0


def test_inertia_resistance_eq26():
    # 1.15 * 1390 kg * 1 m/s2 = 1598.5 N; braking (a = -2) gives -3197 N
    assert inertia_resistance_n(DELTA, MASS, 1.0) == pytest.approx(1598.5, rel=REL)
    assert inertia_resistance_n(DELTA, MASS, -2.0) == pytest.approx(-3197.0, rel=REL)


# Operating point for eq 22/27: flat road, 20 m/s, 1 m/s2, no wind.
R_R = 163.6308  # 0.012 * 13 635.9
R_A = 171.36  # 0.4284 * 400
R_I = 1598.5  # 1.15 * 1390 * 1
R_SUM = 1933.4908  # 163.6308 + 171.36 + 0 + 1598.5


def test_transmission_resistance_eq27():
    # R_T = 1933.4908 * (1 - 0.97)/0.97 = 1933.4908 * 3/97 = 5800.4724/97 = 59.79868 N
    r_t = transmission_resistance_n(R_R, R_A, 0.0, R_I, ETA_G)
    assert r_t == pytest.approx(59.79868, abs=1e-5)  # abs 1e-5 N: hand value to 5 decimals


def test_transmission_resistance_grade_sign():
    # downhill 5 % (-680.944 N): sum = 1933.4908 - 680.944 = 1252.5468 N
    # R_T = 1252.5468 * 3/97 = 38.73856 N; abs 1e-5 N: hand value to 5 decimals
    r_t = transmission_resistance_n(R_R, R_A, -680.944, R_I, ETA_G)
    assert r_t == pytest.approx(38.73856, abs=1e-5)


def test_wheel_power_eq22():
    # (0 + 163.6308 + 171.36 + 1598.5 + 59.79868) * 20 = 1993.28948 * 20 = 39 865.79 W
    r_t = transmission_resistance_n(R_R, R_A, 0.0, R_I, ETA_G)
    p = wheel_power_w(0.0, R_R, R_A, R_I, r_t, 20.0)
    assert p == pytest.approx(39865.79, abs=0.01)  # abs 0.01 W: hand value to 2 decimals


def test_eq27_eq22_consistency_gearbox_loss():
    # R_T*V is the gearbox loss (1 - eta)/eta of the wheel power without R_T:
    # 1933.4908 N * 20 m/s = 38 669.816 W; * 0.03/0.97 = 1195.97 W = 59.79868 N * 20 m/s.
    # Hence eq 22 = 38 669.816 / 0.97 = 39 865.79 W (the motor-side power).
    v = 20.0
    r_t = transmission_resistance_n(R_R, R_A, 0.0, R_I, ETA_G)
    p_no_rt = wheel_power_w(0.0, R_R, R_A, R_I, 0.0, v)
    p_total = wheel_power_w(0.0, R_R, R_A, R_I, r_t, v)
    assert p_no_rt == pytest.approx(38669.816, rel=REL)
    assert r_t * v == pytest.approx(1195.97, abs=0.01)  # abs 0.01 W: hand value to 2 decimals
    # rel 1e-12: exact algebraic identity, float round off only
    assert r_t * v == pytest.approx(p_no_rt * (1.0 - ETA_G) / ETA_G, rel=REL)
    assert p_total == pytest.approx(p_no_rt / ETA_G, rel=REL)


# EPA MY2014 BMW i3 BEV target coefficients (evsim's bmw-i3-2014-bev vehicle file)
A_LBF, B_LBF, C_LBF = 22.9, 0.346, 0.01626


def test_coastdown_force_at_50_mph_matches_epa_formula_in_lbf():
    # EPA in lbf at 50 mph: 22.9 + 0.346*50 + 0.01626*50^2 = 22.9 + 17.3 + 40.65 = 80.85 lbf
    # = 80.85 * 4.4482216152605 = 359.638718 N; 50 mph = 50 * 0.44704 = 22.352 m/s
    a, b, c = coastdown_si_from_lbf(A_LBF, B_LBF, C_LBF)
    f = coastdown_force_n(50.0 * 0.44704, a, b, c)
    assert f == pytest.approx(359.638718, abs=1e-6)  # abs 1e-6 N: hand value to 6 decimals


def test_coastdown_force_uses_speed_magnitude():
    # F = 10 + 2*|V| + 0.5*V^2 at |V| = 4: 10 + 8 + 8 = 26 N, both directions
    assert coastdown_force_n(4.0, 10.0, 2.0, 0.5) == 26.0  # exact: small integers
    assert coastdown_force_n(-4.0, 10.0, 2.0, 0.5) == 26.0
    assert coastdown_force_n(0.0, 10.0, 2.0, 0.5) == 10.0


def test_rolling_temperature_factor_iso_28580():
    from evsim.physics.dynamics import rolling_temperature_factor

    # F_t/F_ref = 1/(1 + K (t - t_ref)), K = 0.008/K, t_ref = 20 degC:
    # at 0 degC 1/(1 - 0.16) = 1.19048; at 30 degC 1/1.08 = 0.92593; at 20 degC 1.
    assert rolling_temperature_factor(0.0, 0.008, 20.0) == pytest.approx(1.19048, rel=1e-5)
    assert rolling_temperature_factor(30.0, 0.008, 20.0) == pytest.approx(0.92593, rel=1e-5)
    assert rolling_temperature_factor(20.0, 0.008, 20.0) == 1.0
    # Held below -20 degC: 1/(1 - 0.32) = 1.47059.
    assert rolling_temperature_factor(-40.0, 0.008, 20.0) == pytest.approx(1.47059, rel=1e-5)
    assert rolling_temperature_factor(-5.0, 0.0, 20.0) == 1.0
