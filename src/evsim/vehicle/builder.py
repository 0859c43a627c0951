"""The generic battery-electric vehicle builder: a complete vehicle from public specs.

A vehicle file with ``build: bev`` holds, under ``spec``, the handful of figures a
user can find for any electric car (a data sheet, the EPA test car list, a FASTSim
file): test weight or curb mass, road load, tyre, motor power and torque, top speed,
gear ratio, usable battery energy and voltage, chemistry. :func:`build_bev` turns
them into every parameter of :class:`~evsim.vehicle.schema.Vehicle`, by the scaling
laws below, and records for each derived value where it came from (``sources``).

Scaling laws
------------
Electric machine and inverter (``reference_machine``)
    The efficiency map of a reference drive is kept as a function of the per-unit
    torque ``T / T_max`` and per-unit speed ``n / n_max``: the torque axis of the map is
    multiplied by ``k_T = T_max / T_max,ref``, the speed axis by
    ``k_n = n_max / n_max,ref``, and so every loss by ``k_T k_n`` (the power ratio).
    This is the axial (length) scaling of a permanent-magnet machine, where torque and
    losses both grow with the stack length at the same current density, combined with a
    rewinding that moves the speed range at the same losses per unit of power
    (Stipetic, Zarko & Popescu, "Ultra-fast axial and radial scaling of synchronous
    permanent magnet machines", IET Electr. Power Appl. 10 (2016) 658-666). The drive's
    no-load loss scales with it: speed axis by ``k_n``, loss by ``k_T k_n``. Several
    motors are lumped into one machine of their total torque and power.
Machine technology (``machine``)
    ``pmsm`` (default): the reference drive ``reference_machine``, a ``pmsm-map``
    machine. ``induction``: the reference induction drive ``ac83-induction`` (maps
    derived from ADVISOR 2003 data (NREL), ``data/components/DATA.md``), an
    ``induction-map`` machine scaled by the same law, its magnetising loss with it. A
    coast-down of an induction car is taken to run the machine de-energised (no flux,
    so no magnetising loss in the road load: ``includes_drive_no_load_loss: false``);
    its bearing and windage loss, a small part of the no-load loss, is then counted
    in both.
Battery (``chemistry``)
    Generic cells of the chemistry's reference cell table in series to the nominal
    voltage (``round(V_nom / V_cell)``), their capacity chosen so that the pack delivers
    the stated usable energy at its terminals between ``soc_full`` and ``soc_min`` in a
    C/3 constant-current discharge at 25 degC (the rate of the usable-energy tests of
    IEC 62660-1 and SAE J1634's usable battery energy), with a Li-ion cell's coulombic
    efficiency (:data:`COULOMBIC_EFFICIENCY`, 0.999; not the paper's lumped 95 %, which
    would discard 10 % of every regenerated ampere-hour over its round trip):
    ``C = E / (n eta_c mean(U_OC - I (R0 + R1)) (SoC_high - SoC_low))``.
    A maker's "usable" figure is what the car draws from the pack, not the open-circuit
    energy of the window. The table's resistances are scaled by ``C_ref / C`` and its
    RC capacitance by ``C / C_ref`` (cells of one design made larger: same current
    density, same time constant), so the C/3 voltage drop is the reference cell's.
Pack heat balance (``battery_thermal``)
    Pack mass from its nominal energy and a pack-level specific energy of the chemistry
    (:data:`PACK_SPECIFIC_ENERGY_WH_PER_KG`), heat capacity at the reference car's
    1.0 kJ/(kg K), the housing's conductance with the pack's surface,
    ``UA = UA_ref (m / m_ref)^(2/3)``, the cooling power with the energy; thermostats and
    derating as the reference car's.
Drivetrain heat balance (``drivetrain_thermal``, with a coast-down road load)
    The reference car's viscous drag and heat capacity times ``M / M_ref`` (bearings,
    gears and oil volume grow with the car), its housing conductance times
    ``(M / M_ref)^(2/3)``; the oil and the friction law are the reference car's.
Cabin (``hvac``)
    The reference cabin's conductances, heat capacities (air and interior), envelope
    and glazing areas times ``(M_curb / M_curb,ref)^(2/3)`` (a geometrically similar
    cabin); the heater a PTC
    (COP 1) or, with ``spec.cabin_heater: heat_pump``, a heat pump of
    :data:`HEAT_PUMP_COP`.
Regenerative braking
    The reference car's limit at the wheels per unit of machine power (55 kW of the
    i3's 125 kW, paper section 2.2.2) times the machine's power.
Gear ratio, when not given
    ``G = omega_max r / v_max``: the machine at its top speed at the car's top speed.
Machine top speed, when not given
    The reference machine's 11,400 rpm (a typical production PMSM, 10,000-16,000 rpm).
Rotating inertia
    The reference car's rotating inertia (12.5 kg m^2 for wheels, tyres and drive, SUMO
    MMPEVEM BMW i3 model) scaled with the mass: ``delta = 1 + 12.5 (M / 1417.5) / (M r^2)``.
Masses
    EPA equivalent test weight = curb mass + 300 lb (40 CFR 1066.805), and back; WLTP
    test mass ~ curb + 25 kg + 15 % of a 425 kg payload; NEDC ~ curb + 75 kg (driver).
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..errors import EvsimInputError
from ..physics.machine import rpm_from_radps
from ..units import LB_TO_KG, MPS_TO_KMH, radps_from_rpm
from .checks import SPEC_GEAR_RATIO, SPEC_MACHINE_SPEED_RPM, SPEC_TOP_SPEED_KMH

if TYPE_CHECKING:
    from .schema import Vehicle

#: The car whose climate-control model, charger curve and auxiliary devices a built
#: car takes.
REFERENCE_CAR = "bmw-i3-2014-bev"

#: Builders a vehicle file may name with ``build:``.
BUILDERS = ("bev",)

#: kW per mechanical horsepower (550 ft lbf/s).
KW_PER_HP = 0.745699872

#: EPA equivalent test weight over curb mass: 300 lb (40 CFR 1066.805, "loaded vehicle
#: weight" = curb + 300 lb, rounded to the inertia class).
ETW_OVER_CURB_KG = 300.0 * LB_TO_KG


def _components_dir() -> Path:
    return Path(str(resources.files("evsim") / "data" / "components"))


#: Reference drives: the shipped maps and the rating they were built for.
REFERENCE_MACHINES: dict[str, dict[str, Any]] = {
    "i3-pmsm": {
        "description": "BMW i3 (2014) PMSM and inverter: 250 N m, 125 kW, 11,400 rpm",
        "efficiency_map": "i3_motor_efficiency.csv",
        "inverter_efficiency_map": "i3_inverter_efficiency.csv",
        "no_load_loss_table": "i3_drive_no_load_loss.csv",
        "max_torque_nm": 250.0,
        "max_power_w": 125_000.0,
        "max_speed_rpm": 11_400.0,
        # its inverter: Si IGBT at the i3's 360 V pack (BMW i3 (2013) technical data)
        "dc_voltage_v": 360.0,
        "source": "data/components/DATA.md (SUMO MMPEVEM BMW i3 loss map, Koch et al. 2021)",
    },
    "ac83-induction": {
        "description": "83 kW induction motor and inverter: 203 N m, 83 kW, 13,000 rpm",
        "kind": "induction-map",
        "efficiency_map": "induction_motor_efficiency.csv",
        "inverter_efficiency_map": "induction_inverter_efficiency.csv",
        "magnetising_loss_table": "induction_magnetising_loss.csv",
        "max_torque_nm": 203.0,
        "max_power_w": 83_000.0,
        "max_speed_rpm": 13_000.0,
        "source": "data/components/DATA.md (derived from ADVISOR 2003 data (NREL), MC_AC83: "
        "GE induction drive tested by Virginia Tech, 1997)",
    },
}

#: The machine technologies ``spec.machine`` may name, and the reference drive of each
#: (``pmsm``: ``spec.reference_machine``).
MACHINE_REFERENCES: dict[str, str | None] = {"pmsm": None, "induction": "ac83-induction"}

#: Reference cells: the shipped cell table, its capacity and voltage window.
REFERENCE_CELLS: dict[str, dict[str, Any]] = {
    "nmc": {
        "cell_table": "i3_60ah_cell.csv",
        "resistance_temperature_table": "i3_60ah_cell_resistance_vs_temperature.csv",
        "capacity_ah": 60.0,
        "voltage_min_v": 2.7,
        "voltage_max_v": 4.15,
        "source": "data/components/DATA.md (Samsung SDI NMC cell, SimSES, TU Munich)",
    },
    "lfp": {
        "cell_table": "lfp_cell.csv",
        # no R(T) table shipped (the source has 10/25/40 degC; data/components/DATA.md)
        "resistance_temperature_table": None,
        "capacity_ah": 100.0,
        "voltage_min_v": 2.5,
        "voltage_max_v": 3.65,
        "source": "data/components/DATA.md (Sony US26650FTC1 LFP cell, SimSES, TU Munich; "
        "scaled to 100 Ah)",
    },
}

#: The machine's share of the reference drive's loss (data/components/DATA.md, step 4:
#: 0.70 machine, 0.30 inverter): of the no-load loss, the part a coasting car feels as
#: drag, and so the part a coast-down road load holds.
MACHINE_LOSS_SHARE = 0.70

#: The reference car's regenerative limit at the wheels per watt of machine power:
#: 55 kW of 125 kW (paper section 2.2.2, Table 1).
REGEN_PER_MACHINE_POWER = 55.0 / 125.0
#: Reference rotating inertia [kg m^2] at the reference mass [kg] (SUMO MMPEVEM i3).
REFERENCE_INERTIA_KGM2 = 12.5
REFERENCE_INERTIA_MASS_KG = 1417.5

#: The coulombic efficiency the built pack is given: the charge a Li-ion cell gives back
#: of the charge put in, 0.999 and above for commercial cells (A. J. Smith, J. C. Burns,
#: S. Trussler, J. R. Dahn, "Precision measurements of the coulombic efficiency of
#: lithium-ion batteries", J. Electrochem. Soc. 157 (2010) A196). The paper's 95 %
#: (section 2.2.5) stays with the i3 presets, whose figures it sets; on a built car it
#: took 5 % of every regenerated ampere-hour twice (in and out), 4 % of the UDDS range of
#: a car that recovers a third of its gross discharge, while the label's usable energy
#: is what the pack gives back net.
COULOMBIC_EFFICIENCY = 0.999
#: The discharge rate the usable energy is stated at [1/h]: C/3.
USABLE_ENERGY_C_RATE_PER_H = 1.0 / 3.0

#: Pack-level specific energy [Wh/kg] by chemistry, for the pack's mass and heat capacity.
PACK_SPECIFIC_ENERGY_WH_PER_KG = {"nmc": 130.0, "lfp": 120.0}
#: Specific heat of a pack: cells and housing [J/(kg K)] (the reference car's 1.0 kJ/(kg K)).
PACK_SPECIFIC_HEAT_J_PER_KG_K = 1000.0
#: The reference car's pack: 230 kg (BMW i3 (2013) technical data).
REFERENCE_PACK_MASS_KG = 230.0
#: The reference car's pack energy, 96 cells x 60 Ah x 3.75 V [Wh].
REFERENCE_PACK_ENERGY_WH = 21_600.0
#: The reference car's curb mass [kg] (BMW i3 (2013) technical data, DIN 1195 kg + 75 kg).
REFERENCE_CURB_MASS_KG = 1270.0
#: Heating COP of a cabin heat pump (``spec.cabin_heater: heat_pump``).
HEAT_PUMP_COP = 2.0

#: The builder's flux control of an induction machine (``spec.induction_flux``).
INDUCTION_FLUX = "rated"

Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]


class Coastdown(BaseModel):
    """Coast-down (or EPA target) road load ``F = A + B v + C v^2``."""

    model_config = ConfigDict(extra="forbid", strict=True)
    a_lbf: Annotated[float, Field(ge=0.0, le=5000.0)]
    b_lbf_per_mph: Annotated[float, Field(ge=-5.0, le=10.0)]
    c_lbf_per_mph2: Annotated[float, Field(ge=0.0, le=5.0)]


class AxleSpec(BaseModel):
    """One axle's machine of a ``build: bev`` spec (``spec.machines``)."""

    model_config = ConfigDict(extra="forbid", strict=True)
    axle: Literal["front", "rear"]
    machine: Literal["pmsm", "induction"] = "pmsm"
    #: Its share of ``spec.motor_power_kw`` (and of ``spec.motor_torque_nm``); the
    #: shares not given split what the given leave equally.
    power_share: Annotated[float, Field(gt=0.0, lt=1.0)] | None = None
    #: A disconnect clutch opens it while it carries no torque.
    decoupled: bool = False


