"""The vehicle parameter schema: typed, bounded sections, validated by pydantic.

A vehicle file (YAML, see ``data/vehicles/``) is validated into a :class:`Vehicle`,
one section class per block of the model, with physical bounds on every value.
Validation is strict: a number field takes a finite int or float only (``true``,
``"16"``, ``.nan`` are refused), an integer field an int only. Every number has an
upper bound too, physically plausible with a wide margin, so that a slip of the
keyboard (``1e300``) is caught here rather than in the results.
The component sections (``motor``, ``transmission``, ``battery``) are each of a kind
(:mod:`evsim.vehicle.kinds`), their models defined beside their compile functions
(:mod:`evsim.vehicle.machine`, :mod:`~evsim.vehicle.gearbox`,
:mod:`~evsim.vehicle.battery`) and imported here.
:meth:`Vehicle.with_overrides` replaces parameters by their dotted paths and
validates again; :meth:`Vehicle.compile` hands the vehicle to
:mod:`evsim.vehicle.compile`. Reading files and presets is :mod:`evsim.vehicle.loading`.
"""

from __future__ import annotations

import functools
import itertools
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, Field, PrivateAttr, Strict, ValidationError, model_validator

from ..errors import EvsimInputError
from . import split_drive  # noqa: F401  (registers the split-drive kind)
from .battery import BATTERY_KINDS, Battery
from .checks import check_vehicle
from .gearbox import GEARBOX_KINDS, Transmission
from .machine import MACHINE_KINDS, Motor
from .section import SECTION_CONFIG, DrivePower, Fraction

if TYPE_CHECKING:
    from .compile import CompiledVehicle

__all__ = [
    "Auxiliaries",
    "Battery",
    "BatteryThermal",
    "Body",
    "Charger",
    "Charging",
    "Coastdown",
    "Driver",
    "DrivetrainThermal",
    "Environment",
    "Hvac",
    "Motor",
    "Regen",
    "RoadLoad",
    "Transmission",
    "Vehicle",
]


#: A speed of the regeneration fade-out [km/h]: up to 300 km/h, a car's top speed.
FadeSpeed = Annotated[float, Field(ge=0.0, le=300.0)]
#: A PI driver gain [%/(m/s) or %/m]: up to 10,000, 100 times the paper's largest (Table 2).
Gain = Annotated[float, Field(ge=0.0, le=10_000.0)]


class _Section(BaseModel):
    model_config = SECTION_CONFIG


class Body(_Section):
    """Vehicle body (paper Table 1)."""

    mass_kg: Annotated[float, Field(gt=0.0, le=50_000.0)]
    test_mass_kg: dict[str, Annotated[float, Field(gt=0.0, le=50_000.0)]] = {}
    drag_coefficient: Annotated[float, Field(gt=0.0, le=2.0)]
    frontal_area_m2: Annotated[float, Field(gt=0.0, le=20.0)]
    rotating_inertia_factor: Annotated[float, Field(ge=1.0, le=2.0)]
    wheel_radius_m: Annotated[float, Field(gt=0.05, le=2.0)]
    adhesion_coefficient: Annotated[float, Field(gt=0.0, le=1.5)] = 0.8


class Coastdown(_Section):
    """Coast-down road load ``F = A + B*v + C*v^2`` in US EPA units."""

    #: Up to 5,000 lbf (22 kN): a rolling resistance coefficient of 0.045 at the
    #: largest mass (50 t), three times a truck tyre's.
    a_lbf: Annotated[float, Field(ge=0.0, le=5000.0)]
    b_lbf_per_mph: Annotated[float, Field(ge=-5.0, le=10.0)]
    #: Up to 5 lbf/mph^2 (111 N/(m/s)^2), nearly three times the aerodynamic drag at the
    #: body's bounds (drag coefficient 2, 20 m^2, air at 2 kg/m^3: 40 N/(m/s)^2).
    c_lbf_per_mph2: Annotated[float, Field(ge=0.0, le=5.0)]
    #: The car coasted with its drive connected, so the road load holds the drive's
    #: no-load loss; the simulator then adds only the loss above it.
    includes_drive_no_load_loss: bool = True
    #: The share of the drive's no-load loss (``motor.no_load_loss_table``) the coast-down
    #: holds: the machine's spin losses drag the coasting car, the inverter's idle loss
    #: is drawn from the battery and does not. 1 = all of it.
    drive_no_load_loss_share: Annotated[float, Field(ge=0.0, le=1.0)] = 1.0
    #: Air density the C term was corrected to (SAE J1263 standard conditions).
    reference_air_density_kgpm3: Annotated[float, Field(gt=0.3, le=2.0)] = 1.167


