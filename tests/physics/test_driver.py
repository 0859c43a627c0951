"""Driver model, eq 6 (PI controller) and the pedal split of Figure 4B.

Covers ``pi_command_pct`` (unsaturated eq 6), ``pi_driver_step`` (saturation to
+-100 % and anti-windup by conditional integration) and ``split_pedal_commands``.
The paper's tuned gains P = 60 %/(m/s) and I = 2 %/m (section 2.2.1) are used.
"""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from evsim.physics.driver import (
    COMMAND_LIMIT_PCT,
    pi_command_pct,
    pi_driver_step,
    split_pedal_commands,
)

P_GAIN = 60.0  # paper section 2.2.1, Table 2
I_GAIN = 2.0  # paper section 2.2.1, Table 2

# rel 1e-12 everywhere below unless stated: a handful of float multiply/adds on
# values of order 1..100, no approximation in the code path.
REL = 1e-12


def test_command_limit_is_100_percent():
    # Paper section 2.2.1: the command spans -100 % .. +100 %.
    assert COMMAND_LIMIT_PCT == 100.0


def test_pi_command_eq6():
    # u = P*e + I*int(e) = 60 * 0.5 m/s + 2 * 1.0 m = 30 + 2 = 32 %
    assert pi_command_pct(0.5, 1.0, P_GAIN, I_GAIN) == pytest.approx(32.0, rel=REL)


def test_pi_command_negative_error():
    # 60 * (-0.25) + 2 * (-0.5) = -15 - 1 = -16 %
    assert pi_command_pct(-0.25, -0.5, P_GAIN, I_GAIN) == pytest.approx(-16.0, rel=REL)


def test_step_unsaturated_integrates():
    # integral' = 1.0 + 0.5 m/s * 0.1 s = 1.05 m; u = 60*0.5 + 2*1.05 = 30 + 2.1 = 32.1 %
    u, integral = pi_driver_step(0.5, 1.0, P_GAIN, I_GAIN, 0.1)
    assert u == pytest.approx(32.1, rel=REL)
    assert integral == pytest.approx(1.05, rel=REL)


def test_step_exactly_at_limit_still_integrates():
    # integral' = 19 + 1*1 = 20; u = 60*1 + 2*20 = 100 %, not above the limit,
    # so the integral advances.
    u, integral = pi_driver_step(1.0, 19.0, P_GAIN, I_GAIN, 1.0)
    assert u == pytest.approx(100.0, rel=REL)
    assert integral == pytest.approx(20.0, rel=REL)


def test_positive_saturation_holds_integral_when_error_pushes_further():
    # trial integral = 0 + 2*1 = 2; u = 60*2 + 2*2 = 124 % > 100 and e > 0:
    # integral held at 0, u = 60*2 + 2*0 = 120 -> clamped to 100 %.
    u, integral = pi_driver_step(2.0, 0.0, P_GAIN, I_GAIN, 1.0)
    assert u == 100.0  # exact: the clamp returns the constant itself
    assert integral == 0.0  # exact: the old value is passed through unchanged


def test_positive_saturation_integrates_when_error_reverses():
    # integral = 70, e = -0.5, dt = 1 -> trial 69.5; u = -30 + 139 = 109 % > 100 but
    # e < 0 unwinds the integral, so it is kept: (100 %, 69.5 m).
    u, integral = pi_driver_step(-0.5, 70.0, P_GAIN, I_GAIN, 1.0)
    assert u == 100.0  # exact: clamp constant
    assert integral == pytest.approx(69.5, rel=REL)


def test_negative_saturation_holds_integral_when_error_pushes_further():
    # trial = 0 - 2*1 = -2; u = -120 - 4 = -124 % < -100 and e < 0: held at 0;
    # u = -120 -> clamped to -100 %.
    u, integral = pi_driver_step(-2.0, 0.0, P_GAIN, I_GAIN, 1.0)
    assert u == -100.0  # exact: clamp constant
    assert integral == 0.0  # exact: passed through


def test_negative_saturation_integrates_when_error_reverses():
    # integral = -70, e = +0.5 -> trial -69.5; u = 30 - 139 = -109 %; e > 0 unwinds:
    # kept. (-100 %, -69.5 m)
    u, integral = pi_driver_step(0.5, -70.0, P_GAIN, I_GAIN, 1.0)
    assert u == -100.0  # exact: clamp constant
    assert integral == pytest.approx(-69.5, rel=REL)


