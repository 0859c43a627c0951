"""The result of a simulation: summary, time series, energy breakdown, audit, text, plot.

:class:`Result` follows the result protocol of :mod:`evsim.protocol`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.layouts import CHANNELS
from ..errors import EvsimInputError
from ..physics.energy import battery_energy_wh, consumption_wh_per_km
from ..units import J_PER_WH, MPS_TO_KMH
from .protocol import PlotPath, Reportable, finish_plot, json_ready, legend_above, open_plot

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from ..charging.recharge import Recharge
    from ..cycles import Cycle
    from ..vehicle.schema import Vehicle
    from .conditions import Conditions

#: The energy breakdown: name -> total of the loop (:data:`evsim.core.layouts.TOTALS`).
BREAKDOWN = {
    "aero": "aero_j",
    "rolling": "rolling_j",
    "grade": "grade_j",
    "inertia": "inertia_j",
    "friction_brakes": "friction_brakes_j",
    "motor_inverter_losses": "motor_inverter_losses_j",
    "transmission_losses": "transmission_losses_j",
    "battery_losses": "battery_losses_j",
    "auxiliaries": "auxiliaries_j",
    "regen_recovered": "regen_j",
}

#: Terms of the breakdown whose sum is the net battery terminal energy.
AUDIT_TERMS = (
    "aero",
    "rolling",
    "grade",
    "inertia",
    "friction_brakes",
    "motor_inverter_losses",
    "transmission_losses",
    "auxiliaries",
)


TRACE_SHORT_REPORT_KM = 0.01
"""``evsim run`` says how far the car fell short of the trace beyond this [km] (the PI
driver's lag alone stays well within it)."""


@dataclass
class Result(Reportable):
    """Outcome of :func:`evsim.simulate` (the result protocol of :mod:`evsim.protocol`:
    ``summary``, ``to_pandas()``, ``format()``, ``plot()``).

    Attributes
    ----------
    summary : dict
        The headline figures (the keys of ``evsim run --json``), JSON-ready.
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
    #: The channels, a row a step (:data:`evsim.core.layouts.CHANNELS`); None when the
    #: run kept only its totals (``record="summary"``).
    data: np.ndarray | None
    #: The run's totals, one record of :data:`evsim.core.layouts.TOTALS`.
    totals: np.void
    #: What the run's conditions were resolved to (ambient, set point, start
    #: temperatures, tyres and road...).
    conditions: Conditions
    aux_devices: list[str] = field(default_factory=list)
    aux_device_power_w: float = 0.0
    aux_power_w: float = 0.0
    #: Modelled climate-control load per step [W] (None: climate model off).
    hvac_power_w: np.ndarray | None = None
    #: Why the run ended (:data:`evsim.core.layouts.STOP_REASONS`): the end of the
    #: schedule unless it was run with stop conditions (to depletion).
    stop_reason: str = "end_of_schedule"
    #: ``forward`` (a driver follows the trace) or ``backward`` (the speed follows it).
    mode: str = "forward"
    #: Distance of the schedule over the time run [km].
    schedule_distance_km: float = 0.0

    def channel(self, name: str) -> np.ndarray:
        """One time series by its name in :data:`evsim.core.layouts.CHANNELS`."""
        if self.data is None:
            raise EvsimInputError(
                "this run kept no time series (record='summary')", field="record", value="summary"
            )
        if name not in (CHANNELS.names or ()):
            raise EvsimInputError("no such channel", field="channel", value=name)
        return self.data[name]

    def _wh(self, name: str) -> float:
        return float(self.totals[name] / J_PER_WH)

    @property
    def distance_km(self) -> float:
        """Distance driven [km]."""
        return float(self.totals["distance_m"] / 1000.0)

    @property
    def soc_start(self) -> float:
        """State of charge at the start [-]."""
        return float(self.totals["soc_start"])

    @property
    def soc_end(self) -> float:
        """State of charge at the end [-]."""
        return float(self.totals["soc_end"])

    @property
    def chemical_energy_wh(self) -> float:
        """Chemical energy the cells gave up, ``integral(V_OC*I_eff) dt`` [W h]."""
        return self._wh("chemical_j")

    @property
    def released_energy_wh(self) -> float:
        """Kinetic and potential energy given up over the steps in which the car lost them [W h].

        An upper bound of what regeneration can return.
        """
        return self._wh("released_j")

    @property
    def regen_wheel_energy_wh(self) -> float:
        """Energy taken from the wheels by regenerative braking [W h]."""
        return self._wh("regen_wheel_j")

    @property
    def battery_energy_wh(self) -> float:
        """Net energy out of the battery terminals (eq 2), discharge minus charge [W h]."""
        return totals_energy_wh(self.totals)

    @property
    def hvac_energy_wh(self) -> float:
        """Energy drawn by the modelled climate control [W h] (0 when it is off)."""
        if self.hvac_power_w is None:
            return 0.0
        return float(np.sum(self.hvac_power_w[:-1]) * self.dt_s / J_PER_WH)

    @property
    def plug_in(self) -> tuple[float, float | None]:
        """The ambient of the recharge after the run and the pack's temperature at the
        plug-in [degC]: the run's ambient (else the vehicle's) and the pack as the drive
        left it (None without a pack heat balance: the ambient)."""
        c = self.conditions
        ambient = self.vehicle.environment.ambient_c if c.ambient_c is None else c.ambient_c
        return ambient, self.thermal_summary["pack_temp_end_c"]

    @cached_property
    def recharge(self) -> Recharge | None:
        """The recharge that puts back what the run drew (:mod:`evsim.charging.recharge`):
        the car's measured recharge ratio at the run's ambient, else a Level 2 session
        from the end SoC back to the start; None if the vehicle has no charger."""
        from ..charging.recharge import recharge_after

        return recharge_after(
            self.vehicle, self.battery_energy_wh, self.soc_end, self.soc_start, *self.plug_in
        )

    @property
    def wall_energy_wh(self) -> float | None:
        """AC energy from the wall to recharge what the battery gave [W h] (:attr:`recharge`).

        None if the vehicle has no charger data.
        """
        r = self.recharge
        return None if r is None else r.wall_energy_wh

    @property
    def charger_efficiency(self) -> float | None:
        """DC energy drawn over the wall energy of its recharge [-] (:attr:`recharge`)."""
        r = self.recharge
        return None if r is None else r.ratio

    @property
    def breakdown_wh(self) -> dict[str, float]:
        return {name: self._wh(field) for name, field in BREAKDOWN.items()}

    @property
    def audit(self) -> dict[str, float]:
        b = self.breakdown_wh
        total = sum(b[k] for k in AUDIT_TERMS)
        e = self.battery_energy_wh
        resid = e - total
        pct = 100.0 * resid / abs(e) if e != 0.0 else 0.0
        return {
            "battery_energy_wh": e,
            "sum_of_terms_wh": total,
            "residual_wh": resid,
            "residual_pct": pct,
        }

    @property
    def speed_error_kmh(self) -> np.ndarray:
        """Actual minus reference speed at each step [km/h]."""
        return (self.channel("speed_mps") - self.channel("speed_ref_mps")) * MPS_TO_KMH

    @property
    def speed_tolerance_violation_s(self) -> float:
        """Time spent outside the drive-trace tolerance band [s]: at each moment the
        speed must be within 2 km/h of some point of the schedule no more than 1 s away
        (UNECE R83/R101, 40 CFR 86.115; counted by the loop)."""
        return float(self.totals["speed_band_outside_steps"] * self.dt_s)

    @property
    def summary(self) -> dict[str, Any]:
        """The headline figures (the keys of ``evsim run --json``), JSON-ready."""
        e = self.battery_energy_wh
        err_max = float(self.totals["speed_error_max_mps"] * MPS_TO_KMH)
        err_min = float(self.totals["speed_error_min_mps"] * MPS_TO_KMH)
        return json_ready(
            {
                "vehicle": self.vehicle.name,
                "cycle": self.cycle.name,
                "dt_s": self.dt_s,
                "duration_s": float(self.time_s[-1]),
                "distance_km": self.distance_km,
                "cycle_distance_km": self.cycle.distance_km,
                "mass_kg": self.vehicle.body.mass_kg,
                "battery_energy_wh": e,
                "consumption_wh_per_km": consumption_wh_per_km(e, self.distance_km),
                "traction_energy_wh": self._wh("traction_j"),
                "regen_energy_wh": self._wh("regen_j"),
                "aux_energy_wh": self._wh("auxiliaries_j"),
                "battery_out_wh": self._wh("battery_out_j"),
                "battery_in_wh": self._wh("battery_in_j"),
                "aux_devices": list(self.aux_devices),
                "aux_device_power_w": self.aux_device_power_w,
                "aux_extra_power_w": self.aux_power_w,
                "base_load_w": self.vehicle.auxiliaries.base_load_w,
                "ambient_c": self.conditions.ambient_c,
                "cabin_setpoint_c": self.conditions.cabin_setpoint_c,
                "hvac_energy_wh": self.hvac_energy_wh,
                "charger_efficiency": self.charger_efficiency,
                "wall_energy_wh": self.wall_energy_wh,
                "recharge_source": None if self.recharge is None else self.recharge.source,
                "soc_start": self.soc_start,
                "soc_end": self.soc_end,
                "max_speed_error_kmh": max(err_max, -err_min),
                "max_speed_error_pos_kmh": err_max,
                "max_speed_error_neg_kmh": err_min,
                "speed_tolerance_violation_s": self.speed_tolerance_violation_s,
                "mode": self.mode,
                "trace_short_s": float(self.totals["limited_below_trace_s"]),
                "trace_short_km": max(self.schedule_distance_km - self.distance_km, 0.0),
                "energy_balance_residual_pct": self.audit["residual_pct"],
                **self.thermal_summary,
                "breakdown_wh": self.breakdown_wh,
            }
        )

    @property
    def thermal_summary(self) -> dict[str, float | None]:
        """The heat balances' figures (:mod:`evsim.physics.thermal`): pack temperature at
        the start and end and its extremes, what the pack heater and cooler drew, the
        drivetrain's end temperature and the work against its drag beyond the road
        load's; None where the vehicle has no such balance or the run no ambient."""
        t, v = self.totals, self.vehicle
        on = self.conditions.thermal
        pack = on and v.battery_thermal is not None
        drive = on and v.drivetrain_thermal is not None
        return {
            "pack_temp_start_c": self.conditions.pack_start_c if pack else None,
            "pack_temp_end_c": float(t["pack_temp_end_c"]) if pack else None,
            "pack_temp_min_c": float(t["pack_temp_min_c"]) if pack else None,
            "pack_temp_max_c": float(t["pack_temp_max_c"]) if pack else None,
            "pack_heat_wh": self._wh("pack_heat_j") if pack else None,
            "pack_thermal_energy_wh": self._wh("pack_thermal_j") if pack else None,
            "drivetrain_temp_start_c": (self.conditions.drivetrain_start_c if drive else None),
            "drivetrain_temp_end_c": float(t["drivetrain_temp_end_c"]) if drive else None,
            "cold_drag_energy_wh": self._wh("cold_drag_j") if drive else None,
        }

    def to_pandas(self) -> pd.DataFrame:
        """The time series, one row per step, indexed by ``time_s``: the channels of
        :data:`evsim.core.layouts.CHANNELS`, then ``speed_kmh``, ``speed_ref_kmh`` and
        the cumulative ``battery_energy_wh``."""
        import pandas as pd

        df = pd.DataFrame({name: self.channel(name) for name in CHANNELS.names or ()})
        df.insert(0, "time_s", self.time_s)
        df["speed_kmh"] = df["speed_mps"] * MPS_TO_KMH
        df["speed_ref_kmh"] = df["speed_ref_mps"] * MPS_TO_KMH
        df["battery_energy_wh"] = np.cumsum(df["battery_power_w"].to_numpy()) * self.dt_s / J_PER_WH
        return df.set_index("time_s")

    def format(self) -> str:
        """The text ``evsim run`` prints: distance, energies, SoC, speed error and where
        the energy went."""
        s = self.summary
        lines = [
            f"{s['vehicle']} on {s['cycle']}: {s['distance_km']:.3f} km in {s['duration_s']:.0f} s",
            f"  battery energy      {s['battery_energy_wh']:10.1f} Wh  "
            f"({_num(s['consumption_wh_per_km'], '.1f')} Wh/km)",
            f"  traction / regen    {s['traction_energy_wh']:10.1f} / "
            f"{s['regen_energy_wh']:.1f} Wh;  auxiliaries {s['aux_energy_wh']:.1f} Wh",
        ]
        if s["cabin_setpoint_c"] is not None:
            lines.append(
                f"  climate control     {s['hvac_energy_wh']:10.1f} Wh  (set point "
                f"{s['cabin_setpoint_c']:g} degC)"
            )
        if s["wall_energy_wh"] is not None:
            ratio = s["charger_efficiency"]
            how = (
                "nothing to put back"
                if ratio is None
                else f"recharge {ratio:.3f}, {s['recharge_source']}"
            )
            lines.append(f"  from the wall       {s['wall_energy_wh']:10.1f} Wh  ({how})")
        lines.append(f"  SoC                 {s['soc_start']:.4f} -> {s['soc_end']:.4f}")
        lines.append(f"  max speed error     {s['max_speed_error_kmh']:10.2f} km/h")
        if s["trace_short_km"] > TRACE_SHORT_REPORT_KM:
            lines.append(
                f"  short of the trace  {s['trace_short_km']:10.3f} km  (the powertrain or the "
                f"battery held the car back for {s['trace_short_s']:.1f} s)"
            )
        lines.append("  where the energy went [Wh]:")
        lines += [f"    {k:<24s}{val:10.1f}" for k, val in s["breakdown_wh"].items()]
        lines.append(f"  energy audit residual {_num(s['energy_balance_residual_pct'], '.2e')} %")
        return "\n".join(lines)

    def _report_parts(self) -> list[Any]:
        """The plots of :meth:`report`: speed, power, SoC and temperatures over time on
        linked axes, and the energy breakdown."""
        import pandas as pd

        from ..report import Table, frame_series

        series = frame_series(
            self.to_pandas(),
            f"{self.vehicle.name} on {self.cycle.name}",
            [
                ("speed [km/h]", ["speed_ref_kmh", "speed_kmh"]),
                ("power [W]", ["battery_power_w", "motor_elec_power_w", "aux_power_w"]),
                ("SoC", ["soc"]),
                ("temperature [degC]", ["pack_temp_c", "drivetrain_temp_c"]),
            ],
            x_label="time [s]",
            dashes={"speed_ref_kmh": "dot"},
        )
        rows = pd.DataFrame(
            {"term": list(self.breakdown_wh), "energy_wh": list(self.breakdown_wh.values())}
        )
        return [*([series] if series else []), Table("Energy breakdown [Wh]", rows)]

    def plot(
        self, ax: Any = None, *, path: PlotPath | None = None, fmt: str | None = None
    ) -> Figure:
        """Speed (reference and actual), battery power and SoC against time.

        Parameters
        ----------
        ax : matplotlib Axes or sequence of Axes, optional
            Where to draw: None, a new figure with the three panels; one Axes, the
            speed panel alone; a sequence of up to three Axes, the speed, battery power
            and SoC panels in that order. A file name in its place is taken as ``path``
            (``res.plot("out.png")``).
        path : str or path, optional
            Where to save the figure.
        fmt : str, optional
            File format (``png``, ``pdf``, ``svg``, ...); by default from the
            extension of ``path``.

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn into (the caller's, when ``ax`` is given).
        """
        fig, axes, own, path = open_plot(ax, path, 3, 1, figsize=(10, 7.5), sharex=True)
        t = self.time_s
        axes[0].plot(t, self.channel("speed_ref_mps") * MPS_TO_KMH, label="reference", lw=1.0)
        axes[0].plot(t, self.channel("speed_mps") * MPS_TO_KMH, label="simulated", lw=1.0, ls="--")
        axes[0].set_ylabel("speed [km/h]")
        legend_above(axes[0])
        if len(axes) > 1:
            axes[1].plot(t, self.channel("battery_power_w") / 1000.0, lw=0.8)
            axes[1].axhline(0.0, color="k", lw=0.5)
            axes[1].set_ylabel("battery power [kW]")
        if len(axes) > 2:
            axes[2].plot(t, self.channel("soc") * 100.0, lw=1.0)
            axes[2].set_ylabel("SoC [%]")
        axes[-1].set_xlabel("time [s]")
        wh_km = consumption_wh_per_km(self.battery_energy_wh, self.distance_km)
        title = (
            f"{self.vehicle.name} on {self.cycle.name}: {wh_km:.1f} Wh/km, "
            f"{self.distance_km:.2f} km"
        )
        return finish_plot(fig, axes, own, title, path, fmt, dpi=110)


def totals_energy_wh(totals: np.void) -> float:
    """Net battery energy of a run from its totals (eq 2) [W h]; ``totals`` is the one
    record of :data:`evsim.core.layouts.TOTALS`."""
    return battery_energy_wh(
        float(totals["battery_out_j"] / J_PER_WH), float(totals["battery_in_j"] / J_PER_WH)
    )


def _num(x: float | None, spec: str) -> str:
    """A figure of a summary as text: ``n/a`` where the summary holds None (a consumption
    over no distance, say)."""
    return "n/a" if x is None else format(x, spec)
