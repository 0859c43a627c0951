"""The simulator: run options, prepared inputs, the compiled loop, the result."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from .core import layouts, loop
from .cycles import Cycle, load_cycle
from .errors import EvsimInputError
from .physics.dynamics import rolling_temperature_factor
from .physics.environment import air_density_kgpm3, barometric_pressure_pa
from .physics.hvac import (
    HVAC_PARAMS,
    blower_power_w,
    humidity_ratio,
    hvac_power_trace_w,
    solar_gain_w,
)
from .physics.road import (
    MAX_WIND_MPS,
    SURFACE_FACTORS,
    TYRE_FACTORS,
    road_rolling_factor,
    wind_along_path_mps,
)
from .plausible import MAX_AUX_POWER_W
from .results import Result
from .units import MPS_TO_KMH
from .vehicle.compile import CompiledVehicle
from .vehicle.loading import load_vehicle
from .vehicle.schema import Vehicle

AMBIENT_RANGE_C = (-60.0, 70.0)
"""Ambient temperatures accepted [degC]."""

AuxSpec = None | str | Sequence[str]

DT_MIN_S = 0.001
"""Shortest time step accepted [s]."""
DT_MAX_S = 0.4
"""Longest time step accepted [s]. The explicit loop of the PI driver (P = 60 %/(m/s))
with the vehicle's braking authority (0.8 g) stays within 2.3 % of the consumption at
0.1 s on all 15 shipped cycles up to 0.4 s (0.42 % at 0.2 s); at 0.5 s it chatters
between pedals at the steepest accelerations and the consumption rises by 6-11 %
(UDDS, US06), and at about 0.6 s it is unstable."""


def resolve_aux(vehicle: Vehicle, cycle: Cycle, aux: AuxSpec) -> list[str]:
    """The auxiliary devices an ``aux`` argument switches on.

    ``None`` or ``"none"``: no device (the paper's case 1). ``"case2"``: the
    devices the paper's case 2 switches on for this test (section 3.1,
    ``auxiliaries.case2`` in the vehicle file). Otherwise device names from
    Table 3, as a list or comma-separated; they are checked against the
    vehicle's devices when their power is summed
    (:meth:`evsim.Vehicle.aux_devices_power_w`).
    """
    if aux is None:
        return []
    if isinstance(aux, str):
        key = aux.strip().lower()
        if key in ("", "none"):
            return []
        if key == "case2":
            return vehicle.case2_devices(cycle.name)
        names = [a.strip() for a in aux.split(",") if a.strip()]
    else:
        names = list(aux)
    return names


def _check_ambient(value: float | None, field: str) -> None:
    lo, hi = AMBIENT_RANGE_C
    if value is not None and not (
        isinstance(value, (int, float))
        and not isinstance(value, bool)
        and math.isfinite(value)
        and lo <= value <= hi
    ):
        raise EvsimInputError(
            f"ambient temperature must be within {lo:g}..{hi:g} degC", field=field, value=value
        )


def hvac_trace_w(
    vehicle: Vehicle,
    ambient_c: np.ndarray,
    dt_s: float,
    setpoint_c: float,
    on: np.ndarray | None = None,
    *,
    speed_mps: np.ndarray | None = None,
    options: RunOptions | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Modelled climate-control load [W] and cabin temperature [degC] per step
    (:mod:`evsim.physics.hvac`); ``on`` is 0 where the vehicle is parked and off, or
    the climate control off in a soak; ``speed_mps`` the speed (for the body's
    conductance); ``options`` the cabin's start, the sun, the fan level, the air intake
    and the humidity (:class:`RunOptions`)."""
    h = vehicle.hvac
    if h is None:
        raise EvsimInputError(
            "this vehicle has no climate-control model (an 'hvac' section)",
            source=vehicle.origin,
            field="hvac",
        )
    o = options or RunOptions()
    n = ambient_c.size
    if o.cabin_start_c is not None:
        cabin0 = float(o.cabin_start_c)
    else:
        cabin0 = float(ambient_c[0]) if h.cabin_start_c is None else h.cabin_start_c
    level = o.fan if o.fan is not None else h.fan
    air = 0.0
    blower = h.blower_w
    if h.fan_air_kg_per_s:
        if level not in h.fan_air_kg_per_s:
            raise EvsimInputError(
                f"not a fan level of this vehicle (levels: {', '.join(h.fan_air_kg_per_s)})",
                field="fan",
                value=level,
            )
        air = h.fan_air_kg_per_s[level]
        blower = blower_power_w(h.blower_w, air, h.fan_air_kg_per_s[h.fan])
    rh = DEFAULT_RELATIVE_HUMIDITY if o.relative_humidity is None else o.relative_humidity
    hp = np.zeros(1, dtype=HVAC_PARAMS)
    for name, value in {
        "ua_w_per_k": h.ua_w_per_k,
        "heat_capacity_j_per_k": h.heat_capacity_j_per_k,
        "occupant_w": h.occupant_w,
        "tau_s": h.control_time_constant_s,
        "heater_max_w": h.heater_max_w,
        "heater_cop": h.heater_cop,
        "cooler_max_w": h.cooler_max_w,
        "cooler_cop": h.cooler_cop,
        "blower_w": blower,
        "loop_heat_capacity_j_per_k": h.loop_heat_capacity_j_per_k,
        "core_ua_w_per_k": h.core_ua_w_per_k,
        "loop_max_c": h.loop_max_c,
        "loop_tau_s": h.loop_time_constant_s,
        "air_kg_per_s": air,
        "fresh_share": (1.0 - h.recirculation_share) if o.air == "recirculation" else 1.0,
        "envelope_area_m2": h.envelope_area_m2,
        "evaporator_c": h.evaporator_c,
        "condenser_approach_k": h.condenser_approach_k,
        "cooler_second_law_efficiency": h.cooler_second_law_efficiency or 0.0,
        "humidity_ratio": humidity_ratio(float(np.mean(ambient_c)), rh),
    }.items():
        hp[name] = value
    irradiance = 0.0 if o.solar_w_per_m2 is None else float(o.solar_w_per_m2)
    solar = np.full(
        n, h.solar_w + solar_gain_w(irradiance, h.glazing_area_m2, h.glazing_transmittance)
    )
    power = np.empty(n)
    cabin = np.empty(n)
    on_arr = np.ones(n) if on is None else np.ascontiguousarray(on, dtype=np.float64)
    speed = np.zeros(n) if speed_mps is None else np.ascontiguousarray(speed_mps, dtype=np.float64)
    hvac_power_trace_w(
        np.ascontiguousarray(ambient_c, dtype=np.float64),
        on_arr,
        speed,
        solar,
        hp,
        float(setpoint_c),
        cabin0,
        float(dt_s),
        power,
        cabin,
    )
    return power, cabin