class BevSpec(BaseModel):
    """The public specifications the builder needs (see the module docstring).

    Give the test weight or the curb mass, and a road load: ``coastdown`` (EPA target
    coefficients) or ``drag_coefficient``, ``frontal_area_m2`` and
    ``rolling_resistance``.
    """

    model_config = ConfigDict(extra="forbid", strict=True)

    make: str = ""
    model: str = ""
    year: Annotated[int, Field(ge=1990, le=2100)] | None = None
    #: EPA equivalent test weight [lb].
    test_weight_lb: Annotated[float, Field(gt=500.0, le=20_000.0)] | None = None
    curb_mass_kg: Annotated[float, Field(gt=200.0, le=10_000.0)] | None = None
    coastdown: Coastdown | None = None
    drag_coefficient: Annotated[float, Field(gt=0.1, le=1.5)] | None = None
    frontal_area_m2: Annotated[float, Field(gt=0.5, le=15.0)] | None = None
    rolling_resistance: Annotated[float, Field(gt=0.003, le=0.05)] | None = None
    #: Tyre size as on its side wall (``205/55 R16``), or the wheel radius.
    tyre: str | None = None
    wheel_radius_m: Annotated[float, Field(gt=0.15, le=0.8)] | None = None
    motor_power_kw: Annotated[float, Field(gt=5.0, le=2000.0)]
    motor_torque_nm: Annotated[float, Field(gt=10.0, le=20_000.0)] | None = None
    motors: Annotated[int, Field(ge=1, le=4)] = 1
    driven_axles: Literal["front", "rear", "all"] = "front"
    motor_max_speed_rpm: (
        Annotated[float, Field(gt=SPEC_MACHINE_SPEED_RPM[0], le=SPEC_MACHINE_SPEED_RPM[1])] | None
    ) = None
    max_speed_kmh: (
        Annotated[float, Field(gt=SPEC_TOP_SPEED_KMH[0], le=SPEC_TOP_SPEED_KMH[1])] | None
    ) = None
    gear_ratio: Annotated[float, Field(gt=SPEC_GEAR_RATIO[0], le=SPEC_GEAR_RATIO[1])] | None = None
    battery_usable_kwh: Annotated[float, Field(gt=1.0, le=300.0)]
    battery_nominal_v: Annotated[float, Field(gt=50.0, le=1000.0)] = 360.0
    chemistry: Literal["nmc", "lfp"] = "nmc"
    reference_machine: Literal["i3-pmsm"] = "i3-pmsm"
    #: The machine technology: ``pmsm`` (``reference_machine``) or ``induction``.
    machine: Literal["pmsm", "induction"] = "pmsm"
    #: The machines per axle, each of its own technology; two or more make a
    #: ``split-drive`` shared by ``torque_split`` (one: as ``machine``).
    machines: Annotated[list[AxleSpec], Field(min_length=1, max_length=4)] | None = None
    #: An induction machine's flux control (``motor.flux_control``): ``rated`` as the
    #: reference drive's map, or ``loss_minimising`` at part load.
    induction_flux: Literal["rated", "loss_minimising"] = INDUCTION_FLUX
    #: The inverter technology (``motor.inverter``, at ``battery_nominal_v``): the
    #: reference inverter map's losses rescaled (``evsim.vehicle.inverter``); none: the
    #: reference map as it is.
    inverter: Literal["si-igbt", "sic-mosfet"] | None = None
    #: A two-speed gearbox: first gear's ratio, then the top gear's (``gear_ratio`` is
    #: then the top gear's); shifted for the least loss.
    gear_ratios: (
        Annotated[
            list[Annotated[float, Field(gt=SPEC_GEAR_RATIO[0], le=SPEC_GEAR_RATIO[1])]],
            Field(min_length=2, max_length=2),
        ]
        | None
    ) = None
    #: The split rule of two or more ``machines`` (``evsim.vehicle.split_drive``).
    torque_split: Literal["fixed", "primary", "min_loss"] = "min_loss"
    #: Always-on load drawn from the HV battery (12 V system, control units, pumps) [W].
    aux_base_load_w: Annotated[float, Field(ge=0.0, le=5000.0)] = 250.0
    #: This car's measured recharge ratio (DC energy a drive drew over the AC wall
    #: energy of its recharge) at 22 degC; None: a charging session through the
    #: reference car's charger curve finds it.
    charger_efficiency: Annotated[float, Field(gt=0.5, le=1.0)] | None = None
    #: The cabin heater: a resistive (PTC) heater or a heat pump.
    cabin_heater: Literal["ptc", "heat_pump"] = "ptc"

    @model_validator(mode="after")
    def _enough(self) -> BevSpec:
        if self.test_weight_lb is None and self.curb_mass_kg is None:
            raise ValueError("give spec.test_weight_lb or spec.curb_mass_kg")
        physical = (self.drag_coefficient, self.frontal_area_m2, self.rolling_resistance)
        if self.coastdown is None and None in physical:
            raise ValueError(
                "give spec.coastdown (a_lbf, b_lbf_per_mph, c_lbf_per_mph2) or all of "
                "spec.drag_coefficient, spec.frontal_area_m2 and spec.rolling_resistance"
            )
        if self.tyre is None and self.wheel_radius_m is None:
            raise ValueError("give spec.tyre (e.g. '205/55 R16') or spec.wheel_radius_m")
        if self.tyre is not None:
            tyre_radius_m(self.tyre)
        if self.machines is not None:
            given = sum(m.power_share or 0.0 for m in self.machines)
            open_ = sum(m.power_share is None for m in self.machines)
            if given > 1.0 + 1e-9 or (open_ == 0 and abs(given - 1.0) > 1e-6):
                raise ValueError(f"spec.machines power_share add up to {given:g}, not 1")
        return self


