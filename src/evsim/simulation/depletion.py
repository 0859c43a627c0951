"""Range to depletion: a cycle or trip driven again and again until the battery is used up.

The schedule is repeated back to back from a start SoC (by default a full charge,
``battery.soc_full``) and simulated as one run, so that the open-circuit voltage and
the cell resistance follow the falling SoC. The run stops at the first of:

* ``soc_min``: the SoC is down to the usable minimum (``battery.soc_min``; 6 % for
  the i3 REx, where its range extender starts);
* ``cannot_follow_trace``: the battery's power limit (its cut-off voltage) holds the
  car more than :data:`TRACE_TOLERANCE_KMH` below the schedule for
  :data:`TRACE_TIME_S` on end. A car too weak for a cycle at full charge is not
  stopped by this: the lag must come from the battery's limit;
* ``end_of_schedule``: ``max_repeats`` repeats were driven without depleting the
  battery (a schedule that gains energy, downhill).

Energy closure: the chemical energy drawn at the open-circuit voltage (``used``),
plus what the cell stores between the final SoC and the minimum (``remaining``),
equals the energy stored between the start SoC and the minimum (``usable``,
:func:`evsim.physics.battery.stored_energy_wh`). The battery's terminal energy is
``used`` less its internal losses (the 95 % discharge efficiency and the I^2 R of
the Thevenin circuit).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from ..cycles import Cycle, load_cycle
from ..errors import EvsimInputError
from ..physics.battery import stored_energy_wh
from ..units import M_PER_MI
from ..vehicle.loading import load_vehicle
from ..vehicle.schema import Vehicle
from .options import RunOptions, StopConditions, run_options
from .protocol import PlotPath, Reportable, finish_plot, json_ready, legend_above, open_plot
from .result import Result
from .run import Prepared, execute, prepare

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

#: Speed tolerance below the trace [km/h]: the +-2 km/h band of UN R101 / GTR 15 and
#: 40 CFR 86.115.
TRACE_TOLERANCE_KMH = 2.0
#: How long the battery-limited car may stay below that band before the run ends [s]:
#: GTR 15 Annex 8 ends a consecutive-cycle test when the trace cannot be followed for
#: 4 consecutive seconds.
TRACE_TIME_S = 4.0
#: Most repeats of a schedule in one run.
MAX_REPEATS = 400


def depletion_stop(soc_min: float) -> StopConditions:
    """The stop conditions of a run to depletion."""
    return StopConditions(soc_min, TRACE_TOLERANCE_KMH, TRACE_TIME_S)


@dataclass
class RangeResult(Reportable):
    """A run to depletion (:func:`range_to_depletion`; the result protocol of
    :mod:`evsim.protocol`).

    Attributes
    ----------
    result : Result
        The simulation of the repeated schedule, up to where it stopped.
    cycle : Cycle
        The schedule that was repeated (one pass).
    soc_min : float
        The usable minimum SoC [-].
    repeats_scheduled : int
        Repeats in the schedule that was run (the run may stop before their end).
    """

    result: Result
    cycle: Cycle
    soc_min: float
    repeats_scheduled: int

    @property
    def stop_reason(self) -> str:
        """Why the run ended: ``soc_min``, ``cannot_follow_trace`` or ``end_of_schedule``."""
        return self.result.stop_reason

    @property
    def distance_km(self) -> float:
        """The range: distance driven until the run stopped [km]."""
        return self.result.distance_km

    @property
    def soc_start(self) -> float:
        return self.result.soc_start

    @property
    def soc_end(self) -> float:
        return self.result.soc_end

    @property
    def usable_energy_wh(self) -> float:
        """Chemical energy stored between the start SoC and the minimum [W h]."""
        return pack_energy_wh(self.result.vehicle, self.soc_min, self.soc_start)

    @property
    def used_energy_wh(self) -> float:
        """Chemical energy drawn over the run (terminal energy plus internal losses) [W h]."""
        return self.result.chemical_energy_wh

    @property
    def remaining_energy_wh(self) -> float:
        """Chemical energy left above the minimum at the end [W h] (slightly negative when
        the last step went just below it)."""
        return pack_energy_wh(self.result.vehicle, self.soc_min, self.soc_end)

    @property
    def energy_closure_pct(self) -> float:
        """``100 (used + remaining - usable) / usable`` [%]."""
        u = self.usable_energy_wh
        return 100.0 * (self.used_energy_wh + self.remaining_energy_wh - u) / u

    @cached_property
    def recharge_session(self) -> dict[str, Any] | None:
        """The Level 2 session that puts back what the run drew, from its end SoC to its
        start (:func:`evsim.charging.recharge.recharge_session`), as ``wall_energy_wh``,
        ``ratio`` (DC drawn over it), ``supply_kw``, ``duration_s``,
        ``battery_energy_in_wh`` and ``losses_wh`` by part; also where the wall energy
        comes from the car's measured ratios, to set the physics beside them. None for
        a car without an on-board charger curve."""
        from ..charging.recharge import from_session, recharge_session

        res = self.result
        rc = res.recharge
        if rc is not None and rc.source == "session":
            session = rc.session
        else:
            session = recharge_session(res.vehicle, self.soc_end, self.soc_start, *res.plug_in)
        if session is None:
            return None
        return from_session(res.battery_energy_wh, session).summary

    @cached_property
    def summary(self) -> dict[str, Any]:
        """The figures of ``evsim range``'s point estimate (computed once), JSON-ready."""
        s = self.result.summary
        d = self.distance_km
        wall = s["wall_energy_wh"]
        one = self.cycle.distance_km
        return json_ready(
            {
                "vehicle": s["vehicle"],
                "cycle": self.cycle.name,
                "dt_s": s["dt_s"],
                "stop_reason": self.stop_reason,
                "range_km": d,
                "range_mi": d * 1000.0 / M_PER_MI,
                "duration_s": s["duration_s"],
                "cycles_driven": d / one if one > 0 else None,
                "soc_start": self.soc_start,
                "soc_end": self.soc_end,
                "soc_min": self.soc_min,
                "battery_energy_wh": s["battery_energy_wh"],
                "consumption_wh_per_km": s["consumption_wh_per_km"],
                "usable_energy_wh": self.usable_energy_wh,
                "used_energy_wh": self.used_energy_wh,
                "remaining_energy_wh": self.remaining_energy_wh,
                "battery_losses_wh": self.used_energy_wh - s["battery_energy_wh"],
                "energy_closure_pct": self.energy_closure_pct,
                "charger_efficiency": s["charger_efficiency"],
                "wall_energy_wh": wall,
                "wall_wh_per_km": wall / d if wall is not None and d > 0 else None,
                "recharge_source": s["recharge_source"],
                "recharge_session": self.recharge_session,
                "ambient_c": s["ambient_c"],
                "aux_devices": s["aux_devices"],
                "aux_extra_power_w": s["aux_extra_power_w"],
                "base_load_w": s["base_load_w"],
                "max_speed_error_kmh": s["max_speed_error_kmh"],
            }
        )

    def to_pandas(self) -> pd.DataFrame:
        """The run to depletion as a time series, one row per step, indexed by ``time_s``:
        the columns of :meth:`evsim.results.Result.to_pandas` and ``distance_km``, the
        distance driven by the start of the step."""
        df = self.result.to_pandas()
        df["distance_km"] = _distance_km(self.result)
        return df

    def format(self) -> str:
        """The range, the energy used and remaining, and why the run stopped, as text (the
        point estimate of ``evsim range``)."""
        s = self.summary
        place = "on the dynamometer" if self.result.conditions.dynamometer else ("on the road")
        return "\n".join(range_lines(s, s, place))

    def plot(
        self, ax: Any = None, *, path: PlotPath | None = None, fmt: str | None = None
    ) -> Figure:
        """SoC against the distance driven, down to the usable minimum. ``ax``, ``path`` and ``fmt``
        as for :meth:`evsim.protocol.ResultProtocol.plot`; returns the figure."""
        fig, (a,), own, path = open_plot(ax, path, figsize=(9, 4.5))
        a.plot(_distance_km(self.result), self.result.channel("soc") * 100.0, lw=1.0, label="SoC")
        a.axhline(self.soc_min * 100.0, color="C3", ls="--", lw=1.0, label="usable minimum")
        a.set_xlabel("distance driven [km]")
        a.set_ylabel("SoC [%]")
        legend_above(a)
        title = (
            f"{self.result.vehicle.name} on {self.cycle.name} to depletion: "
            f"{self.distance_km:.1f} km, stop: {self.stop_reason}"
        )
        return finish_plot(fig, [a], own, title, path, fmt, dpi=110)