def build_inputs(
    v: Vehicle,
    cv: CompiledVehicle,
    c: Cycle,
    dt_s: float,
    aux_power_w: float,
    ambient_c: float | None,
    setpoint_c: float | None,
    rolling_scale: float = 1.0,
    options: RunOptions | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, dict[str, Any]]:
    """The loop's per-step inputs for a cycle (:data:`evsim.core.layouts.INPUTS`;
    ``rolling_scale``: :attr:`RunOptions.rolling_scale`; the start temperatures and the
    climate-control conditions from ``options``, default :class:`RunOptions`'s).

    Returns the time grid [s], the input array, the modelled climate load [W] (None
    when the model is off) and the run's conditions (for :class:`Result`).
    """
    t, vref, grade = c.resample(dt_s)
    inputs = layouts.rows(layouts.INPUTS, t.size)
    inputs["speed_ref_mps"] = vref
    inputs["grade_pct"] = grade

    # Switched on, except where the cycle stands parked and off.
    on = np.ones(t.size)
    if c.parked is not None:
        on = (c.resample_series(dt_s, np.asarray(c.parked, dtype=np.float64), 0.0) < 0.5).astype(
            np.float64
        )
    inputs["vehicle_on"] = on

    # Extra load. Measured climate power (cycle.aux_is_climate): the model replaces it
    # when on; when off, the blower it leaves out (12 V) is added.
    measured_aux = c.aux_power_w
    blower_w = 0.0
    if c.aux_is_climate and measured_aux is not None:
        if setpoint_c is not None:
            measured_aux = None
        elif v.hvac is not None:
            blower_w = v.hvac.blower_w
    inputs["aux_extra_w"] = aux_power_w + blower_w * on + c.resample_series(dt_s, measured_aux, 0.0)

    # Ambient: the cycle's trace, else the argument, else the vehicle's default.
    ambient_given = c.ambient_c is not None or ambient_c is not None
    # (a constant ambient stays a scalar: the functions of it are evaluated once)
    amb: np.ndarray | float = (
        c.resample_series(dt_s, c.ambient_c, 0.0)
        if c.ambient_c is not None
        else float(v.environment.ambient_c if ambient_c is None else ambient_c)
    )
    rl = v.road_load
    on_road = ambient_given and not c.dynamometer  # a dyno applies its road load as set
    if on_road:
        inputs["air_density_kgpm3"] = air_density_kgpm3(
            amb, barometric_pressure_pa(v.environment.altitude_m)
        )
        # Tyres roll harder in the cold (ISO 28580).
        inputs["rolling_factor"] = rolling_temperature_factor(
            amb, rl.rolling_temperature_coefficient_per_k, rl.reference_temperature_c
        )
    else:
        coast = rl.model == "coastdown" and rl.coastdown is not None
        inputs["air_density_kgpm3"] = (
            rl.coastdown.reference_air_density_kgpm3 if coast else v.environment.air_density_kgpm3
        )
        inputs["rolling_factor"] = 1.0
    o = options or RunOptions()
    tyres = o.tyres or c.tyres or "summer"
    surface = o.road or c.road or "dry"
    road_factor = road_rolling_factor(tyres, surface)
    inputs["rolling_factor"] *= rolling_scale * road_factor
    if o.wind_mps > 0.0 and o.wind_deg is not None:
        inputs["wind_mps"] = wind_along_path_mps(o.wind_mps, o.wind_deg)
    elif o.wind_mps > 0.0:
        inputs["wind_any_direction_mps"] = o.wind_mps

    # The cell takes the measured battery temperature, else the ambient (there is no
    # thermal model of the pack).
    if c.battery_temp_c is not None:
        cell_c = c.resample_series(dt_s, c.battery_temp_c, 0.0)
    elif ambient_given:
        cell_c = amb
    else:
        cell_c = v.battery.reference_temperature_c
    inputs["resistance_factor"] = cv.resistance_factor_at(cell_c)

    hvac_w = None
    if setpoint_c is not None:
        climate_on = (
            on
            if c.climate_off is None
            else on
            * (c.resample_series(dt_s, np.asarray(c.climate_off, dtype=np.float64), 0.0) < 0.5)
        )
        hvac_w, _ = hvac_trace_w(
            v,
            np.broadcast_to(amb, t.shape),
            dt_s,
            setpoint_c,
            climate_on,
            speed_mps=vref,
            options=options,
        )
        inputs["aux_extra_w"] += hvac_w

    amb_mean = float(np.mean(amb))
    inputs["ambient_c"] = amb
    amb0 = float(np.ravel(amb)[0])
    if o.battery_start_c is not None:
        pack0 = float(o.battery_start_c)
    elif c.battery_temp_c is not None:
        pack0 = float(c.battery_temp_c[0])  # the measured one
    else:
        pack0 = amb0 if ambient_given else v.battery.reference_temperature_c
    conditions = {
        # the heat balances run when the run has an ambient temperature
        "thermal": bool(ambient_given) and o.thermal != "off",
        "pack_start_c": pack0,
        "drivetrain_start_c": amb0 if o.drivetrain_start_c is None else o.drivetrain_start_c,
        "ambient_c": amb_mean if ambient_given else None,
        "cabin_setpoint_c": setpoint_c,
        "dynamometer": bool(c.dynamometer),
        "air_density_kgpm3": float(np.mean(inputs["air_density_kgpm3"])),
        "rolling_scale": float(rolling_scale),
        "tyres": tyres,
        "road": surface,
        "road_rolling_factor": road_factor,
        "wind_mps": float(o.wind_mps),
        "wind_deg": o.wind_deg,
        "charger_efficiency": (v.charger.efficiency(amb_mean) if v.charger is not None else None),
    }
    return t, inputs, hvac_w, conditions