class RoadLoad(_Section):
    """Road-load model: the paper's (eq 24, 25, 28) or coast-down coefficients."""

    model: Literal["paper", "coastdown"] = "paper"
    rolling_base_coefficient: Annotated[float, Field(ge=0.0, le=0.1)] = 0.01
    #: Speed at which the rolling resistance doubles (eq 25) [m/s]: 1 m/s up to 100 km/s
    #: (the speed term then below 0.1 % at any road speed, i.e. off).
    rolling_speed_scale_mps: Annotated[float, Field(ge=1.0, le=1e5)] = 100.0
    coastdown: Coastdown | None = None
    #: Tyre temperature coefficient K_t of ISO 28580 [1/K]; applied on the road when
    #: an ambient temperature is known (0 = no temperature effect).
    rolling_temperature_coefficient_per_k: Annotated[float, Field(ge=0.0, le=0.02)] = 0.0
    #: Temperature the rolling resistance figures hold at [degC].
    reference_temperature_c: Annotated[float, Field(ge=-40.0, le=60.0)] = 20.0

    @model_validator(mode="after")
    def _coastdown_given(self) -> RoadLoad:
        if self.model == "coastdown" and self.coastdown is None:
            raise ValueError("road_load.model is 'coastdown' but road_load.coastdown is missing")
        return self


class Environment(_Section):
    """Ambient conditions."""

    air_density_kgpm3: Annotated[float, Field(gt=0.3, le=2.0)] = 1.2
    gravity_mps2: Annotated[float, Field(gt=9.7, lt=9.9)] = 9.81
    wind_speed_mps: Annotated[float, Field(ge=-60.0, le=60.0)] = 0.0
    #: Ambient temperature when a run gives none (HVAC, battery, charger) [degC].
    ambient_c: Annotated[float, Field(ge=-60.0, le=70.0)] = 20.0
    #: Altitude for the air density when an ambient temperature is given [m].
    altitude_m: Annotated[float, Field(ge=-500.0, le=6000.0)] = 0.0


class Regen(_Section):
    """Regenerative braking limits (section 2.2.2, Figure 6)."""

    max_power_at_wheels_w: DrivePower
    speed_off_kmh: FadeSpeed = 10.0
    speed_full_kmh: FadeSpeed = 20.0
    max_deceleration_g: Annotated[float, Field(gt=0.0, le=2.0)] = 0.7
    max_soc: Annotated[float, Field(ge=0.0, le=1.0)] = 0.95

    @model_validator(mode="after")
    def _speeds_ordered(self) -> Regen:
        if self.speed_full_kmh <= self.speed_off_kmh:
            raise ValueError("regen.speed_full_kmh must exceed regen.speed_off_kmh")
        return self


class Driver(_Section):
    """PI driver gains (eq 6)."""

    p_gain: Gain = 60.0
    i_gain: Gain = 2.0


