"""Named layouts of everything the compiled loop reads and writes.

Each layout is a numpy structured dtype; numba reads a record of it by field
name (``p.mass_kg``), so no quantity is ever addressed by a bare index. The
names are those of the vehicle file where a quantity comes from it (one name
from the YAML key to the argument of the equation), with the unit as suffix
(see the glossary in ``docs/model.md``).

================  ==========================================================
layout            what it holds
================  ==========================================================
:data:`PARAMS`    the vehicle, compiled (:func:`evsim.vehicle.compile`): one record
:data:`OPTIONS`   the run: time step, start, modes, stop conditions: one record
:data:`INPUTS`    per-step inputs: the schedule and the conditions, a row a step
:data:`CHANNELS`  per-step outputs: the time series, a row a step (or one row,
                  reused, when only the summary is wanted)
:data:`TOTALS`    the run's accumulators: energy terms, distance, extremes
:data:`STATE`     what carries from one step to the next
:class:`Tables`   the lookup tables (efficiency maps, cell table, no-load loss)
================  ==========================================================

A change of any layout changes the type signature numba compiles for, so the
on-disk cache can never serve a loop compiled for another layout (and
:mod:`evsim.jit.cache` keys the cache on the source of every compiled module).
"""

from typing import NamedTuple

import numpy as np


def _layout(*names: str, flags: tuple[str, ...] = ()) -> np.dtype:
    """A structured dtype of float64 fields, and boolean ones for ``flags``."""
    return np.dtype([(n, np.float64) for n in names] + [(f, np.bool_) for f in flags])


PARAMS = _layout(
    # body and road (paper Table 1, eq 7, 23-28)
    "mass_kg",
    "rotating_inertia_factor",
    "drag_coefficient",
    "frontal_area_m2",
    "adhesion_coefficient",
    "wheel_radius_m",
    "gravity_mps2",
    "wind_speed_mps",
    "rolling_base_coefficient",
    "rolling_speed_scale_mps",
    # coast-down road load F = A + B v + C v^2 in SI units
    "coastdown_a_n",
    "coastdown_b_n_per_mps",
    "coastdown_c_n_per_mps2",
    "coastdown_air_density_kgpm3",
    # transmission (eq 19-21) and machine (eq 11, Figure 2)
    "gear_ratio",
    "gear_efficiency",
    "max_torque_nm",
    "max_power_w",
    "max_speed_radps",
    "loss_scale",
    # regenerative braking (eq 4-10, Figure 6); the power limit at the motor shaft (eq 20)
    "regen_max_power_motor_w",
    "regen_speed_off_kmh",
    "regen_speed_full_kmh",
    "regen_max_deceleration_mps2",
    "regen_max_soc",
    # driver (eq 6)
    "p_gain",
    "i_gain",
    # battery (eq 13-18)
    "cells_series",
    "cells_parallel",
    "cell_capacity_ah",
    "cell_voltage_min_v",
    "cell_voltage_max_v",
    "coulombic_efficiency",
    # auxiliaries (eq 12) and the always-on load
    "dcdc_efficiency",
    "lv_battery_efficiency",
    "base_load_w",
    "moving_load_w",
    # pack heat balance (eq T1-T4): heat capacity, conductance, entropic coefficient,
    # heater and cooler and their thermostats
    "pack_heat_capacity_j_per_k",
    "pack_ua_ambient_w_per_k",
    "pack_entropic_coefficient_v_per_k",
    "pack_heater_w",
    "pack_heater_on_below_c",
    "pack_heater_off_above_c",
    "pack_cooler_w",
    "pack_cooler_cop",
    "pack_cooler_on_above_c",
    "pack_cooler_off_below_c",
    # 1: the charge share holds the regeneration fed to the auxiliaries too (eq B1)
    "regen_aux_follows_charge_limit",
    # drivetrain heat balance and viscous drag (eq T1, T5-T7), B in SI
    "drivetrain_viscous_b_n_per_mps",
    "drivetrain_heat_capacity_j_per_k",
    "drivetrain_ua_ambient_w_per_k",
    flags=(
        "coastdown",  # the road load is the coast-down form, not eq 24-25 and 28
        "no_load_in_road_load",  # the coast-down road load holds the drive's no-load loss
        "maps_share_grid",  # machine and inverter maps on the same torque and speed grids
        "pack_thermal",  # the vehicle has a pack heat balance
        "drivetrain_thermal",  # ... and a drivetrain one
    ),
)
"""Vehicle parameters, one record."""

