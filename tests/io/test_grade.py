"""Grade from elevation: a synthetic road of known grade, quantised to whole metres with
noise and stops on it, must come back within a stated tolerance, keep its climb, and give
finite values at standstill; a flat road gives ~0."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evsim.errors import EvsimInputError
from evsim.io import grade_from_elevation

# The road: (length [m], grade [%]). Climb 50 m, then descend 40 m: net +10 m.
SECTIONS = [(1000.0, 0.0), (1000.0, 5.0), (1000.0, 0.0), (1000.0, -4.0), (1000.0, 0.0)]
EDGES = np.cumsum([0.0] + [L for L, _ in SECTIONS])
STOPS_M = (1500.0, 2500.0)  # mid-climb and mid-plateau, 60 s each
WINDOW = 200.0  # the default window [m]


def true_elevation(s: np.ndarray) -> np.ndarray:
    z = np.full_like(s, 500.0)
    for (length, g), a in zip(SECTIONS, EDGES[:-1], strict=True):
        z += np.clip(s - a, 0.0, length) * g / 100.0
    return z


def true_grade(s: np.ndarray) -> np.ndarray:
    i = np.clip(np.searchsorted(EDGES, s, side="right") - 1, 0, len(SECTIONS) - 1)
    return np.array([SECTIONS[j][1] for j in i])


def drive(dt: float = 0.1, cruise: float = 15.0, accel: float = 1.0):
    """10 Hz drive over the road at 15 m/s, stopping 60 s at each of STOPS_M."""
    t, s, v = [0.0], [0.0], [0.0]
    stops = list(STOPS_M)
    while s[-1] < EDGES[-1]:
        target = cruise
        if stops and stops[0] - s[-1] <= v[-1] ** 2 / (2.0 * accel) + 0.05:
            target = 0.0
        nv = max(v[-1] + np.clip(target - v[-1], -accel * dt, accel * dt), 0.0)
        if nv == 0.0 and target == 0.0:
            for _ in range(600):  # 60 s standstill
                t.append(t[-1] + dt)
                s.append(s[-1])
                v.append(0.0)
            stops.pop(0)
            nv = accel * dt
        t.append(t[-1] + dt)
        s.append(s[-1] + 0.5 * (v[-1] + nv) * dt)
        v.append(nv)
    return np.array(t), np.array(v), np.array(s)


@pytest.fixture(scope="module")
def road():
    t, v, s = drive()
    rng = np.random.default_rng(20210501)
    # Map elevation in whole metres, plus 0.5 m (1 sigma) of measurement noise.
    z = np.rint(true_elevation(s)) + rng.normal(0.0, 0.5, s.size)
    return t, v, s, z


def test_recovers_known_grade_away_from_edges(road):
    t, v, s, z = road
    g = grade_from_elevation(t, v, z)
    # Tolerance 0.5 percentage points. Per 2 m cell the elevation error is the 0.5 m noise
    # plus the quantisation (uniform +-0.5 m: 0.29 m), ~0.58 m per 1.5 m sample, ~0.5 m
    # per cell. The derivative of a Hann kernel of N = 101 cells of 2 m has a noise gain
    # sqrt(2*pi^2/N^3)/ds = 2.2e-3 per metre, so the grade noise is ~0.11 %-points (1 sigma);
    # over ~25 independent windows away from the edges, 0.5 is > 4 sigma.
    away = (s > WINDOW / 2) & (s < EDGES[-1] - WINDOW / 2)
    for e in EDGES[1:-1]:
        away &= np.abs(s - e) > WINDOW / 2 + 5.0  # the kernel's half-width, plus a cell
    assert np.max(np.abs(g[away] - true_grade(s)[away])) < 0.5


def test_climb_and_net_change_preserved(road):
    t, v, s, z = road
    g = grade_from_elevation(t, v, z)
    step = np.diff(s)
    gm = 0.5 * (g[1:] + g[:-1]) / 100.0
    net = float(np.sum(gm * step))
    ascent = float(np.sum(np.clip(gm, 0.0, None) * step))
    # Net +10 m within 1 m: the end elevations come from line fits over half a window
    # (50 cells of 0.5 m noise: ~0.14 m each), 1 m is > 5 sigma. 1 m of a 1.5 t car is
    # 4 Wh, against the 200 Wh of the 50 m climb.
    assert net == pytest.approx(10.0, abs=1.0)
    # Ascent 50 m within 3 m: residual noise on the 3 km of flat and the descent adds small
    # spurious climbs, about 0.4 * 0.11 % * 3 km ~ 1.3 m expected.
    assert ascent == pytest.approx(50.0, abs=3.0)


def test_noise_free_staircase_is_near_exact(road):
    t, v, s, _ = road
    g = grade_from_elevation(t, v, np.rint(true_elevation(s)))
    step = np.diff(s)
    net = float(np.sum(0.5 * (g[1:] + g[:-1]) / 100.0 * step))
    # Only 1 m quantisation at both ends (start 500 m, end 510 m are whole numbers).
    assert net == pytest.approx(10.0, abs=0.05)
    mid_climb = np.abs(s - 1250.0) < 50.0
    assert g[mid_climb] == pytest.approx(5.0, abs=0.2)


def test_standstill_holds_grade(road):
    t, v, s, z = road
    g = grade_from_elevation(t, v, z)
    for stop, grade in zip(STOPS_M, (5.0, 0.0), strict=True):
        parked = (v == 0.0) & (np.abs(s - stop) < 1.0)
        assert parked.sum() >= 600
        assert np.all(np.isfinite(g[parked]))
        assert np.ptp(g[parked]) == 0.0  # held: one distance, one grade
        assert g[parked][0] == pytest.approx(grade, abs=0.5)


def test_standstill_with_wild_elevation_jitter(road):
    # A GPS fix wandering by metres while parked must not create grade: all samples at one
    # distance fall in one cell and are averaged.
    t, v, s, _ = road
    z = true_elevation(s).copy()
    parked = v == 0.0
    z[parked] += np.random.default_rng(3).normal(0.0, 5.0, parked.sum())
    g = grade_from_elevation(t, v, z)
    on_flat = np.abs(s - 2500.0) < 50.0
    assert np.max(np.abs(g[on_flat])) < 1.0


def test_flat_road():
    t = np.arange(0.0, 600.0, 0.1)
    v = np.full(t.size, 12.0)
    assert np.max(np.abs(grade_from_elevation(t, v, np.full(t.size, 432.0)))) < 1e-9
    z = np.rint(432.0 + np.random.default_rng(7).normal(0.0, 0.4, t.size))
    # Same noise argument as above with less noise: well inside 0.5 %-points.
    assert np.max(np.abs(grade_from_elevation(t, v, z))) < 0.5


def test_never_moving_gives_zero():
    t = np.arange(10.0)
    g = grade_from_elevation(t, np.zeros(10), np.linspace(500.0, 510.0, 10))
    assert np.all(g == 0.0)


def test_glitch_clipped():
    # A 30 m jump within 1 m of road: the grade is clipped at 30 % (the documented limit).
    t = np.arange(0.0, 200.0, 1.0)
    v = np.full(t.size, 10.0)
    z = np.where(np.arange(t.size) < 100, 400.0, 430.0)
    g = grade_from_elevation(t, v, z, window_m=100.0)
    assert g.max() == pytest.approx(30.0)
    assert np.max(np.abs(grade_from_elevation(t, v, z, window_m=100.0, max_grade_pct=None))) > 30


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (([0, 1, 1], [1, 1, 1], [0, 0, 0]), "time_s"),
        (([0, 1, 2], [1, -1, 1], [0, 0, 0]), "speed_mps"),
        (([0, 1, 2], [1, 1], [0, 0, 0]), "speed_mps"),
        (([0, 1, 2], [1, 1, 1], [0, np.nan, 0]), "elevation_m"),
        (([0], [1], [0]), "time_s"),
    ],
)
def test_bad_arguments(args, field):
    with pytest.raises(EvsimInputError, match=field):
        grade_from_elevation(*args)
    with pytest.raises(EvsimInputError, match="window_m"):
        grade_from_elevation([0, 1], [1, 1], [0, 0], window_m=0.0)


@settings(max_examples=30, deadline=None)
@given(
    grade=st.floats(-12.0, 12.0),
    speed=st.floats(2.0, 35.0),
    stop_at=st.integers(50, 250),
    window=st.floats(50.0, 400.0),
)
def test_steady_slope_is_exact(grade, speed, stop_at, window):
    # A constant slope passes the smoothing unchanged, ends and standstill included.
    t = np.arange(0.0, 300.0, 1.0)
    v = np.full(t.size, speed)
    v[stop_at : stop_at + 20] = 0.0
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]))])
    g = grade_from_elevation(t, v, 300.0 + s * grade / 100.0, window_m=window)
    assert g == pytest.approx(np.full(t.size, grade), abs=1e-6)