DEFAULT_RELATIVE_HUMIDITY = 0.4
"""Relative humidity of the ambient air when a run gives none: the SC03 test's 100
grains of water per pound of dry air at 95 degF (40 CFR 86.161-00) is 40 %."""
MAX_SOLAR_W_PER_M2 = 1400.0
"""Most sun on the glazing a run may give [W/m2]: above the solar constant (1361)."""
ROLLING_SCALE_RANGE = (0.2, 5.0)
"""Bounds of :attr:`RunOptions.rolling_scale`: from a fifth of the vehicle's rolling
resistance to five times it, a check on the value given (the road factors of
:mod:`evsim.physics.road` stay well inside it)."""
MODES = ("forward", "backward")
"""Forward: a driver follows the trace (the paper's model). Backward (quasi-static): the
speed follows the trace exactly and the wheel force comes from it."""
RECORDS = ("full", "summary")
"""Full: every step's channels are kept. Summary: only the run's totals (faster; for
range, Monte Carlo, sweeps and calibration)."""
SPEED_BAND_KMH = 2.0
"""The drive-trace tolerance of the test regulations: +-2 km/h ..."""
SPEED_BAND_S = 1.0
"""... about any point of the schedule within +-1 s (UNECE R83/R101, 40 CFR 86.115)."""


