"""The simulator: prepare inputs, run the compiled kernel, wrap the result."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import kernel
from .cycles import Cycle, load_cycle
from .errors import EvsimInputError
from .physics.dynamics import rolling_temperature_factor
from .physics.environment import air_density_kgpm3, barometric_pressure_pa
from .physics.hvac import hvac_power_trace_w
from .results import Result
from .vehicle import CompiledVehicle, Vehicle, load_vehicle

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
    if value is not None and not (isinstance(value, (int, float)) and math.isfinite(value)
                                  and lo <= value <= hi):
        raise EvsimInputError(f"ambient temperature must be within {lo:g}..{hi:g} degC",
                              field=field, value=value)


def hvac_trace_w(vehicle: Vehicle, ambient_c: np.ndarray, dt_s: float,
                 setpoint_c: float, on: np.ndarray | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Modelled climate-control load [W] and cabin temperature [degC] per step
    (:mod:`evsim.physics.hvac`); ``on`` is 0 where the vehicle is parked and off."""
    h = vehicle.hvac
    if h is None:
        raise EvsimInputError("this vehicle has no climate-control model (an 'hvac' section)",
                              source=vehicle.origin, field="hvac")
    cabin0 = float(ambient_c[0]) if h.cabin_start_c is None else h.cabin_start_c
    power = np.empty(ambient_c.size)
    cabin = np.empty(ambient_c.size)
    on_arr = (np.ones(ambient_c.size) if on is None
              else np.ascontiguousarray(on, dtype=np.float64))
    hvac_power_trace_w(np.ascontiguousarray(ambient_c, dtype=np.float64), on_arr,
                       float(setpoint_c),
                       cabin0, float(dt_s), h.ua_w_per_k, h.heat_capacity_j_per_k, h.solar_w,
                       h.occupant_w, h.control_time_constant_s, h.heater_max_w, h.heater_cop,
                       h.cooler_max_w, h.cooler_cop, h.blower_w, h.loop_heat_capacity_j_per_k,
                       h.core_ua_w_per_k, h.loop_max_c, h.loop_time_constant_s, power, cabin)
    return power, cabin


def build_inputs(v: Vehicle, cv: CompiledVehicle, c: Cycle, dt_s: float, aux_power_w: float,
                 ambient_c: float | None, setpoint_c: float | None
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, dict[str, Any]]:
    """The kernel's per-step inputs for a cycle (:data:`evsim.kernel.INPUTS`).

    Returns the time grid [s], the input array, the modelled climate load [W] (None
    when the model is off) and the run's conditions (for :class:`Result`).
    """
    t, vref, grade = c.resample(dt_s)
    inputs = kernel.allocate_inputs(t.size)
    inputs[:, kernel.I_VREF] = vref
    inputs[:, kernel.I_GRADE] = grade

    # Switched on, except where the cycle stands parked and off.
    on = np.ones(t.size)
    if c.parked is not None:
        on = (c.resample_series(dt_s, np.asarray(c.parked, dtype=np.float64), 0.0)
              < 0.5).astype(np.float64)
    inputs[:, kernel.I_ON] = on

    # Extra load. Measured climate power (cycle.aux_is_climate): the model replaces it
    # when on; when off, the blower it leaves out (12 V) is added.
    measured_aux = c.aux_power_w
    blower_w = 0.0
    if c.aux_is_climate and measured_aux is not None:
        if setpoint_c is not None:
            measured_aux = None
        elif v.hvac is not None:
            blower_w = v.hvac.blower_w
    inputs[:, kernel.I_AUX] = (aux_power_w + blower_w * on
                               + c.resample_series(dt_s, measured_aux, 0.0))

    # Ambient: the cycle's trace, else the argument, else the vehicle's default.
    ambient_given = c.ambient_c is not None or ambient_c is not None
    # (a constant ambient stays a scalar: the functions of it are evaluated once)
    amb: np.ndarray | float = (
        c.resample_series(dt_s, c.ambient_c, 0.0) if c.ambient_c is not None
        else float(v.environment.ambient_c if ambient_c is None else ambient_c))
    rl = v.road_load
    on_road = ambient_given and not c.dynamometer  # a dyno applies its road load as set
    if on_road:
        inputs[:, kernel.I_RHO] = air_density_kgpm3(
            amb, barometric_pressure_pa(v.environment.altitude_m))
        # Tyres roll harder in the cold (ISO 28580).
        inputs[:, kernel.I_ROLL] = rolling_temperature_factor(
            amb, rl.rolling_temperature_coefficient_per_k, rl.reference_temperature_c)
    else:
        coast = rl.model == "coastdown" and rl.coastdown is not None
        inputs[:, kernel.I_RHO] = (rl.coastdown.reference_air_density_kgpm3 if coast
                                   else v.environment.air_density_kgpm3)
        inputs[:, kernel.I_ROLL] = 1.0

    # The cell takes the measured battery temperature, else the ambient (there is no
    # thermal model of the pack).
    if c.battery_temp_c is not None:
        cell_c = c.resample_series(dt_s, c.battery_temp_c, 0.0)
    elif ambient_given:
        cell_c = amb
    else:
        cell_c = v.battery.reference_temperature_c
    inputs[:, kernel.I_RFAC] = cv.resistance_factor_at(cell_c)

    hvac_w = None
    if setpoint_c is not None:
        hvac_w, _ = hvac_trace_w(v, np.broadcast_to(amb, t.shape), dt_s, setpoint_c, on)
        inputs[:, kernel.I_AUX] += hvac_w

    amb_mean = float(np.mean(amb))
    conditions = {
        "ambient_c": amb_mean if ambient_given else None,
        "cabin_setpoint_c": setpoint_c,
        "dynamometer": bool(c.dynamometer),
        "air_density_kgpm3": float(np.mean(inputs[:, kernel.I_RHO])),
        "charger_efficiency": (v.charger.efficiency(amb_mean) if v.charger is not None
                               else None),
    }
    return t, inputs, hvac_w, conditions