class Auxiliaries(_Section):
    """Auxiliary devices (eq 12, Table 3) and the device sets of the test procedures."""

    dcdc_efficiency: Fraction = 0.9
    lv_battery_efficiency: Fraction = 0.8
    #: Always-on load drawn from the HV battery (control units, pumps, through
    #: the DC/DC converter) [W]; the paper's case 1 has none.
    base_load_w: Annotated[float, Field(ge=0.0, le=20_000.0)] = 0.0
    #: Load drawn on top of it while the vehicle moves (the drive's speed-independent
    #: loss, :func:`evsim.physics.auxiliaries.moving_load_w`) [W]; 0 unless given.
    moving_load_w: Annotated[float, Field(ge=0.0, le=20_000.0)] = 0.0
    #: Power of each device [W], up to 100 kW (five times a bus's air conditioning).
    devices_w: dict[str, Annotated[float, Field(ge=0.0, le=100_000.0)]] = {}
    case2: dict[str, list[str]] = {}

    @model_validator(mode="after")
    def _known_devices(self) -> Auxiliaries:
        for test, names in self.case2.items():
            for name in names:
                if name not in self.devices_w:
                    raise ValueError(f"auxiliaries.case2.{test} names unknown device '{name}'")
        return self


class Hvac(_Section):
    """Cabin climate control model (:mod:`evsim.physics.hvac`, eq H1-H3)."""

    #: Cabin set point [degC]; None = climate control off unless a run sets one.
    setpoint_c: Annotated[float, Field(ge=5.0, le=35.0)] | None = None
    ua_w_per_k: Annotated[float, Field(gt=0.0, le=1000.0)]
    heat_capacity_j_per_k: Annotated[float, Field(gt=0.0, le=1e7)]
    control_time_constant_s: Annotated[float, Field(gt=0.0, le=1e5)] = 300.0
    solar_w: Annotated[float, Field(ge=0.0, le=5000.0)] = 0.0
    occupant_w: Annotated[float, Field(ge=0.0, le=2000.0)] = 0.0
    heater_max_w: Annotated[float, Field(ge=0.0, le=20_000.0)]
    heater_cop: Annotated[float, Field(gt=0.0, le=6.0)] = 1.0
    cooler_max_w: Annotated[float, Field(ge=0.0, le=20_000.0)]
    cooler_cop: Annotated[float, Field(gt=0.0, le=6.0)]
    blower_w: Annotated[float, Field(ge=0.0, le=2000.0)] = 0.0
    loop_heat_capacity_j_per_k: Annotated[float, Field(gt=0.0, le=1e6)] = 23_000.0
    core_ua_w_per_k: Annotated[float, Field(gt=0.0, le=5000.0)] = 100.0
    loop_max_c: Annotated[float, Field(ge=20.0, le=120.0)] = 85.0
    loop_time_constant_s: Annotated[float, Field(gt=0.0, le=1e4)] = 60.0
    #: Cabin temperature at the start [degC]; None = the ambient (a soaked car).
    cabin_start_c: Annotated[float, Field(ge=-60.0, le=80.0)] | None = None
    #: Blower air flow at each fan level [kg/s] (eq H8, H11); empty: the ventilation is
    #: part of ``ua_w_per_k`` and the cooling is limited by ``cooler_max_w`` alone.
    fan_air_kg_per_s: dict[str, Annotated[float, Field(gt=0.0, le=2.0)]] = {}
    #: The fan level when a run names none (a key of ``fan_air_kg_per_s``); ``blower_w``
    #: is the blower's power at it.
    fan: str | None = None
    #: Share of the blower's air recirculated with the air intake on recirculation.
    recirculation_share: Annotated[float, Field(ge=0.0, le=1.0)] = 0.8
    #: Envelope area for the speed-dependent conductance (eq H9) [m2]; 0: constant UA.
    envelope_area_m2: Annotated[float, Field(ge=0.0, le=100.0)] = 0.0
    #: Glazing area the sun shines through, projected toward it, and its solar
    #: transmittance (eq H10).
    glazing_area_m2: Annotated[float, Field(ge=0.0, le=50.0)] = 0.0
    glazing_transmittance: Annotated[float, Field(ge=0.0, le=1.0)] = 0.6
    #: Evaporator air temperature [degC] and the condenser's temperature above ambient
    #: [K] (eq H11, H13).
    evaporator_c: Annotated[float, Field(ge=-5.0, le=20.0)] = 5.0
    condenser_approach_k: Annotated[float, Field(ge=1.0, le=50.0)] = 15.0
    #: Share of the Carnot COP the air conditioner reaches (eq H13); None: the constant
    #: ``cooler_cop``.
    cooler_second_law_efficiency: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    #: Heat capacity of the cabin's interior mass, seats, dash, trim and glazing (eq
    #: H15-H17) [J/K]; 0: the cabin is one mass, ``heat_capacity_j_per_k``. With it,
    #: ``heat_capacity_j_per_k`` is the air's node and ``ua_w_per_k`` the interior's
    #: conductance to the ambient.
    interior_heat_capacity_j_per_k: Annotated[float, Field(ge=0.0, le=1e7)] = 0.0
    #: Conductance between the cabin air and the interior's surfaces (eq H15) [W/K]; the
    #: default an estimate for a compact car: about 20 m2 of seats, dash, trim and
    #: glazing at about 10 W/(m2 K) (blower convection and radiation).
    interior_ua_w_per_k: Annotated[float, Field(gt=0.0, le=5000.0)] = 200.0
    #: Conductance of the coolant loop's hoses and heater housing to the ambient with the
    #: climate control off (eq H19) [W/K]; None: the loop follows the cabin's temperature
    #: within ``loop_time_constant_s`` (it keeps none of its heat).
    loop_off_ua_w_per_k: Annotated[float, Field(ge=0.0, le=1000.0)] | None = None

    @model_validator(mode="after")
    def _fan_known(self) -> Hvac:
        if self.fan is not None and self.fan not in self.fan_air_kg_per_s:
            known = ", ".join(self.fan_air_kg_per_s) or "none given"
            raise ValueError(
                f"hvac.fan '{self.fan}' is not a level of hvac.fan_air_kg_per_s ({known})"
            )
        if self.fan_air_kg_per_s and self.fan is None:
            raise ValueError("hvac.fan_air_kg_per_s needs hvac.fan, the default level")
        self._interior_in_series()
        return self

    def _interior_in_series(self) -> None:
        """With an interior mass, the air-to-interior conductance must exceed the body's
        air-to-ambient one at any speed (eq H18): its bound as the outside film grows
        without end (:func:`evsim.physics.hvac.envelope_ua_bound_w_per_k`)."""
        if self.interior_heat_capacity_j_per_k <= 0.0:
            return
        from ..physics.hvac import envelope_ua_bound_w_per_k  # physics loads numba: on use

        bound = envelope_ua_bound_w_per_k(self.ua_w_per_k, self.envelope_area_m2)
        if self.interior_ua_w_per_k <= bound:
            raise ValueError(
                f"hvac.interior_ua_w_per_k {self.interior_ua_w_per_k:g} must exceed the "
                f"body's largest conductance, {bound:.4g} W/K (eq H18)"
            )