@dataclass(frozen=True)
class StopConditions:
    """When a run ends before its schedule does (runs to depletion)."""

    #: Stop once the SoC is down to this [-] (0: never).
    soc_min: float = 0.0
    #: Stop once the battery's power limit has held the car more than this below the
    #: trace [km/h] ...
    trace_tolerance_kmh: float = 0.0
    #: ... for this long on end [s] (0: never).
    trace_time_s: float = 0.0


@dataclass(frozen=True)
class RunOptions:
    """How to run a simulation: one bundle for :func:`simulate`, range to depletion,
    the Monte Carlo band, validation and the online estimator alike.

    Attributes
    ----------
    dt_s : float
        Time step [s]; the cycle is interpolated linearly onto it.
    aux : None, "none", "case2" or device names
        Auxiliary devices of Table 3 to switch on (see :func:`resolve_aux`).
    soc_start : float, optional
        Initial state of charge, 0..1; the vehicle's ``battery.soc_start`` if None.
    aux_power_w : float
        A further constant electrical load drawn directly from the HV battery [W]
        (added to the cycle's own ``aux_power_w`` trace, if it has one). When the
        cycle's trace is measured climate power (``cycle.aux_is_climate``), the
        climate model replaces it if on, and the blower is added if off.
    ambient_c : float, optional
        Ambient temperature [degC] when the cycle has no ``ambient_c`` trace. With an
        ambient temperature (here or in the cycle), the air density follows it (off a
        dynamometer) and the cell resistance follows it. Without one, the vehicle's
        ``environment`` values hold.
    cabin_setpoint_c : float, optional
        Cabin set point [degC]: switches the climate-control model on (default: the
        vehicle's ``hvac.setpoint_c``, normally None = off).
    hvac : {"auto", "off"}
        ``"off"``: no modelled climate control whatever the set point, for when the
        measured heating and cooling power is given as ``aux_power_w``.
    rolling_scale : float
        A factor on the rolling resistance, on the road and on a dynamometer alike: the
        tyres and the road surface (winter tyres, a wet or snowy road) against the
        vehicle's figures (1). Within :data:`ROLLING_SCALE_RANGE`.
    battery_start_c : float, optional
        Pack temperature at the start [degC] for the vehicle's ``battery_thermal`` heat
        balance; default the trip's measured battery temperature, else the ambient (a
        car soaked there).
    drivetrain_start_c : float, optional
        Drivetrain temperature at the start [degC] (``drivetrain_thermal``); default
        the ambient (soaked). A warm car: the reference temperature of its road load.
    thermal : {"auto", "off"}
        ``"auto"``: the vehicle's heat balances of the pack and drivetrain
        (``battery_thermal``, ``drivetrain_thermal``) run when the run has an ambient
        temperature; ``"off"``: they do not (the pack at the ambient or measured
        temperature, the drivetrain at its reference), as the label procedures hold it.
    cabin_start_c : float, optional
        Cabin temperature at the start [degC]; default the vehicle's
        ``hvac.cabin_start_c``, else the ambient (a soaked car).
    solar_w_per_m2 : float, optional
        Sun on the glazing [W/m2] (``hvac.glazing_area_m2``, eq H10); default none.
    fan : str, optional
        Fan level (a key of ``hvac.fan_air_kg_per_s``); default ``hvac.fan``.
    air : {"fresh", "recirculation"}
        The air intake: fresh air, or ``hvac.recirculation_share`` recirculated.
    relative_humidity : float, optional
        Of the ambient air, 0..1, for the evaporator's latent load (eq H11); default
        :data:`DEFAULT_RELATIVE_HUMIDITY`.
    tyres : {"summer", "all-season", "winter"}, optional
        The tyres (:data:`evsim.physics.road.TYRE_FACTORS`, eq R1); default the
        cycle's (a trip's metadata), else summer tyres: the road load's.
    road : {"dry", "wet", "snow"}, optional
        The road surface (:data:`evsim.physics.road.SURFACE_FACTORS`, eq R1); default
        the cycle's (a trip's weather), else dry.
    wind_mps : float
        Wind speed [m/s], 0..60, on top of ``environment.wind_speed_mps``.
    wind_deg : float, optional
        The wind's angle to the direction of travel [deg], 0 head-on, 180 from behind
        (eq R2); None: unknown, the drag averaged over all directions (eq R3).
    mode : {"forward", "backward"}
        See :data:`MODES`.
    record : {"full", "summary"}
        See :data:`RECORDS`.
    stop : StopConditions, optional
        When to end before the schedule does.
    """

    dt_s: float = 0.1
    aux: AuxSpec = None
    soc_start: float | None = None
    aux_power_w: float = 0.0
    ambient_c: float | None = None
    cabin_setpoint_c: float | None = None
    hvac: str = "auto"
    rolling_scale: float = 1.0
    battery_start_c: float | None = None
    drivetrain_start_c: float | None = None
    thermal: str = "auto"
    cabin_start_c: float | None = None
    solar_w_per_m2: float | None = None
    fan: str | None = None
    air: str = "fresh"
    relative_humidity: float | None = None
    tyres: str | None = None
    road: str | None = None
    wind_mps: float = 0.0
    wind_deg: float | None = None
    mode: str = "forward"
    record: str = "full"
    stop: StopConditions | None = None

    def replace(self, **changes: Any) -> RunOptions:
        """A copy with some fields changed (unknown names are an error)."""
        known = {f.name for f in fields(self)}
        for name in changes:
            if name not in known:
                raise EvsimInputError(
                    f"unknown run option (known: {', '.join(sorted(known))})", field=name
                )
        return replace(self, **changes)


