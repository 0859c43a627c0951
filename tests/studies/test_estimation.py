"""Online remaining-energy estimation (``evsim.studies.estimation``, ``evsim estimate``).

Expected numbers are hand arithmetic written out beside them, never from running evsim.
The synthetic trip's "measured" battery power is produced by the model itself (that is
its point: the ``model`` estimator must then be nearly exact), and the thresholds on it
come from the bounds worked out in the comments.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from evsim import cli
from evsim.cycles import Cycle
from evsim.errors import EvsimInputError
from evsim.io import read_trip
from evsim.simulation import RunOptions, simulate
from evsim.studies.estimation import (
    CORRECTION_BOUNDS,
    ESTIMATORS,
    OnlineEstimate,
    check_every,
    correction_factor,
    history_estimate_wh,
    moment_steps,
    replay,
    trailing_mean,
)
from evsim.vehicle import load_vehicle

BEV = "bmw-i3-2014-bev"
TRIP_A04 = (
    Path(__file__).resolve().parents[2]
    / "data"
    / "measured"
    / "tum_bmw_i3_trips"
    / "TripA04.csv.gz"
)
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
BIN_LABELS = [
    "0-10",
    "10-20",
    "20-30",
    "30-40",
    "40-50",
    "50-60",
    "60-70",
    "70-80",
    "80-90",
    "90-100",
]
#: Plain float arithmetic on a handful of values: exact to round-off.
REL = 1e-12

# ------------------------------------------------------------------------ history estimator

#: A route of 4 km: 100, 200, 300 and 400 Wh in its four kilometres.
ROUTE_KM = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
ROUTE_WH = np.array([0.0, 100.0, 300.0, 600.0, 1000.0])


def _history(
    driven_km,
    used_wh,
    remaining_km,
    nominal=150.0,
    window_km=2.0,
    min_km=0.5,
    route_km=ROUTE_KM,
    route_wh=ROUTE_WH,
):
    return history_estimate_wh(
        route_km,
        route_wh,
        np.atleast_1d(driven_km),
        np.atleast_1d(used_wh),
        np.atleast_1d(remaining_km),
        nominal,
        window_km=window_km,
        min_km=min_km,
    )


def test_history_uses_the_last_window():
    # At 4 km, a 2 km window starts at 2 km (300 Wh): (1000 - 300) / 2 = 350 Wh/km;
    # 6 km left: 2100 Wh.
    assert _history(4.0, 1000.0, 6.0)[0] == pytest.approx(2100.0, rel=REL)


def test_history_uses_the_trip_so_far_when_shorter_than_the_window():
    # At 1.5 km (200 Wh, half-way through the second km), the window is the trip so
    # far: 200 / 1.5 = 133.33 Wh/km; 1 km left: 133.33 Wh.
    assert _history(1.5, 200.0, 1.0)[0] == pytest.approx(200.0 / 1.5, rel=REL)


def test_history_window_start_is_interpolated():
    # At 3.5 km (800 Wh), the window starts at 1.5 km: 100 + 0.5 * 200 = 200 Wh;
    # (800 - 200) / 2 = 300 Wh/km; 2 km left: 600 Wh.
    assert _history(3.5, 800.0, 2.0)[0] == pytest.approx(600.0, rel=REL)


def test_history_falls_back_to_the_nominal_before_the_minimum_distance():
    # 0.3 km < 0.5 km: the nominal 150 Wh/km times 5 km = 750 Wh, whatever was used.
    assert _history(0.3, 999.0, 5.0)[0] == pytest.approx(750.0, rel=REL)


def test_history_window_counts_a_standstill_at_its_start():
    # The car stood at 1 km and used 30 Wh there. A 1 km window at 2 km starts where the
    # distance first reaches 1 km (100 Wh), so the standstill is inside it:
    # (230 - 100) / 1 = 130 Wh/km; 3 km left: 390 Wh.
    km = np.array([0.0, 1.0, 1.0, 2.0])
    wh = np.array([0.0, 100.0, 130.0, 230.0])
    est = _history(2.0, 230.0, 3.0, window_km=1.0, route_km=km, route_wh=wh)
    assert est[0] == pytest.approx(390.0, rel=REL)


@given(st.floats(0.5, 4.0), st.floats(0.0, 100.0), st.floats(0.1, 10.0))
def test_history_is_proportional_to_the_remaining_distance(driven, remaining, factor):
    used = float(np.interp(driven, ROUTE_KM, ROUTE_WH))
    one = _history(driven, used, remaining)[0]
    assert _history(driven, used, remaining * factor)[0] == pytest.approx(
        one * factor, rel=1e-9, abs=1e-9
    )


# ------------------------------------------------------------------------ correction factor


def test_correction_factor_hand_worked():
    # (1100 + 200) / (1000 + 200) = 1.08333...
    k = correction_factor(np.array([1100.0]), np.array([1000.0]), 200.0)
    assert k[0] == pytest.approx(1300.0 / 1200.0, rel=REL)


def test_correction_factor_is_clipped():
    # 5000 / 1000 = 5 -> 2; 100 / 1000 = 0.1 -> 0.5.
    k = correction_factor(np.array([5000.0, 100.0]), np.array([1000.0, 1000.0]), 0.0)
    assert list(k) == [2.0, 0.5]


def test_correction_factor_is_one_for_a_non_positive_denominator():
    # -300 + 200 = -100 <= 0 and 0 + 0 = 0: no correction.
    k = correction_factor(np.array([500.0, 50.0]), np.array([-300.0, 0.0]), np.array([200.0, 0.0]))
    assert list(k) == [1.0, 1.0]


def test_correction_factor_starts_at_one():
    # Nothing driven yet: (0 + E0) / (0 + E0) = 1.
    assert correction_factor(np.zeros(1), np.zeros(1), 350.0)[0] == 1.0


@given(st.floats(-1e5, 1e5), st.floats(-1e5, 1e5), st.floats(0.0, 1e4))
def test_correction_factor_stays_within_its_bounds(measured, modelled, prior):
    k = correction_factor(np.array([measured]), np.array([modelled]), prior)[0]
    lo, hi = CORRECTION_BOUNDS
    assert lo <= k <= hi
    if modelled + prior <= 0.0:
        assert k == 1.0


# ------------------------------------------------------------------------ the moments


def test_trailing_mean_hand_worked():
    # Spans of 2: [1] -> 1, [2, 3] -> 2.5, [4, 5] -> 4.5.
    v = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    assert trailing_mean(v, np.array([0, 2, 4]), 2) == pytest.approx([1.0, 2.5, 4.5], rel=REL)


def test_moment_steps_on_the_time_grid():
    # 11 steps of 0.1 s (0..1 s), every 0.3 s: 0, 0.3, 0.6, 0.9 s; not the last step.
    assert list(moment_steps(11, 0.1, 0.3)) == [0, 3, 6, 9]
    assert list(moment_steps(11, 0.1, 0.5)) == [0, 5]


@pytest.mark.parametrize("every", [0.05, 0.0, -1.0, math.nan, math.inf, 1000.0])
def test_check_every_rejects(every):
    with pytest.raises(EvsimInputError, match="spacing of the moments"):
        check_every(every, 0.1, 600.0)


# ------------------------------------------------------------------------ a synthetic trip

DT_S = 0.4
EVERY_S = 10.0


def _urban_block_kmh() -> np.ndarray:
    """150 s: 0 -> 50 km/h in 15 s, 75 s at 50, down to 0 in 15 s, 45 s standing.
    Distance: 50/3.6 m/s * (75 + 15) s = 1250 m."""
    t = np.arange(0.0, 150.0, DT_S)
    return np.clip(
        np.minimum.reduce([t / 15.0 * 50.0, np.full(t.size, 50.0), (105.0 - t) / 15.0 * 50.0]),
        0.0,
        None,
    )


def _motorway_kmh() -> np.ndarray:
    """600 s: 0 -> 120 km/h in 30 s, 540 s at 120, down in 30 s.
    Distance: 120/3.6 m/s * (540 + 30) s = 19 000 m."""
    t = np.arange(0.0, 600.0, DT_S)
    return np.clip(
        np.minimum.reduce([t / 30.0 * 120.0, np.full(t.size, 120.0), (600.0 - t) / 30.0 * 120.0]),
        0.0,
        None,
    )


@pytest.fixture(scope="module")
def synthetic_csv(tmp_path_factory) -> Path:
    """Urban then motorway (6 x 1.25 km + 19 km = 26.5 km), its battery power and SoC
    the model's own on that trace: a trip the model explains exactly."""
    kmh = np.concatenate([*(_urban_block_kmh() for _ in range(6)), _motorway_kmh(), [0.0]])
    t = np.arange(kmh.size) * DT_S
    res = simulate(BEV, Cycle("urban_motorway", t, kmh / 3.6), dt_s=DT_S, soc_start=0.9)
    path = tmp_path_factory.mktemp("estimate") / "urban_motorway.csv"
    pd.DataFrame(
        {
            "time_s": t,
            "speed_kmh": kmh,
            "battery_power_w": res.channel("battery_power_w"),
            "soc": res.channel("soc"),
        }
    ).to_csv(path, index=False)
    return path


