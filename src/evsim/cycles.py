"""Drive cycles: the standard schedules shipped with evsim, and custom CSV files.

A cycle is a speed schedule over time, optionally with road grade. The shipped
cycles are 1 Hz CSV files under ``data/cycles/`` (provenance in
``data/cycles/SOURCES.md``). Any CSV with a ``time_s`` column and one of
``speed_mps`` / ``speed_kmh`` / ``speed_mph`` (and optionally ``grade_pct``)
loads as a custom cycle; time need not be evenly spaced.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd

from .errors import EvsimInputError

KMH_TO_MPS = 1.0 / 3.6
MPH_TO_MPS = 0.44704

SPEED_COLUMNS = {"speed_mps": 1.0, "speed_kmh": KMH_TO_MPS, "speed_mph": MPH_TO_MPS}

#: Shipped cycles: name -> (title, where the schedule comes from).
STANDARD_CYCLES: dict[str, tuple[str, str]] = {
    "nedc": ("New European Driving Cycle (4 x ECE-15 + EUDC)", "UNECE R83/R101 segment tables"),
    "ftp75": ("EPA FTP-75 (UDDS bags 1+2, bag 3 = first 505 s; soak omitted)",
              "40 CFR 86 App. I, built from the UDDS"),
    "udds": ("EPA Urban Dynamometer Driving Schedule (LA-4)", "US EPA schedule via FASTSim 2.1.5"),
    "hwfet": ("EPA Highway Fuel Economy Test", "US EPA schedule via FASTSim 2.1.5"),
    "us06": ("EPA US06 Supplemental FTP (high speed/acceleration)",
             "US EPA schedule via FASTSim 2.1.5"),
    "sc03": ("EPA SC03 Supplemental FTP (air conditioning)", "US EPA schedule via FASTSim 3"),
    "wltc_class1": ("WLTC class 1 (Low1 + Medium1 + Low1)", "UNECE GTR 15 via JRC wltp"),
    "wltc_class2": ("WLTC class 2", "UNECE GTR 15 via JRC wltp"),
    "wltc_class3a": ("WLTC class 3a", "UNECE GTR 15 via JRC wltp"),
    "wltc_class3b": ("WLTC class 3b", "UNECE GTR 15 via JRC wltp"),
    "artemis_urban": ("Artemis urban (CADC)", "ARTEMIS project (Andre 2004) via carculator_utils"),
    "artemis_road": ("Artemis rural road (CADC)",
                     "ARTEMIS project (Andre 2004) via carculator_utils"),
    "artemis_motorway130": ("Artemis motorway 130 km/h (CADC)",
                            "ARTEMIS project (Andre 2004) via carculator_utils"),
    "artemis_motorway150": ("Artemis motorway 150 km/h (CADC)",
                            "ARTEMIS project (Andre 2004) via carculator_utils"),
    "jc08": ("Japanese JC08", "MLIT regulatory values"),
}


def trace_distance_km(time_s: np.ndarray, speed_mps: np.ndarray) -> float:
    """Distance of a speed trace by the trapezoidal rule [km]."""
    return float(np.trapezoid(speed_mps, time_s) / 1000.0)


@dataclass(frozen=True)
class Cycle:
    """A drive cycle: speed (and grade) against time.

    Attributes
    ----------
    name : str
        Short name (the shipped name, or the file's stem).
    time_s : numpy.ndarray
        Strictly increasing time from the start [s].
    speed_mps : numpy.ndarray
        Reference speed [m/s], >= 0.
    grade_pct : numpy.ndarray or None
        Road grade [%] (rise/run*100), or None for flat.
    source : str
        Where the schedule came from.
    title : str
        A longer description.
    aux_power_w : numpy.ndarray or None
        Extra electrical load drawn from the HV battery [W], for example measured
        heating and air-conditioning power; None for none.
    ambient_c : numpy.ndarray or None
        Ambient temperature [degC]; None when not known (the caller's or the
        vehicle's ambient applies).
    dynamometer : bool
        Driven on a chassis dynamometer: the road load is the dyno's setting, so
        it does not follow the air density of the test cell.
    aux_is_climate : bool
        ``aux_power_w`` is the measured power of the climate system's HV parts
        (heater, compressor), as in the TUM logs: the climate model replaces it
        when on, and the blower (12 V, not in such channels) is added when off.
    battery_temp_c : numpy.ndarray or None
        Measured battery temperature [degC]: the cell resistance follows it instead
        of the ambient.
    parked : numpy.ndarray or None
        1 where the vehicle stands switched off (a soak between test phases), else
        0: no base load, devices or climate control there. None: always on.
    """

    name: str
    time_s: np.ndarray
    speed_mps: np.ndarray
    grade_pct: np.ndarray | None = None
    source: str = ""
    title: str = ""
    aux_power_w: np.ndarray | None = None
    ambient_c: np.ndarray | None = None
    dynamometer: bool = False
    aux_is_climate: bool = False
    battery_temp_c: np.ndarray | None = None
    parked: np.ndarray | None = None

    @property
    def duration_s(self) -> float:
        """Length of the schedule [s]."""
        return float(self.time_s[-1] - self.time_s[0])

    @property
    def distance_km(self) -> float:
        """Distance of the schedule by the trapezoidal rule [km]."""
        return trace_distance_km(self.time_s, self.speed_mps)

    @property
    def max_speed_kmh(self) -> float:
        """Top speed of the schedule [km/h]."""
        return float(np.max(self.speed_mps) * 3.6)

    def repeat(self, times: int) -> Cycle:
        """The cycle driven ``times`` times back to back, as one schedule.

        Every channel (grade, extra load, ambient, battery temperature, parked) repeats
        with the speed. Where the schedule does not end at the speed it starts with
        (a measured trip), each repeat begins 1 s after the previous one ends, so the
        speed ramps between them instead of jumping.
        """
        if not (isinstance(times, (int, np.integer)) and times >= 1):
            raise EvsimInputError("the number of repeats must be an integer >= 1",
                                  field="repeats", value=times)
        times = int(times)
        t = self.time_s - self.time_s[0]
        seamless = bool(self.speed_mps[0] == self.speed_mps[-1])
        period = t[-1] + (0.0 if seamless else 1.0)
        cut = 1 if seamless else 0  # the seam point is shared when the speeds agree

        def _tile(x: np.ndarray | None) -> np.ndarray | None:
            if x is None:
                return None
            return np.concatenate([x] + [x[cut:]] * (times - 1))

        time = np.concatenate([t] + [t[cut:] + k * period for k in range(1, times)])
        return dataclasses.replace(
            self, time_s=time, speed_mps=_tile(self.speed_mps), grade_pct=_tile(self.grade_pct),
            aux_power_w=_tile(self.aux_power_w), ambient_c=_tile(self.ambient_c),
            battery_temp_c=_tile(self.battery_temp_c), parked=_tile(self.parked),
            title=f"{times} x {self.title or self.name}")

    def resample(self, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Time grid at ``dt_s`` from 0 to the end, with speed and grade interpolated linearly.

        Returns
        -------
        time_s, speed_mps, grade_pct : numpy.ndarray
        """
        t0 = self.time_s[0]
        n = int(np.floor(self.duration_s / dt_s + 1e-9)) + 1
        t = np.arange(n) * dt_s
        v = np.interp(t + t0, self.time_s, self.speed_mps)
        g = (np.interp(t + t0, self.time_s, self.grade_pct) if self.grade_pct is not None
             else np.zeros(n))
        return t, v, g

    def resample_series(self, dt_s: float, values: np.ndarray | None,
                        default: float) -> np.ndarray:
        """A per-point series of this cycle (``aux_power_w``, ``ambient_c``) on the
        :meth:`resample` grid; ``default`` everywhere when ``values`` is None."""
        t0 = self.time_s[0]
        n = int(np.floor(self.duration_s / dt_s + 1e-9)) + 1
        if values is None:
            return np.full(n, float(default))
        return np.interp(np.arange(n) * dt_s + t0, self.time_s, values)


def list_cycles() -> list[str]:
    """Names of the cycles that ship with evsim."""
    return list(STANDARD_CYCLES)


def _cycles_dir() -> Path:
    return Path(str(resources.files("evsim") / "data" / "cycles"))


def _numeric_column(df: pd.DataFrame, col: str, source: str) -> np.ndarray:
    raw = df[col]
    vals = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=np.float64)
    bad = ~np.isfinite(vals)
    if bad.any():
        i = int(np.argmax(bad))
        raise EvsimInputError(f"non-numeric or missing value in row {i + 2}", source=source,
                              field=col, value=str(raw.iloc[i]))
    return vals


def read_cycle_csv(path: str | Path, *, name: str | None = None, source_note: str = "") -> Cycle:
    """Read a cycle CSV (``time_s`` and one speed column; optional ``grade_pct``).

    Raises
    ------
    EvsimInputError
        Unreadable, empty or non-numeric file, NaN, negative speed or time, or
        time that does not strictly increase.
    """
    src = str(path)
    try:
        df = pd.read_csv(path, skipinitialspace=True)
    except pd.errors.EmptyDataError:
        raise EvsimInputError("the file is empty", source=src) from None
    except (OSError, UnicodeDecodeError, pd.errors.ParserError) as exc:
        reason = str(exc).strip().splitlines()[0]
        raise EvsimInputError(f"cannot read the file as CSV: {reason}", source=src) from None
    df.columns = [str(c).strip() for c in df.columns]
    if "time_s" not in df.columns:
        raise EvsimInputError(f"missing column (found: {', '.join(df.columns)})", source=src,
                              field="time_s")
    speed_cols = [c for c in SPEED_COLUMNS if c in df.columns]
    if not speed_cols:
        raise EvsimInputError("missing speed column: need one of speed_mps, speed_kmh, "
                              "speed_mph", source=src, field="speed")
    if len(df) < 2:
        raise EvsimInputError(f"need at least 2 rows, found {len(df)}", source=src,
                              field="time_s")
    t = _numeric_column(df, "time_s", src)
    if t[0] < 0.0:
        raise EvsimInputError("time must not be negative", source=src, field="time_s",
                              value=float(t[0]))
    dt = np.diff(t)
    if np.any(dt <= 0.0):
        i = int(np.argmax(dt <= 0.0))
        raise EvsimInputError(f"time must strictly increase (row {i + 3} after "
                              f"{t[i]:g})", source=src, field="time_s", value=float(t[i + 1]))
    col = speed_cols[0]
    v = _numeric_column(df, col, src) * SPEED_COLUMNS[col]
    if np.any(v < 0.0):
        i = int(np.argmax(v < 0.0))
        raise EvsimInputError(f"speed must not be negative (row {i + 2})", source=src,
                              field=col, value=float(df[col].iloc[i]))
    grade = None
    if "grade_pct" in df.columns:
        grade = _numeric_column(df, "grade_pct", src)
        if np.any(np.abs(grade) > 100.0):
            i = int(np.argmax(np.abs(grade) > 100.0))
            raise EvsimInputError("grade beyond +-100 % (45 degrees)", source=src,
                                  field="grade_pct", value=float(grade[i]))
    return Cycle(name=name or Path(path).stem, time_s=t, speed_mps=v, grade_pct=grade,
                 source=source_note or src)


@cache
def _standard_cycle(key: str) -> Cycle:
    title, src = STANDARD_CYCLES[key]
    c = read_cycle_csv(_cycles_dir() / f"{key}.csv", name=key, source_note=src)
    for arr in (c.time_s, c.speed_mps):
        arr.flags.writeable = False  # shared between callers
    # The regulatory schedules are driven on a chassis dynamometer.
    return Cycle(c.name, c.time_s, c.speed_mps, c.grade_pct, src, title, c.aux_power_w,
                 c.ambient_c, dynamometer=True)


def load_cycle(name_or_path: str | Path | Cycle) -> Cycle:
    """Load a shipped cycle by name (see :func:`list_cycles`) or a file by path.

    A file is read by :func:`evsim.io.read_trip`: a generic CSV (``time_s``, a speed
    column, optional ``grade_pct`` or ``elevation_m``, ``aux_power_w``,
    ``ambient_c``), a TUM trip, an ANL D3 test or a GPX track.

    Parameters
    ----------
    name_or_path : str, path or Cycle
        ``"udds"``, ``"nedc"``, ... or the path of a file.

    Returns
    -------
    Cycle

    Raises
    ------
    EvsimInputError
        Unknown name, or a file that does not pass validation.
    """
    if isinstance(name_or_path, Cycle):
        return name_or_path
    s = str(name_or_path)
    key = s.lower()
    if key in STANDARD_CYCLES:
        return _standard_cycle(key)
    p = Path(s)
    if not p.is_file():
        raise EvsimInputError(f"unknown cycle: not a shipped cycle ({', '.join(STANDARD_CYCLES)})"
                              " nor a file", source=s, field="cycle")
    from .io import read_trip  # measured-data readers: generic CSV, TUM, ANL D3, GPX

    return read_trip(p).to_cycle()