def _distance_km(res: Result) -> np.ndarray:
    """Distance driven by the start of each step of a run [km]."""
    v = res.channel("speed_mps")
    return np.concatenate([[0.0], np.cumsum(v[:-1])]) * res.dt_s / 1000.0


def range_lines(
    head: Mapping[str, Any], point: Mapping[str, Any], place: str = "on the road"
) -> list[str]:
    """The text of a range's point estimate: what was driven, the range and the energy.

    ``head`` holds ``vehicle``, ``cycle``, ``soc_start``, ``soc_min`` and ``ambient_c``;
    ``point`` is a :attr:`RangeResult.summary`.
    """
    amb = head["ambient_c"]
    at = f"{place} at {amb:.1f} degC" if amb is not None else place
    return [
        f"{head['vehicle']} on {head['cycle']}, repeated to depletion (SoC "
        f"{head['soc_start']:.3f} -> {head['soc_min']:.3f}), {at}",
        f"  point estimate  {point['range_km']:7.1f} km ({point['range_mi']:.1f} mi), "
        f"{_fmt(point['consumption_wh_per_km'], '.1f')} Wh/km, stop: {point['stop_reason']}",
        f"  energy          used {point['used_energy_wh']:.0f} Wh "
        f"{_remaining_text(point['remaining_energy_wh'])} = usable "
        f"{point['usable_energy_wh']:.0f} Wh ({_fmt(point['energy_closure_pct'], '+.2e')} %)",
    ]