def simulate(
    vehicle: Vehicle | str,
    cycle: Cycle | str,
    *,
    dt_s: float = 0.1,
    aux: AuxSpec = None,
    soc_start: float | None = None,
    aux_power_w: float = 0.0,
    ambient_c: float | None = None,
    cabin_setpoint_c: float | None = None,
    hvac: str = "auto",
) -> Result:
    """Simulate a vehicle on a drive cycle with the forward model of the paper.

    Parameters
    ----------
    vehicle : Vehicle or str
        A vehicle (:func:`evsim.load_vehicle`) or a preset name / file path.
    cycle : Cycle or str
        A cycle (:func:`evsim.load_cycle`) or a shipped name / CSV path.
    dt_s : float, default 0.1
        Time step [s]; the cycle is interpolated linearly onto it.
    aux : None, "none", "case2" or device names, optional
        Auxiliary devices of Table 3 to switch on (see :func:`resolve_aux`).
    soc_start : float, optional
        Initial state of charge, 0..1; the vehicle's ``battery.soc_start`` if None.
    aux_power_w : float, default 0
        A further constant electrical load drawn directly from the HV battery [W]
        (added to the cycle's own ``aux_power_w`` trace, if it has one). When the
        cycle's trace is measured climate power (``cycle.aux_is_climate``), the
        climate model replaces it if on, and the blower is added if off.
    ambient_c : float, optional
        Ambient temperature [degC] when the cycle has no ``ambient_c`` trace. With
        an ambient temperature (here or in the cycle), the air density follows it
        (off a dynamometer) and the cell resistance follows it. Without one, the
        vehicle's ``environment`` values hold.
    cabin_setpoint_c : float, optional
        Cabin set point [degC]: switches the climate-control model on (default: the
        vehicle's ``hvac.setpoint_c``, normally None = off).
    hvac : {"auto", "off"}
        ``"off"``: no modelled climate control whatever the set point, for when the
        measured heating and cooling power is given as ``aux_power_w``.

    Returns
    -------
    Result
        Summary, time series, energy breakdown and audit.
    """
    prep = prepare(vehicle, cycle, dt_s=dt_s, aux=aux, soc_start=soc_start,
                   aux_power_w=aux_power_w, ambient_c=ambient_c,
                   cabin_setpoint_c=cabin_setpoint_c, hvac=hvac)
    return execute(prep)


