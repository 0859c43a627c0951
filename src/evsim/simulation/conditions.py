"""The conditions of a run, resolved once: the run option, else the trip or cycle, else
the vehicle.

:func:`resolve_conditions` decides, for one run, the ambient temperature, the tyres and
the road surface, the wind, whether the heat balances run and from which start
temperatures, the cabin set point and the start SoC. What it decides is a typed
:class:`Conditions` record, which the inputs (:mod:`evsim.simulation.inputs`), the loop's
options (:meth:`evsim.simulation.Prepared.loop_options`) and the result
(:attr:`evsim.simulation.Result.conditions`) read by attribute.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..physics.environment import air_density_kgpm3, barometric_pressure_pa
from ..physics.road import road_rolling_factor
from ..schedule import Cycle
from ..vehicle.schema import Vehicle
from .options import RunOptions, check_soc_start

#: The loop's start temperatures when the heat balances are off [degC] (unused then).
IDLE_START_C = 25.0


@dataclass(frozen=True)
class Ambient:
    """The run's ambient temperature on its time grid: a constant stays a scalar (the
    functions of it are then evaluated once)."""

    #: [degC] per step, or one value for the whole run.
    value_c: np.ndarray | float
    #: Whether the run has an ambient temperature of its own (the cycle's trace or the
    #: option); without one, the vehicle's ``environment`` values hold.
    given: bool

    @property
    def first_c(self) -> float:
        """At the first step [degC]."""
        return float(np.ravel(self.value_c)[0])

    @property
    def mean_c(self) -> float:
        """Over the run [degC]."""
        return float(np.mean(self.value_c))


def run_ambient(vehicle: Vehicle, cycle: Cycle, options: RunOptions) -> Ambient:
    """The ambient temperature: the cycle's trace, else the option, else the vehicle's
    ``environment.ambient_c`` (then not "given")."""
    if cycle.ambient_c is not None:
        return Ambient(cycle.resample_series(options.dt_s, cycle.ambient_c, 0.0), True)
    if options.ambient_c is not None:
        return Ambient(float(options.ambient_c), True)
    return Ambient(float(vehicle.environment.ambient_c), False)


def cabin_setpoint_c(vehicle: Vehicle, options: RunOptions) -> float | None:
    """The cabin set point: the option, else the vehicle's ``hvac.setpoint_c``; None (the
    climate model off) with ``hvac="off"``."""
    if options.hvac == "off":
        return None
    if options.cabin_setpoint_c is not None:
        return options.cabin_setpoint_c
    return vehicle.hvac.setpoint_c if vehicle.hvac is not None else None


@dataclass(frozen=True)
class Conditions:
    """What a run was resolved to (:func:`resolve_conditions`)."""

    #: Start state of charge [-].
    soc_start: float
    #: Mean ambient temperature [degC]; None without one of the run's own.
    ambient_c: float | None
    #: Cabin set point [degC]; None: the climate model is off.
    cabin_setpoint_c: float | None
    #: Whether the heat balances of the pack and drivetrain run.
    thermal: bool
    #: Pack and drivetrain temperatures at the start [degC].
    pack_start_c: float
    drivetrain_start_c: float
    #: Whether the cycle is a dynamometer test (the road load as set there).
    dynamometer: bool
    #: Whether the air density and rolling resistance follow the ambient (on the road,
    #: with an ambient temperature).
    on_road: bool
    #: Altitude of the road [m] (the air pressure on the road, ISO 2533).
    altitude_m: float
    #: Mean air density [kg/m3].
    air_density_kgpm3: float
    rolling_scale: float
    tyres: str
    road: str
    #: The tyres' and road's factor on the rolling resistance (eq R1).
    road_rolling_factor: float
    wind_mps: float
    wind_deg: float | None

    @property
    def ambient_given(self) -> bool:
        """Whether the run has an ambient temperature of its own (see :class:`Ambient`)."""
        return self.ambient_c is not None


def air_density_series(
    vehicle: Vehicle, ambient: Ambient, on_road: bool, altitude_m: float
) -> np.ndarray | float:
    """Air density [kg/m3] per step: from the ambient and the altitude on the road, else
    the road load's reference density (coast-down) or the vehicle's ``environment``."""
    if on_road:
        pressure = barometric_pressure_pa(altitude_m)
        return air_density_kgpm3(ambient.value_c, pressure)
    rl = vehicle.road_load
    if rl.model == "coastdown" and rl.coastdown is not None:
        return rl.coastdown.reference_air_density_kgpm3
    return vehicle.environment.air_density_kgpm3


def _pack_start_c(vehicle: Vehicle, cycle: Cycle, options: RunOptions, ambient: Ambient) -> float:
    if options.battery_start_c is not None:
        return float(options.battery_start_c)
    if cycle.battery_temp_c is not None:
        return float(cycle.battery_temp_c[0])  # the measured one
    return ambient.first_c if ambient.given else vehicle.battery.reference_temperature_c


def resolve_conditions(
    vehicle: Vehicle, cycle: Cycle, options: RunOptions, ambient: Ambient | None = None
) -> Conditions:
    """The conditions of a run of ``vehicle`` on ``cycle`` with ``options`` (checked):
    each the option, else the cycle's (a trip's metadata), else the vehicle's."""
    amb = run_ambient(vehicle, cycle, options) if ambient is None else ambient
    soc0 = vehicle.battery.soc_start if options.soc_start is None else options.soc_start
    on_road = amb.given and not cycle.dynamometer  # a dyno applies its road load as set
    tyres = options.tyres or cycle.tyres or "summer"
    road = options.road or cycle.road or "dry"
    altitude = options.altitude_m
    if altitude is None:  # the trip's logged elevation, else the vehicle's
        altitude = vehicle.environment.altitude_m if cycle.altitude_m is None else cycle.altitude_m
    return Conditions(
        soc_start=check_soc_start(soc0),
        ambient_c=amb.mean_c if amb.given else None,
        cabin_setpoint_c=cabin_setpoint_c(vehicle, options),
        thermal=amb.given and options.thermal != "off",
        pack_start_c=_pack_start_c(vehicle, cycle, options, amb),
        drivetrain_start_c=(
            amb.first_c if options.drivetrain_start_c is None else options.drivetrain_start_c
        ),
        dynamometer=bool(cycle.dynamometer),
        on_road=on_road,
        altitude_m=float(altitude),
        air_density_kgpm3=float(np.mean(air_density_series(vehicle, amb, on_road, altitude))),
        rolling_scale=float(options.rolling_scale),
        tyres=tyres,
        road=road,
        road_rolling_factor=road_rolling_factor(tyres, road),
        wind_mps=float(options.wind_mps),
        wind_deg=options.wind_deg,
    )
