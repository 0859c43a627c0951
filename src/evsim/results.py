"""The result of a simulation: summary, time series, energy breakdown, audit, plot."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import kernel as kn
from .physics.energy import battery_energy_wh, consumption_wh_per_km

if TYPE_CHECKING:
    import pandas as pd

    from .cycles import Cycle
    from .vehicle import Vehicle

J_PER_WH = 3600.0

#: The energy breakdown: name -> accumulator of the kernel.
BREAKDOWN = {
    "aero": kn.A_AERO, "rolling": kn.A_ROLL, "grade": kn.A_GRADE, "inertia": kn.A_INERTIA,
    "friction_brakes": kn.A_FRIC, "motor_inverter_losses": kn.A_MLOSS,
    "transmission_losses": kn.A_TLOSS, "battery_losses": kn.A_BLOSS,
    "auxiliaries": kn.A_AUX, "regen_recovered": kn.A_REGEN,
}

#: Terms of the breakdown whose sum is the net battery terminal energy.
AUDIT_TERMS = ("aero", "rolling", "grade", "inertia", "friction_brakes",
               "motor_inverter_losses", "transmission_losses", "auxiliaries")


@dataclass
class Result:
    """Outcome of :func:`evsim.simulate`.

    Attributes
    ----------
    summary : dict
        The headline figures (the keys of ``evsim run --json``).
    breakdown_wh : dict
        Where the battery's energy went [W h]. The terms of :data:`AUDIT_TERMS`
        add up to the net battery terminal energy; ``battery_losses`` (inside the
        cell, beyond the terminals) and ``regen_recovered`` (energy returned to
        the terminals by regeneration, already netted in the others) are shown
        beside them.
    audit : dict
        ``battery_energy_wh``, ``sum_of_terms_wh``, ``residual_wh`` and
        ``residual_pct`` of the closure above.
    """

    vehicle: Vehicle
    cycle: Cycle
    dt_s: float
    time_s: np.ndarray
    data: np.ndarray
    acc: np.ndarray
    aux_devices: list[str] = field(default_factory=list)
    aux_device_power_w: float = 0.0
    aux_power_w: float = 0.0
    #: Modelled climate-control load per step [W] (None: climate model off).
    hvac_power_w: np.ndarray | None = None
    #: Conditions of the run: ``ambient_c`` (mean), ``cabin_setpoint_c``,
    #: ``charger_efficiency``, ``dynamometer``, ``air_density_kgpm3`` (mean).
    conditions: dict[str, Any] = field(default_factory=dict)
    #: Why the run ended (:data:`evsim.kernel.STOP_REASONS`): the end of the schedule
    #: unless it was run with stop conditions (to depletion).
    stop_reason: str = "end_of_schedule"

    def channel(self, name: str) -> np.ndarray:
        """One time series by its name in :data:`evsim.kernel.CHANNELS`."""
        return self.data[:, kn.CHANNELS.index(name)]

    def _wh(self, idx: int) -> float:
        return float(self.acc[idx] / J_PER_WH)

    @property
    def distance_km(self) -> float:
        """Distance driven [km]."""
        return float(self.acc[kn.A_DIST] / 1000.0)

    @property
    def released_energy_wh(self) -> float:
        """Kinetic and potential energy given up over the steps in which the car lost them [W h].

        An upper bound of what regeneration can return.
        """
        return self._wh(kn.A_RELEASED)

    @property
    def regen_wheel_energy_wh(self) -> float:
        """Energy taken from the wheels by regenerative braking [W h]."""
        return self._wh(kn.A_REGEN_WHEEL)

    @property
    def battery_energy_wh(self) -> float:
        """Net energy out of the battery terminals (eq 2), discharge minus charge [W h]."""
        net, _, _ = battery_energy_wh(self.channel("battery_power_w"), self.dt_s)
        return net

    @property
    def hvac_energy_wh(self) -> float:
        """Energy drawn by the modelled climate control [W h] (0 when it is off)."""
        if self.hvac_power_w is None:
            return 0.0
        return float(np.sum(self.hvac_power_w[:-1]) * self.dt_s / J_PER_WH)

    @property
    def wall_energy_wh(self) -> float | None:
        """AC energy from the wall to recharge what the battery gave [W h].

        None if the vehicle has no charger data.
        """
        from .physics.charger import wall_energy_wh

        eta = self.conditions.get("charger_efficiency")
        return None if eta is None else wall_energy_wh(self.battery_energy_wh, eta)

    @property
    def breakdown_wh(self) -> dict[str, float]:
        return {name: self._wh(idx) for name, idx in BREAKDOWN.items()}

    @property
    def audit(self) -> dict[str, float]:
        b = self.breakdown_wh
        total = sum(b[k] for k in AUDIT_TERMS)
        e = self.battery_energy_wh
        resid = e - total
        pct = 100.0 * resid / abs(e) if e != 0.0 else 0.0
        return {"battery_energy_wh": e, "sum_of_terms_wh": total, "residual_wh": resid,
                "residual_pct": pct}

    @property
    def speed_error_kmh(self) -> np.ndarray:
        """Actual minus reference speed at each step [km/h]."""
        return (self.channel("speed_mps") - self.channel("speed_ref_mps")) * 3.6

    def speed_tolerance_violation_s(self, speed_tol_kmh: float = 2.0,
                                    time_tol_s: float = 1.0) -> float:
        """Time spent outside the drive-trace tolerance band [s].

        The band of the test regulations (UNECE R83/R101, 40 CFR 86.115): at each
        moment the speed must be within ``speed_tol_kmh`` of some point of the
        schedule no more than ``time_tol_s`` away.
        """
        from numpy.lib.stride_tricks import sliding_window_view

        ref = self.channel("speed_ref_mps") * 3.6
        v = self.channel("speed_mps") * 3.6
        half = round(time_tol_s / self.dt_s)
        padded = np.pad(ref, half, mode="edge")
        win = sliding_window_view(padded, 2 * half + 1)
        outside = (v > win.max(axis=1) + speed_tol_kmh) | (v < win.min(axis=1) - speed_tol_kmh)
        return float(np.count_nonzero(outside) * self.dt_s)

    @property
    def summary(self) -> dict[str, Any]:
        err = self.speed_error_kmh
        soc = self.channel("soc")
        e = self.battery_energy_wh
        return {
            "vehicle": self.vehicle.name,
            "cycle": self.cycle.name,
            "dt_s": self.dt_s,
            "duration_s": float(self.time_s[-1]),
            "distance_km": self.distance_km,
            "cycle_distance_km": self.cycle.distance_km,
            "mass_kg": self.vehicle.body.mass_kg,
            "battery_energy_wh": e,
            "consumption_wh_per_km": consumption_wh_per_km(e, self.distance_km),
            "traction_energy_wh": self._wh(kn.A_TRAC),
            "regen_energy_wh": self._wh(kn.A_REGEN),
            "aux_energy_wh": self._wh(kn.A_AUX),
            "battery_out_wh": self._wh(kn.A_BOUT),
            "battery_in_wh": self._wh(kn.A_BIN),
            "aux_devices": list(self.aux_devices),
            "aux_device_power_w": self.aux_device_power_w,
            "aux_extra_power_w": self.aux_power_w,
            "base_load_w": self.vehicle.auxiliaries.base_load_w,
            "ambient_c": self.conditions.get("ambient_c"),
            "cabin_setpoint_c": self.conditions.get("cabin_setpoint_c"),
            "hvac_energy_wh": self.hvac_energy_wh,
            "charger_efficiency": self.conditions.get("charger_efficiency"),
            "wall_energy_wh": self.wall_energy_wh,
            "soc_start": float(soc[0]),
            "soc_end": float(soc[-1]),
            "max_speed_error_kmh": float(np.max(np.abs(err))),
            "max_speed_error_pos_kmh": float(np.max(err)),
            "max_speed_error_neg_kmh": float(np.min(err)),
            "speed_tolerance_violation_s": self.speed_tolerance_violation_s(),
            "energy_balance_residual_pct": self.audit["residual_pct"],
            "breakdown_wh": self.breakdown_wh,
        }

    def to_pandas(self) -> pd.DataFrame:
        """The time series, one row per step, indexed by ``time_s``."""
        import pandas as pd

        df = pd.DataFrame(self.data, columns=list(kn.CHANNELS))
        df.insert(0, "time_s", self.time_s)
        df["speed_kmh"] = df["speed_mps"] * 3.6
        df["speed_ref_kmh"] = df["speed_ref_mps"] * 3.6
        df["battery_energy_wh"] = np.cumsum(df["battery_power_w"].to_numpy()) * self.dt_s / 3600
        return df.set_index("time_s")

    def plot(self, path: str | Path | None = None, *, fmt: str | None = None):
        """Speed (reference and actual), battery power and SoC against time.

        Parameters
        ----------
        path : str or path, optional
            Where to save the figure.
        fmt : str, optional
            File format (``png``, ``pdf``, ``svg``, ...); by default from the
            extension of ``path``.

        Returns
        -------
        matplotlib.figure.Figure
        """
        import matplotlib

        if path is not None:
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t = self.time_s
        fig, axes = plt.subplots(3, 1, figsize=(10, 7.5), sharex=True)
        axes[0].plot(t, self.channel("speed_ref_mps") * 3.6, label="reference", lw=1.0)
        axes[0].plot(t, self.channel("speed_mps") * 3.6, label="simulated", lw=1.0, ls="--")
        axes[0].set_ylabel("speed [km/h]")
        axes[0].legend(loc="upper right")
        axes[1].plot(t, self.channel("battery_power_w") / 1000.0, lw=0.8)
        axes[1].axhline(0.0, color="k", lw=0.5)
        axes[1].set_ylabel("battery power [kW]")
        axes[2].plot(t, self.channel("soc") * 100.0, lw=1.0)
        axes[2].set_ylabel("SoC [%]")
        axes[2].set_xlabel("time [s]")
        s = self.summary
        fig.suptitle(f"{s['vehicle']} on {s['cycle']}: {s['consumption_wh_per_km']:.1f} Wh/km, "
                     f"{s['distance_km']:.2f} km")
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=110, format=fmt)
            plt.close(fig)
        return fig
