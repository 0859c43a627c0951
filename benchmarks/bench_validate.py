"""Timing of measured-data validation: reading a trip and simulating it.

Run: ``python benchmarks/bench_validate.py [repeat]``. Prints the median time to read
each sample file (gzip, as shipped) and to simulate it at dt = 0.1 s. Not a test.
"""

from __future__ import annotations

import statistics
import sys
import time
import warnings
from pathlib import Path

import evsim
from evsim.io import read_trip
from evsim.simulation import RunOptions
from evsim.studies.validation import simulate_trip

ROOT = Path(__file__).resolve().parents[1] / "data" / "measured"
FILES = [
    ROOT / "tum_bmw_i3_trips" / "TripA06.csv.gz",
    ROOT / "anl_d3_bmw_i3_2014" / "61505014 Test Data.txt.gz",
]


def main(repeat: int = 5) -> None:
    warnings.simplefilter("ignore")
    v = evsim.load_vehicle("bmw-i3-2014-bev")
    opts = RunOptions()
    for f in FILES:
        trip = read_trip(f)
        simulate_trip(v, trip, opts)  # warm-up: numba cache load
        t_read, t_sim = [], []
        for _ in range(repeat):
            t0 = time.perf_counter()
            trip = read_trip(f)
            t1 = time.perf_counter()
            simulate_trip(v, trip, opts)
            t2 = time.perf_counter()
            t_read.append(t1 - t0)
            t_sim.append(t2 - t1)
        steps = int(trip.duration_s / opts.dt_s) + 1
        print(
            f"{f.name}: {trip.duration_s:.0f} s, {steps} steps; read median "
            f"{1e3 * statistics.median(t_read):.1f} ms, simulate median "
            f"{1e3 * statistics.median(t_sim):.1f} ms"
        )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