_TYRE = re.compile(r"^\s*(\d{3})\s*/\s*(\d{2})\s*Z?R\s*F?\s*(\d{2}(?:\.\d)?)\s*$", re.IGNORECASE)


def tyre_radius_m(size: str) -> float:
    """Unloaded radius of a tyre from its ISO metric size: ``(d_rim + 2 w h) / 2``.

    ``"155/70 R19"``: width 155 mm, aspect ratio 70 %, rim 19 in:
    ``(19 x 25.4 + 2 x 0.70 x 155) / 2 = 349.8 mm``.

    Raises
    ------
    ValueError
        Not a size of the form ``WWW/AA RDD``.
    """
    m = _TYRE.match(size)
    if not m:
        raise ValueError(f"tyre size {size!r} is not of the form '205/55 R16'")
    width_mm, aspect, rim_in = float(m.group(1)), float(m.group(2)), float(m.group(3))
    return (rim_in * 25.4 + 2.0 * width_mm * aspect / 100.0) / 2.0 / 1000.0


def cell_ocv_mean_v(cell_table: Path, soc_low: float = 0.0, soc_high: float = 1.0) -> float:
    """Mean open-circuit voltage of a cell table over ``soc_low..soc_high`` [V]
    (the energy per amp-hour)."""
    from .components import read_cell_table

    soc, cell = read_cell_table(cell_table)
    grid = np.linspace(soc_low, soc_high, 201)
    return float(np.mean(np.interp(grid, soc, cell[:, 0])))