def _remaining_text(remaining_wh: float) -> str:
    """What the run left of the usable energy, as the range's text gives it: ``+ remaining
    R Wh``, or, where the last step went below the usable minimum, ``- D Wh below the
    minimum (last step)`` (no ``remaining -0.3 Wh``, no ``-0.0``)."""
    if remaining_wh > -0.05:  # what rounds to 0.0 or more
        return f"+ remaining {max(remaining_wh, 0.0):.1f} Wh"
    return f"- {-remaining_wh:.1f} Wh below the minimum (last step)"


def _fmt(x: float | None, spec: str) -> str:
    """``x`` formatted, ``n/a`` for None (no figure) or NaN."""
    if x is None or x != x:
        return "n/a"
    return format(x, spec)


def pack_energy_wh(vehicle: Vehicle, soc_low: float, soc_high: float) -> float:
    """Chemical energy the vehicle's pack stores between two states of charge [W h]
    (:func:`evsim.physics.battery.stored_energy_wh` on its cell table)."""
    cv = vehicle.compile()
    b = vehicle.battery
    return stored_energy_wh(
        cv.tables.cell_soc,
        cv.tables.cell_ocv_v,
        soc_low,
        soc_high,
        b.cell_capacity_ah,
        b.cells_series * b.cells_parallel,
    )


def _check_soc(value: float, field: str) -> float:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and 0.0 <= value <= 1.0):
        raise EvsimInputError("must be a state of charge within 0..1", field=field, value=value)
    return float(value)


