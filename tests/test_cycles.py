"""Drive cycles: the 15 shipped schedules against their published figures, and custom CSVs."""

from __future__ import annotations

import math

import numpy as np
import pytest

import evsim
from evsim.cycles import Cycle, load_cycle
from evsim.errors import EvsimInputError

MPH_TO_KMH = 1.609344  # exact (international mile)

#: The 15 cycles that ship with evsim (src/evsim/data/cycles/SOURCES.md).
SHIPPED_CYCLES = (
    "nedc",
    "ftp75",
    "udds",
    "hwfet",
    "us06",
    "sc03",
    "wltc_class1",
    "wltc_class2",
    "wltc_class3a",
    "wltc_class3b",
    "artemis_urban",
    "artemis_road",
    "artemis_motorway130",
    "artemis_motorway150",
    "jc08",
)

# --------------------------------------------------------------------------- shipped cycles

# Duration [s] and distance [km, with the number of decimals SOURCES.md prints] from the
# table in src/evsim/data/cycles/SOURCES.md.
SOURCES_MD = {
    "nedc": (1180, 11.013, 3),
    "udds": (1369, 11.99, 2),
    "ftp75": (1874, 17.77, 2),
    "hwfet": (765, 16.51, 2),
    "us06": (600, 12.89, 2),
    "sc03": (600, 5.76, 2),
    "wltc_class1": (1611, 11.43, 2),
    "wltc_class2": (1800, 22.65, 2),
    "wltc_class3a": (1800, 23.19, 2),
    "wltc_class3b": (1800, 23.27, 2),
    "artemis_urban": (993, 4.87, 2),
    "artemis_road": (1081, 17.27, 2),
    "artemis_motorway130": (1067, 28.74, 2),
    "artemis_motorway150": (1067, 29.55, 2),
    "jc08": (1204, 8.16, 2),
}

# Published top speeds [km/h] with a tolerance [km/h].
# * US EPA schedules are tabulated in mph at 0.1 mph resolution: the regulation value is
#   exact to +-0.05 mph = +-0.08 km/h. UDDS (and FTP-75 built from it) 56.7 mph, HWFET
#   59.9 mph, US06 80.3 mph, SC03 54.8 mph (40 CFR 86 App. I).
# * km/h schedules (UNECE R83 NEDC 120 km/h, GTR 15 WLTC class 1 64.4 km/h, class 2
#   123.1 km/h, class 3a/3b 131.3 km/h, JC08 81.6 km/h) are tabulated at 0.1 km/h: +-0.05.
# * Artemis (Andre 2004): the motorway sub-cycles are named for their top plateau; the
#   figures are "about 130 / 150 km/h", so +-2 % around the name. The urban and rural
#   sub-cycles are checked against their road type only (urban below 60 km/h, rural
#   road about 110 km/h, +-5 %), which is all we can vouch for without the source tables.
EPA_TOL = 0.05 * MPH_TO_KMH
KMH_TOL = 0.05
TOP_SPEED_KMH = {
    "nedc": (120.0, KMH_TOL),
    "udds": (56.7 * MPH_TO_KMH, EPA_TOL),
    "ftp75": (56.7 * MPH_TO_KMH, EPA_TOL),
    "hwfet": (59.9 * MPH_TO_KMH, EPA_TOL),
    "us06": (80.3 * MPH_TO_KMH, EPA_TOL),
    "sc03": (54.8 * MPH_TO_KMH, EPA_TOL),
    "wltc_class1": (64.4, KMH_TOL),
    "wltc_class2": (123.1, KMH_TOL),
    "wltc_class3a": (131.3, KMH_TOL),
    "wltc_class3b": (131.3, KMH_TOL),
    "artemis_urban": (50.0, 10.0),  # an urban cycle: 40..60 km/h
    "artemis_road": (110.0, 0.05 * 110.0),
    "artemis_motorway130": (130.0, 0.02 * 130.0),
    "artemis_motorway150": (150.0, 0.02 * 150.0),
    "jc08": (81.6, KMH_TOL),
}


def test_the_fifteen_cycles_ship():
    assert set(evsim.list_cycles()) == set(SHIPPED_CYCLES)
    assert len(evsim.list_cycles()) == 15
    assert set(SOURCES_MD) == set(SHIPPED_CYCLES) == set(TOP_SPEED_KMH)


@pytest.fixture(scope="module")
def shipped() -> dict[str, Cycle]:
    return {name: load_cycle(name) for name in SHIPPED_CYCLES}


