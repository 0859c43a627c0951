"""Ambient conditions, climate control, base load, charger and the coast-down's no-load loss,
through :func:`evsim.simulate`.

Expected values come from the parameter files and the equations written out here, not from
running evsim.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import evsim
from evsim import EvsimInputError
from evsim.cycles import Cycle

MPH = 0.44704


def _cruise(speed_mps: float, seconds: float = 600.0, *, dyno: bool = False) -> Cycle:
    """Accelerate gently to a speed and hold it."""
    t = np.array([0.0, 60.0, 60.0 + seconds])
    return Cycle("cruise", t, np.array([0.0, speed_mps, speed_mps]), dynamometer=dyno)


def _steady(res: evsim.Result, name: str) -> float:
    """Median of a channel over the held part of :func:`_cruise`."""
    x = res.channel(name)
    return float(np.median(x[res.time_s > 120.0][:-1]))


@pytest.fixture(scope="module")
def bev() -> evsim.Vehicle:
    return evsim.load_vehicle("bmw-i3-2014-bev")


def test_coastdown_aero_follows_air_density_on_the_road_not_on_the_dyno(bev):
    v = 70 * MPH
    c_n = 0.01626 * 4.4482216152605 / MPH**2  # C in N/(m/s)^2
    road = evsim.simulate(bev, _cruise(v), ambient_c=-17.0)
    dyno = evsim.simulate(bev, _cruise(v, dyno=True), ambient_c=-17.0)
    # Road: C v^2 rho/rho_ref, rho = 101325/(287.05 * 256.15) = 1.3780, rho_ref 1.167.
    # The held speed is within the driver's 0.1 % of 70 mph, so 0.5 % on the force.
    assert _steady(road, "aero_force_n") == pytest.approx(c_n * v * v * 1.3780 / 1.167, rel=5e-3)
    # Dyno: the road load as set, C v^2.
    assert _steady(dyno, "aero_force_n") == pytest.approx(c_n * v * v, rel=5e-3)


def test_rolling_resistance_follows_temperature_on_the_road(bev):
    v = 50 / 3.6
    a_n, b_n = 22.9 * 4.4482216152605, 0.346 * 4.4482216152605 / MPH
    # (the drivetrain's heat balance off: the tyres alone; its drag is tested below)
    cold = evsim.simulate(bev, _cruise(v), ambient_c=0.0, thermal="off")
    # ISO 28580: (A + B v) / (1 + 0.008 (0 - 20)) = (A + B v) * 1.19048.
    assert _steady(cold, "rolling_force_n") == pytest.approx((a_n + b_n * v) / 0.84, rel=5e-3)
    plain = evsim.simulate(bev, _cruise(v))  # no ambient given: the road load as published
    assert _steady(plain, "rolling_force_n") == pytest.approx(a_n + b_n * v, rel=5e-3)


def test_no_load_loss_is_not_counted_twice(bev):
    v = 70 * MPH
    with_credit = evsim.simulate(bev, _cruise(v, dyno=True))
    off = bev.with_overrides({"road_load.coastdown.includes_drive_no_load_loss": False})
    without = evsim.simulate(off, _cruise(v, dyno=True))
    # The difference is the drive's no-load loss at the motor speed, from the shipped
    # table: n = v / r * G * 30/pi.
    rpm = v / bev.body.wheel_radius_m * bev.transmission.gear_ratio * 30.0 / math.pi
    table = pd.read_csv(bev.resolve(bev.motor.no_load_loss_table))
    l0 = float(np.interp(rpm, table["speed_rpm"], table["loss_w"]))
    diff = _steady(without, "motor_elec_power_w") - _steady(with_credit, "motor_elec_power_w")
    # The map loss at this point exceeds l0, so all of it is credited; 1 % for the
    # driver's small speed ripple.
    assert diff == pytest.approx(l0, rel=0.01)
    assert l0 > 1000.0  # the map's zero-torque loss at ~9000 rpm is kilowatts


def test_base_load_is_drawn_from_the_hv_battery(bev):
    r = evsim.simulate(bev, _cruise(10.0, 60.0))
    assert np.all(r.channel("aux_power_w")[:-1] == pytest.approx(250.0))
    assert r.summary["base_load_w"] == 250.0
    rex = evsim.simulate("bmw-i3-2014-rex", _cruise(10.0, 60.0))
    assert np.all(rex.channel("aux_power_w")[:-1] == 0.0)  # the paper's case 1


def test_climate_control_adds_its_load_and_reports_it(bev):
    c = _cruise(15.0, 1200.0)
    off = evsim.simulate(bev, c, ambient_c=-7.0)
    on = evsim.simulate(bev, c, ambient_c=-7.0, cabin_setpoint_c=22.0)
    hv = on.summary["hvac_energy_wh"]
    assert off.summary["hvac_energy_wh"] == 0.0
    # The extra auxiliary energy is the HVAC energy (same steps, same rule).
    extra = on.summary["aux_energy_wh"] - off.summary["aux_energy_wh"]
    assert extra == pytest.approx(hv, rel=1e-9)
    # 21 minutes at -7 degC with a 22 degC set point: at least the steady loss
    # UA * 29 K = 90 * 29 = 2610 W for the time (913 Wh), at most the heater's
    # 5.5 kW + blower (1978 Wh).
    hours = on.time_s[-1] / 3600.0
    assert 2610.0 * hours < hv < (5500.0 + 150.0) * hours
    assert on.summary["cabin_setpoint_c"] == 22.0
    off_forced = evsim.simulate(bev, c, ambient_c=-7.0, cabin_setpoint_c=22.0, hvac="off")
    assert off_forced.summary["hvac_energy_wh"] == 0.0


def test_wall_energy_uses_the_charger_at_the_ambient(bev):
    r = evsim.simulate(bev, "udds", ambient_c=4.0)
    s = r.summary
    # 4 degC: the table's 0.8692.
    assert s["charger_efficiency"] == pytest.approx(0.8692)
    assert s["wall_energy_wh"] == pytest.approx(s["battery_energy_wh"] / 0.8692)
    # No ambient given: the vehicle's 20 degC, between 4 (0.8692) and 22 degC (0.8818):
    # 0.8692 + (20 - 4)/18 * 0.0126 = 0.8804.
    assert evsim.simulate(bev, "udds").summary["charger_efficiency"] == pytest.approx(
        0.8804, abs=1e-4
    )


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"ambient_c": -80.0}, "ambient_c"),
        ({"ambient_c": float("nan")}, "ambient_c"),
        ({"cabin_setpoint_c": 50.0}, "cabin_setpoint_c"),
        ({"hvac": "maybe"}, "hvac"),
    ],
)
def test_bad_conditions_are_rejected(bev, kwargs, field):
    with pytest.raises(EvsimInputError) as info:
        evsim.simulate(bev, "udds", **kwargs)
    assert info.value.field == field


def test_set_point_needs_a_climate_model(bev):
    data = bev.model_dump()
    data["hvac"] = None
    from evsim.vehicle import Vehicle

    bare = Vehicle.model_validate(data)
    with pytest.raises(EvsimInputError) as info:
        evsim.simulate(bare, _cruise(10.0, 60.0), cabin_setpoint_c=21.0)
    assert info.value.field == "hvac"


def test_measured_climate_power_is_replaced_by_the_model_not_added(bev):
    trip_file = (
        Path(__file__).resolve().parents[1]
        / "data"
        / "measured"
        / "tum_bmw_i3_trips"
        / "TripA04.csv.gz"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the file's data-quality notes, if any
        cyc = evsim.load_cycle(trip_file)
    assert cyc.aux_is_climate and cyc.aux_power_w is not None
    hours = cyc.duration_s / 3600.0
    # Model off: measured climate power + base load + the blower the HV channels leave out.
    # The kernel integrates 0.1 s rectangles of the interpolated 10 Hz trace, the
    # measurement's trapezoid differs from it by the last step only (< 0.1 %).
    off = evsim.simulate(bev, cyc)
    measured_wh = float(np.trapezoid(cyc.aux_power_w, cyc.time_s)) / 3600.0
    expected = measured_wh + (250.0 + bev.hvac.blower_w) * hours
    assert off.summary["aux_energy_wh"] == pytest.approx(expected, rel=1e-3)
    # Model on: the model's energy (blower included) + base load, the measurement dropped.
    on = evsim.simulate(bev, cyc, cabin_setpoint_c=22.0)
    assert on.summary["aux_energy_wh"] == pytest.approx(
        on.summary["hvac_energy_wh"] + 250.0 * hours, rel=1e-3
    )


def test_measured_battery_temperature_sets_the_cell_resistance(bev):
    from dataclasses import replace

    base = _cruise(25.0, 300.0)
    n = base.time_s.size
    volts = {}
    for temp in (35.0, 25.0, 5.0, -10.0):
        c = replace(base, battery_temp_c=np.full(n, temp))
        r = evsim.simulate(bev, c, ambient_c=25.0)
        volts[temp] = _steady(r, "battery_voltage_v")
    # Under the same load a colder cell (higher resistance) sags further; the ambient
    # (25 degC) is the same in every run, so only the battery temperature acts.
    assert volts[35.0] > volts[25.0] > volts[5.0] > volts[-10.0]
    # By hand: 90 km/h takes ~14 kW, ~38 A at ~370 V; R0 + R1 ~ 1.1 mOhm per cell at 25 degC
    # (the cell table near 90 % SoC), 96 in series: I R ~ 4.0 V. At 5 degC the resistance
    # is about twice that (data/components), so about 4 V more sag. The bracket 2..8 V
    # allows for the rough power and resistance figures.
    assert 2.0 < volts[25.0] - volts[5.0] < 8.0


def test_parked_soak_draws_no_base_load(bev, tmp_path):
    from evsim.io import parked_mask, read_trip

    # A drive, a 300 s soak with the car switched off (0 W measured), a second drive.
    t = np.arange(0.0, 900.0, 1.0)
    v = np.where((t < 300) | (t >= 600), 10.0 * np.sin(np.pi * (t % 300) / 300.0), 0.0)
    v = np.clip(v, 0.0, None)
    p = np.where((t >= 300) & (t < 600), 0.0, 3000.0)
    f = tmp_path / "soak.csv"
    pd.DataFrame({"time_s": t, "speed_mps": v, "battery_power_w": p}).to_csv(f, index=False)
    trip = read_trip(f)
    mask = parked_mask(trip.time_s, trip.speed_mps, trip.battery_power_w)
    # The standstill runs from where the sine returns to 0 (t = 300) to t = 599: all parked.
    assert mask is not None and mask[(t >= 300) & (t < 600)].all() and not mask[t < 299].any()
    parked = evsim.simulate(bev, trip.to_cycle())
    from dataclasses import replace

    awake = evsim.simulate(bev, replace(trip.to_cycle(), parked=None))
    # The 250 W base load is not drawn over the ~300 s soak: 250 * 300 / 3600 = 20.8 Wh
    # less (+-1 s of the mask's edges: +-0.07 Wh; 0.5 Wh margin).
    diff = awake.summary["aux_energy_wh"] - parked.summary["aux_energy_wh"]
    assert diff == pytest.approx(250.0 * 300.0 / 3600.0, abs=0.5)


def test_sample_files_have_no_parked_interval():
    # Every sample drive keeps its car switched on: awake standstills draw >= 136 W (D3)
    # and >= 200 W (TUM), far above the 50 W band.
    from evsim.io import parked_mask, read_trip

    root = Path(__file__).resolve().parents[1] / "data" / "measured"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for f in sorted(root.glob("*/*.gz")):
            if f.name.startswith("Overview"):
                continue
            trip = read_trip(f)
            assert parked_mask(trip.time_s, trip.speed_mps, trip.battery_power_w) is None, f


def test_a_soak_with_the_climate_off_draws_the_base_load_only(bev):
    from dataclasses import replace

    t = np.arange(0.0, 1201.0)
    v = np.where((t > 300) & (t < 900), 0.0, 8.0)
    v[:5] = 0.0
    off = np.where((t >= 400) & (t <= 800), 1.0, 0.0)
    base = evsim.Cycle("soak", t, v)
    soaked = replace(base, climate_off=off)
    on = evsim.simulate(bev, base, ambient_c=-10.0, cabin_setpoint_c=22.0)
    r = evsim.simulate(bev, soaked, ambient_c=-10.0, cabin_setpoint_c=22.0)
    mid = (r.time_s > 420) & (r.time_s < 780)
    # in the soak: the base load alone (no heater, no blower)
    assert r.channel("aux_power_w")[mid] == pytest.approx(bev.auxiliaries.base_load_w)
    assert on.channel("aux_power_w")[mid].min() > 1000.0
    # after it the cabin has cooled: the heater works harder than without the soak
    after = (r.time_s > 800) & (r.time_s < 860)
    assert r.hvac_power_w[after].mean() > on.hvac_power_w[after].mean()


def test_condition_options_on_the_command_line(run_cli, one_line_error):
    ok = run_cli(
        "run",
        "--cycle",
        "udds",
        "--vehicle",
        "bmw-i3-2014-bev",
        "--ambient-c",
        "-5",
        "--tyres",
        "winter",
        "--road",
        "wet",
        "--wind-mps",
        "5",
        "--wind-deg",
        "0",
        "--cabin-setpoint-c",
        "21",
        "--fan",
        "high",
        "--air",
        "recirculation",
        "--solar-w-per-m2",
        "300",
        "--battery-start-c",
        "10",
        "--json",
    )
    assert ok.returncode == 0, ok.stderr
    import json

    s = json.loads(ok.stdout)
    assert s["pack_temp_start_c"] == 10.0 and s["hvac_energy_wh"] > 0.0
    for args, field in [
        (["--fan", "turbo"], "fan"),
        (["--solar-w-per-m2", "-1"], "solar_w_per_m2"),
        (["--wind-mps", "100"], "wind_mps"),
        (["--battery-start-c", "nan"], "--battery-start-c"),
    ]:
        bad = run_cli(
            "run",
            "--cycle",
            "udds",
            "--vehicle",
            "bmw-i3-2014-bev",
            "--cabin-setpoint-c",
            "21",
            *args,
        )
        assert bad.returncode == 1
        one_line_error(bad.stderr, field)