def rotating_inertia_factor(mass_kg: float, wheel_radius_m: float) -> float:
    """``delta = 1 + J / (M r^2)`` with the reference car's rotating inertia scaled by
    mass, ``J = 12.5 kg m^2 x M / 1417.5 kg`` (SUMO MMPEVEM BMW i3; paper eq 26's delta).

    The i3 (1417.5 kg, r = 0.3498 m) gives 1 + 12.5 / (1417.5 x 0.3498^2) = 1.072.
    """
    inertia_kgm2 = REFERENCE_INERTIA_KGM2 * mass_kg / REFERENCE_INERTIA_MASS_KG
    return 1.0 + inertia_kgm2 / (mass_kg * wheel_radius_m**2)


def gear_ratio_for_top_speed(
    machine_speed_max_rpm: float, wheel_radius_m: float, speed_max_kmh: float
) -> float:
    """``G = omega_max r / v_max``: the single-speed ratio that puts the machine at its
    top speed at the car's top speed. The i3: 11,400 rpm, 0.3498 m, 150 km/h gives
    1193.8 rad/s x 0.3498 m / 41.67 m/s = 10.02 (its real ratio is 9.665)."""
    return radps_from_rpm(machine_speed_max_rpm) * wheel_radius_m / (speed_max_kmh / MPS_TO_KMH)


def machine_speed_at_top_speed_rpm(
    speed_max_kmh: float, gear_ratio: float, wheel_radius_m: float
) -> float:
    """The machine's speed at the car's top speed, ``n = v_max G / r`` [rpm] (the
    inverse of :func:`gear_ratio_for_top_speed`)."""
    return rpm_from_radps(speed_max_kmh / MPS_TO_KMH * gear_ratio / wheel_radius_m)


def corner_torque_nm(power_w: float, speed_max_rpm: float, corner_per_unit: float) -> float:
    """Peak torque of a machine of ``power_w`` whose corner (base) speed is
    ``corner_per_unit`` of its top speed: ``T = P / (k omega_max)``."""
    return power_w / (corner_per_unit * radps_from_rpm(speed_max_rpm))


def series_cells(pack_voltage_v: float, cell_voltage_v: float) -> int:
    """Cells in series for a nominal pack voltage: ``round(V_pack / V_cell)``, at least 1."""
    return max(1, round(pack_voltage_v / cell_voltage_v))


def cell_capacity_ah(
    usable_energy_wh: float,
    cells: int,
    mean_voltage_v: float,
    soc_low: float,
    soc_high: float,
    coulombic_efficiency: float = 1.0,
) -> float:
    """Capacity of each series cell that delivers ``usable_energy_wh`` between two SoC:
    ``C = E / (n eta_c V_mean (SoC_high - SoC_low))`` (the energy as voltage times the
    charge delivered, ``eta_c`` of the stored charge on discharge)."""
    return usable_energy_wh / (cells * coulombic_efficiency * mean_voltage_v * (soc_high - soc_low))


def cell_terminal_mean_v(
    cell_table: Path, table_capacity_ah: float, c_rate_per_h: float, soc_low: float, soc_high: float
) -> float:
    """Mean terminal voltage of a cell table's cell over ``soc_low..soc_high`` in a
    constant-current discharge at ``c_rate_per_h`` [V]: ``mean(U_OC - I (R0 + R1))``,
    ``I = c_rate C_ref`` (the RC pair settled). The same for a cell of any capacity
    built from the table: its current grows with ``C``, its resistance with ``1 / C``."""
    from .components import read_cell_table

    soc, cell = read_cell_table(cell_table)
    grid = np.linspace(soc_low, soc_high, 201)
    current_a = c_rate_per_h * table_capacity_ah
    ocv = np.interp(grid, soc, cell[:, 0])
    r_ohm = np.interp(grid, soc, cell[:, 1]) + np.interp(grid, soc, cell[:, 2])
    return float(np.mean(ocv - current_a * r_ohm))


def _masses(s: BevSpec) -> tuple[float, float, str]:
    """(curb mass, EPA test mass) [kg] and how they were found."""
    if s.test_weight_lb is not None:
        test = s.test_weight_lb * LB_TO_KG
        curb = s.curb_mass_kg if s.curb_mass_kg is not None else test - ETW_OVER_CURB_KG
        how = "spec.test_weight_lb" + ("" if s.curb_mass_kg is not None else " less 300 lb")
        return curb, test, how
    assert s.curb_mass_kg is not None
    return s.curb_mass_kg, s.curb_mass_kg + ETW_OVER_CURB_KG, "spec.curb_mass_kg + 300 lb"


def _body(spec: BevSpec, src: dict[str, str]) -> dict[str, Any]:
    curb, test, how = _masses(spec)
    if spec.wheel_radius_m is not None:
        radius, src["body.wheel_radius_m"] = spec.wheel_radius_m, "spec.wheel_radius_m"
    else:
        assert spec.tyre is not None
        radius = tyre_radius_m(spec.tyre)
        src["body.wheel_radius_m"] = f"evsim builder: unloaded radius of the {spec.tyre} tyre"
    src["body.mass_kg"] = f"evsim builder: the EPA test mass, from {how}"
    src["body.test_mass_kg"] = (
        "evsim builder: epa as body.mass_kg; wltp ~ curb + 25 kg + 15 % of a 425 kg "
        "payload; nedc ~ curb + 75 kg"
    )
    src["body.rotating_inertia_factor"] = (
        "evsim builder: 1 + J/(M r^2), J = 12.5 kg m2 (SUMO MMPEVEM BMW i3) x M / 1417.5 kg"
    )
    if spec.drag_coefficient is None:
        src["body.drag_coefficient"] = "evsim builder: 0.30, for wind only (coast-down road load)"
        src["body.frontal_area_m2"] = "evsim builder: 2.3 m2, for wind only (coast-down road load)"
    return {
        "mass_kg": round(test, 2),
        "test_mass_kg": {
            "epa": round(test, 2),
            "wltp": round(curb + 25.0 + 0.15 * 425.0, 2),
            "nedc": round(curb + 75.0, 2),
        },
        "drag_coefficient": spec.drag_coefficient or 0.30,
        "frontal_area_m2": spec.frontal_area_m2 or 2.3,
        "rotating_inertia_factor": round(rotating_inertia_factor(test, radius), 4),
        "wheel_radius_m": round(radius, 4),
    }


