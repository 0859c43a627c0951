"""Charging sessions (evsim.charging): energy books, limits, stops and the result."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import evsim
from evsim.charging import ChargeOptions, charge, charge_to
from evsim.errors import EvsimInputError
from evsim.physics.battery import stored_energy_wh
from evsim.vehicle.components import read_cell_table

I3 = "bmw-i3-2014-bev"


@pytest.fixture(scope="module")
def i3():
    return evsim.load_vehicle(I3)


@pytest.fixture(scope="module")
def i3_constant(i3):
    # the charger as one efficiency at the ambient (the table of recharge ratios)
    return i3.with_overrides({"charger.efficiency_by_grid_power_w": []})


def _books(r):
    return r["stored_energy_wh"] + sum(r["losses_wh"].values())


def test_ac_session_by_hand(i3_constant):
    # 600 s at mid SoC through a charger of one efficiency 0.8818 (22 degC in the table),
    # far from the voltage ceiling: the outlet gives 7400 W the whole time, 1233.33 Wh;
    # the battery takes 7400 x 0.8818 - 250 W base load = 6275.32 W, 1045.887 Wh. Sums
    # of 600 equal terms: rel 1e-9.
    r = charge(i3_constant, ChargeOptions(soc_from=0.4, duration_s=600, ac_kw=7.4, ambient_c=22))
    assert r["duration_s"] == 600.0
    assert r["wall_energy_wh"] == pytest.approx(7400 * 600 / 3600, rel=1e-9)
    assert r["battery_energy_in_wh"] == pytest.approx(6275.32 * 600 / 3600, rel=1e-9)
    assert r["losses_wh"]["base_load"] == pytest.approx(250 * 600 / 3600, rel=1e-9)
    assert r["peak_power_kw"] == pytest.approx(7.4, rel=1e-9)


@settings(
    max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    soc0=st.floats(0.05, 0.9),
    span=st.floats(0.01, 0.95),
    kw=st.floats(1.5, 150.0),
    ambient=st.floats(-25.0, 40.0),
    dc=st.booleans(),
    dt=st.sampled_from([1.0, 5.0, 20.0]),
    cabin=st.one_of(st.none(), st.floats(5.0, 35.0)),
)
def test_books_close(i3, soc0, span, kw, ambient, dc, dt, cabin):
    # wall = stored + losses by part within 0.1 %, with the stored energy from the cell
    # table's OCV integral between the SoCs reached (evsim.physics.battery.stored_energy_wh),
    # not from the loop's own sum; with the cabin held or not (its draw in the base load)
    soc1 = min(soc0 + span, 1.0)
    opts = ChargeOptions(
        soc_from=soc0,
        soc_to=soc1,
        ac_kw=None if dc else min(kw, 11.0),
        dc_kw=kw if dc else None,
        ambient_c=ambient,
        dt_s=dt,
        record=False,
        cabin_setpoint_c=cabin,
    )
    r = charge(i3, opts)
    grid, cell = read_cell_table(i3.resolve(i3.battery.cell_table))
    b = i3.battery
    stored = stored_energy_wh(
        grid,
        cell[:, 0],
        r["soc_start"],
        r["soc_end"],
        b.cell_capacity_ah,
        b.cells_series * b.cells_parallel,
    )
    assert r["wall_energy_wh"] == pytest.approx(_books(r), rel=1e-3)
    assert r["stored_energy_wh"] == pytest.approx(stored, rel=1e-3, abs=1e-6)
    assert min(r["losses_wh"].values()) >= -1e-9
    assert r["soc_end"] <= soc1 + 1e-9
    assert 0.0 <= r["cabin_energy_wh"] <= r["losses_wh"]["base_load"] + 1e-9


def test_cc_cv_holds_the_voltage_ceiling_and_tapers(i3):
    r = charge(i3, ChargeOptions(soc_from=0.5, dc_kw=50, ambient_c=25, dt_s=2.0))
    df = r.to_pandas()
    # the ceiling is reached at the end of a step (eq C1); a step's start sits at or
    # under it (1 mV: the OCV table's interpolation between SoC points)
    assert df["cell_voltage_v"].max() <= i3.battery.cell_voltage_max_v + 1e-3
    assert df["battery_power_w"].iloc[-1] < 0.5 * df["battery_power_w"].max()
    assert r["soc_end"] > 0.97


def test_supply_limits(i3):
    ac = charge(i3, ChargeOptions(soc_from=0.2, soc_to=0.3, ac_kw=3.7, record=False))
    assert ac["peak_power_kw"] <= 3.7 * (1 + 1e-9)
    dc = charge(i3, ChargeOptions(soc_from=0.2, soc_to=0.6, dc_kw=20, ambient_c=25))
    assert dc["peak_power_kw"] <= 20.0 * (1 + 1e-9)
    assert dc["losses_wh"]["charger"] == 0.0  # the station's losses are not the car's


def test_cold_pack_stalls_without_heat_and_charges_preconditioned(i3):
    # below -10 degC the battery management allows no charge (the preset's table)
    cold = ChargeOptions(soc_from=0.3, soc_to=0.5, dc_kw=50, ambient_c=-20, dt_s=5.0)
    stalled = charge(i3.with_overrides({"charging.heater_w": 0.0}), cold)
    assert stalled["stop_reason"] == "stalled"
    assert stalled["soc_end"] == pytest.approx(0.3)
    warmed = charge(i3, ChargeOptions(**{**cold.__dict__, "precondition": True}))
    assert warmed["soc_end"] == pytest.approx(0.5, abs=1e-6)
    assert warmed["losses_wh"]["heater"] > 0.0
    assert warmed["pack_temp_end_c"] > -10.0


def test_stops_by_duration_and_energy(i3):
    r = charge(i3, ChargeOptions(soc_from=0.2, duration_s=300, ac_kw=7.4, dt_s=1.0))
    assert r["duration_s"] == 300.0 and len(r.to_pandas()) == 300
    e = charge(i3, ChargeOptions(soc_from=0.2, energy_wh=1000, dc_kw=50, record=False))
    # stops on the first step at or past 1000 Wh: at most one step (50 kW x 1 s) over
    assert 1000.0 <= e["battery_energy_in_wh"] <= 1000.0 + 50_000 / 3600


def test_time_to_80(i3):
    r = charge(i3, ChargeOptions(soc_from=0.1, soc_to=0.9, dc_kw=50, ambient_c=25))
    df = r.to_pandas()
    t = r["time_to_80_pct_s"]
    assert df["soc"][df["time_s"] <= t].max() <= 0.8 + 1e-9
    assert df["soc"][df["time_s"] >= t + 1.0].min() >= 0.8
    above = charge(i3, ChargeOptions(soc_from=0.85, soc_to=0.9, dc_kw=50, record=False))
    assert above["time_to_80_pct_s"] == 0.0
    below = charge(i3, ChargeOptions(soc_from=0.1, soc_to=0.5, dc_kw=50, record=False))
    assert below["time_to_80_pct_s"] is None


def test_charge_to_matches_the_session(i3):
    fast = charge_to(i3, 0.1, 0.8, 50.0, pack_temp_c=25.0, ambient_c=25.0, dt_s=1.0)
    full = charge(i3, ChargeOptions(soc_from=0.1, soc_to=0.8, dc_kw=50, ambient_c=25))
    assert fast["duration_s"] == full["duration_s"]
    assert fast.to_pandas().empty


@pytest.mark.parametrize(
    ("opts", "option"),
    [
        (ChargeOptions(ac_kw=0.0), "--ac-kw"),
        (ChargeOptions(dc_kw=1001.0), "--dc-kw"),
        (ChargeOptions(soc_from=0.8, soc_to=0.5, ac_kw=7.4), "--to"),
        (ChargeOptions(soc_from=1.5, ac_kw=7.4), "--from"),
        (ChargeOptions(ac_kw=7.4, dt_s=0.0), "--dt"),
        (ChargeOptions(ac_kw=7.4, duration_s=-1.0), "--duration-s"),
    ],
)
def test_bad_options(i3, opts, option):
    with pytest.raises(EvsimInputError) as exc:
        charge(i3, opts)
    assert option in str(exc.value)


def test_result_protocol(i3):
    from evsim.simulation.protocol import ResultProtocol

    r = charge(i3, ChargeOptions(soc_from=0.5, soc_to=0.6, ac_kw=7.4))
    assert isinstance(r, ResultProtocol)
    assert "from the supply" in r.format()
    fig = r.plot()
    assert len(fig.axes) == 3
    assert np.all(np.diff(r.to_pandas()["soc"]) > 0)


def test_cli_charge_json(run_cli):
    proc = run_cli(
        "charge", "--from", "0.5", "--to", "0.6", "--dc-kw", "50", "--json", "--samples", "3"
    )
    assert proc.returncode == 0, proc.stderr
    import json

    out = json.loads(proc.stdout)
    for key in (
        "duration_s",
        "soc_start",
        "soc_end",
        "wall_energy_wh",
        "battery_energy_in_wh",
        "stored_energy_wh",
        "mean_power_kw",
        "peak_power_kw",
        "pack_temp_start_c",
        "pack_temp_end_c",
        "time_to_80_pct_s",
    ):
        assert key in out
    assert set(out["losses_wh"]) == {"charger", "battery", "base_load", "heater"}
    assert out["soc_end"] == pytest.approx(0.6, abs=1e-9)
    assert out["band"]["samples"] == 3
    assert out["band"]["duration_s"]["p10"] <= out["band"]["duration_s"]["p90"]


def test_cli_charge_writes_the_trace(run_cli, tmp_path):
    csv = tmp_path / "s.csv"
    proc = run_cli("charge", "--from", "0.5", "--to", "0.55", "--ac-kw", "7.4", "--csv", csv)
    assert proc.returncode == 0, proc.stderr
    assert "from the supply" in proc.stdout
    assert csv.read_text().startswith("time_s,soc,pack_temp_c,wall_power_w")


def test_cli_charge_writes_the_html_report(run_cli, tmp_path):
    page = tmp_path / "s.html"
    proc = run_cli("charge", "--from", "0.5", "--to", "0.55", "--ac-kw", "7.4", "--html", page)
    assert proc.returncode == 0, proc.stderr
    text = page.read_text(encoding="utf-8")
    # the generic report: the summary's figures and the time series' channels
    assert "evsim charge" in text and "wall_energy_wh" in text and "pack_temp_c" in text


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (("--ac-kw", "0"), ("--ac-kw", "0")),
        (("--from", "0.8", "--to", "0.5", "--ac-kw", "7"), ("--to", "0.5")),
        (("--vehicle", "fiat-500e-2014", "--dc-kw", "50"), ("--dc-kw", "50")),
    ],
)
def test_cli_charge_bad_input(run_cli, one_line_error, args, needles):
    proc = run_cli("charge", *args)
    assert proc.returncode == 1
    one_line_error(proc.stderr, *needles)


def test_charger_curve_by_hand(i3):
    # the i3's curve ends at 7030 W grid with 0.8938, held beyond; the curve was measured
    # on whole cars, so it holds the car's own draw (charger.curve_includes_base_load):
    # at 7.4 kW and the curve's reference 23 degC the battery gets 7400 x 0.8938 =
    # 6614.12 W (600 equal steps: rel 1e-9)
    r = charge(i3, ChargeOptions(soc_from=0.4, duration_s=600, ac_kw=7.4, ambient_c=23))
    assert r["battery_energy_in_wh"] == pytest.approx(6614.12 * 600 / 3600, rel=1e-9)
    assert r["losses_wh"]["base_load"] == 0.0
    # 10 K colder at 0.2 %/K the loss is 0.98 times as large: the DC side takes
    # 7400 / (1 + 0.98 x (1/0.8938 - 1)) = 6628.18 W; bisection to 1e-12 W: rel 1e-6
    cold = charge(i3, ChargeOptions(soc_from=0.4, duration_s=600, ac_kw=7.4, ambient_c=13))
    dc_w = 7400 / (1 + 0.98 * (1 / 0.8938 - 1))
    assert cold["battery_energy_in_wh"] == pytest.approx(dc_w * 600 / 3600, rel=1e-6)


def test_a_curve_of_the_charger_alone_adds_the_base_load(i3):
    # the same supply with a curve measured at the charger's output: the car's 250 W
    # (charging.base_load_w) come out of the 6614.12 W, 600 s of it is 41.667 Wh
    alone = i3.with_overrides({"charger.curve_includes_base_load": False})
    r = charge(alone, ChargeOptions(soc_from=0.4, duration_s=600, ac_kw=7.4, ambient_c=23))
    assert r["battery_energy_in_wh"] == pytest.approx((6614.12 - 250.0) * 600 / 3600, rel=1e-9)
    assert r["losses_wh"]["base_load"] == pytest.approx(250.0 * 600 / 3600, rel=1e-9)
    # a DC station has no such curve: the base load is drawn there whatever the flag
    dc = charge(i3, ChargeOptions(soc_from=0.4, duration_s=600, dc_kw=50.0, ambient_c=23))
    assert dc["losses_wh"]["base_load"] == pytest.approx(250.0 * 600 / 3600, rel=1e-9)


def test_preset_charger_curve_is_the_generic_curve_at_its_rating(i3):
    import csv

    from tests.conftest import PACKAGE_DIR

    path = PACKAGE_DIR / "data" / "components" / "onboard_charger_generic_curve.csv"
    with path.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    ch = i3.charger
    assert [p for p, _ in ch.efficiency_by_grid_power_w] == pytest.approx(
        [float(r["load_share"]) * ch.max_power_w for r in rows]
    )
    assert [e for _, e in ch.efficiency_by_grid_power_w] == [float(r["efficiency"]) for r in rows]


@pytest.mark.parametrize("name", [I3, "nissan-leaf-2016-30kwh"])
def test_the_car_never_takes_more_than_its_dc_curve(name):
    v = evsim.load_vehicle(name)
    r = charge(v, ChargeOptions(soc_from=0.05, soc_to=0.95, dc_kw=150, ambient_c=25, dt_s=5.0))
    df = r.to_pandas()
    soc, kw = zip(*v.charging.dc_power_kw_by_soc, strict=True)
    curve_w = np.interp(df["soc"], soc, kw) * 1e3
    assert np.all(df["battery_power_w"] <= curve_w * (1 + 1e-9))


def test_reversible_heat_warms_or_cools_the_pack(i3):
    # eq T3 on charge (current < 0): a cell with dU/dT > 0 warms by -I T dU/dT N_s; over
    # 10 min the extra temperature is about the heat over the pack's 230 kJ/K (its 15 W/K
    # to the ambient takes a few per cent of a kelvin's difference: 5 %)
    opts = ChargeOptions(soc_from=0.3, duration_s=600, dc_kw=40, ambient_c=25, dt_s=1.0)
    key = "battery_thermal.entropic_coefficient_v_per_k"
    base = charge(i3, opts)
    warm = charge(i3.with_overrides({key: 0.0005}), opts)
    cool = charge(i3.with_overrides({key: -0.0005}), opts)
    df = base.to_pandas()
    q_j = float((-df["pack_current_a"] * (df["pack_temp_c"] + 273.15) * 0.0005 * 96).sum())
    extra_k = warm["pack_temp_end_c"] - base["pack_temp_end_c"]
    assert extra_k == pytest.approx(q_j / 230_000.0, rel=0.05)
    assert cool["pack_temp_end_c"] < base["pack_temp_end_c"] < warm["pack_temp_end_c"]


def test_a_session_beyond_the_step_limit_is_refused(i3):
    # 48 h (the longest session without a duration) at 0.01 s: 17,280,000 steps, above
    # the 5,000,000 of max_steps; a duration of 1e9 s likewise
    with pytest.raises(EvsimInputError, match="EVSIM_MAX_STEPS") as exc:
        charge(i3, ChargeOptions(ac_kw=7.4, dt_s=0.01))
    assert "--dt" in str(exc.value)
    with pytest.raises(EvsimInputError) as exc:
        charge(i3, ChargeOptions(ac_kw=7.4, duration_s=1e9))
    assert "--duration-s" in str(exc.value)