@pytest.mark.parametrize("name", SHIPPED_CYCLES)
def test_duration_matches_sources_md(shipped, name):
    duration_s, _, _ = SOURCES_MD[name]
    c = shipped[name]
    # 1 Hz schedules from t = 0: the duration is a whole number of seconds, exactly.
    assert c.time_s[0] == 0.0
    assert c.duration_s == pytest.approx(duration_s, abs=1e-9)
    assert np.allclose(np.diff(c.time_s), 1.0)
    assert c.time_s.size == duration_s + 1


@pytest.mark.parametrize("name", SHIPPED_CYCLES)
def test_distance_matches_sources_md(shipped, name):
    _, distance_km, decimals = SOURCES_MD[name]
    # SOURCES.md rounds the distance to `decimals` places: the true value lies within half
    # a unit of the last printed digit (plus float round-off).
    tol = 0.5 * 10.0 ** (-decimals) + 1e-9
    assert shipped[name].distance_km == pytest.approx(distance_km, abs=tol)


@pytest.mark.parametrize("name", SHIPPED_CYCLES)
def test_top_speed_matches_published_value(shipped, name):
    top, tol = TOP_SPEED_KMH[name]
    assert shipped[name].max_speed_kmh == pytest.approx(top, abs=tol)


@pytest.mark.parametrize("name", SHIPPED_CYCLES)
def test_shipped_cycle_is_valid_schedule(shipped, name):
    c = shipped[name]
    assert c.name == name
    assert c.title and c.source
    assert np.all(np.isfinite(c.speed_mps)) and np.all(c.speed_mps >= 0.0)
    # Every regulatory schedule starts and ends at standstill.
    assert c.speed_mps[0] == 0.0 and c.speed_mps[-1] == 0.0


def test_nedc_is_four_ece15_and_an_eudc(shipped):
    # UNECE R83 Annex 4a: ECE-15 is 195 s with a 50 km/h top; EUDC is 400 s, top 120 km/h.
    v = shipped["nedc"].speed_mps * 3.6
    ece = v[0:196]
    for k in range(1, 4):
        assert np.array_equal(v[195 * k : 195 * k + 196], ece)
    assert ece.max() == pytest.approx(50.0, abs=KMH_TOL)
    assert v[780:].max() == pytest.approx(120.0, abs=KMH_TOL)
    assert shipped["nedc"].duration_s == 4 * 195 + 400


def test_ftp75_is_udds_plus_first_505_s(shipped):
    # 40 CFR 86 App. I: FTP-75 = UDDS (bags 1 and 2) + the first 505 s again (bag 3).
    f, u = shipped["ftp75"].speed_mps, shipped["udds"].speed_mps
    assert np.array_equal(f[:1370], u)
    assert np.array_equal(f[1369:], u[:506])


def test_wltc_class1_is_low_medium_low(shipped):
    # GTR 15: class 1 = Low1 (589 s, top 49.1 km/h) + Medium1 (433 s, top 64.4) + Low1.
    v = shipped["wltc_class1"].speed_mps * 3.6
    assert shipped["wltc_class1"].duration_s == 589 + 433 + 589
    assert np.array_equal(v[:590], v[1022:])
    assert v[:590].max() == pytest.approx(49.1, abs=KMH_TOL)
    assert v[589:1023].max() == pytest.approx(64.4, abs=KMH_TOL)


def test_load_cycle_by_name_is_case_insensitive_and_passes_cycles_through(shipped):
    c = load_cycle("NEDC")
    assert c.name == "nedc"
    assert np.array_equal(c.speed_mps, shipped["nedc"].speed_mps)
    assert load_cycle(shipped["udds"]) is shipped["udds"]


# --------------------------------------------------------------------------- custom CSVs


# A trapezoid 0 -> 10 m/s -> 10 m/s -> 0 at t = 0, 10, 20, 30 s covers
# 10*10/2 + 10*10 + 10*10/2 = 200 m by the trapezoidal rule.
@pytest.mark.parametrize(
    "column, value",
    [
        ("speed_mps", "10"),
        ("speed_kmh", "36"),  # 36 km/h = 10 m/s exactly
        ("speed_mph", "22.369362920544024"),  # 10 m/s / 0.44704 (m/s)/mph
    ],
)
def test_custom_cycle_units(write_cycle, column, value):
    p = write_cycle("trap.csv", f"time_s,{column}\n0,0\n10,{value}\n20,{value}\n30,0\n")
    c = load_cycle(p)
    assert c.name == "trap"
    assert c.duration_s == 30.0
    assert np.allclose(c.speed_mps, [0.0, 10.0, 10.0, 0.0], rtol=1e-12, atol=1e-12)
    assert c.distance_km == pytest.approx(0.200, rel=1e-12)
    assert c.max_speed_kmh == pytest.approx(36.0, rel=1e-12)
    assert c.grade_pct is None