def run_options(options: RunOptions | None = None, **changes: Any) -> RunOptions:
    """``options`` (default :class:`RunOptions`) with ``changes`` applied."""
    return (options or RunOptions()).replace(**changes)


def simulate(
    vehicle: Vehicle | str,
    cycle: Cycle | str,
    options: RunOptions | None = None,
    **changes: Any,
) -> Result:
    """Simulate a vehicle on a drive cycle with the forward (or backward) model.

    Parameters
    ----------
    vehicle : Vehicle or str
        A vehicle (:func:`evsim.load_vehicle`) or a preset name / file path.
    cycle : Cycle or str
        A cycle (:func:`evsim.load_cycle`) or a shipped name / CSV path.
    options : RunOptions, optional
        How to run (time step, auxiliaries, start SoC, ambient, climate, mode, record,
        stop conditions); defaults as in :class:`RunOptions`.
    **changes
        Any field of :class:`RunOptions` by name (``dt_s=0.2``, ``aux="case2"``,
        ``mode="backward"``, ``record="summary"``...), applied over ``options``.

    Returns
    -------
    Result
        Summary, time series (unless ``record="summary"``), energy breakdown and audit.
    """
    return execute(prepare(vehicle, cycle, run_options(options, **changes)))


@dataclass
class Prepared:
    """Everything a run needs, checked and built: :func:`prepare` makes it, :func:`execute`
    runs it. Runs that vary only a few inputs (a Monte Carlo, a replay) change copies of
    ``inputs`` and execute again without rebuilding the rest."""

    vehicle: Vehicle
    cycle: Cycle
    compiled: CompiledVehicle
    options: RunOptions
    soc_start: float
    time_s: np.ndarray
    inputs: np.ndarray
    hvac_w: np.ndarray | None
    conditions: dict[str, Any]
    devices: list[str]
    device_w: float

    @property
    def dt_s(self) -> float:
        return float(self.options.dt_s)

    @property
    def aux_power_w(self) -> float:
        return float(self.options.aux_power_w)

    def loop_options(
        self,
        *,
        soc_start: float | None = None,
        stop: StopConditions | None = None,
        conditions: dict[str, Any] | None = None,
    ) -> np.ndarray:
        """The run's :data:`evsim.core.layouts.OPTIONS` record (the heat balances' flag
        and start temperatures from ``conditions``, default this run's)."""
        st = stop if stop is not None else (self.options.stop or StopConditions())
        cond = self.conditions if conditions is None else conditions
        return layouts.record(
            layouts.OPTIONS,
            dt_s=self.dt_s,
            soc_start=self.soc_start if soc_start is None else float(soc_start),
            aux_device_w=self.device_w,
            soc_min=st.soc_min,
            trace_tolerance_mps=st.trace_tolerance_kmh / MPS_TO_KMH,
            trace_time_s=st.trace_time_s,
            speed_band_kmh=SPEED_BAND_KMH,
            speed_band_steps=round(SPEED_BAND_S / self.dt_s),
            backward=self.options.mode == "backward",
            thermal=bool(cond.get("thermal", False)),
            pack_start_c=float(cond.get("pack_start_c", 25.0)),
            drivetrain_start_c=float(cond.get("drivetrain_start_c", 25.0)),
        )

    def run(
        self,
        out: np.ndarray,
        totals: np.ndarray,
        *,
        inputs: np.ndarray | None = None,
        params: np.ndarray | None = None,
        soc_start: float | None = None,
        stop: StopConditions | None = None,
        conditions: dict[str, Any] | None = None,
    ) -> tuple[int, str]:
        """Run the compiled loop (:func:`evsim.core.loop.run`) into ``out`` and ``totals``
        (:func:`evsim.core.loop.allocate`), with this preparation's inputs, parameters,
        initial SoC and conditions (:func:`build_inputs`' last return) unless others are
        given. Returns the rows run and why it stopped."""
        totals.view(np.float64)[:] = 0.0
        used = loop.run(
            self.compiled.params if params is None else params,
            self.compiled.tables,
            self.inputs if inputs is None else inputs,
            self.loop_options(soc_start=soc_start, stop=stop, conditions=conditions),
            loop.new_state(),
            out,
            totals,
        )
        return int(used), layouts.STOP_REASONS[int(totals[0]["stop_reason"])]