def machine_kinds(spec: BevSpec) -> tuple[str, ...]:
    """The technologies of a spec's machines (``machines``, else ``machine``)."""
    return tuple(m.machine for m in spec.machines) if spec.machines else (spec.machine,)


def _road_load(spec: BevSpec, src: dict[str, str]) -> dict[str, Any]:
    if spec.coastdown is not None and set(machine_kinds(spec)) == {"induction"}:
        src["road_load"] = (
            "spec.coastdown (target coefficients; an induction machine coasts de-energised, "
            "so they hold none of its magnetising loss)"
        )
        coast = {**spec.coastdown.model_dump(), "includes_drive_no_load_loss": False}
        return {"model": "coastdown", "coastdown": coast}
    if spec.coastdown is not None:
        src["road_load"] = (
            "spec.coastdown (target coefficients, drive connected: they hold the machine's "
            "spin loss, 0.70 of the drive's no-load loss, the machine's share in "
            "data/components/DATA.md; the inverter's 0.30 is drawn from the battery)"
        )
        coast = {**spec.coastdown.model_dump(), "drive_no_load_loss_share": MACHINE_LOSS_SHARE}
        return {"model": "coastdown", "coastdown": coast}
    src["road_load"] = (
        "spec.rolling_resistance (no speed term), spec.drag_coefficient and "
        "spec.frontal_area_m2; ISO 28580 K_t = 0.008 /K"
    )
    return {
        "model": "paper",
        "rolling_base_coefficient": spec.rolling_resistance,
        "rolling_speed_scale_mps": 1.0e5,
        "rolling_temperature_coefficient_per_k": 0.008,
    }


def _machine(spec: BevSpec, radius_m: float, src: dict[str, str]) -> tuple[dict[str, Any], float]:
    """The ``motor`` section and the gear ratio."""
    ref_name = reference_machine_name(spec)
    ref = REFERENCE_MACHINES[ref_name]
    comp = _components_dir()
    power_w = spec.motor_power_kw * 1000.0
    if spec.motor_max_speed_rpm:
        n_max, src["motor.max_speed_rpm"] = spec.motor_max_speed_rpm, "spec.motor_max_speed_rpm"
    elif spec.gear_ratio and spec.max_speed_kmh:
        n_max = machine_speed_at_top_speed_rpm(spec.max_speed_kmh, spec.gear_ratio, radius_m)
        src["motor.max_speed_rpm"] = (
            "evsim builder: v_max G / r from spec.max_speed_kmh and spec.gear_ratio"
        )
    else:
        n_max = ref["max_speed_rpm"]
        src["motor.max_speed_rpm"] = (
            f"evsim builder: the reference machine's {ref['max_speed_rpm']:.0f} rpm"
        )
    if spec.motor_torque_nm is not None:
        torque, src["motor.max_torque_nm"] = spec.motor_torque_nm, "spec.motor_torque_nm"
    else:
        corner = (ref["max_power_w"] / ref["max_torque_nm"]) / radps_from_rpm(ref["max_speed_rpm"])
        torque = corner_torque_nm(power_w, n_max, corner)
        src["motor.max_torque_nm"] = (
            f"evsim builder: P / omega_corner, the corner at {corner:.3f} of the top speed "
            "as the reference machine's"
        )
    if spec.gear_ratio is not None:
        gear, src["transmission.gear_ratio"] = spec.gear_ratio, "spec.gear_ratio"
    else:
        gear = gear_ratio_for_top_speed(n_max, radius_m, spec.max_speed_kmh or 150.0)
        src["transmission.gear_ratio"] = "evsim builder: omega_max r / v_max with " + (
            "spec.max_speed_kmh" if spec.max_speed_kmh else "150 km/h"
        )
    src["motor.max_power_w"] = "spec.motor_power_kw" + (
        f" (the total of {spec.motors} motors)" if spec.motors > 1 else ""
    )
    src["motor.efficiency_map"] = (
        f"evsim builder: reference machine {ref_name} ({ref['source']}), axes "
        "scaled by k_T = T_max / T_ref and k_n = n_max / n_ref (Stipetic et al. 2016)"
    )
    src["motor.map_torque_scale"] = "evsim builder: T_max / T_max,ref"
    src["motor.map_speed_scale"] = "evsim builder: n_max / n_max,ref"
    motor = {
        "max_torque_nm": round(float(torque), 2),
        "max_power_w": power_w,
        "max_speed_rpm": float(n_max),
        **_machine_files(ref, comp, src, spec.motors, spec.induction_flux),
        "map_torque_scale": round(float(torque / ref["max_torque_nm"]), 6),
        "map_speed_scale": round(float(n_max / ref["max_speed_rpm"]), 6),
    }
    if spec.inverter is not None:
        motor["inverter"] = _inverter(spec, ref, ref_name, src)
    return motor, float(gear)


def _inverter(
    spec: BevSpec, ref: dict[str, Any], ref_name: str, src: dict[str, str]
) -> dict[str, Any]:
    """The ``motor.inverter`` section of ``spec.inverter``, from the reference drive's
    own inverter (Si IGBT at its pack voltage)."""
    if "dc_voltage_v" not in ref:
        raise EvsimInputError(
            f"the reference drive {ref_name} has no known inverter voltage: "
            "spec.inverter is for a PMSM",
            field="spec.inverter",
            value=spec.inverter,
        )
    src["motor.inverter"] = (
        "spec.inverter at spec.battery_nominal_v; the reference inverter: "
        f"Si IGBT at {ref['dc_voltage_v']:.0f} V (evsim.vehicle.inverter)"
    )
    return {
        "technology": spec.inverter,
        "dc_voltage_v": spec.battery_nominal_v,
        "reference_dc_voltage_v": ref["dc_voltage_v"],
    }


