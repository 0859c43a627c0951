"""The compiled loop as a whole: its record modes, its backward mode, its named layouts."""

from __future__ import annotations

import numpy as np
import pytest

import evsim
from evsim.core import layouts

CYCLES = ("udds", "hwfet", "us06")


@pytest.fixture(scope="module")
def bev():
    return evsim.load_vehicle("bmw-i3-2014-bev")


@pytest.mark.parametrize("cycle", ("udds", "us06", "nedc"))
def test_summary_record_gives_the_same_totals(bev, cycle):
    # record="summary" runs the very same steps into one reused row: every total and
    # every summary figure is bit for bit the one of the full record
    full = evsim.simulate(bev, cycle, aux="case2", ambient_c=-5.0, cabin_setpoint_c=21.0)
    fast = evsim.simulate(
        bev, cycle, aux="case2", ambient_c=-5.0, cabin_setpoint_c=21.0, record="summary"
    )
    assert fast.data is None and full.data is not None
    assert fast.totals.tobytes() == full.totals.tobytes()
    assert fast.summary == full.summary


def test_summary_record_has_no_time_series(bev):
    r = evsim.simulate(bev, "udds", record="summary")
    with pytest.raises(evsim.EvsimInputError, match="summary"):
        r.to_pandas()


def test_full_record_sums_to_the_totals(bev):
    # the battery energy of eq 2 from the rows (rectangle rule) equals the loop's
    # totals to round-off of ~1.4e4 additions (rel 1e-12)
    r = evsim.simulate(bev, "udds")
    rows_wh = float(np.sum(r.channel("battery_power_w")) * r.dt_s / 3600.0)
    assert rows_wh == pytest.approx(r.battery_energy_wh, rel=1e-12)
    err = r.speed_error_kmh
    assert r.summary["max_speed_error_pos_kmh"] == pytest.approx(float(err.max()), abs=1e-12)
    assert r.summary["max_speed_error_neg_kmh"] == pytest.approx(float(err.min()), abs=1e-12)


@pytest.mark.parametrize("cycle", CYCLES)
def test_backward_follows_the_trace_exactly(bev, cycle):
    r = evsim.simulate(bev, cycle, mode="backward")
    s = r.summary
    assert s["mode"] == "backward"
    assert s["max_speed_error_kmh"] == 0.0
    assert s["speed_tolerance_violation_s"] == 0.0
    assert s["trace_short_s"] == 0.0
    # distance: the trapezoid of the trace, to round-off (abs 1e-9 km)
    assert s["trace_short_km"] == pytest.approx(0.0, abs=1e-9)
    assert abs(s["energy_balance_residual_pct"]) < 1e-9


@pytest.mark.parametrize("cycle", CYCLES)
def test_backward_and_forward_agree(bev, cycle):
    # the same components on the same trace; forward only adds the driver's small lag,
    # so the battery energies agree within the 3 % target (measured: < 0.2 %)
    fwd = evsim.simulate(bev, cycle).battery_energy_wh
    bwd = evsim.simulate(bev, cycle, mode="backward").battery_energy_wh
    assert bwd == pytest.approx(fwd, rel=0.03)


def test_backward_reports_what_the_powertrain_cannot_follow(bev):
    # a 40 kW machine cannot follow US06's hard accelerations (up to 3.8 m/s^2 at
    # 50-80 km/h asks ~ 1450 kg * 3.8 m/s^2 * 18 m/s ~ 100 kW): the summary says for
    # how long, and how far the car falls short of the schedule (~1 minute, ~40 m
    # measured)
    weak = bev.with_overrides({"motor.max_power_w": 40_000.0})
    s = evsim.simulate(weak, "us06", mode="backward").summary
    assert s["trace_short_s"] > 10.0
    assert s["trace_short_km"] > 0.01
    assert s["max_speed_error_kmh"] > 5.0
    ok = evsim.simulate(bev, "us06", mode="backward").summary
    assert ok["trace_short_s"] == 0.0


def test_unknown_mode_or_record_is_an_input_error(bev):
    with pytest.raises(evsim.EvsimInputError, match="mode"):
        evsim.simulate(bev, "udds", mode="sideways")
    with pytest.raises(evsim.EvsimInputError, match="record"):
        evsim.simulate(bev, "udds", record="some")
    with pytest.raises(evsim.EvsimInputError, match="unknown run option"):
        evsim.simulate(bev, "udds", dt=0.1)


def test_layouts_are_named_float_records():
    # every layout the loop reads is addressed by name; the totals are all float64
    # (the caller zeroes them through a float view)
    for layout in (
        layouts.PARAMS,
        layouts.OPTIONS,
        layouts.INPUTS,
        layouts.CHANNELS,
        layouts.TOTALS,
        layouts.STATE,
    ):
        assert layout.names and len(set(layout.names)) == len(layout.names)
    assert all(layouts.TOTALS[n] == np.float64 for n in layouts.TOTALS.names)
    rec = layouts.record(layouts.OPTIONS, dt_s=0.1, backward=True)
    assert rec[0]["dt_s"] == 0.1 and bool(rec[0]["backward"])
    with pytest.raises(KeyError, match="not_a_field"):
        layouts.record(layouts.OPTIONS, not_a_field=1.0)


def test_compiled_vehicle_names_every_parameter(bev):
    p = bev.compile().params[0]
    assert p["mass_kg"] == bev.body.mass_kg
    # eq 20 at compile time: the regen limit at the motor is eta_G times the one at the
    # wheels (exact product)
    assert p["regen_max_power_motor_w"] == (
        bev.transmission.efficiency * bev.regen.max_power_at_wheels_w
    )
    assert bool(p["coastdown"]) and bool(p["no_load_in_road_load"])