def repeats_needed(usable_wh: float, energy_per_pass_wh: float, max_repeats: int) -> int:
    """A first guess of the repeats a run to depletion needs: the usable energy over one
    pass's terminal energy, with a 25 % margin (the battery's losses grow as it
    empties), at least 1 and at most ``max_repeats``."""
    if energy_per_pass_wh <= 0.0:
        return max_repeats
    return int(min(max(math.ceil(1.25 * usable_wh / energy_per_pass_wh) + 1, 1), max_repeats))


def prepare_depletion(
    vehicle: Vehicle | str,
    cycle: Cycle | str,
    options: RunOptions | None = None,
    *,
    soc_min: float | None = None,
    on_road: bool = False,
    repeats: int | None = None,
    max_repeats: int = MAX_REPEATS,
    **changes: Any,
) -> tuple[Prepared, Cycle, float, int]:
    """Check the arguments of :func:`range_to_depletion` and prepare the repeated run.

    Returns the prepared run, the one-pass cycle, the minimum SoC and the repeats in
    the prepared schedule. Without ``repeats``, one pass is simulated first to guess how
    many the run needs (:func:`repeats_needed`).
    """
    o = run_options(options, **changes)
    v = load_vehicle(vehicle) if not isinstance(vehicle, Vehicle) else vehicle
    c = load_cycle(cycle)
    if on_road:
        c = dataclasses.replace(c, dynamometer=False)
    soc0 = _check_soc(v.battery.soc_full if o.soc_start is None else o.soc_start, "soc_start")
    smin = _check_soc(v.battery.soc_min if soc_min is None else soc_min, "soc_min")
    if soc0 <= smin:
        raise EvsimInputError(
            f"the start SoC must be above the usable minimum ({smin:g})",
            field="soc_start",
            value=soc0,
        )
    if not (isinstance(max_repeats, int) and max_repeats >= 1):
        raise EvsimInputError("must be an integer >= 1", field="max_repeats", value=max_repeats)
    o = o.replace(soc_start=soc0, stop=depletion_stop(smin))
    if repeats is None:
        one = execute(prepare(v, c, o.replace(record="summary")), stop=StopConditions())
        repeats = repeats_needed(pack_energy_wh(v, smin, soc0), one.battery_energy_wh, max_repeats)
    repeats = min(repeats, max_repeats)
    return prepare(v, c.repeat(repeats), o), c, smin, repeats


def range_to_depletion(
    vehicle: Vehicle | str,
    cycle: Cycle | str,
    options: RunOptions | None = None,
    *,
    soc_min: float | None = None,
    on_road: bool = False,
    max_repeats: int = MAX_REPEATS,
    **changes: Any,
) -> RangeResult:
    """Drive a cycle or trip repeatedly from ``soc_start`` until the battery is depleted.

    Parameters
    ----------
    vehicle, cycle
        As for :func:`evsim.simulate`; ``cycle`` may be a measured trip's file.
    options : RunOptions, optional
        How to run, as for :func:`evsim.simulate` (any field also by keyword). Its
        ``soc_start`` defaults here to the vehicle's full charge, ``battery.soc_full``;
        its stop conditions are those of a run to depletion (:func:`depletion_stop`).
    soc_min : float, optional
        Usable minimum SoC [-]; default ``battery.soc_min``.
    on_road : bool, default False
        Drive a dynamometer schedule as if on the road: the air density and the tyres
        then follow the ambient temperature.
    max_repeats : int
        Most repeats of the schedule.

    Returns
    -------
    RangeResult
        The range, the energy used and remaining, and why the run stopped.
    """
    o = run_options(options, **changes)
    kw: dict[str, Any] = dict(soc_min=soc_min, on_road=on_road, max_repeats=max_repeats)
    prep, one, smin, n = prepare_depletion(vehicle, cycle, o, **kw)
    while True:
        res = execute(prep)
        if res.stop_reason != "end_of_schedule" or n >= max_repeats:
            return RangeResult(res, one, smin, n)
        # Not depleted within the schedule: twice as many repeats.
        prep, _, _, n = prepare_depletion(prep.vehicle, one, o, repeats=2 * n, **kw)
