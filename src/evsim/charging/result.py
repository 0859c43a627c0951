"""The result of a charging session, with the result protocol
(:mod:`evsim.simulation.protocol`): ``summary``, ``to_pandas()``, ``format()``, ``plot()``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..simulation.protocol import ReportMapping, finish_plot, open_plot
from .layouts import CH_BATTERY, CH_SOC, CH_TEMP, CH_TIME, CH_WALL, CHANNELS, STOP_NAMES

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from .session import Prepared


class ChargeResult(ReportMapping):
    """A charging session: its figures (``summary``, the keys below) and its time series.

    Energies are in W h, powers in kW (``mean_power_kw``, ``peak_power_kw``: drawn from
    the supply). ``wall_energy_wh`` is what the supply gave (AC from the outlet; DC at
    the car's inlet); it equals ``stored_energy_wh`` plus ``losses_wh`` by part:
    ``charger`` (the on-board charger; 0 on DC), ``battery`` (the cells' Joule heat and
    charge inefficiency), ``base_load`` (the car's own draw while plugged in) and
    ``heater`` (pack heating and cooling). ``cabin_energy_wh`` is the part of
    ``base_load`` the cabin's climate control drew (0 unless ``cabin_setpoint_c``).
    ``time_to_80_pct_s`` is None where the session never reached 80 % (0 when it started
    there).
    """

    def __init__(
        self,
        vehicle: str,
        prep: Prepared,
        series: np.ndarray,
        tot: Any,
        cabin_setpoint_c: float | None = None,
    ) -> None:
        self.series = series
        s = prep.session[0]
        duration = float(tot["time_s"])
        wall = float(tot["wall_wh"])
        mark = float(tot["time_to_mark_s"])
        self.figures: dict[str, Any] = {
            "vehicle": vehicle,
            "supply": prep.supply,
            "supply_kw": prep.supply_kw,
            "ambient_c": float(s["ambient_c"]),
            "dt_s": float(s["dt_s"]),
            "duration_s": duration,
            "soc_start": float(s["soc_start"]),
            "soc_end": float(tot["soc_end"]),
            "wall_energy_wh": wall,
            "battery_energy_in_wh": float(tot["battery_in_wh"]),
            "stored_energy_wh": float(tot["stored_wh"]),
            "losses_wh": {
                "charger": float(tot["charger_loss_wh"]),
                "battery": float(tot["battery_loss_wh"]),
                "base_load": float(tot["base_load_wh"]),
                "heater": float(tot["heater_wh"]),
            },
            "mean_power_kw": wall / duration * 3.6 if duration > 0.0 else 0.0,
            "peak_power_kw": float(tot["peak_wall_w"]) / 1e3,
            "cabin_setpoint_c": cabin_setpoint_c,
            "cabin_energy_wh": float(tot["cabin_wh"]),
            "pack_temp_start_c": float(s["pack_start_c"]),
            "pack_temp_end_c": float(tot["pack_temp_end_c"]),
            "time_to_80_pct_s": mark if mark >= 0.0 else None,
            "stop_reason": STOP_NAMES[int(tot["stop"])],
        }

    def to_pandas(self) -> pd.DataFrame:
        """The time series, a row a step (its start): ``time_s, soc, pack_temp_c,
        wall_power_w, battery_power_w, cell_voltage_v, pack_current_a (negative:
        charging), heater_power_w`` (empty when the session kept only its totals)."""
        import pandas as pd

        return pd.DataFrame(self.series, columns=list(CHANNELS))

    def format(self) -> str:
        """The session as the command line prints it."""
        r = self.figures
        loss = r["losses_wh"]
        t80 = r["time_to_80_pct_s"]
        lines = [
            f"{r['vehicle']}: {r['supply'].upper()} {r['supply_kw']:.1f} kW at "
            f"{r['ambient_c']:.1f} degC, SoC {r['soc_start']:.3f} -> {r['soc_end']:.3f} "
            f"({r['stop_reason']})",
            f"  duration            {r['duration_s'] / 60.0:10.1f} min",
            f"  time to 80 %        {'-' if t80 is None else f'{t80 / 60.0:.1f}':>10} min",
            f"  from the supply     {r['wall_energy_wh']:10.1f} Wh",
            f"  into the battery    {r['battery_energy_in_wh']:10.1f} Wh",
            f"  stored              {r['stored_energy_wh']:10.1f} Wh",
        ]
        lines += [f"  loss: {k:<13} {v:10.1f} Wh" for k, v in loss.items()]
        if r["cabin_setpoint_c"] is not None:
            lines.append(
                f"    of it the cabin {r['cabin_energy_wh']:10.1f} Wh  (held at "
                f"{r['cabin_setpoint_c']:g} degC)"
            )
        lines += [
            f"  mean / peak power   {r['mean_power_kw']:6.2f} / {r['peak_power_kw']:.2f} kW",
            f"  pack temperature    {r['pack_temp_start_c']:6.1f} -> "
            f"{r['pack_temp_end_c']:.1f} degC",
        ]
        return "\n".join(lines)

    def plot(
        self, ax: Any = None, *, path: Any = None, fmt: str | None = None, dpi: int = 120
    ) -> Figure:
        """Three panels against time: power (supply and battery), SoC, pack temperature."""
        fig, axes, own, path = open_plot(ax, path, 3, 1, sharex=True, figsize=(8, 7))
        t_min = self.series[:, CH_TIME] / 60.0
        panels = (
            ((CH_WALL, "supply"), (CH_BATTERY, "battery"), "power [kW]", 1e-3),
            ((CH_SOC, "SoC"), None, "SoC [-]", 1.0),
            ((CH_TEMP, "pack"), None, "pack temperature [degC]", 1.0),
        )
        for axis, (first, second, label, scale) in zip(axes, panels, strict=False):
            for col, name in (first, second) if second else (first,):
                axis.plot(t_min, self.series[:, col] * scale, label=name)
            axis.set_ylabel(label)
            axis.grid(True, alpha=0.3)
        axes[0].legend(fontsize="small")
        axes[-1].set_xlabel("time [min]")
        r = self.figures
        title = f"{r['vehicle']}: {r['supply'].upper()} {r['supply_kw']:.1f} kW charge"
        return finish_plot(fig, axes, own, title, path, fmt, dpi)