TemperatureC = Annotated[float, Field(ge=-60.0, le=150.0)]
#: ``[[temperature_c, fraction], ...]``: a power limit's share against temperature.
DeratingTable = list[
    Annotated[
        tuple[Annotated[float, Field(ge=-60.0, le=150.0)], Annotated[float, Field(ge=0.0, le=1.0)]],
        Strict(False),
    ]
]


def _check_derating(table: list[tuple[float, float]], name: str) -> None:
    temps = [t for t, _ in table]
    if table and len(table) < 2:
        raise ValueError(f"battery_thermal.{name} needs at least two points")
    if any(b <= a for a, b in itertools.pairwise(temps)):
        raise ValueError(f"battery_thermal.{name}: temperature must strictly increase")


class BatteryThermal(_Section):
    """Lumped heat balance of the pack (:mod:`evsim.physics.thermal`, eq T1-T4); on in
    runs with an ambient temperature."""

    #: Heat capacity of the pack: cells, modules and housing [J/K].
    heat_capacity_j_per_k: Annotated[float, Field(gt=0.0, le=1e8)]
    #: Conductance from the pack to the ambient through its housing [W/K].
    ua_ambient_w_per_k: Annotated[float, Field(ge=0.0, le=1e4)]
    #: dU_OC/dT of a cell, for the reversible heat (eq T3) [V/K].
    entropic_coefficient_v_per_k: Annotated[float, Field(ge=-0.002, le=0.002)] = 0.0
    #: Heat of the pack heater while on [W] (0: none while driving).
    heater_w: Annotated[float, Field(ge=0.0, le=50_000.0)] = 0.0
    heater_on_below_c: TemperatureC = 0.0
    heater_off_above_c: TemperatureC = 5.0
    #: Heat the pack cooling takes while on [W] (0: none).
    cooler_w: Annotated[float, Field(ge=0.0, le=50_000.0)] = 0.0
    cooler_cop: Annotated[float, Field(gt=0.0, le=10.0)] = 2.5
    cooler_on_above_c: TemperatureC = 40.0
    cooler_off_below_c: TemperatureC = 35.0
    #: Share of the voltage-limited charge (regeneration) power the battery management
    #: allows, against the pack temperature; empty: no derating.
    charge_limit_by_temperature_c: DeratingTable = []
    #: Likewise for discharge.
    discharge_limit_by_temperature_c: DeratingTable = []
    #: Whether the charge share also holds the regeneration that feeds the auxiliaries
    #: (eq B1: a cold pack's car regenerates only the share of its auxiliary load too);
    #: False: the drive may regenerate the whole auxiliary load beside the pack's charge.
    regen_aux_follows_charge_limit: bool = False

    @model_validator(mode="after")
    def _thermostats(self) -> BatteryThermal:
        if self.heater_off_above_c <= self.heater_on_below_c:
            raise ValueError(
                "battery_thermal.heater_off_above_c must exceed battery_thermal.heater_on_below_c"
            )
        if self.cooler_on_above_c <= self.cooler_off_below_c:
            raise ValueError(
                "battery_thermal.cooler_on_above_c must exceed battery_thermal.cooler_off_below_c"
            )
        _check_derating(self.charge_limit_by_temperature_c, "charge_limit_by_temperature_c")
        _check_derating(self.discharge_limit_by_temperature_c, "discharge_limit_by_temperature_c")
        return self