def _check(options: RunOptions, c: Cycle) -> None:
    o = options
    dt_s = o.dt_s
    if isinstance(dt_s, bool) or not isinstance(dt_s, (int, float)) or not math.isfinite(dt_s):
        raise EvsimInputError(
            "time step must be a finite number of seconds", field="dt", value=dt_s
        )
    if dt_s < DT_MIN_S:
        raise EvsimInputError(f"time step must be at least {DT_MIN_S} s", field="dt", value=dt_s)
    if dt_s > DT_MAX_S:
        raise EvsimInputError(
            f"time step must be at most {DT_MAX_S} s (the PI driver at the paper's gains is "
            "unstable with longer steps)",
            field="dt",
            value=dt_s,
        )
    if dt_s > c.duration_s:
        raise EvsimInputError("time step longer than the cycle", field="dt", value=dt_s)
    if not (
        isinstance(o.aux_power_w, (int, float))
        and not isinstance(o.aux_power_w, bool)
        and math.isfinite(o.aux_power_w)
        and 0.0 <= o.aux_power_w <= MAX_AUX_POWER_W
    ):
        raise EvsimInputError(
            f"auxiliary power must be a number within 0..{MAX_AUX_POWER_W:,.0f} W",
            field="aux_power_w",
            value=o.aux_power_w,
        )
    _check_ambient(o.ambient_c, "ambient_c")
    _check_conditions(o)
    if o.mode not in MODES:
        raise EvsimInputError(f"expected one of {', '.join(MODES)}", field="mode", value=o.mode)
    if o.record not in RECORDS:
        raise EvsimInputError(
            f"expected one of {', '.join(RECORDS)}", field="record", value=o.record
        )


