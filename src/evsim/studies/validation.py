"""Validation against measured drives: simulate a logged trip, compare battery energy.

For each measured trip or dynamometer test (:mod:`evsim.io`), the simulator drives
the measured speed trace, with the measured grade (or grade from elevation), the
ambient temperature and any measured extra HV load (heating, air conditioning)
as inputs. It starts from the measured state of charge. The simulated net
battery energy is then compared with the measured one,
``E_meas = integral(P_bat dt)`` with ``P_bat`` positive on discharge.

The error is ``100 * (E_sim - E_meas) / |E_meas|`` [%]: positive when the model
uses more energy than the car did.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import EvsimInputError
from ..io import Trip, read_trip
from ..results import Result
from ..simulation import Prepared, execute, prepare
from ..units import J_PER_WH, MPS_TO_KMH
from ..vehicle.schema import Vehicle


@dataclass
class SimOptions:
    """How a measured trip is simulated (the options ``evsim validate`` passes on).

    Attributes
    ----------
    dt_s : float
        Time step [s].
    ambient_c : float or None
        Ambient temperature [degC] for files without one.
    cabin_setpoint_c : float or None
        Cabin set point [degC]: the climate-control model on.
    hvac : {"auto", "off"}
        ``"off"``: no modelled climate control.
    phases : list of int or None
        D3 test phases to keep.
    """

    dt_s: float = 0.1
    ambient_c: float | None = None
    cabin_setpoint_c: float | None = None
    hvac: str = "auto"
    phases: list[int] | None = None


@dataclass
class Comparison:
    """One measured file against its simulation."""

    trip: Trip
    result: Result

    @property
    def measured_wh(self) -> float:
        """Measured net battery energy [Wh]."""
        e = self.trip.measured_battery_energy_wh
        assert e is not None
        return e

    @property
    def simulated_wh(self) -> float:
        """Simulated net battery energy [Wh]."""
        return self.result.battery_energy_wh

    @property
    def error_pct(self) -> float:
        """``100 (E_sim - E_meas) / |E_meas|`` [%]."""
        m = self.measured_wh
        return 100.0 * (self.simulated_wh - m) / abs(m) if m != 0.0 else float("inf")

    def row(self) -> dict[str, Any]:
        """The figures of ``evsim validate --json`` for this file."""
        t, r = self.trip, self.result
        d = t.distance_km
        amb = None if t.ambient_c is None else float(np.mean(t.ambient_c))
        return {
            "file": t.source,
            "name": t.name,
            "format": t.format,
            "phases": t.meta.get("phases"),
            "distance_km": d,
            "simulated_distance_km": r.distance_km,
            "duration_s": t.duration_s,
            "measured_battery_energy_wh": self.measured_wh,
            "simulated_battery_energy_wh": self.simulated_wh,
            "error_wh": self.simulated_wh - self.measured_wh,
            "error_pct": self.error_pct,
            "measured_wh_per_km": self.measured_wh / d if d > 0 else None,
            "simulated_wh_per_km": self.simulated_wh / d if d > 0 else None,
            "soc_start": float(r.channel("soc")[0]),
            "measured_soc_end": None if t.soc is None else float(t.soc[-1]),
            "simulated_soc_end": float(r.channel("soc")[-1]),
            "ambient_c": amb if amb is not None else r.conditions.get("ambient_c"),
            "mass_kg": r.vehicle.body.mass_kg,
            "extra_payload_kg": t.meta.get("extra_payload_kg"),
            "measured_aux_energy_wh": (None if t.aux_power_w is None else
                                       float(np.trapezoid(t.aux_power_w, t.time_s) / J_PER_WH)),
            "hvac_energy_wh": r.hvac_energy_wh,
            "wall_energy_wh": r.wall_energy_wh,
            "max_speed_error_kmh": float(np.max(np.abs(r.speed_error_kmh))),
        }

    def plot(self, path: str | Path, fmt: str | None = None) -> None:
        """Overlay of measured and simulated speed, battery power and SoC."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t, r = self.trip, self.result
        fig, ax = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
        ax[0].plot(t.time_s, t.speed_mps * MPS_TO_KMH, lw=0.9, label="measured")
        ax[0].plot(r.time_s, r.channel("speed_mps") * MPS_TO_KMH, lw=0.9, ls="--",
                   label="simulated")
        ax[0].set_ylabel("speed [km/h]")
        ax[0].legend(loc="upper right")
        if t.battery_power_w is not None:
            ax[1].plot(t.time_s, t.battery_power_w / 1e3, lw=0.6, label="measured")
        ax[1].plot(r.time_s, r.channel("battery_power_w") / 1e3, lw=0.6, alpha=0.8,
                   label="simulated")
        ax[1].axhline(0.0, color="k", lw=0.4)
        ax[1].set_ylabel("battery power [kW]")
        ax[1].legend(loc="upper right")
        if t.soc is not None:
            ax[2].plot(t.time_s, t.soc * 100.0, lw=0.9, label="measured (BMS)")
        ax[2].plot(r.time_s, r.channel("soc") * 100.0, lw=0.9, ls="--", label="simulated")
        ax[2].set_ylabel("SoC [%]")
        ax[2].set_xlabel("time [s]")
        ax[2].legend(loc="upper right")
        fig.suptitle(f"{t.name} ({r.vehicle.name}): measured {self.measured_wh:.0f} Wh, "
                     f"simulated {self.simulated_wh:.0f} Wh ({self.error_pct:+.1f} %)")
        fig.tight_layout()
        fig.savefig(path, dpi=100, format=fmt)
        plt.close(fig)