@pytest.fixture(scope="module")
def synthetic(synthetic_csv) -> OnlineEstimate:
    return replay(
        load_vehicle(BEV), read_trip(synthetic_csv), RunOptions(dt_s=DT_S), every_s=EVERY_S
    )


def test_synthetic_model_estimate_is_nearly_exact(synthetic):
    # From each moment the model drives the same inputs as the run that made the
    # "measurement" (no climate load, constant air density and resistance factors, so
    # holding them changes nothing); it only restarts its states: the driver's integral,
    # the RC polarisation and the speed (the schedule's instead of the driven one, within
    # the driver's 2 km/h: at 120 km/h, 0.5 * 1520 kg * (33.3^2 - 32.8^2) m2/s2 = 25 kJ =
    # 7 Wh). Remaining energy in the headline range is at least the last 10 % of the
    # motorway, 2.65 km at >= 170 Wh/km (below) = 450 Wh, so 7 Wh is 1.6 % at worst.
    head = synthetic.headline_mae()
    assert head["model"] < 2.0
    # The correction learns k = 1: the model's energy so far is the measured one.
    assert head["corrected"] < 2.0
    assert np.all(np.abs(synthetic.correction[synthetic.in_headline] - 1.0) < 0.01)


def test_synthetic_history_misses_the_motorway(synthetic):
    # Urban, per 1.25 km block at most: road load at 50 km/h (31.07 mph) 22.9 + 0.346 *
    # 31.07 + 0.01626 * 31.07^2 = 49.4 lbf = 219.5 N over 1250 m = 76 Wh; kinetic energy
    # 0.5 * 1417.5 * 1.072 * 13.89^2 = 41 Wh even with no regeneration; 250 W base load
    # for 150 s = 10 Wh; drive losses at most 30 %: (76 + 41) * 1.3 + 10 = 162 Wh, 130
    # Wh/km. Motorway at 120 km/h (74.56 mph): 22.9 + 25.8 + 90.4 = 139.1 lbf = 619 N,
    # 172 Wh/km at the wheels alone. At the end of the urban part history therefore
    # underestimates the rest by at least 1 - 130/172 = 24 %; later its 20 km window
    # still holds urban kilometres (the whole trip is 26.5 km), so it stays low.
    head = synthetic.headline_mae()
    assert head["history"] > 10.0
    assert head["history"] > 5.0 * head["model"]
    err = synthetic.errors_pct()["history"]
    assert np.nanmean(err[synthetic.in_headline]) < 0.0  # an underestimate