def _in_range(x: Any, lo: float, hi: float) -> bool:
    return (
        isinstance(x, (int, float))
        and not isinstance(x, bool)
        and math.isfinite(x)
        and lo <= x <= hi
    )


def _check_conditions(o: RunOptions) -> None:
    """The run options of the conditions: climate control, start temperatures, sun,
    humidity, air intake, road."""
    for name, lo, hi, what in (
        ("battery_start_c", -60.0, 120.0, "a temperature within -60..120 degC"),
        ("drivetrain_start_c", -60.0, 120.0, "a temperature within -60..120 degC"),
        ("cabin_start_c", -60.0, 80.0, "a temperature within -60..80 degC"),
        ("solar_w_per_m2", 0.0, MAX_SOLAR_W_PER_M2, f"within 0..{MAX_SOLAR_W_PER_M2:g} W/m2"),
        ("relative_humidity", 0.0, 1.0, "a share within 0..1"),
    ):
        x = getattr(o, name)
        if x is not None and not _in_range(x, lo, hi):
            raise EvsimInputError(f"must be {what}", field=name, value=x)
    if o.cabin_setpoint_c is not None and not _in_range(o.cabin_setpoint_c, 5.0, 35.0):
        raise EvsimInputError(
            "cabin set point must be within 5..35 degC",
            field="cabin_setpoint_c",
            value=o.cabin_setpoint_c,
        )
    lo, hi = ROLLING_SCALE_RANGE
    if not _in_range(o.rolling_scale, lo, hi):
        raise EvsimInputError(
            f"must be a number within {lo:g}..{hi:g}", field="rolling_scale", value=o.rolling_scale
        )
    for name, allowed in (
        ("hvac", ("auto", "off")),
        ("air", ("fresh", "recirculation")),
        ("thermal", ("auto", "off")),
    ):
        if getattr(o, name) not in allowed:
            raise EvsimInputError(
                f"expected {' or '.join(map(repr, allowed))}", field=name, value=getattr(o, name)
            )
    if o.fan is not None and not isinstance(o.fan, str):
        raise EvsimInputError("must be a fan level name", field="fan", value=o.fan)
    for name, known in (("tyres", TYRE_FACTORS), ("road", SURFACE_FACTORS)):
        x = getattr(o, name)
        if x is not None and x not in known:
            raise EvsimInputError(f"expected one of {', '.join(known)}", field=name, value=x)
    if not _in_range(o.wind_mps, 0.0, MAX_WIND_MPS):
        raise EvsimInputError(
            f"must be a wind speed within 0..{MAX_WIND_MPS:g} m/s",
            field="wind_mps",
            value=o.wind_mps,
        )
    if o.wind_deg is not None and not _in_range(o.wind_deg, -360.0, 360.0):
        raise EvsimInputError(
            "must be an angle within -360..360 deg", field="wind_deg", value=o.wind_deg
        )


