"""GPX tracks: speed from position on tracks of known spacing, elevation, speed
extensions, both namespaces, time zones, duplicate times and bad input.

Positions are laid out so the distances are known by hand: along the equator or a
meridian, a step of d metres is an angle of d/R radians (R = 6 371 008.8 m, the mean Earth
radius the reader documents), and the great-circle distance is exactly R times the angle.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evsim.errors import EvsimInputError
from evsim.io import read_gpx, read_trip

R = 6_371_008.8
NS = {"1.0": "http://www.topografix.com/GPX/1/0", "1.1": "http://www.topografix.com/GPX/1/1"}
T0 = datetime(2021, 5, 4, 8, 30, 0, tzinfo=UTC)


def deg(metres: float) -> float:
    return math.degrees(metres / R)


def gpx(points: list[dict], version: str = "1.1", extra_ns: str = "") -> str:
    """A GPX document; each point dict: lat, lon, and optional time/ele/inner (raw XML)."""
    body = []
    for p in points:
        inner = ""
        if p.get("ele") is not None:
            inner += f"<ele>{p['ele']}</ele>"
        if p.get("time") is not None:
            inner += f"<time>{p['time']}</time>"
        inner += p.get("inner", "")
        body.append(f'<trkpt lat="{p["lat"]}" lon="{p["lon"]}">{inner}</trkpt>')
    ns = f' xmlns="{NS[version]}"' if version in NS else ""
    return (
        f'<?xml version="1.0" encoding="UTF-8"?>\n<gpx version="{version}" creator="test"'
        f"{ns}{extra_ns}><trk><name>t</name><trkseg>{''.join(body)}</trkseg></trk></gpx>\n"
    )


def iso(seconds: float) -> str:
    return (T0 + timedelta(seconds=seconds)).isoformat().replace("+00:00", "Z")


def equator_track(steps_m: list[float], dt_s: float = 1.0, ele: list[float] | None = None):
    lon = np.concatenate([[0.0], np.cumsum([deg(d) for d in steps_m])])
    return [
        {
            "lat": 0.0,
            "lon": f"{x:.12f}",
            "time": iso(i * dt_s),
            "ele": None if ele is None else ele[i],
        }
        for i, x in enumerate(lon)
    ]


@pytest.mark.parametrize("version", ["1.0", "1.1", "none"])
def test_speed_from_position_known_spacing(write_file, version):
    # 5 steps of 10 m then 5 of 20 m, one per second: 10 m/s then 20 m/s; at the point
    # between them the central difference gives (10 + 20) m / 2 s = 15 m/s.
    p = write_file("walk.gpx", gpx(equator_track([10.0] * 5 + [20.0] * 5), version))
    trip = read_gpx(p)
    assert trip.format == "gpx" and trip.name == "walk"
    assert trip.time_s == pytest.approx(np.arange(11.0))
    assert trip.speed_mps == pytest.approx([10, 10, 10, 10, 10, 15, 20, 20, 20, 20, 20], abs=1e-6)
    # 150 m in all; with even time steps the trapezoid of the central speeds is exact.
    assert trip.distance_km == pytest.approx(0.150, abs=1e-8)
    assert trip.elevation_m is None
    assert trip.meta["speed_source"].startswith("position")


def test_meridian_uneven_steps_with_elevation(write_file):
    # Along the meridian through Munich: 30 m in 2 s, then 30 m in 3 s.
    lat0 = 48.137
    pts = [
        {"lat": lat0, "lon": 11.575, "time": iso(0), "ele": 520.0},
        {"lat": lat0 + deg(30.0), "lon": 11.575, "time": iso(2), "ele": 521.0},
        {"lat": lat0 + deg(60.0), "lon": 11.575, "time": iso(5), "ele": 523.5},
    ]
    trip = read_gpx(write_file("m.gpx", gpx(pts)))
    assert trip.speed_mps == pytest.approx([15.0, 60.0 / 5.0, 10.0], abs=1e-6)
    assert trip.elevation_m == pytest.approx([520.0, 521.0, 523.5])
    assert trip.meta["distance_from_position_km"] == pytest.approx(0.060, abs=1e-9)
    cycle = trip.to_cycle()
    assert cycle.grade_pct is not None and np.all(np.isfinite(cycle.grade_pct))


def test_speed_extensions_used(write_file):
    tpx = ' xmlns:gpxtpx="http://www.garmin.com/xmlschemas/TrackPointExtension/v2"'
    pts = equator_track([10.0, 10.0, 10.0])
    for p, v in zip(pts, (1.5, 2.5, 3.5, 4.5), strict=True):
        p["inner"] = (
            f"<extensions><gpxtpx:TrackPointExtension><gpxtpx:speed>{v}"
            "</gpxtpx:speed></gpxtpx:TrackPointExtension></extensions>"
        )
    trip = read_gpx(write_file("ext.gpx", gpx(pts, "1.1", tpx)))
    assert trip.speed_mps == pytest.approx([1.5, 2.5, 3.5, 4.5])
    assert trip.meta["speed_source"] == "speed element"
    # GPX 1.0 puts <speed> directly in the point
    pts10 = equator_track([10.0, 10.0])
    for p in pts10:
        p["inner"] = "<speed>7.25</speed>"
    trip10 = read_gpx(write_file("v10.gpx", gpx(pts10, "1.0")))
    assert trip10.speed_mps == pytest.approx([7.25] * 3)


def test_time_zone_offsets_and_fractional_seconds(write_file):
    pts = equator_track([5.0, 5.0])
    pts[0]["time"] = "2021-05-04T10:30:00+02:00"  # = 08:30:00Z
    pts[1]["time"] = "2021-05-04T08:30:00.500Z"
    pts[2]["time"] = "2021-05-04T03:30:01-05:00"  # = 08:30:01Z
    trip = read_gpx(write_file("tz.gpx", gpx(pts)))
    assert trip.time_s == pytest.approx([0.0, 0.5, 1.0])
    assert trip.speed_mps == pytest.approx([10.0, 10.0, 10.0])
    assert trip.meta["start_time"] == "2021-05-04T08:30:00+00:00"


def test_duplicate_times_merged(write_file):
    pts = equator_track([10.0, 10.0, 10.0])
    pts[2]["time"] = pts[1]["time"]  # points at 10 m and 20 m both stamped 1 s
    trip = read_gpx(write_file("dup.gpx", gpx(pts)))
    assert trip.meta["merged_duplicate_times"] == 1
    # merged point at 15 m, 1 s; then 30 m at 3 s
    assert trip.time_s == pytest.approx([0.0, 1.0, 3.0])
    assert trip.meta["distance_from_position_km"] == pytest.approx(0.030, abs=1e-9)


def test_untimed_points_skipped_and_partial_elevation(write_file):
    pts = equator_track([10.0, 10.0, 10.0], ele=[100.0, None, 104.0, 106.0])
    pts.insert(2, {"lat": 0.0, "lon": 0.5})  # no time: skipped
    trip = read_gpx(write_file("part.gpx", gpx(pts)))
    assert trip.meta["dropped_untimed"] == 1
    assert trip.elevation_m == pytest.approx([100.0, 102.0, 104.0, 106.0])


def test_gzipped_gpx_detected(write_file):
    import gzip

    p = write_file("g.gpx.gz", gzip.compress(gpx(equator_track([10.0, 10.0])).encode()))
    trip = read_trip(p)
    assert trip.format == "gpx" and trip.name == "g"
    assert trip.distance_km == pytest.approx(0.020, abs=1e-9)


@pytest.mark.parametrize(
    ("doc", "field"),
    [
        (gpx([{"lat": 0, "lon": 0}, {"lat": 0, "lon": 0.001}]), "time"),
        (gpx([{"lat": 0, "lon": 0, "time": iso(0)}]), "time"),
        (gpx([]), "trkpt"),
        (gpx([{"lat": 95, "lon": 0, "time": iso(0)}, {"lat": 0, "lon": 0, "time": iso(1)}]), "lat"),
        (
            gpx([{"lat": 0, "lon": "east", "time": iso(0)}, {"lat": 0, "lon": 0, "time": iso(1)}]),
            "lon",
        ),
        (
            gpx([{"lat": 0, "lon": 0, "time": "yesterday"}, {"lat": 0, "lon": 0, "time": iso(1)}]),
            "time",
        ),
        (gpx([{"lat": 0, "lon": 0, "time": iso(5)}, {"lat": 0, "lon": 0, "time": iso(1)}]), "time"),
        (
            gpx(
                [
                    {"lat": 0, "lon": 0, "time": iso(0), "ele": "high"},
                    {"lat": 0, "lon": 0, "time": iso(1)},
                ]
            ),
            "ele",
        ),
        ("<gpx><trk><trkseg><trkpt lat='0' lon='0'>", "gpx"),
        ("<kml></kml>", "gpx"),
        ("", "gpx"),
    ],
)
def test_bad_gpx(write_file, doc, field):
    p = write_file("bad.gpx", doc)
    with pytest.raises(EvsimInputError) as err:
        read_gpx(p)
    assert "bad.gpx" in str(err.value) and f"field '{field}'" in str(err.value)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(0.0, 50.0), min_size=1, max_size=40))
def test_distance_equals_sum_of_steps_for_even_time(tmp_path_factory, steps):
    # With evenly spaced times, the trapezoid of the central-difference speeds telescopes
    # to the summed step lengths.
    p = tmp_path_factory.mktemp("gpx") / "h.gpx"
    p.write_text(gpx(equator_track(steps, dt_s=2.0)), encoding="utf-8")
    trip = read_gpx(p)
    assert trip.distance_km * 1000.0 == pytest.approx(sum(steps), abs=1e-5)