def test_custom_cycle_mph_conversion(write_cycle):
    # 50 mph = 50 * 0.44704 = 22.352 m/s; 0-60-120-180 s trapezoid: (30 + 60 + 30) s at it.
    p = write_cycle("mph.csv", "time_s,speed_mph\n0,0\n60,50\n120,50\n180,0\n")
    c = load_cycle(p)
    assert c.speed_mps[1] == pytest.approx(22.352, rel=1e-12)
    assert c.distance_km == pytest.approx(22.352 * 120.0 / 1000.0, rel=1e-12)
    assert c.max_speed_kmh == pytest.approx(50 * MPH_TO_KMH, rel=1e-12)


def test_custom_cycle_uneven_time_steps(write_cycle):
    # Trapezoids: 0.5*(0+1)/2 + 2*(1+3)/2 + 7.5*(3+0)/2 = 0.25 + 4 + 11.25 = 15.5 m.
    p = write_cycle("uneven.csv", "time_s,speed_mps\n0,0\n0.5,1\n2.5,3\n10,0\n")
    c = load_cycle(p)
    assert c.duration_s == 10.0
    assert c.distance_km == pytest.approx(0.0155, rel=1e-12)
    t, v, g = c.resample(0.5)
    assert t.size == 21 and t[-1] == pytest.approx(10.0)
    # Linear interpolation: at 1.5 s, halfway from 1 m/s (0.5 s) to 3 m/s (2.5 s) -> 2 m/s;
    # at 6.25 s, halfway from 3 m/s (2.5 s) to 0 (10 s) -> 1.5 m/s.
    assert v[3] == pytest.approx(2.0)
    assert np.interp(6.25, t, v) == pytest.approx(1.5)
    assert np.all(g == 0.0)


def test_custom_cycle_time_offset(write_cycle):
    # A schedule that starts at 5 s: its duration is 2 s and the resampled grid starts at 0.
    p = write_cycle("offset.csv", "time_s,speed_mps\n5,0\n6,2\n7,0\n")
    c = load_cycle(p)
    assert c.duration_s == 2.0
    t, v, _ = c.resample(0.5)
    assert np.allclose(t, [0.0, 0.5, 1.0, 1.5, 2.0])
    assert np.allclose(v, [0.0, 1.0, 2.0, 1.0, 0.0])


def test_custom_cycle_grade(write_cycle):
    p = write_cycle("hill.csv", "time_s,speed_kmh,grade_pct\n0,0,0\n10,36,4\n20,36,-2\n")
    c = load_cycle(p)
    assert c.grade_pct is not None
    assert np.array_equal(c.grade_pct, [0.0, 4.0, -2.0])
    _, _, g = c.resample(1.0)
    assert g[5] == pytest.approx(2.0)  # halfway from 0 % to 4 %
    assert g[15] == pytest.approx(1.0)  # halfway from 4 % to -2 %


def test_custom_cycle_ignores_unknown_columns(write_cycle):
    p = write_cycle(
        "extra.csv",
        "phase,time_s,note,speed_kmh,temperature_c\n"
        "1,0,start,0,20\n1,1,go,18,20\n2,2,stop here,0,21\n",
    )
    c = load_cycle(p)
    assert np.allclose(c.speed_mps, [0.0, 5.0, 0.0])
    assert c.grade_pct is None
    # 1 s at a mean 2.5 m/s twice: 5 m.
    assert c.distance_km == pytest.approx(0.005)


def test_custom_cycle_header_whitespace(write_cycle):
    p = write_cycle("spaces.csv", "time_s, speed_kmh\n0, 0\n1, 36\n")
    assert np.allclose(load_cycle(p).speed_mps, [0.0, 10.0])