def test_synthetic_scoring_bookkeeping(synthetic):
    s = synthetic.summary
    assert set(s["estimators"]) == set(ESTIMATORS)
    assert list(s["estimators"]["model"]["mae_pct_by_fraction"]) == BIN_LABELS
    assert s["moments_in_headline"] <= s["moments_scored"] <= s["moments"]
    # 1500 s every 10 s: moments at 0, 10, ..., 1490 s.
    assert s["moments"] == 150
    assert s["distance_km"] == pytest.approx(26.5, rel=1e-3)  # 7.5 + 19 km by hand
    fraction = synthetic.elapsed_fraction
    assert fraction[0] == 0.0 and np.all(np.diff(fraction) >= 0.0) and fraction[-1] <= 1.0
    # The truth at the start is the whole trip's energy.
    assert synthetic.true_remaining_wh[0] == pytest.approx(s["measured_battery_energy_wh"])
    errors = synthetic.errors_pct()
    assert np.all(np.isnan(errors["model"][~synthetic.scored]))
    df = synthetic.to_pandas()
    assert len(df) == 150 and df.index.name == "time_s"
    assert {
        "true_remaining_wh",
        "history_wh",
        "model_wh",
        "corrected_wh",
        "model_error_pct",
        "scored",
    } <= set(df.columns)
    table = synthetic.format()
    assert "90-100 *" in table and "headline" in table


