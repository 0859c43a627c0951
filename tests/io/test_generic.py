"""Generic trip CSV: units, power from V*I, elevation vs grade, ignored columns and the
validation of every used column (message names file, column, value and line)."""

from __future__ import annotations

import numpy as np
import pytest

from evsim.errors import EvsimInputError
from evsim.io import read_generic_csv, read_trip


@pytest.mark.parametrize(
    ("col", "value", "mps"),
    [
        ("speed_mps", 10.0, 10.0),
        ("speed_kmh", 36.0, 10.0),
        ("speed_mph", 10.0, 4.4704),  # international mile: 1609.344 m / 3600 s
    ],
)
def test_speed_units(write_file, col, value, mps):
    p = write_file("u.csv", f"time_s,{col}\n0,{value}\n2,{value}\n")
    trip = read_generic_csv(p)
    assert trip.format == "generic" and trip.name == "u"
    assert trip.speed_mps == pytest.approx([mps, mps])
    assert trip.distance_km == pytest.approx(2.0 * mps / 1000.0)
    assert trip.meta["speed_column"] == col


def test_all_optional_columns_and_ignored_extra(write_file):
    text = (
        "time_s, speed_kmh, grade_pct, aux_power_w, ambient_c, battery_power_w, soc, "
        "battery_temp_c, driver_mood\n"
        "10, 0, 2.0, 500, -5.0, 1000, 0.9, 15, happy\n"
        "11, 36, 2.0, 500, -5.0, 3000, 0.9, 15, calm\n"
    )
    trip = read_generic_csv(write_file("all.csv", text))
    assert trip.time_s == pytest.approx([0.0, 1.0])  # shifted to start at 0
    assert trip.meta["time_offset_s"] == 10.0
    assert trip.grade_pct == pytest.approx([2.0, 2.0])
    assert trip.aux_power_w == pytest.approx([500.0, 500.0])
    assert trip.ambient_c == pytest.approx([-5.0, -5.0])
    assert trip.soc == pytest.approx([0.9, 0.9])
    assert trip.battery_temp_c == pytest.approx([15.0, 15.0])
    assert trip.meta["ignored_columns"] == ["driver_mood"]
    # (1000 + 3000)/2 W for 1 s
    assert trip.measured_battery_energy_wh == pytest.approx(2000.0 / 3600.0)
    cycle = trip.to_cycle()
    assert cycle.grade_pct == pytest.approx([2.0, 2.0])
    assert cycle.aux_power_w == pytest.approx([500.0, 500.0])
    assert cycle.ambient_c == pytest.approx([-5.0, -5.0])
    assert cycle.source.endswith("all.csv")


def test_power_from_voltage_and_current(write_file):
    # current positive = discharge: 350 V * 20 A = 7000 W, -5 A -> -1750 W (charging)
    p = write_file(
        "vi.csv", "time_s,speed_mps,battery_voltage_v,battery_current_a\n0,1,350,20\n1,1,350,-5\n"
    )
    trip = read_generic_csv(p)
    assert trip.battery_power_w == pytest.approx([7000.0, -1750.0])
    assert trip.meta["battery_power_from"] == "battery_voltage_v * battery_current_a"


def test_power_column_preferred_over_vi(write_file):
    p = write_file(
        "both.csv",
        "time_s,speed_mps,battery_power_w,battery_voltage_v,"
        "battery_current_a\n0,1,100,350,20\n1,1,100,350,20\n",
    )
    assert read_generic_csv(p).battery_power_w == pytest.approx([100.0, 100.0])


def test_voltage_without_current(write_file):
    p = write_file("v.csv", "time_s,speed_mps,battery_voltage_v\n0,1,350\n1,1,350\n")
    with pytest.raises(EvsimInputError) as err:
        read_generic_csv(p)
    assert "v.csv" in str(err.value) and "battery_current_a" in str(err.value)


def test_elevation_gives_grade_in_cycle(write_file):
    # 10 m/s for 100 s up a steady 3 % slope (0.3 m per 10 m): a linear profile comes
    # through the smoothing unchanged, so the cycle's grade is 3 % everywhere.
    t = np.arange(101.0)
    rows = "\n".join(f"{ti:g},10,{500.0 + 0.3 * ti:.4f}" for ti in t)
    trip = read_trip(write_file("hill.csv", "time_s,speed_mps,elevation_m\n" + rows + "\n"))
    assert trip.grade_pct is None
    cycle = trip.to_cycle()
    assert cycle.grade_pct == pytest.approx(np.full(101, 3.0), abs=1e-6)


def test_given_grade_wins_over_elevation(write_file):
    p = write_file("g.csv", "time_s,speed_mps,grade_pct,elevation_m\n0,10,1.0,0\n1,10,1.0,5\n")
    assert read_generic_csv(p).to_cycle().grade_pct == pytest.approx([1.0, 1.0])


def test_semicolon_and_gzip(write_file):
    import gzip

    p = write_file("s.csv.gz", gzip.compress(b"time_s;speed_kmh\n0;18\n1;18\n"))
    trip = read_trip(p)
    assert trip.format == "generic" and trip.name == "s"
    assert trip.speed_mps == pytest.approx([5.0, 5.0])


GOOD = (
    "time_s,speed_kmh,aux_power_w,ambient_c,grade_pct\n0,10,100,20,1\n1,20,100,20,1\n"
    "2,30,100,20,1\n"
)


def _with(row: int, col: int, value: str) -> str:
    lines = GOOD.splitlines()
    cells = lines[row].split(",")
    cells[col] = value
    lines[row] = ",".join(cells)
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    ("text", "field", "needle"),
    [
        ("", "header", "empty"),
        ("time_s,speed_kmh\n", "time_s", "no data rows"),
        ("time_s,speed_kmh\n0,10\n", "time_s", "at least 2 rows"),
        (_with(2, 1, "NaN"), "speed_kmh", "row 3"),
        (_with(2, 1, ""), "speed_kmh", "row 3"),
        (_with(3, 0, "two"), "time_s", "row 4"),
        (_with(1, 0, "-1"), "time_s", "negative"),
        (_with(3, 0, "1"), "time_s", "strictly increase"),
        (_with(2, 1, "-0.1"), "speed_kmh", "negative"),
        (_with(2, 2, "-50"), "aux_power_w", "row 3"),
        (_with(2, 3, "85"), "ambient_c", "row 3"),
        (_with(3, 4, "120"), "grade_pct", "row 4"),
        ("speed_kmh\n1\n2\n", "time_s", "missing column"),
        ("time_s,velocity\n0,1\n1,2\n", "speed", "missing speed column"),
        ("time_s,speed_kmh,speed_mph\n0,1,1\n1,2,2\n", "speed_mph", "several speed columns"),
        ("time_s,speed_kmh\n0,1\n1,2,3\n", None, "header columns"),
    ],
)
def test_bad_input(write_file, text, field, needle):
    p = write_file("bad_trip.csv", text)
    with pytest.raises(EvsimInputError) as err:
        read_generic_csv(p)
    msg = str(err.value)
    assert "bad_trip.csv" in msg and needle in msg
    if field is not None:
        assert f"field '{field}'" in msg


def test_bad_value_message_names_value(write_file):
    with pytest.raises(EvsimInputError) as err:
        read_generic_csv(write_file("v.csv", _with(2, 3, "85")))
    assert err.value.value == 85.0 and "85" in str(err.value)