class DrivetrainThermal(_Section):
    """Temperature of the running gear and its viscous drag (:mod:`evsim.physics.thermal`,
    eq T1, T5-T7); on in runs with an ambient temperature."""

    #: The speed-proportional part of the car's own running losses, warm, at the
    #: reference temperature (on a dynamometer: target less set coefficient B) [lbf/mph].
    viscous_b_lbf_per_mph: Annotated[float, Field(ge=0.0, le=5.0)]
    #: Drivetrain temperature the road load holds at (warmed up) [degC].
    reference_temperature_c: Annotated[float, Field(ge=-20.0, le=120.0)] = 35.0
    #: Vogel constants of the oil, ``ln nu = a + b/(T + c)``, T in degC [K].
    vogel_b_k: Annotated[float, Field(gt=0.0, le=5000.0)] = 870.0
    vogel_c_k: Annotated[float, Field(gt=61.0, le=400.0)] = 113.5
    #: Exponent of the viscosity in the drag (eq T6) [-].
    viscosity_exponent: Annotated[float, Field(ge=0.0, le=1.5)] = 2.0 / 3.0
    #: Largest drag factor (eq T6) [-], a bound for oil colder than its pour point.
    max_drag_factor: Annotated[float, Field(ge=1.0, le=100.0)] = 20.0
    heat_capacity_j_per_k: Annotated[float, Field(gt=0.0, le=1e7)]
    ua_ambient_w_per_k: Annotated[float, Field(gt=0.0, le=1e4)]


def _pairs(lo: float, hi: float, lo_y: float, hi_y: float) -> Any:
    """The type of a table of ``[x, y]`` pairs (a pair may be a YAML list: Strict(False)
    on the pair only, its numbers stay strict)."""
    return list[
        Annotated[
            tuple[Annotated[float, Field(ge=lo, le=hi)], Annotated[float, Field(ge=lo_y, le=hi_y)]],
            Strict(False),
        ]
    ]


def _check_increasing(table: list[tuple[float, float]], name: str, what: str, least: int) -> None:
    if len(table) < least:
        raise ValueError(f"{name} needs at least {least} point(s)")
    if any(b <= a for a, b in itertools.pairwise(x for x, _ in table)):
        raise ValueError(f"{name}: {what} must strictly increase")