def load_trips(files: Iterable[str | Path], phases: Sequence[int] | None = None) -> list[Trip]:
    """Read measured files, each with a measured battery power (else an error)."""
    trips = []
    for f in files:
        trip = read_trip(f, phases=list(phases) if phases else None)
        if trip.battery_power_w is None:
            raise EvsimInputError("no measured battery power to validate against (need "
                                  "battery_power_w, or battery_voltage_v and battery_current_a)",
                                  source=str(f), field="battery_power_w")
        trips.append(trip)
    return trips


def trip_vehicle(vehicle: Vehicle, trip: Trip) -> Vehicle:
    """The vehicle as it drove the trip: any extra payload the trip's notes state
    (``meta["extra_payload_kg"]``) added to its mass."""
    payload = trip.meta.get("extra_payload_kg")
    if payload:  # a payload the trip's notes state rides on top of the vehicle's mass
        return vehicle.with_overrides({"body.mass_kg": vehicle.body.mass_kg + payload})
    return vehicle


def prepare_trip(vehicle: Vehicle, trip: Trip, opts: SimOptions) -> Prepared:
    """The run of :func:`simulate_trip`, prepared (:func:`evsim.simulation.prepare`) but
    not executed."""
    soc0 = None
    if trip.soc is not None:
        soc0 = float(np.clip(trip.soc[0], 0.0, 1.0))
    return prepare(trip_vehicle(vehicle, trip), trip.to_cycle(), dt_s=opts.dt_s,
                   soc_start=soc0, ambient_c=opts.ambient_c,
                   cabin_setpoint_c=opts.cabin_setpoint_c, hvac=opts.hvac)


def simulate_trip(vehicle: Vehicle, trip: Trip, opts: SimOptions) -> Result:
    """Simulate a measured trip: its speed, grade, ambient and measured extra load, from
    its measured initial state of charge (measured climate power: see
    :func:`evsim.simulate`), with any extra payload its notes state
    (``meta["extra_payload_kg"]``) added to the vehicle's mass."""
    return execute(prepare_trip(vehicle, trip, opts))


def compare(vehicle: Vehicle, trips: Iterable[Trip], opts: SimOptions) -> list[Comparison]:
    """Simulate every trip and pair it with its measurement."""
    return [Comparison(t, simulate_trip(vehicle, t, opts)) for t in trips]


def error_statistics(errors_pct: Sequence[float]) -> dict[str, Any]:
    """Mean, mean absolute, median absolute and worst error of a set of files [%]."""
    e = np.asarray(list(errors_pct), dtype=np.float64)
    if e.size == 0:
        return {"n": 0}
    worst = int(np.argmax(np.abs(e)))
    return {
        "n": int(e.size),
        "mean_error_pct": float(np.mean(e)),
        "mean_abs_error_pct": float(np.mean(np.abs(e))),
        "median_abs_error_pct": float(np.median(np.abs(e))),
        "rms_error_pct": float(np.sqrt(np.mean(e * e))),
        "worst_error_pct": float(e[worst]),
        "worst_index": worst,
    }


def summarise(comparisons: Sequence[Comparison]) -> dict[str, Any]:
    """Summary statistics over the files of a validation."""
    stats = error_statistics([c.error_pct for c in comparisons])
    if stats["n"]:
        stats["worst_file"] = comparisons[stats.pop("worst_index")].trip.source
        stats["measured_battery_energy_wh"] = float(sum(c.measured_wh for c in comparisons))
        stats["simulated_battery_energy_wh"] = float(sum(c.simulated_wh for c in comparisons))
    return stats


def format_table(comparisons: Sequence[Comparison], title: str = "") -> str:
    """A plain-text table of the comparisons and their summary."""
    lines = [title] if title else []
    lines.append(f"{'file':<28s}{'km':>8s}{'meas Wh':>10s}{'sim Wh':>10s}{'meas Wh/km':>12s}"
                 f"{'sim Wh/km':>11s}{'error %':>9s}")
    for c in comparisons:
        r = c.row()
        name = c.trip.name + (f" [{','.join(map(str, r['phases']))}]" if r["phases"] else "")
        per_km = (f"{r['measured_wh_per_km']:>12.1f}{r['simulated_wh_per_km']:>11.1f}"
                  if r["distance_km"] > 0 else f"{'-':>12s}{'-':>11s}")
        lines.append(f"{name[:27]:<28s}{r['distance_km']:>8.2f}{r['measured_battery_energy_wh']:>10.1f}"
                     f"{r['simulated_battery_energy_wh']:>10.1f}{per_km}{r['error_pct']:>+9.2f}")
    s = summarise(comparisons)
    if s["n"]:
        lines.append(f"{s['n']} file(s): mean error {s['mean_error_pct']:+.2f} %, mean |error| "
                     f"{s['mean_abs_error_pct']:.2f} %, median |error| "
                     f"{s['median_abs_error_pct']:.2f} %, worst {s['worst_error_pct']:+.2f} % "
                     f"({Path(s['worst_file']).name})")
    return "\n".join(lines)
