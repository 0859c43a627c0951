"""Invariants of the whole simulation, checked on random inputs with hypothesis.

* The energy audit closes: the terms of the breakdown add up to the net battery
  terminal energy (eq 2).
* The state of charge stays within 0..1, whatever the start and the load.
* Regeneration never returns more than the kinetic and potential energy the car
  gave up, and the battery never receives more than the wheels gave.
* The distance driven equals the integral of the simulated speed.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import evsim
from evsim.cycles import Cycle

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(scope="module")
def rex() -> evsim.Vehicle:
    return evsim.load_vehicle("bmw-i3-2014-rex")


@pytest.fixture(scope="module")
def bev() -> evsim.Vehicle:
    return evsim.load_vehicle("bmw-i3-2014-bev")


@st.composite
def random_cycles(draw) -> Cycle:
    """A random speed schedule: 1 Hz points, speeds 0..45 m/s, optional grade up to +-20 %."""
    n = draw(st.integers(min_value=5, max_value=150))
    speeds = draw(st.lists(st.floats(0.0, 45.0), min_size=n, max_size=n))
    speeds[0] = 0.0
    t = np.arange(n, dtype=float)
    grade = None
    if draw(st.booleans()):
        grade = np.array(draw(st.lists(st.floats(-20.0, 20.0), min_size=n, max_size=n)))
    return Cycle("random", t, np.array(speeds), grade)


inputs = st.fixed_dictionaries(
    {
        "cycle": random_cycles(),
        "dt_s": st.sampled_from([0.05, 0.1, 0.25, 0.4]),
        "soc_start": st.floats(0.0, 1.0),
        "aux_power_w": st.floats(0.0, 5000.0),
        "mass_kg": st.floats(900.0, 2500.0),
        "preset": st.sampled_from(["rex", "bev"]),
        # Road conditions: an ambient temperature changes the air density, the tyres' rolling
        # resistance and the cell resistance; a set point adds the climate-control load.
        "ambient_c": st.one_of(st.none(), st.floats(-30.0, 45.0)),
        "cabin_setpoint_c": st.one_of(st.none(), st.floats(16.0, 28.0)),
    }
)


def _run(case, rex, bev):
    base = rex if case["preset"] == "rex" else bev
    v = base.with_overrides({"body.mass_kg": case["mass_kg"]})
    return evsim.simulate(
        v,
        case["cycle"],
        dt_s=case["dt_s"],
        soc_start=case["soc_start"],
        aux_power_w=case["aux_power_w"],
        aux="case2",
        ambient_c=case.get("ambient_c"),
        cabin_setpoint_c=case.get("cabin_setpoint_c"),
    )


@SETTINGS
@given(case=inputs)
def test_energy_audit_closes(case, rex, bev):
    r = _run(case, rex, bev)
    a = r.audit
    # Every term is integrated with the same rectangle rule as the kernel's power
    # flows, so the closure is exact up to float round-off: 1e-9 of the largest flow.
    scale = max(r.summary["battery_out_wh"], r.summary["battery_in_wh"], 1e-3)
    assert abs(a["residual_wh"]) <= 1e-9 * scale + 1e-9


@SETTINGS
@given(case=inputs)
def test_soc_stays_within_bounds(case, rex, bev):
    soc = _run(case, rex, bev).channel("soc")
    assert np.all(soc >= 0.0)
    assert np.all(soc <= 1.0)


@SETTINGS
@given(case=inputs)
def test_regen_bounded_by_energy_released(case, rex, bev):
    r = _run(case, rex, bev)
    released = r.released_energy_wh
    wheel = r.regen_wheel_energy_wh
    to_battery = r.summary["regen_energy_wh"]
    # Exact inequalities of the energy flows; 1e-9 Wh absorbs float round-off.
    assert wheel <= released + 1e-9
    assert to_battery <= wheel + 1e-9


@SETTINGS
@given(case=inputs)
def test_distance_is_integral_of_speed(case, rex, bev):
    r = _run(case, rex, bev)
    v = r.channel("speed_mps")
    # The kernel advances distance with the mean speed of each step (trapezoid rule).
    trapezoid_km = float(np.sum(0.5 * (v[1:] + v[:-1])) * r.dt_s / 1000.0)
    assert r.distance_km == pytest.approx(trapezoid_km, rel=1e-9, abs=1e-12)
    assert np.all(v >= 0.0)


@pytest.mark.parametrize("name", evsim.list_cycles())
def test_audit_on_every_bundled_cycle(name, rex, bev):
    """Target: audit residual below 0.1 % of battery energy on every cycle."""
    for v in (rex, bev):
        for aux in ("none", "case2"):
            s = evsim.simulate(v, name, aux=aux).summary
            assert abs(s["energy_balance_residual_pct"]) < 0.1


def test_regen_off_above_max_soc(rex):
    """From a full battery (SoC 1.0 > 0.95) no energy flows back until SoC falls to 0.95."""
    r = evsim.simulate(rex, "sc03", soc_start=1.0)
    soc = r.channel("soc")
    p = r.channel("battery_power_w")
    above = soc > 0.95
    # Only the steps while SoC is still above the cut-off: none may charge the battery.
    assert above.sum() > 100  # SC03 uses less than 5 % SoC, so most steps qualify
    assert np.all(p[above] >= 0.0)


def test_more_aux_load_more_energy(rex):
    e = [
        evsim.simulate(rex, "udds", aux_power_w=w).summary["battery_energy_wh"]
        for w in (0.0, 500.0, 1000.0)
    ]
    assert e[0] < e[1] < e[2]
    # Hand check: 500 W over the 1369 s UDDS is 500*1369/3600 = 190.14 Wh drawn at the
    # terminals; the traction part is unchanged, so the step is that within 1 Wh.
    assert e[1] - e[0] == pytest.approx(190.14, abs=1.0)


@SETTINGS
@given(case=inputs, v_min=st.floats(2.7, 3.7), v_max=st.floats(3.75, 4.2))
def test_terminal_voltage_respects_cut_offs(case, v_min, v_max, rex, bev):
    """Power is limited at the cut-off voltages (section 2.2.5): the pack's terminal voltage
    never leaves [N_s*V_min, N_s*V_max], however narrow the window is made."""
    base = rex if case["preset"] == "rex" else bev
    v = base.with_overrides(
        {
            "body.mass_kg": case["mass_kg"],
            "battery.cell_voltage_min_v": v_min,
            "battery.cell_voltage_max_v": v_max,
        }
    )
    r = evsim.simulate(
        v,
        case["cycle"],
        dt_s=case["dt_s"],
        soc_start=case["soc_start"],
        aux_power_w=case["aux_power_w"],
    )
    n_s = v.battery.cells_series
    volts = r.channel("battery_voltage_v")[:-1]
    current = r.channel("battery_current_a")[:-1]
    # 1e-6 V per cell: the limits are solved in closed form, and a traction cut-back that
    # does not settle ends with no traction, so only round-off and the mean-speed
    # correction of a step's power (a few 1e-12 relative) remain.
    tol = 1e-6 * n_s
    loaded = current > 0.0
    assert np.all(volts[loaded] >= n_s * v_min - tol)
    charging = current < 0.0
    assert np.all(volts[charging] <= n_s * v_max + tol)