def test_replay_needs_battery_power(tmp_path):
    p = tmp_path / "speed_only.csv"
    p.write_text("time_s,speed_kmh\n0,0\n10,50\n20,0\n", encoding="utf-8")
    with pytest.raises(EvsimInputError, match="battery power"):
        replay(load_vehicle(BEV), read_trip(p))


# ------------------------------------------------------------------------ the command line


@pytest.fixture(scope="module")
def a04_run(run_cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("estimate_cli")
    proc = run_cli("estimate", TRIP_A04, "--every", "60", "--json", "--plot", "a04.png", cwd=d)
    return proc, d


def test_cli_estimate_json(a04_run):
    proc, _ = a04_run
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    out = json.loads(proc.stdout)
    for key in (
        "vehicle",
        "file",
        "distance_km",
        "measured_battery_energy_wh",
        "every_s",
        "moments_scored",
        "estimators",
        "choices",
    ):
        assert key in out, key
    assert out["vehicle"] == BEV and out["every_s"] == 60.0
    # SOURCES.md / docs/measured.md: TripA04 is 10.73 km and 1899.9 Wh.
    assert out["distance_km"] == pytest.approx(10.73, abs=0.01)
    assert out["measured_battery_energy_wh"] == pytest.approx(1899.9, abs=0.1)
    assert out["moments_scored"] > 0
    for name in ESTIMATORS:
        est = out["estimators"][name]
        assert math.isfinite(est["mae_pct_from_10pct"])
        assert list(est["mae_pct_by_fraction"]) == BIN_LABELS
    assert out["choices"]["history_window_km"] == 20.0
    assert out["choices"]["aux_hold_s"] == 300.0


def test_cli_estimate_plot(a04_run):
    _, d = a04_run
    assert (d / "a04.png").read_bytes()[:8] == PNG_MAGIC
    assert not list(d.glob(".*.part"))


def test_cli_estimate_without_battery_power_writes_nothing(run_cli, one_line_error, tmp_path):
    p = tmp_path / "speed_only.csv"
    p.write_text("time_s,speed_kmh\n0,0\n10,50\n20,0\n", encoding="utf-8")
    proc = run_cli("estimate", p, "--plot", "out.png", cwd=tmp_path)
    assert proc.returncode == 1
    one_line_error(proc.stderr, "speed_only.csv", "battery_power_w")
    assert not (tmp_path / "out.png").exists()
    assert not list(tmp_path.glob(".*.part"))


def test_cli_estimate_text(capsys, synthetic_csv):
    assert cli.main(["estimate", str(synthetic_csv), "--dt", "0.4", "--every", "100"]) == 0
    out = capsys.readouterr().out
    assert "history" in out and "corrected" in out and "from 10 %" in out


@pytest.mark.parametrize(
    ("every", "needle"),
    [("abc", "not a number"), ("0.1", "spacing of the moments"), ("1e6", "spacing of the moments")],
)
def test_cli_estimate_bad_every(capsys, synthetic_csv, every, needle):
    assert cli.main(["estimate", str(synthetic_csv), "--dt", "0.4", "--every", every]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert "--every" in err and needle in err


def test_cli_estimate_trip_too_short(capsys, tmp_path):
    # 5 s, driving only in the first 2 s, every 4 s: moments at 0 s (0 % of the distance)
    # and 4 s (100 %), none between 10 and 90 %.
    p = tmp_path / "short.csv"
    p.write_text(
        "time_s,speed_kmh,battery_power_w\n0,50,10000\n1,50,10000\n2,0,300\n"
        "3,0,300\n4,0,300\n5,0,300\n",
        encoding="utf-8",
    )
    assert cli.main(["estimate", str(p), "--every", "4"]) == 1
    err = capsys.readouterr().err
    assert "too short to score" in err and len(err.strip().splitlines()) == 1