OPTIONS = _layout(
    "dt_s",
    "soc_start",
    "aux_device_w",  # P_Ac of eq 12: the switched-on devices of Table 3 [W]
    "soc_min",  # stop once the SoC is down to this (<= 0: never)
    "trace_tolerance_mps",  # stop once the battery has held the car this far below ...
    "trace_time_s",  # ... the schedule for this long (<= 0: never)
    "speed_band_kmh",  # the drive-trace tolerance band: +- this speed ...
    "speed_band_steps",  # ... about any point of the schedule within +- this many steps
    "pack_start_c",  # pack and drivetrain temperatures at the start [degC]
    "drivetrain_start_c",
    flags=(
        "backward",  # the speed follows the trace (quasi-static), no driver
        "thermal",  # the heat balances run (the run has an ambient temperature)
    ),
)
"""Options of one run, one record."""

INPUTS = _layout(
    "speed_ref_mps",
    "grade_pct",
    "aux_extra_w",  # extra HV load: measured or modelled climate power, a constant load [W]
    "air_density_kgpm3",
    "resistance_factor",  # cell R0, R1 at the cell temperature over the table's [-]
    "rolling_factor",  # rolling resistance at the tyre temperature over its reference [-]
    "vehicle_on",  # 1 while on, 0 while parked and switched off (no base load, devices)
    "ambient_c",  # ambient temperature, for the heat balances [degC]
    "wind_mps",  # wind along the path, from behind positive (eq 28, R2) [m/s]
    "wind_any_direction_mps",  # a wind of unknown direction, averaged over all (R3) [m/s]
)
"""Per-step inputs, a row a step."""

CHANNELS = _layout(
    "speed_ref_mps",
    "speed_mps",
    "accel_mps2",
    "driver_command_pct",
    "accel_cmd",
    "brake_cmd",
    "regen_brake_cmd",
    "friction_brake_cmd",
    "motor_torque_nm",
    "motor_speed_rpm",
    "motor_mech_power_w",
    "motor_elec_power_w",
    "aux_power_w",
    "battery_power_w",
    "battery_voltage_v",
    "battery_current_a",
    "soc",
    "tractive_force_n",
    "regen_force_n",
    "friction_force_n",
    "aero_force_n",
    "rolling_force_n",
    "grade_force_n",
    "grade_pct",
    "pack_temp_c",
    "drivetrain_temp_c",
    "pack_thermal_power_w",  # the pack heater's and cooler's draw (in aux_power_w) [W]
    "cold_drag_force_n",  # running resistance beyond the road load's (in rolling_force_n)
)
"""Per-step outputs. Row k holds the state at the start of step k and the step's
powers and forces; the last row filled holds the final state, with zero power."""

