"""Derive the distributions of the validation band from the TUM sample trips.

``evsim validate --samples N`` draws four inputs from
``src/evsim/data/uncertainty/validate-default.yaml`` (:mod:`evsim.studies.band`). This
script computes, from the measured trips, the figures that file states, and prints them:

1. ``road_load_scale``: per trip, the positive motor shaft energy the log holds
   (``Motor Torque [Nm]`` times the motor speed from the vehicle speed, gear ratio and
   wheel radius) against the simulated one (``motor_mech_power_w``), and the road-load
   factor (on coast-down A, B and C together) that makes the simulated shaft energy
   equal the measured one; the spread of its logarithm is the lognormal's sigma.
2. ``base_load_w``: per trip, the median draw at standstill beyond the measured climate
   power (battery power minus heating and A/C, the car stopped for 2 s either side),
   against the vehicle's ``auxiliaries.base_load_w + hvac.blower_w``.
3. ``climate_measured_scale``: per trip, the gain of the measured climate power as the
   battery sees it at standstill (least squares of battery power on climate power over
   the standstill samples where the climate power does not exceed the battery power).
4. ``climate_model_scale``: per trip, the measured climate energy against the modelled
   one (the climate model on at the trip's target cabin temperature, ``Overview.csv``).

A centre other than the neutral one (factor 1, 0 W) is taken only where the mean is
more than twice its standard error from it.

Usage::

    python tools/derive_validate_uncertainty.py [FILE ...] [--vehicle NAME]

(default: the eight trips of ``data/measured/tum_bmw_i3_trips``).
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from evsim.io import read_trip
from evsim.io.trip import Trip
from evsim.simulation import RunOptions
from evsim.studies.band import road_load_overrides
from evsim.studies.validation import simulate_trip
from evsim.units import J_PER_WH
from evsim.vehicle.loading import load_vehicle
from evsim.vehicle.schema import Vehicle

ROOT = Path(__file__).resolve().parents[1]
TRIPS = sorted((ROOT / "data" / "measured" / "tum_bmw_i3_trips").glob("Trip*.csv.gz"))
VEHICLE = "bmw-i3-2014-bev"
TORQUE = "Motor Torque [Nm]"
#: The car counts as standing when it has not moved for this long either side [s].
HOLD_S = 2.0


def standstill(time_s: np.ndarray, speed_mps: np.ndarray, hold_s: float = HOLD_S) -> np.ndarray:
    """Samples with no motion within +-``hold_s``."""
    moving = np.concatenate([[0], np.cumsum(speed_mps > 0.0)])
    lo = np.searchsorted(time_s, time_s - hold_s, side="left")
    hi = np.searchsorted(time_s, time_s + hold_s, side="right")
    return (moving[hi] - moving[lo]) == 0


def measured_shaft_wh(path: Path, vehicle: Vehicle) -> float:
    """Positive motor shaft energy of the log [Wh]: torque times the motor speed."""
    raw = pd.read_csv(path, sep=";", encoding="latin-1")
    raw.columns = [c.strip() for c in raw.columns]
    t = raw["Time [s]"].to_numpy(dtype=float)
    torque = raw[TORQUE].to_numpy(dtype=float)
    v = raw["Velocity [km/h]"].to_numpy(dtype=float) / 3.6
    omega = v / vehicle.body.wheel_radius_m * vehicle.transmission.gear_ratio
    ok = np.isfinite(t) & np.isfinite(torque) & np.isfinite(omega)
    p = np.maximum(torque[ok] * omega[ok], 0.0)
    return float(np.trapezoid(p, t[ok]) / J_PER_WH)


def simulated_shaft_wh(vehicle: Vehicle, trip: Trip, k: float) -> float:
    """Positive motor shaft energy of the simulated trip [Wh], road load times ``k``."""
    v = vehicle.with_overrides(road_load_overrides(vehicle, k)) if k != 1.0 else vehicle
    r = simulate_trip(v, trip)
    p = r.channel("motor_mech_power_w")
    return float(np.sum(np.maximum(p[:-1], 0.0)) * r.dt_s / J_PER_WH)


def matching_factor(
    vehicle: Vehicle, trip: Trip, target_wh: float, e0_wh: float
) -> tuple[float, float]:
    """The road-load factor whose simulated shaft energy is ``target_wh`` (secant on the
    logarithms), and the elasticity d ln E / d ln k at 1."""
    u0, g0 = 0.0, math.log(e0_wh / target_wh)
    u1 = 0.1
    g1 = math.log(simulated_shaft_wh(vehicle, trip, math.exp(u1)) / target_wh)
    elasticity = (g1 - g0) / (u1 - u0)
    for _ in range(8):
        if abs(g1) < 1e-5 or g1 == g0:
            break
        u0, g0, u1 = u1, g1, u1 - g1 * (u1 - u0) / (g1 - g0)
        g1 = math.log(simulated_shaft_wh(vehicle, trip, math.exp(u1)) / target_wh)
    return math.exp(u1), elasticity


def stats(x: list[float]) -> tuple[float, float, float]:
    """Mean, standard deviation (n - 1) and the mean's t value (mean / standard error)."""
    a = np.asarray(x, dtype=float)
    mean = float(np.mean(a))
    sd = float(np.std(a, ddof=1)) if a.size > 1 else math.nan
    t = mean / (sd / math.sqrt(a.size)) if a.size > 1 and sd > 0 else math.nan
    return mean, sd, t


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", type=Path, default=TRIPS)
    ap.add_argument("--vehicle", default=VEHICLE)
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    vehicle = load_vehicle(args.vehicle)
    trips = [(Path(f), read_trip(f)) for f in args.files]
    base_w = vehicle.auxiliaries.base_load_w
    blower_w = vehicle.hvac.blower_w if vehicle.hvac is not None else 0.0

    print(f"vehicle {vehicle.name}, {len(trips)} trips")
    print("\n1. road load (positive motor shaft energy, measured torque against simulated)")
    print(f"{'trip':<9s}{'meas Wh':>9s}{'sim Wh':>9s}{'ratio':>8s}{'dlnE/dlnk':>11s}{'k':>8s}")
    ln_ratio, ln_k = [], []
    for path, trip in trips:
        e_meas = measured_shaft_wh(path, vehicle)
        e_sim = simulated_shaft_wh(vehicle, trip, 1.0)
        k, el = matching_factor(vehicle, trip, e_meas, e_sim)
        ln_ratio.append(math.log(e_meas / e_sim))
        ln_k.append(math.log(k))
        print(
            f"{trip.name:<9s}{e_meas:>9.0f}{e_sim:>9.0f}{e_meas / e_sim:>8.3f}{el:>11.3f}{k:>8.3f}"
        )
    m, sd, t = stats(ln_ratio)
    print(f"ln(meas/sim shaft energy): mean {m:+.4f}, sd {sd:.4f} (t {t:+.2f})")
    m, sd, t = stats(ln_k)
    print(f"ln k: mean {m:+.4f} (median {math.exp(m):.3f}), sd {sd:.4f} (t {t:+.2f})")
    print(
        f"=> road_load_scale: lognormal, median {math.exp(m) if abs(t) > 2 else 1.0:.3f}, "
        f"sigma {sd:.3f}"
    )

    print("\n2. base load (standstill draw beyond the measured climate power)")
    print(
        f"vehicle: base_load_w {base_w:.0f} W + hvac.blower_w {blower_w:.0f} W = "
        f"{base_w + blower_w:.0f} W"
    )
    print(f"{'trip':<9s}{'still s':>9s}{'meas W':>9s}{'sim W':>9s}{'excess W':>10s}")
    excess = []
    for _, trip in trips:
        if trip.battery_power_w is None or trip.aux_power_w is None:
            continue
        still = standstill(trip.time_s, trip.speed_mps)
        if still.sum() < 10:
            print(f"{trip.name:<9s}{still.sum() * 0.1:>9.0f}  (too little standstill)")
            continue
        draw = float(np.median((trip.battery_power_w - trip.aux_power_w)[still]))
        r = simulate_trip(vehicle, trip)
        ts = r.time_s
        still_sim = np.interp(ts, trip.time_s, still.astype(float)) > 0.5
        clim = np.interp(ts, trip.time_s, trip.aux_power_w)
        sim = float(np.median((r.channel("battery_power_w") - clim)[still_sim]))
        excess.append(draw - (base_w + blower_w))
        dur = float(np.sum(np.diff(trip.time_s)[still[:-1]]))
        print(f"{trip.name:<9s}{dur:>9.0f}{draw:>9.0f}{sim:>9.0f}{excess[-1]:>+10.0f}")
    m, sd, t = stats(excess)
    print(
        f"excess over base + blower: mean {m:+.0f} W, sd {sd:.0f} W (t {t:+.2f}, n {len(excess)})"
    )
    print(f"=> base_load_w: normal, mean {m if abs(t) > 2 else 0.0:+.0f}, sd {sd:.0f}")

    print("\n3. measured climate power (its gain as the battery sees it at standstill)")
    print(f"{'trip':<9s}{'samples':>9s}{'span W':>9s}{'gain':>8s}{'offset W':>10s}")
    ln_gain = []
    for _, trip in trips:
        if trip.battery_power_w is None or trip.aux_power_w is None:
            continue
        still = standstill(trip.time_s, trip.speed_mps)
        c, b = trip.aux_power_w[still], trip.battery_power_w[still]
        ok = c <= b  # the battery supplies the climate control: more is a glitch
        c, b = c[ok], b[ok]
        if c.size < 10 or np.ptp(c) <= 0.0:
            continue
        gain, offset = np.polyfit(c, b, 1)
        span = float(np.percentile(c, 95) - np.percentile(c, 5))
        ln_gain.append(math.log(gain))
        print(f"{trip.name:<9s}{c.size:>9d}{span:>9.0f}{gain:>8.3f}{offset:>10.0f}")
    m, sd, t = stats(ln_gain)
    print(f"ln gain: mean {m:+.4f}, sd {sd:.4f} (t {t:+.2f}, n {len(ln_gain)})")
    print(
        f"=> climate_measured_scale: lognormal, median "
        f"{math.exp(m) if abs(t) > 2 else 1.0:.3f}, sigma {sd:.3f}"
    )
    print("heating channels' energy where the file has several [Wh]:")
    for path, trip in trips:
        raw = pd.read_csv(path, sep=";", encoding="latin-1")
        raw.columns = [c.strip() for c in raw.columns]
        tr = raw["Time [s]"].to_numpy(dtype=float)
        got = {
            c: np.trapezoid(raw[c].to_numpy(dtype=float) * (1000.0 if "[kW]" in c else 1.0), tr)
            / J_PER_WH
            for c in raw.columns
            if "Heating Power" in c
        }
        used = trip.meta.get("heating_source")
        print(
            f"  {trip.name}: "
            + ", ".join(f"{c} {e:.0f}" for c, e in got.items())
            + f" (used: {used})"
        )

    print("\n4. modelled climate control (measured climate energy against the model's)")
    print(f"{'trip':<9s}{'set C':>7s}{'amb C':>7s}{'meas Wh':>9s}{'model Wh':>10s}{'factor':>8s}")
    ln_f = []
    for _, trip in trips:
        sp = trip.meta.get("cabin_set_point_c")
        if sp is None or trip.aux_power_w is None:
            continue
        r = simulate_trip(vehicle, trip, RunOptions(cabin_setpoint_c=float(sp)))
        meas = float(np.trapezoid(trip.aux_power_w, trip.time_s) / J_PER_WH)
        model = r.hvac_energy_wh
        if meas <= 0.0 or model <= 0.0:
            continue
        ln_f.append(math.log(meas / model))
        amb = float(np.mean(trip.ambient_c)) if trip.ambient_c is not None else math.nan
        print(f"{trip.name:<9s}{sp:>7.1f}{amb:>7.1f}{meas:>9.0f}{model:>10.0f}{meas / model:>8.3f}")
    m, sd, t = stats(ln_f)
    print(f"ln(measured/modelled): mean {m:+.4f}, sd {sd:.4f} (t {t:+.2f}, n {len(ln_f)})")
    print(
        f"=> climate_model_scale: lognormal, median {math.exp(m) if abs(t) > 2 else 1.0:.3f}, "
        f"sigma {sd:.3f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