def power_shares(spec: BevSpec) -> list[float]:
    """Each of ``spec.machines``' share of the drive's power: as given, the rest split
    equally among those that give none."""
    ms = spec.machines or []
    given = sum(m.power_share or 0.0 for m in ms)
    open_ = sum(m.power_share is None for m in ms)
    rest = (1.0 - given) / open_ if open_ else 0.0
    return [m.power_share if m.power_share is not None else rest for m in ms]


def _drive(spec: BevSpec, radius_m: float, src: dict[str, str]) -> tuple[dict[str, Any], float]:
    """The ``motor`` section and the gear ratio: one machine (``machine``, or the one of
    ``machines``), or a ``split-drive`` of two or more."""
    if not spec.machines:
        return _machine(spec, radius_m, src)
    if len(spec.machines) == 1:
        one = spec.model_copy(update={"machine": spec.machines[0].machine, "machines": None})
        return _machine(one, radius_m, src)
    parts: list[dict[str, Any]] = []
    common: dict[str, Any] = {}  # the first machine's top speed and gear for the others
    for i, (m, share) in enumerate(zip(spec.machines, power_shares(spec), strict=True)):
        torque = spec.motor_torque_nm * share if spec.motor_torque_nm else None
        sub = spec.model_copy(
            update={
                "machine": m.machine,
                "machines": None,
                "motors": 1,
                "motor_power_kw": spec.motor_power_kw * share,
                "motor_torque_nm": torque,
                **common,
            }
        )
        own: dict[str, str] = {}
        motor, gear = _machine(sub, radius_m, own)
        if not common:
            common = {"motor_max_speed_rpm": motor["max_speed_rpm"], "gear_ratio": gear}
            src["transmission.gear_ratio"] = own["transmission.gear_ratio"]
        for key, value in own.items():
            if key.startswith("motor."):
                src[f"motor.machines.{i}.machine.{key[6:]}"] = value
        entry: dict[str, Any] = {"axle": m.axle, "machine": motor}
        if m.decoupled:
            entry["decoupled"] = True
        parts.append(entry)
    src["motor.kind"] = "spec.machines (two or more: a split drive)"
    src["motor.machines"] = (
        "evsim builder: each machine scaled from its technology's reference drive "
        "(as a single machine) at its share of spec.motor_power_kw (equal unless "
        "power_share is given); speed ratio 1 (one gear ratio)"
    )
    src["motor.split"] = "spec.torque_split (evsim builder default min_loss)"
    motor = {
        "kind": "split-drive",
        "max_torque_nm": round(sum(p["machine"]["max_torque_nm"] for p in parts), 6),
        "max_power_w": round(sum(p["machine"]["max_power_w"] for p in parts), 6),
        "max_speed_rpm": min(p["machine"]["max_speed_rpm"] for p in parts),
        "machines": parts,
        "split": spec.torque_split,
    }
    src["motor.max_power_w"] = "spec.motor_power_kw (the sum of the machines)"
    return motor, gear


def reference_machine_name(spec: BevSpec) -> str:
    """The reference drive a spec's machine is scaled from: ``spec.reference_machine``
    for a PMSM, :data:`MACHINE_REFERENCES` otherwise."""
    return MACHINE_REFERENCES[spec.machine] or spec.reference_machine


def _machine_files(
    ref: dict[str, Any], comp: Path, src: dict[str, str], motors: int = 1, flux: str = "rated"
) -> dict[str, Any]:
    """The ``motor`` section's kind and component files of a reference drive (``motors``
    lumped into one: an induction drive's magnetising loss is one machine's)."""
    files = ("efficiency_map", "inverter_efficiency_map")
    out: dict[str, Any] = {k: str(comp / ref[k]) for k in files}
    if ref.get("kind") == "induction-map":
        src["motor.kind"] = "spec.machine"
        src["motor.magnetising_loss_table"] = (
            "evsim builder: the reference drive's magnetising loss, speed by k_n, loss by k_T k_n"
        )
        src["motor.energised_share"] = (
            f"evsim builder: 1 / {motors} motors: at part load one machine stays energised, "
            "the others coast de-fluxed"
        )
        return {
            "kind": "induction-map",
            **out,
            "magnetising_loss_table": str(comp / ref["magnetising_loss_table"]),
            "energised_share": round(1.0 / motors, 6),
            **({"flux_control": flux} if flux != "rated" else {}),
        }
    return {**out, "no_load_loss_table": str(comp / ref["no_load_loss_table"])}


def with_machine(spec: dict[str, Any], machine: str, *, source: str = "") -> dict[str, Any]:
    """A copy of a ``build: bev`` spec mapping with ``machine`` set (for an importer
    that knows a row's machine technology).

    Raises
    ------
    EvsimInputError
        ``machine`` is not one of :data:`MACHINE_REFERENCES`.
    """
    if machine not in MACHINE_REFERENCES:
        raise EvsimInputError(
            f"unknown machine technology (known: {', '.join(MACHINE_REFERENCES)})",
            source=source or None,
            field="spec.machine",
            value=machine,
        )
    return {**spec, "machine": machine}


def _pack(spec: BevSpec, soc_min: float, soc_full: float, src: dict[str, str]) -> dict[str, Any]:
    cellref = REFERENCE_CELLS[spec.chemistry]
    comp = _components_dir()
    cell_table = comp / cellref["cell_table"]
    v_cell = cell_ocv_mean_v(cell_table)
    series = series_cells(spec.battery_nominal_v, v_cell)
    v_c3 = cell_terminal_mean_v(
        cell_table, cellref["capacity_ah"], USABLE_ENERGY_C_RATE_PER_H, soc_min, soc_full
    )
    capacity = cell_capacity_ah(
        spec.battery_usable_kwh * 1000.0, series, v_c3, soc_min, soc_full, COULOMBIC_EFFICIENCY
    )
    src["battery.cells_series"] = (
        f"evsim builder: spec.battery_nominal_v / {v_cell:.3f} V (mean OCV of the cell table)"
    )
    src["battery.cell_capacity_ah"] = (
        f"evsim builder: spec.battery_usable_kwh delivered at the terminals by {series} cells "
        f"from SoC {soc_full:g} to {soc_min:g} at C/3 ({v_c3:.3f} V mean) with the "
        f"coulombic efficiency {COULOMBIC_EFFICIENCY:g}"
    )
    src["battery.coulombic_efficiency"] = (
        "Smith, Burns, Trussler, Dahn, J. Electrochem. Soc. 157 (2010) A196 (Li-ion 0.999)"
    )
    src["battery.cell_table"] = f"evsim builder: {spec.chemistry} cell ({cellref['source']})"
    src["battery.cell_table_capacity_ah"] = (
        "evsim builder: the reference cell's capacity; its resistances scale by C_ref / C"
    )
    return {
        "cells_series": int(series),
        "cells_parallel": 1,
        "cell_capacity_ah": round(float(capacity), 3),
        "cell_table": str(cell_table),
        "cell_table_capacity_ah": cellref["capacity_ah"],
        "resistance_temperature_table": (
            str(comp / cellref["resistance_temperature_table"])
            if cellref["resistance_temperature_table"]
            else None
        ),
        "cell_voltage_min_v": cellref["voltage_min_v"],
        "cell_voltage_max_v": cellref["voltage_max_v"],
        "coulombic_efficiency": COULOMBIC_EFFICIENCY,
        "soc_start": 0.9,
        "soc_min": soc_min,
        "soc_full": soc_full,
    }