def test_saturated_zero_error_keeps_integral():
    # e = 0: trial = 60 (unchanged); u = 2*60 = 120 -> clamp 100 %; integral 60.
    u, integral = pi_driver_step(0.0, 60.0, P_GAIN, I_GAIN, 1.0)
    assert u == 100.0
    assert integral == pytest.approx(60.0, rel=REL)


def test_windup_does_not_accumulate_over_many_saturated_steps():
    # 1000 steps of a 10 m/s error at dt = 0.1 s would add 1000 m to a free
    # integrator; with anti-windup it stays at its start value 0.
    integral = 0.0
    for _ in range(1000):
        u, integral = pi_driver_step(10.0, integral, P_GAIN, I_GAIN, 0.1)
        assert u == 100.0
    assert integral == 0.0


def test_persistent_error_drives_command_into_saturation():
    # e = 1 m/s, integral 19.95 m, dt = 0.1 s: the held-integral command is
    # 60*1 + 2*19.95 = 99.9 % (not saturated), the trial one 60 + 2*20.05 = 100.1 %.
    # Conditional integration integrates while the controller is unsaturated, so the
    # command must reach the 100 % limit within a step or two; after 100 steps of the
    # same positive error it certainly must be saturated.
    integral = 19.95
    u = 0.0
    for _ in range(100):
        u, integral = pi_driver_step(1.0, integral, P_GAIN, I_GAIN, 0.1)
    assert u == 100.0


def test_integral_stops_exactly_at_the_limit():
    # Same start: the free trial integral 20.05 m would give 100.1 %; the integral
    # advances only to (100 - 60*1)/2 = 20.0 m, where the command is exactly 100 %.
    u, integral = pi_driver_step(1.0, 19.95, P_GAIN, I_GAIN, 0.1)
    assert integral == pytest.approx(20.0, rel=1e-12)  # float arithmetic only
    assert u == pytest.approx(100.0, rel=1e-12)


finite_err = st.floats(-50.0, 50.0, allow_nan=False)
finite_int = st.floats(-1000.0, 1000.0, allow_nan=False)
dt = st.floats(0.001, 1.0, allow_nan=False)


@given(finite_err, finite_int, dt)
def test_property_command_within_limits(e, integral, step):
    u, _ = pi_driver_step(e, integral, P_GAIN, I_GAIN, step)
    assert -100.0 <= u <= 100.0


@given(finite_err, finite_int, dt)
def test_property_integral_held_when_saturating_further(e, integral, step):
    # Already saturated (with the old integral) and the error pushes further:
    # the integral is returned unchanged. Trial command within the limits: it
    # advances by e*dt. In between it advances only up to the limit.
    u_old = P_GAIN * e + I_GAIN * integral
    u_trial = P_GAIN * e + I_GAIN * (integral + e * step)
    _, new_integral = pi_driver_step(e, integral, P_GAIN, I_GAIN, step)
    # always between the old value and the freely advanced one
    lo, hi = sorted((integral, integral + e * step))
    assert lo <= new_integral <= hi
    if (u_old > 100.0 and e > 0.0) or (u_old < -100.0 and e < 0.0):
        assert new_integral == integral
    elif -100.0 <= u_trial <= 100.0:
        assert new_integral == integral + e * step  # exact: same single addition


@pytest.mark.parametrize(
    ("command", "accel", "brake"),
    [
        (50.0, 0.5, 0.0),  # 50 % / 100 % = 0.5 accelerator
        (-30.0, 0.0, 0.3),  # -(-30) / 100 = 0.3 brake
        (0.0, 0.0, 0.0),  # zero command: both released
        (100.0, 1.0, 0.0),  # fully pressed accelerator
        (-100.0, 0.0, 1.0),  # fully pressed brake
        (150.0, 1.0, 0.0),  # beyond +100 %: saturated to 1
        (-250.0, 0.0, 1.0),  # beyond -100 %: saturated to 1
    ],
)
def test_split_pedal_commands(command, accel, brake):
    a, b = split_pedal_commands(command)
    # rel 1e-15 / abs 1e-15: one division by 100, at most 1 ulp off
    assert a == pytest.approx(accel, rel=1e-15, abs=1e-15)
    assert b == pytest.approx(brake, rel=1e-15, abs=1e-15)


@given(st.floats(-1e6, 1e6, allow_nan=False))
def test_property_never_both_pedals(command):
    a, b = split_pedal_commands(command)
    assert a == 0.0 or b == 0.0
    assert 0.0 <= a <= 1.0
    assert 0.0 <= b <= 1.0
    # The sign of the command picks the pedal.
    if command > 0.0:
        assert b == 0.0
    if command < 0.0:
        assert a == 0.0
