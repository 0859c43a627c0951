"""Measured against simulated battery energy, phase by phase, of whole Argonne D3 tests.

A whole test is simulated once, as ``evsim validate`` does (the heat balances and the
cabin carry through its phases and soaks), and the energy of each phase's rows, and of
the whole test, is compared with the measurement::

    python tools/phase_windows.py "data/measured/anl_d3_bmw_i3_2014/61505044 Test Data.txt.gz" \\
        --coastdown-lbf 23.6,0.6633,0.0117 --test-mass-kg 1443 --cabin-setpoint-c 22.2 --fan mid

Any run option of ``evsim validate`` that this script offers may be given.
"""

from __future__ import annotations

import argparse
import sys
import warnings

import numpy as np

import evsim
from evsim.io import read_trip
from evsim.io.anl_d3 import assign_phases
from evsim.simulation import RunOptions
from evsim.studies.validation import simulate_trip


def phase_of_rows(path: str, time_s: np.ndarray, origin_s: float) -> np.ndarray:
    """The phase of each of the trip's rows, from the file's ``Phase_#`` column."""
    import gzip

    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt", encoding="latin-1") as f:  # type: ignore[operator]
        head = f.readline().rstrip("\r\n").split("\t")
        col = head.index("Phase_#")
        t_col = 0
        rows = [line.rstrip("\r\n").split("\t") for line in f]
    t = np.array([float(r[t_col]) for r in rows])
    ph = assign_phases(np.array([float(r[col]) for r in rows]))
    return np.interp(time_s + origin_s, t, ph).round()


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("files", nargs="+")
    p.add_argument("--vehicle", default="bmw-i3-2014-bev")
    p.add_argument("--coastdown-lbf", default=None, help="A,B,C")
    p.add_argument("--test-mass-kg", type=float, default=None)
    p.add_argument("--cabin-setpoint-c", type=float, default=None)
    p.add_argument("--fan", default=None)
    p.add_argument("--solar-w-per-m2", type=float, default=None)
    p.add_argument("--cabin-start-c", type=float, default=None)
    a = p.parse_args(argv)
    v = evsim.load_vehicle(a.vehicle)
    over: dict[str, object] = {}
    if a.coastdown_lbf:
        ca, cb, cc = (float(x) for x in a.coastdown_lbf.split(","))
        over |= {
            "road_load.model": "coastdown",
            "road_load.coastdown.a_lbf": ca,
            "road_load.coastdown.b_lbf_per_mph": cb,
            "road_load.coastdown.c_lbf_per_mph2": cc,
        }
    if a.test_mass_kg:
        over["body.mass_kg"] = a.test_mass_kg
    v = v.with_overrides(over) if over else v
    opts = RunOptions(
        cabin_setpoint_c=a.cabin_setpoint_c,
        fan=a.fan,
        solar_w_per_m2=a.solar_w_per_m2,
        cabin_start_c=a.cabin_start_c,
    )
    for path in a.files:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            trip = read_trip(path)
        r = simulate_trip(v, trip, opts)
        tm, pm = trip.time_s, trip.battery_power_w
        ps = np.interp(tm, r.time_s, r.channel("battery_power_w"))
        phase = phase_of_rows(path, tm, trip.meta.get("time_origin_s", 0.0))
        print(f"{trip.name}: phase, measured Wh, simulated Wh, error %")
        for k in sorted({int(x) for x in phase} - {0}):
            m = phase == k
            em = np.trapezoid(np.where(m, pm, 0.0), tm) / 3600.0
            es = np.trapezoid(np.where(m, ps, 0.0), tm) / 3600.0
            print(f"  phase {k}: {em:8.1f} {es:8.1f} {100.0 * (es - em) / em:+7.1f}")
        em, es = trip.measured_battery_energy_wh, r.battery_energy_wh
        print(f"  whole:   {em:8.1f} {es:8.1f} {100.0 * (es - em) / em:+7.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