def prepare(
    vehicle: Vehicle | str, cycle: Cycle | str, options: RunOptions | None = None, **changes: Any
) -> Prepared:
    """Check the arguments of :func:`simulate` and build the loop's inputs."""
    o = run_options(options, **changes)
    v = load_vehicle(vehicle) if not isinstance(vehicle, Vehicle) else vehicle
    c = load_cycle(cycle)
    _check(o, c)
    soc0 = v.battery.soc_start if o.soc_start is None else o.soc_start
    if isinstance(soc0, bool) or not (isinstance(soc0, (int, float)) and 0.0 <= soc0 <= 1.0):
        raise EvsimInputError("initial SoC must be within 0..1", field="soc_start", value=soc0)
    setpoint = (
        o.cabin_setpoint_c
        if o.cabin_setpoint_c is not None
        else (v.hvac.setpoint_c if v.hvac is not None else None)
    )
    if o.hvac == "off":
        setpoint = None
    devices = resolve_aux(v, c, o.aux)
    device_w = v.aux_devices_power_w(devices)
    cv = v.compile()
    t, inputs, hvac_w, conditions = build_inputs(
        v,
        cv,
        c,
        float(o.dt_s),
        float(o.aux_power_w),
        o.ambient_c,
        setpoint,
        float(o.rolling_scale),
        options=o,
    )
    return Prepared(v, c, cv, o, float(soc0), t, inputs, hvac_w, conditions, devices, device_w)


def execute(
    prep: Prepared, *, stop: StopConditions | None = None, record: str | None = None
) -> Result:
    """Run a :class:`Prepared` simulation and wrap its outcome.

    With ``stop`` the run may end before the schedule does; the result then holds the
    steps run and says why it stopped. ``record`` overrides the preparation's.
    """
    rec = prep.options.record if record is None else record
    out, totals = loop.allocate(prep.time_s.size, rec)
    used, reason = prep.run(out, totals, stop=stop)
    hv = prep.hvac_w
    vref = prep.inputs["speed_ref_mps"][:used]
    return Result(
        vehicle=prep.vehicle,
        cycle=prep.cycle,
        dt_s=prep.dt_s,
        time_s=prep.time_s[:used],
        data=out[:used] if rec == "full" else None,
        totals=totals[0],
        aux_devices=prep.devices,
        aux_device_power_w=prep.device_w,
        aux_power_w=prep.aux_power_w,
        hvac_power_w=None if hv is None else hv[:used],
        conditions=prep.conditions,
        stop_reason=reason,
        mode=prep.options.mode,
        schedule_distance_km=float(np.sum(vref[1:] + vref[:-1]) * 0.5 * prep.dt_s / 1000.0),
    )