class Charger(_Section):
    """On-board (AC) charger: its efficiency against grid power, and this car's measured
    recharge ratios against ambient where they are known.

    How a run's wall energy is found (:mod:`evsim.charging.recharge`): from the measured
    ratios (``efficiency_by_ambient_c``) when the file gives them, else from a Level 2
    charging session that puts back what the run drew (``efficiency_by_grid_power_w``).
    """

    #: ``[[ambient_c, ratio], ...]``, ambient strictly increasing (a pair may be a YAML
    #: list: Strict(False) on the pair only, its numbers stay strict): this car's
    #: measured recharges, the DC energy a drive drew over the AC wall energy that put
    #: it back; empty: a charging session finds the wall energy.
    efficiency_by_ambient_c: list[
        Annotated[tuple[Annotated[float, Field(ge=-60.0, le=70.0)], Fraction], Strict(False)]
    ] = []
    #: Largest grid-side power of the on-board charger [W] (None: no AC limit of its own).
    max_power_w: Annotated[float, Field(gt=0.0, le=1e6)] | None = None
    #: ``[[grid_power_w, efficiency], ...]``: battery-side over grid-side power of the
    #: charger, grid power strictly increasing; empty: ``efficiency_by_ambient_c`` at the
    #: ambient, one constant efficiency (:mod:`evsim.physics.charger`).
    efficiency_by_grid_power_w: _pairs(0.0, 1e6, 0.05, 1.0) = []
    #: Relative change of the charger's loss per kelvin of ambient above the reference
    #: (eq C2 of :mod:`evsim.physics.charger`) [1/K].
    loss_temperature_coefficient_per_k: Annotated[float, Field(ge=-0.05, le=0.05)] = 0.0
    #: Ambient temperature the efficiency curve was measured at [degC].
    reference_temperature_c: Annotated[float, Field(ge=-40.0, le=60.0)] = 23.0
    #: Whether the curve's loss holds the car's own draw while it charges (a curve
    #: measured from the grid to the battery terminals of a whole car): then an AC
    #: session adds no ``charging.base_load_w`` on top of it.
    curve_includes_base_load: bool = False

    @model_validator(mode="after")
    def _sorted(self) -> Charger:
        if not self.efficiency_by_ambient_c and not self.efficiency_by_grid_power_w:
            raise ValueError(
                "give efficiency_by_grid_power_w (the charger's curve) or "
                "efficiency_by_ambient_c (measured recharge ratios)"
            )
        if self.efficiency_by_ambient_c:
            _check_increasing(
                self.efficiency_by_ambient_c, "charger.efficiency_by_ambient_c", "ambient", 1
            )
        if self.efficiency_by_grid_power_w:
            _check_increasing(
                self.efficiency_by_grid_power_w,
                "charger.efficiency_by_grid_power_w",
                "grid power",
                2,
            )
        return self

    @property
    def measured(self) -> bool:
        """Whether the file gives this car's measured recharge ratios."""
        return bool(self.efficiency_by_ambient_c)

    def efficiency(self, ambient_c: float) -> float | None:
        """The measured battery-to-wall ratio at an ambient temperature [-] (None: none
        measured, a charging session finds it)."""
        from ..physics.charger import charger_efficiency  # physics loads numba: on use

        if not self.efficiency_by_ambient_c:
            return None
        t = np.array([a for a, _ in self.efficiency_by_ambient_c])
        e = np.array([b for _, b in self.efficiency_by_ambient_c])
        return float(charger_efficiency(ambient_c, t, e))