def test_custom_cycle_runs_in_simulation(write_cycle):
    # 60 s: up to 36 km/h in 20 s (0.5 m/s^2), hold, brake; a gentle, followable schedule.
    p = write_cycle("gentle.csv", "time_s,speed_kmh\n0,0\n20,36\n40,36\n60,0\n")
    s = evsim.simulate(evsim.load_vehicle("bmw-i3-2014-rex"), evsim.load_cycle(p)).summary
    assert s["cycle"] == "gentle"
    assert s["duration_s"] == 60.0
    # Distance by hand: 100 + 200 + 100 m. The PI driver (section 2.2.1) tracks within the
    # paper's +-2 km/h band, so the distance is within 2 km/h * 60 s = 33 m of it, far less
    # in practice; 5 % (10 m) is a loose bound.
    assert s["distance_km"] == pytest.approx(0.4, rel=0.05)
    assert s["max_speed_error_kmh"] < 2.0
    assert s["battery_energy_wh"] > 0.0


# --------------------------------------------------------------------------- rejections

BAD_CYCLES = [
    # (file name, content, field named in the message or None, value named or None)
    ("empty.csv", "", None, None),
    ("header_only.csv", "time_s,speed_kmh\n", "time_s", None),
    ("one_row.csv", "time_s,speed_kmh\n0,0\n", "time_s", None),
    ("ragged.csv", "time_s,speed_kmh\n0,0\n1,2,3,4\n2,0\n", None, None),
    ("binary.csv", b"\x00\x01\xff\xfe\x00\x80binary", None, None),
    ("no_time.csv", "t,speed_kmh\n0,0\n1,5\n", "time_s", None),
    ("no_speed.csv", "time_s,velocity\n0,0\n1,5\n", "speed", None),
    ("text_speed.csv", "time_s,speed_kmh\n0,0\n1,fast\n2,0\n", "speed_kmh", "fast"),
    ("text_time.csv", "time_s,speed_kmh\n0,0\n1s,5\n2,0\n", "time_s", "1s"),
    ("nan_speed.csv", "time_s,speed_kmh\n0,0\n1,nan\n2,0\n", "speed_kmh", "nan"),
    ("blank_speed.csv", "time_s,speed_kmh\n0,0\n1,\n2,0\n", "speed_kmh", "row 3"),
    ("inf_speed.csv", "time_s,speed_mps\n0,0\n1,inf\n2,0\n", "speed_mps", "inf"),
    ("nan_time.csv", "time_s,speed_kmh\n0,0\nNaN,5\n2,0\n", "time_s", "nan"),
    ("neg_speed.csv", "time_s,speed_kmh\n0,0\n1,-5\n2,0\n", "speed_kmh", "-5"),
    ("neg_time.csv", "time_s,speed_kmh\n-1,0\n0,5\n1,0\n", "time_s", "-1"),
    ("backwards.csv", "time_s,speed_kmh\n0,0\n2,5\n1,0\n", "time_s", "1"),
    ("repeated.csv", "time_s,speed_kmh\n0,0\n1,5\n1,6\n2,0\n", "time_s", "1"),
    ("nan_grade.csv", "time_s,speed_kmh,grade_pct\n0,0,0\n1,5,x\n", "grade_pct", "x"),
    ("cliff.csv", "time_s,speed_kmh,grade_pct\n0,0,0\n1,5,150\n", "grade_pct", "150"),
]


@pytest.mark.parametrize("fname, content, field, value", BAD_CYCLES, ids=[b[0] for b in BAD_CYCLES])
def test_bad_cycle_file_is_rejected(write_cycle, fname, content, field, value):
    p = write_cycle(fname, content)
    with pytest.raises(EvsimInputError) as info:
        load_cycle(p)
    err = info.value
    msg = str(err)
    assert "\n" not in msg
    assert str(p) in msg  # the file
    assert err.source == str(p)
    if field is not None:
        assert err.field == field
        assert f"'{field}'" in msg
    if value is not None:
        assert value in msg.lower()


def test_unknown_cycle_name_is_rejected():
    with pytest.raises(EvsimInputError) as info:
        load_cycle("wltc_class4")
    err = info.value
    assert err.field == "cycle"
    assert "wltc_class4" in str(err)
    # The message lists what would have been accepted.
    assert all(name in str(err) for name in SHIPPED_CYCLES)


def test_missing_cycle_file_is_rejected(tmp_path):
    p = tmp_path / "nowhere.csv"
    with pytest.raises(EvsimInputError, match=r"nowhere\.csv"):
        load_cycle(p)


def test_evsim_input_error_is_a_value_error():
    # Callers that catch ValueError still catch evsim's input errors.
    assert issubclass(EvsimInputError, ValueError)
    e = EvsimInputError("bad", source="f.csv", field="speed_kmh", value=-1.0)
    assert str(e) == "f.csv: field 'speed_kmh': value -1.0: bad"
    assert math.isclose(e.value, -1.0)