def pack_mass_kg(nominal_energy_wh: float, chemistry: str) -> float:
    """Mass of a pack from its nominal energy and the chemistry's pack-level specific
    energy, ``m = E / e`` [kg] (:data:`PACK_SPECIFIC_ENERGY_WH_PER_KG`)."""
    return nominal_energy_wh / PACK_SPECIFIC_ENERGY_WH_PER_KG[chemistry]


def area_scale(size: float, size_ref: float) -> float:
    """``(size / size_ref)^(2/3)``: how a surface (a conductance through it) grows with
    the mass of a geometrically similar body."""
    return float((size / size_ref) ** (2.0 / 3.0))


def _battery_thermal(
    spec: BevSpec, pack: dict[str, Any], reference: dict[str, Any], src: dict[str, str]
) -> dict[str, Any]:
    """The pack's heat balance scaled from the reference car's (module docstring)."""
    comp = _components_dir()
    v_mean = cell_ocv_mean_v(comp / REFERENCE_CELLS[spec.chemistry]["cell_table"])
    energy_wh = pack["cells_series"] * pack["cell_capacity_ah"] * v_mean
    mass = pack_mass_kg(energy_wh, spec.chemistry)
    out = dict(reference)
    out["heat_capacity_j_per_k"] = round(mass * PACK_SPECIFIC_HEAT_J_PER_KG_K, 1)
    out["ua_ambient_w_per_k"] = round(
        reference["ua_ambient_w_per_k"] * area_scale(mass, REFERENCE_PACK_MASS_KG), 3
    )
    out["cooler_w"] = round(reference["cooler_w"] * energy_wh / REFERENCE_PACK_ENERGY_WH, 1)
    e_spec = PACK_SPECIFIC_ENERGY_WH_PER_KG[spec.chemistry]
    src["battery_thermal.heat_capacity_j_per_k"] = (
        f"evsim builder: pack mass {mass:.0f} kg = nominal {energy_wh / 1000:.1f} kWh / "
        f"{e_spec:g} Wh/kg ({spec.chemistry} pack), x 1.0 kJ/(kg K) as the reference car"
    )
    src["battery_thermal.ua_ambient_w_per_k"] = (
        "evsim builder: the reference car's housing conductance x (m / 230 kg)^(2/3)"
    )
    src["battery_thermal.cooler_w"] = (
        "evsim builder: the reference car's cooling power x E / 21.6 kWh"
    )
    return out


def _charging(
    thermal: dict[str, Any],
    ref_car: dict[str, Any],
    ref_src: dict[str, str],
    ref_name: str,
    src: dict[str, str],
) -> dict[str, Any]:
    """What a built car does while plugged in, from the reference car: its pack heater
    (scaled by the pack's heat capacity, the same warm-up), thermostat and CV cut-off;
    not the reference's DC curve, which is that car's own."""
    ref = ref_car.get("charging") or {}
    if not ref:
        return {}
    ratio = thermal["heat_capacity_j_per_k"] / ref_car["battery_thermal"]["heat_capacity_j_per_k"]
    copied = ("heater_on_below_c", "heater_off_above_c", "cutoff_c_rate")
    out = {key: ref[key] for key in copied}
    src.update(
        {f"charging.{k}": f"as {ref_name}: {ref_src.get(f'charging.{k}', '')}" for k in copied}
    )
    out["heater_w"] = round(ref["heater_w"] * ratio, 1)
    src["charging.heater_w"] = (
        f"evsim builder: the reference car's pack heater while plugged in ({ref['heater_w']:g} W) "
        f"x this pack's heat capacity / the reference's ({ratio:.3f}), the same warm-up"
    )
    return out


def _drivetrain_thermal(
    test_mass_kg: float, reference: dict[str, Any], src: dict[str, str]
) -> dict[str, Any]:
    """The running gear's heat balance scaled from the reference car's (module docstring)."""
    k_m = test_mass_kg / REFERENCE_INERTIA_MASS_KG
    out = dict(reference)
    out["viscous_b_lbf_per_mph"] = round(reference["viscous_b_lbf_per_mph"] * k_m, 4)
    out["heat_capacity_j_per_k"] = round(reference["heat_capacity_j_per_k"] * k_m, 1)
    out["ua_ambient_w_per_k"] = round(
        reference["ua_ambient_w_per_k"] * area_scale(test_mass_kg, REFERENCE_INERTIA_MASS_KG), 3
    )
    for key in ("viscous_b_lbf_per_mph", "heat_capacity_j_per_k"):
        src[f"drivetrain_thermal.{key}"] = (
            f"evsim builder: the reference car's x M / {REFERENCE_INERTIA_MASS_KG:g} kg"
        )
    src["drivetrain_thermal.ua_ambient_w_per_k"] = (
        f"evsim builder: the reference car's x (M / {REFERENCE_INERTIA_MASS_KG:g} kg)^(2/3)"
    )
    return out


#: The cabin's size-dependent climate parameters, scaled by (M / M_ref)^(2/3).
CABIN_SIZE_KEYS = (
    "ua_w_per_k",
    "heat_capacity_j_per_k",
    "envelope_area_m2",
    "glazing_area_m2",
    "interior_heat_capacity_j_per_k",
    "interior_ua_w_per_k",
)