class Charging(_Section):
    """What the car accepts in a charging session (:mod:`evsim.charging`): its DC charge
    curve, its load while plugged in, and the pack heating it does to charge."""

    #: ``[[soc, power_kw], ...]``: the car's DC charge power against SoC (0..1) at its
    #: usual temperature; empty: the car takes no DC charge.
    dc_power_kw_by_soc: _pairs(0.0, 1.0, 0.0, 1000.0) = []
    #: HV power drawn while charging (battery management, coolant pump, 12 V through
    #: the DC/DC converter) [W]; None: ``auxiliaries.base_load_w``.
    base_load_w: Annotated[float, Field(ge=0.0, le=20_000.0)] | None = None
    #: Heat of the pack heater while plugged in [W] (electric, from the supply); its
    #: thermostat switches on at or below ``heater_on_below_c`` and off at or above
    #: ``heater_off_above_c`` (eq T4).
    heater_w: Annotated[float, Field(ge=0.0, le=50_000.0)] = 0.0
    heater_on_below_c: TemperatureC = 0.0
    heater_off_above_c: TemperatureC = 5.0
    #: Pack temperature that preconditioning heats to (the thermostat's off point while
    #: preconditioning; on 5 K below) [degC].
    precondition_c: TemperatureC = 25.0
    #: The constant-voltage phase ends once the charge current falls to this C-rate [1/h].
    cutoff_c_rate: Annotated[float, Field(gt=0.0, le=1.0)] = 0.05
    #: Charge-side coulombic efficiency of the cells; None: ``battery.coulombic_efficiency``.
    coulombic_efficiency: Fraction | None = None

    @model_validator(mode="after")
    def _tables(self) -> Charging:
        if self.dc_power_kw_by_soc:
            _check_increasing(self.dc_power_kw_by_soc, "charging.dc_power_kw_by_soc", "SoC", 2)
        if self.heater_off_above_c <= self.heater_on_below_c:
            raise ValueError("charging.heater_off_above_c must exceed charging.heater_on_below_c")
        return self


@functools.lru_cache(maxsize=512)
def _resolve(base_dir: Path, relpath: str) -> Path:
    """``relpath`` against ``base_dir``, symbolic links resolved (remembered: a vehicle is
    compiled for every run, and resolving costs a system call per path component)."""
    p = Path(relpath)
    return p if p.is_absolute() else (base_dir / p).resolve()


class Vehicle(_Section):
    """A complete, validated vehicle parameter set."""

    name: str
    description: str = ""
    reference: str = ""
    body: Body
    road_load: RoadLoad = RoadLoad()
    environment: Environment = Environment()
    transmission: GEARBOX_KINDS.field()  # type: ignore[valid-type]
    motor: MACHINE_KINDS.field()  # type: ignore[valid-type]
    regen: Regen
    driver: Driver = Driver()
    battery: BATTERY_KINDS.field()  # type: ignore[valid-type]
    auxiliaries: Auxiliaries = Auxiliaries()
    hvac: Hvac | None = None
    battery_thermal: BatteryThermal | None = None
    drivetrain_thermal: DrivetrainThermal | None = None
    charger: Charger | None = None
    charging: Charging | None = None
    sources: dict[str, str] = {}
    #: The public specifications a built vehicle came from (``build: bev``,
    #: :mod:`evsim.vehicle.builder`); empty for a vehicle given parameter by parameter.
    spec: dict[str, Any] = {}
    #: What ``evsim calibrate`` fitted, on which files, and how well (empty if not calibrated).
    calibration: dict[str, Any] = {}

    _base_dir: Path = PrivateAttr(default=Path("."))
    _origin: str = PrivateAttr(default="")

    @property
    def origin(self) -> str:
        """The file or preset name this vehicle was loaded from."""
        return self._origin

    def resolve(self, relpath: str) -> Path:
        """Resolve a component path given in the vehicle file, relative to that file."""
        return _resolve(self._base_dir, relpath)

    def aux_devices_power_w(self, names: list[str]) -> float:
        """Sum of the Table 3 powers of the named devices, P_Ac of eq 12 [W]."""
        total = 0.0
        for n in names:
            if n not in self.auxiliaries.devices_w:
                known = ", ".join(sorted(self.auxiliaries.devices_w))
                raise EvsimInputError(
                    f"unknown auxiliary device (known: {known})",
                    source=self._origin,
                    field="aux",
                    value=n,
                )
            total += self.auxiliaries.devices_w[n]
        return total

    def case2_devices(self, cycle_name: str) -> list[str]:
        """The auxiliary devices the paper's case 2 switches on for a test (section 3.1)."""
        sets = self.auxiliaries.case2
        key = cycle_name if cycle_name in sets else "default"
        if key not in sets:
            raise EvsimInputError(
                "no case2 device set for this cycle and no 'default' set",
                source=self._origin,
                field="auxiliaries.case2",
                value=cycle_name,
            )
        return list(sets[key])

    def with_overrides(self, overrides: dict[str, Any]) -> Vehicle:
        """A copy with dotted-path parameters replaced, validated again.

        Parameters
        ----------
        overrides : dict
            ``{"body.mass_kg": 1500, "road_load.model": "coastdown", ...}``.
            Paths must exist, except new keys under mapping sections
            (``body.test_mass_kg``, ``auxiliaries.devices_w``, ...).
        """
        data = self.model_dump()
        for path, value in overrides.items():
            _set_dotted(data, path, value, source=self._origin)
        return _validate(data, source=self._origin, base_dir=self._base_dir)

    def compile(self) -> CompiledVehicle:
        """The parameter record and tables the compiled loop reads (tables loaded and
        checked): :func:`evsim.vehicle.compile.compile_vehicle` of this vehicle."""
        from .compile import compile_vehicle  # the compiled side (numba) loads on use

        return compile_vehicle(self)