TOTALS = _layout(
    # where the energy went [J] (the breakdown of :class:`evsim.Result`)
    "aero_j",
    "rolling_j",
    "grade_j",
    "inertia_j",
    "friction_brakes_j",
    "motor_inverter_losses_j",
    "transmission_losses_j",
    "battery_losses_j",
    "auxiliaries_j",
    # energy through the drive and the battery terminals [J]
    "traction_j",
    "regen_j",
    "battery_out_j",
    "battery_in_j",
    "chemical_j",
    "regen_wheel_j",  # taken from the wheels by regeneration
    "released_j",  # kinetic and potential energy given up (0 in steps that gain it)
    "distance_m",
    "steps",  # rows filled
    "soc_start",
    "soc_end",
    "speed_error_max_mps",
    "speed_error_min_mps",  # extremes of actual minus reference
    "speed_band_outside_steps",  # steps outside the drive-trace tolerance band
    "limited_below_trace_s",  # time the powertrain's limits held the car below the trace
    "stop_reason",  # index into :data:`STOP_REASONS`
    "pack_heat_j",  # heat the cells gave off (eq T2 + T3)
    "pack_thermal_j",  # drawn by the pack heater and cooler (in auxiliaries_j)
    "cold_drag_j",  # work against the drag beyond the road load's (in rolling_j)
    "pack_temp_end_c",
    "pack_temp_min_c",
    "pack_temp_max_c",
    "drivetrain_temp_end_c",
)
"""Accumulators of one run, one record."""

STATE = _layout(
    "speed_mps",
    "pi_integral_mps_s",
    "soc",
    "polarisation_v",
    "lag_s",  # time on end the battery's limit has held the car below the trace
    "pack_temp_c",
    "drivetrain_temp_c",
    "pack_heater_on",  # thermostat states (1 on, 0 off)
    "pack_cooler_on",
)
"""What carries over from one step to the next, one record."""

STOP_REASONS = ("end_of_schedule", "soc_min", "cannot_follow_trace")
"""Why a run ended."""
STOP_END, STOP_SOC, STOP_TRACE = range(len(STOP_REASONS))


class Tables(NamedTuple):
    """The lookup tables of a vehicle, as arrays (:mod:`evsim.core.tables`)."""

    motor_torque_nm: np.ndarray  # machine efficiency map (Figure 2A): torque grid
    motor_speed_radps: np.ndarray  # speed grid
    motor_efficiency: np.ndarray  # efficiency [torque, speed]
    inverter_torque_nm: np.ndarray  # inverter efficiency map (Figure 2B)
    inverter_speed_radps: np.ndarray
    inverter_efficiency: np.ndarray
    no_load_speed_radps: np.ndarray  # drive loss at zero torque: speed grid
    no_load_loss_w: np.ndarray  # loss [W]
    cell_soc: np.ndarray  # cell table: SoC grid, then OCV, R0, R1, C1 against it
    cell_ocv_v: np.ndarray
    cell_r0_ohm: np.ndarray
    cell_r1_ohm: np.ndarray
    cell_c1_f: np.ndarray
    #: The heat balances' tables, one row each (:data:`THERMAL_ROWS`) on a grid of
    #: temperatures (row 0) [degC]
    thermal: np.ndarray


THERMAL_ROWS = (
    "grid_c",  # the temperature grid [degC]
    "pack_resistance_factor",  # cell R0, R1 over the cell table's [-]
    "pack_charge_share",  # charge power allowed over the voltage limit's [-]
    "pack_discharge_share",  # discharge power likewise [-]
    "drivetrain_drag_factor",  # viscous drag over the reference's (eq T6) [-]
)
"""The rows of :attr:`Tables.thermal`, in order (one 2-D array, not five: a smaller
tuple of tables keeps the compiled loop fast)."""
THERMAL_GRID, PACK_RESISTANCE, PACK_CHARGE, PACK_DISCHARGE, DRIVETRAIN_DRAG = range(5)


def record(layout: np.dtype, **values: float) -> np.ndarray:
    """A one-record array of ``layout`` (zeros, then ``values`` by field name)."""
    unknown = set(values) - set(layout.names or ())
    if unknown:
        raise KeyError(f"not in the layout: {', '.join(sorted(unknown))}")
    rec = np.zeros(1, dtype=layout)
    for name, value in values.items():
        rec[name] = value
    return rec


def rows(layout: np.dtype, n: int) -> np.ndarray:
    """``n`` zeroed rows of ``layout``."""
    return np.zeros(n, dtype=layout)