@dataclass
class Prepared:
    """Everything a run needs, checked and built: :func:`prepare` makes it, :func:`execute`
    runs it. Runs that vary only a few inputs (a Monte Carlo, a replay) change copies of
    ``inputs`` or ``params`` and execute again without rebuilding the rest."""

    vehicle: Vehicle
    cycle: Cycle
    compiled: CompiledVehicle
    dt_s: float
    soc_start: float
    time_s: np.ndarray
    inputs: np.ndarray
    hvac_w: np.ndarray | None
    conditions: dict[str, Any]
    devices: list[str]
    device_w: float
    aux_power_w: float

    def run_kernel(self, out: np.ndarray, acc: np.ndarray, *, inputs: np.ndarray | None = None,
                   params: np.ndarray | None = None, soc_start: float | None = None,
                   stop: np.ndarray | None = None) -> tuple[int, int]:
        """Run the compiled loop into ``out``/``acc`` (:func:`evsim.kernel.run`), with
        this preparation's inputs, parameters and initial SoC unless others are given."""
        cv = self.compiled
        mm, im = cv.motor_map, cv.inverter_map
        used, reason = kernel.run(
            cv.params if params is None else params, mm.torque_nm, mm.speed_radps,
            mm.efficiency, im.torque_nm, im.speed_radps, im.efficiency,
            cv.no_load_speed_radps, cv.no_load_loss_w, cv.cell_soc, cv.cell_table,
            self.inputs if inputs is None else inputs, self.device_w, self.dt_s,
            self.soc_start if soc_start is None else float(soc_start),
            kernel.no_stop() if stop is None else stop, out, acc)
        return int(used), int(reason)


def prepare(
    vehicle: Vehicle | str,
    cycle: Cycle | str,
    *,
    dt_s: float = 0.1,
    aux: AuxSpec = None,
    soc_start: float | None = None,
    aux_power_w: float = 0.0,
    ambient_c: float | None = None,
    cabin_setpoint_c: float | None = None,
    hvac: str = "auto",
) -> Prepared:
    """Check the arguments of :func:`simulate` and build the kernel's inputs."""
    v = load_vehicle(vehicle) if not isinstance(vehicle, Vehicle) else vehicle
    c = load_cycle(cycle)
    if not (isinstance(dt_s, (int, float)) and math.isfinite(dt_s)
            and DT_MIN_S <= dt_s <= DT_MAX_S):
        raise EvsimInputError(f"time step must be between {DT_MIN_S} and {DT_MAX_S} s (the PI "
                              "driver at the paper's gains is unstable with longer steps)",
                              field="dt", value=dt_s)
    if dt_s > c.duration_s:
        raise EvsimInputError("time step longer than the cycle", field="dt", value=dt_s)
    soc0 = v.battery.soc_start if soc_start is None else soc_start
    if not (isinstance(soc0, (int, float)) and 0.0 <= soc0 <= 1.0):
        raise EvsimInputError("initial SoC must be within 0..1", field="soc_start", value=soc0)
    if not (math.isfinite(aux_power_w) and aux_power_w >= 0.0):
        raise EvsimInputError("auxiliary power must be a finite number >= 0",
                              field="aux_power_w", value=aux_power_w)
    _check_ambient(ambient_c, "ambient_c")
    if hvac not in ("auto", "off"):
        raise EvsimInputError("expected 'auto' or 'off'", field="hvac", value=hvac)
    setpoint = cabin_setpoint_c if cabin_setpoint_c is not None else (
        v.hvac.setpoint_c if v.hvac is not None else None)
    if cabin_setpoint_c is not None and not (
            isinstance(cabin_setpoint_c, (int, float)) and 5.0 <= cabin_setpoint_c <= 35.0):
        raise EvsimInputError("cabin set point must be within 5..35 degC",
                              field="cabin_setpoint_c", value=cabin_setpoint_c)
    if hvac == "off":
        setpoint = None
    devices = resolve_aux(v, c, aux)
    device_w = v.aux_devices_power_w(devices)
    cv = v.compile()
    t, inputs, hvac_w, conditions = build_inputs(v, cv, c, float(dt_s), float(aux_power_w),
                                                 ambient_c, setpoint)
    return Prepared(v, c, cv, float(dt_s), float(soc0), t, inputs, hvac_w, conditions,
                    devices, device_w, float(aux_power_w))


def execute(prep: Prepared, *, stop: np.ndarray | None = None) -> Result:
    """Run a :class:`Prepared` simulation and wrap its outcome.

    With ``stop`` (:func:`evsim.kernel.stop_conditions`) the run may end before the
    schedule does; the result then holds the steps run and says why it stopped.
    """
    out, acc = kernel.allocate(prep.time_s.size)
    used, reason = prep.run_kernel(out, acc, stop=stop)
    hv = prep.hvac_w
    return Result(vehicle=prep.vehicle, cycle=prep.cycle, dt_s=prep.dt_s,
                  time_s=prep.time_s[:used], data=out[:used], acc=acc,
                  aux_devices=prep.devices, aux_device_power_w=prep.device_w,
                  aux_power_w=prep.aux_power_w,
                  hvac_power_w=None if hv is None else hv[:used],
                  conditions=prep.conditions, stop_reason=kernel.STOP_REASONS[reason])