def _set_dotted(data: dict, path: str, value: Any, *, source: str) -> None:
    """Set ``data[a][b]... = value`` for the dotted ``path`` "a.b..." of an override."""
    keys = path.split(".")
    node: Any = data
    for i, k in enumerate(keys[:-1]):
        if not isinstance(node, dict) or k not in node:
            raise EvsimInputError(
                "no such vehicle parameter",
                source=source,
                field=path,
                value=".".join(keys[: i + 1]),
            )
        if node[k] is None:
            node[k] = {}
        node = node[k]
    last = keys[-1]
    if not isinstance(node, dict):
        raise EvsimInputError("no such vehicle parameter", source=source, field=path)
    mapping_sections = {"test_mass_kg", "devices_w", "case2", "sources", "coastdown"}
    if last not in node and (len(keys) < 2 or keys[-2] not in mapping_sections):
        raise EvsimInputError("no such vehicle parameter", source=source, field=path, value=value)
    node[last] = value


def _validate(data: Any, *, source: str, base_dir: Path) -> Vehicle:
    """``data`` validated as a :class:`Vehicle` (the first problem as an
    :class:`~evsim.errors.EvsimInputError`), its component paths relative to ``base_dir``;
    its values weighed together by :func:`evsim.vehicle.checks.check_vehicle`."""
    if not isinstance(data, dict):
        raise EvsimInputError("a vehicle file must hold a mapping of sections", source=source)
    try:
        v = Vehicle.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        field = ".".join(str(x) for x in err["loc"]) or "(top level)"
        msg = _message(err)
        value = err.get("input") if err["type"] != "missing" else None
        if err["type"] == "unknown_kind":  # kinds.KindRegistry: the section's kind field
            field, value = f"{field}.kind", err["ctx"]["kind"]
        if isinstance(value, dict):
            value = None
        raise EvsimInputError(msg, source=source, field=field, value=value) from None
    v._base_dir = base_dir
    v._origin = source
    check_vehicle(v, source=source)
    return v


def _message(err: Any) -> str:
    """The message for one pydantic error: pydantic's, or a plainer one."""
    kind, found = err["type"], err.get("input")
    number = {"float_type": "a number", "int_type": "a whole number"}.get(kind)
    if kind == "extra_forbidden":
        return "unknown parameter"
    if kind == "finite_number":
        return "must be a finite number"
    if number and isinstance(found, bool):
        return f"must be {number}, not a boolean"
    if number and isinstance(found, str):
        return f"must be {number}, not text (decimal digits only, no quotes)"
    if kind == "int_type" and isinstance(found, float):
        return "must be a whole number"
    return err["msg"]
