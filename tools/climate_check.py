"""The climate model's cabin temperature against the TUM trips' cabin sensor.

For each TUM trip of the sample, the climate model (``evsim.simulation.hvac_trace_w``)
runs on the trip's ambient and speed at the overview's set point, from the cabin
sensor's first reading, and its cabin temperature is set beside the logged
``Cabin Temperature Sensor`` column ten minutes in and over the second half::

    python tools/climate_check.py
"""

from __future__ import annotations

import gzip
import io
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

import evsim
from evsim.io import read_trip
from evsim.simulation import RunOptions, hvac_trace_w

TUM = Path(__file__).resolve().parents[1] / "data" / "measured" / "tum_bmw_i3_trips"


def main() -> int:
    v = evsim.load_vehicle("bmw-i3-2014-bev")
    print("trip   set  ambient  start | cabin at 10 min: logged model | 2nd half: logged model")
    for path in sorted(TUM.glob("Trip*.csv.gz")):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            trip = read_trip(path)
        with gzip.open(path) as f:
            raw = pd.read_csv(io.StringIO(f.read().decode("latin-1")), sep=";")
        col = next(c for c in raw.columns if c.startswith("Cabin Temperature Sensor"))
        logged = raw[col].to_numpy(float)
        t_raw = raw[raw.columns[0]].to_numpy(float)
        grid = np.arange(0.0, trip.time_s[-1], 1.0)
        amb = np.interp(grid, trip.time_s, trip.ambient_c)
        speed = np.interp(grid, trip.time_s, trip.speed_mps)
        setpoint = trip.meta["cabin_set_point_c"]
        _, cabin = hvac_trace_w(
            v, amb, 1.0, setpoint, speed_mps=speed, options=RunOptions(cabin_start_c=logged[0])
        )
        meas = np.interp(grid, t_raw - t_raw[0], logged)
        k = min(600, grid.size - 1)
        half = grid.size // 2
        print(
            f"{trip.name} {setpoint:5.1f} {amb.mean():7.1f} {logged[0]:6.1f} | "
            f"{meas[k]:16.1f} {cabin[k]:5.1f} | "
            f"{meas[half:].mean():15.1f} {cabin[half:].mean():5.1f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