def _hvac(
    spec: BevSpec, curb_mass_kg: float, reference: dict[str, Any], src: dict[str, str]
) -> dict[str, Any]:
    """The reference cabin scaled to the car, with its heater kind (module docstring)."""
    k_a = area_scale(curb_mass_kg, REFERENCE_CURB_MASS_KG)
    out = dict(reference)
    for key in CABIN_SIZE_KEYS:
        out[key] = round(reference[key] * k_a, 3)
        src[f"hvac.{key}"] = (
            f"evsim builder: the reference cabin's x (curb {curb_mass_kg:.0f} kg / "
            f"{REFERENCE_CURB_MASS_KG:g} kg)^(2/3)"
        )
    if spec.cabin_heater == "heat_pump":
        out["heater_cop"] = HEAT_PUMP_COP
        src["hvac.heater_cop"] = (
            f"spec.cabin_heater heat_pump: evsim estimate, COP {HEAT_PUMP_COP:g} for a "
            "vehicle heat pump at about -10..+10 degC (air source, cabin at about 20 degC)"
        )
    else:
        out["heater_cop"] = 1.0
        src["hvac.heater_cop"] = "spec.cabin_heater ptc: all electrical power becomes heat"
    return out


def _from_reference(
    spec: BevSpec, reference: Vehicle, out: dict[str, Any], src: dict[str, str]
) -> None:
    """The climate-control model, the heat balances, the auxiliary devices and the
    charger curve of the reference car, scaled to this car (the charger: one measured
    recharge ratio, ``spec.charger_efficiency``, when given)."""
    ref_car, ref_src = reference.model_dump(), dict(reference.sources)
    for key in ("devices_w", "case2"):
        out["auxiliaries"][key] = ref_car["auxiliaries"][key]
    taken = [
        k
        for k in ref_src
        if k.startswith(("hvac", "auxiliaries.devices", "auxiliaries.case", "battery_thermal"))
        or (k.startswith("drivetrain_thermal") and "coastdown" in out["road_load"])
    ]
    src.update({k: f"as {reference.name}: {ref_src[k]}" for k in taken})
    curb, test, _ = _masses(spec)
    out["hvac"] = _hvac(spec, curb, ref_car["hvac"], src)
    out["battery_thermal"] = _battery_thermal(spec, out["battery"], ref_car["battery_thermal"], src)
    if "coastdown" in out["road_load"]:
        # the viscous drag is a part of a coast-down's B term (the running gear's)
        out["drivetrain_thermal"] = _drivetrain_thermal(test, ref_car["drivetrain_thermal"], src)
    out["charging"] = _charging(out["battery_thermal"], ref_car, ref_src, reference.name, src)
    if spec.charger_efficiency is not None:
        out["charger"] = {"efficiency_by_ambient_c": [[22.0, spec.charger_efficiency]]}
        src["charger.efficiency_by_ambient_c"] = "spec.charger_efficiency"
    else:
        # the reference car's charger curve, not its measured recharges (those are of
        # that car): a charging session finds this car's (evsim.charging.recharge)
        out["charger"] = {
            k: v for k, v in ref_car["charger"].items() if k != "efficiency_by_ambient_c"
        }
        src.update(
            {
                k: f"as {reference.name}: {v}"
                for k, v in ref_src.items()
                if k.startswith("charger.") and k != "charger.efficiency_by_ambient_c"
            }
        )


def _transmission(spec: BevSpec, gear: float, src: dict[str, str]) -> dict[str, Any]:
    """The ``transmission`` section: one reduction, or two (``spec.gear_ratios``)."""
    if spec.gear_ratios is None:
        return {"gear_ratio": round(gear, 4), "efficiency": 0.97}
    src["transmission.gear_ratios"] = "spec.gear_ratios"
    src["transmission.efficiencies"] = "paper section 2.2.6 (eta_G = 0.97), each gear"
    src["transmission.shift"] = "evsim builder: min_loss"
    return {
        "kind": "two-speed",
        "gear_ratios": list(spec.gear_ratios),
        "efficiencies": [0.97, 0.97],
        "shift": "min_loss",
    }


def build_bev(
    spec: BevSpec, reference: Vehicle, *, soc_min: float = 0.05, soc_full: float = 1.0
) -> dict[str, Any]:
    """Every section of a vehicle file from ``spec``, and the ``sources`` of each value.

    Parameters
    ----------
    spec : BevSpec
        The public specifications.
    reference : Vehicle
        The car whose climate-control model, charger curve and auxiliary devices the
        built car takes (:data:`REFERENCE_CAR`).
    soc_min, soc_full : float
        The SoC window the usable energy spans (default 5..100 %).

    Returns
    -------
    dict
        The sections of a vehicle file (``body``, ``road_load``, ``transmission``,
        ``motor``, ``regen``, ``battery``, ``auxiliaries``, ``hvac``, ``battery_thermal``,
        ``drivetrain_thermal`` (with a coast-down road load), ``charger``) and
        ``sources``, ready for :func:`evsim.vehicle.schema._validate`.
    """
    src: dict[str, str] = {}
    body = _body(spec, src)
    if spec.gear_ratios is not None:
        spec = spec.model_copy(update={"gear_ratio": spec.gear_ratios[1]})
    motor, gear = _drive(spec, body["wheel_radius_m"], src)
    src["transmission.efficiency"] = "paper section 2.2.6 (eta_G = 0.97)"
    src["regen.max_power_at_wheels_w"] = (
        "evsim builder: 55/125 of the machine power (the reference car, paper section 2.2.2)"
    )
    src["auxiliaries.base_load_w"] = "spec.aux_base_load_w (evsim builder default 250 W)"
    src["auxiliaries.moving_load_w"] = (
        "evsim builder: none (0 W); a measured car can fit it (evsim calibrate --params "
        "moving_load_w --by-phase)"
    )
    out: dict[str, Any] = {
        "body": body,
        "road_load": _road_load(spec, src),
        "transmission": _transmission(spec, gear, src),
        "motor": motor,
        "regen": {
            "max_power_at_wheels_w": round(REGEN_PER_MACHINE_POWER * motor["max_power_w"], 1)
        },
        "battery": _pack(spec, soc_min, soc_full, src),
        "auxiliaries": {"base_load_w": spec.aux_base_load_w},
        "sources": src,
    }
    _from_reference(spec, reference, out, src)
    return out


def spec_from(data: Any, *, source: str) -> BevSpec:
    """The ``spec`` mapping of a ``build: bev`` vehicle file, validated.

    Raises
    ------
    EvsimInputError
        A missing, unknown or out-of-range field, naming ``spec.<field>``.
    """
    try:
        return BevSpec.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        field = ".".join(str(x) for x in ("spec", *err["loc"]))
        raise EvsimInputError(
            err["msg"], source=source, field=field, value=err.get("input")
        ) from None
