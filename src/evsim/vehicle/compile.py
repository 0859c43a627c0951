"""Compilation: the validated vehicle as the compiled loop reads it.

:func:`_compile` (:meth:`evsim.vehicle.Vehicle.compile`) loads the component tables
(:mod:`evsim.vehicle.components`), converts every parameter to SI and lays it out as
:data:`evsim.core.layouts.PARAMS`. This module imports no pydantic, YAML or pandas,
so the core may import it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.layouts import PARAMS, Tables, record
from ..errors import EvsimInputError
from ..physics.battery import resistance_temperature_factor
from ..physics.thermal import THERMAL_GRID_C, viscous_drag_factor, vogel_viscosity_ratio
from ..physics.transmission import motor_power_regen_w
from ..units import coastdown_si_from_lbf, radps_from_rpm
from .components import (
    EfficiencyMap,
    _cached,
    read_cell_table,
    read_efficiency_map,
    read_no_load_loss,
    read_resistance_temperature,
)

if TYPE_CHECKING:
    from .schema import Vehicle


@dataclass(frozen=True)
class CompiledVehicle:
    """Everything the compiled loop reads: the parameter record and the tables."""

    #: One record of :data:`evsim.core.layouts.PARAMS`.
    params: np.ndarray
    tables: Tables
    resistance_temperature_c: np.ndarray  # R(T) factor table: temperatures [degC]
    resistance_factor: np.ndarray  # and R(T)/R(T_ref) [-] (ones when none)

    def resistance_factor_at(self, temperature_c: np.ndarray | float) -> np.ndarray:
        """Cell resistance multiplier at a temperature (piecewise Arrhenius)."""
        if self.resistance_temperature_c.size < 2:
            return np.ones_like(np.asarray(temperature_c, dtype=np.float64))
        return resistance_temperature_factor(
            temperature_c, self.resistance_temperature_c, self.resistance_factor
        )


def scaled_map(m: EfficiencyMap, torque_scale: float, speed_scale: float) -> EfficiencyMap:
    """An efficiency map of a machine scaled from the map's own: the same efficiency at
    the same per-unit torque and speed, so torque axis times ``torque_scale``, speed axis
    times ``speed_scale`` (and every loss times their product, the power ratio;
    :mod:`evsim.vehicle.builder`)."""
    if torque_scale == 1.0 and speed_scale == 1.0:
        return m
    return EfficiencyMap(m.torque_nm * torque_scale, m.speed_radps * speed_scale, m.efficiency)


def scaled_cell(cell: np.ndarray, capacity_ratio: float) -> np.ndarray:
    """Cell table columns (``ocv_v, r0_ohm, r1_ohm, c1_f``) of a cell ``capacity_ratio``
    times as large, of the same design: same OCV, resistances over the ratio,
    capacitance times it (the RC time constant kept)."""
    if capacity_ratio == 1.0:
        return cell
    out = cell.copy()
    out[:, 1:3] /= capacity_ratio
    out[:, 3] *= capacity_ratio
    return out


def _compile(v: Vehicle) -> CompiledVehicle:
    """The vehicle as the loop reads it: every parameter under its name in
    :data:`evsim.core.layouts.PARAMS`, in SI units, and the tables. The conversions
    happen here and nowhere else."""
    b, rl, env, bat, aux = v.body, v.road_load, v.environment, v.battery, v.auxiliaries
    k_t, k_n = v.motor.map_torque_scale, v.motor.map_speed_scale
    mm = scaled_map(_cached(read_efficiency_map, v.resolve(v.motor.efficiency_map)), k_t, k_n)
    im = scaled_map(
        _cached(read_efficiency_map, v.resolve(v.motor.inverter_efficiency_map)), k_t, k_n
    )
    soc, cell = _cached(read_cell_table, v.resolve(bat.cell_table))
    if bat.cell_table_capacity_ah is not None:
        cell = scaled_cell(cell, bat.cell_capacity_ah / bat.cell_table_capacity_ah)
    nl_w, nl_loss = np.array([0.0, 1.0]), np.zeros(2)
    if v.motor.no_load_loss_table:
        nl_w, nl_loss = _cached(read_no_load_loss, v.resolve(v.motor.no_load_loss_table))
        nl_w, nl_loss = nl_w * k_n, nl_loss * (k_t * k_n)
        coast_share = rl.coastdown.drive_no_load_loss_share if rl.coastdown else 1.0
        nl_loss = nl_loss * coast_share if coast_share != 1.0 else nl_loss
    coast = rl.coastdown if rl.model == "coastdown" else None
    if coast is not None and coast.includes_drive_no_load_loss and not v.motor.no_load_loss_table:
        raise EvsimInputError(
            "road_load.coastdown.includes_drive_no_load_loss needs motor.no_load_loss_table",
            source=v.origin,
            field="motor.no_load_loss_table",
        )
    a_n, b_n, c_n = (
        coastdown_si_from_lbf(coast.a_lbf, coast.b_lbf_per_mph, coast.c_lbf_per_mph2)
        if coast is not None
        else (0.0, 0.0, 0.0)
    )
    params = record(
        PARAMS,
        mass_kg=b.mass_kg,
        rotating_inertia_factor=b.rotating_inertia_factor,
        drag_coefficient=b.drag_coefficient,
        frontal_area_m2=b.frontal_area_m2,
        adhesion_coefficient=b.adhesion_coefficient,
        wheel_radius_m=b.wheel_radius_m,
        gravity_mps2=env.gravity_mps2,
        wind_speed_mps=env.wind_speed_mps,
        rolling_base_coefficient=rl.rolling_base_coefficient,
        rolling_speed_scale_mps=rl.rolling_speed_scale_mps,
        coastdown=coast is not None,
        coastdown_a_n=a_n,
        coastdown_b_n_per_mps=b_n,
        coastdown_c_n_per_mps2=c_n,
        coastdown_air_density_kgpm3=(
            coast.reference_air_density_kgpm3 if coast is not None else 0.0
        ),
        no_load_in_road_load=coast is not None and coast.includes_drive_no_load_loss,
        gear_ratio=v.transmission.gear_ratio,
        gear_efficiency=v.transmission.efficiency,
        max_torque_nm=v.motor.max_torque_nm,
        max_power_w=v.motor.max_power_w,
        max_speed_radps=radps_from_rpm(v.motor.max_speed_rpm),
        loss_scale=v.motor.loss_scale,
        maps_share_grid=(
            np.array_equal(mm.torque_nm, im.torque_nm)
            and np.array_equal(mm.speed_radps, im.speed_radps)
        ),
        # 55 kW at the wheels is about 53 kW at the motor (section 2.2.2, eq 20)
        regen_max_power_motor_w=motor_power_regen_w(
            v.regen.max_power_at_wheels_w, v.transmission.efficiency
        ),
        regen_speed_off_kmh=v.regen.speed_off_kmh,
        regen_speed_full_kmh=v.regen.speed_full_kmh,
        regen_max_deceleration_mps2=v.regen.max_deceleration_g * env.gravity_mps2,
        regen_max_soc=v.regen.max_soc,
        p_gain=v.driver.p_gain,
        i_gain=v.driver.i_gain,
        cells_series=bat.cells_series,
        cells_parallel=bat.cells_parallel,
        cell_capacity_ah=bat.cell_capacity_ah,
        cell_voltage_min_v=bat.cell_voltage_min_v,
        cell_voltage_max_v=bat.cell_voltage_max_v,
        coulombic_efficiency=bat.coulombic_efficiency,
        dcdc_efficiency=aux.dcdc_efficiency,
        lv_battery_efficiency=aux.lv_battery_efficiency,
        base_load_w=aux.base_load_w,
        **_thermal_params(v),
    )
    rt_c, rt_f = np.zeros(1), np.ones(1)
    if bat.resistance_temperature_table:
        rt_c, rt_f = _cached(
            read_resistance_temperature, v.resolve(bat.resistance_temperature_table)
        )
        rt_f = rt_f / float(np.interp(bat.reference_temperature_c, rt_c, rt_f))
    tables = Tables(
        mm.torque_nm,
        mm.speed_radps,
        mm.efficiency,
        im.torque_nm,
        im.speed_radps,
        im.efficiency,
        nl_w,
        nl_loss,
        soc,
        *(np.ascontiguousarray(cell[:, j]) for j in range(cell.shape[1])),
        np.ascontiguousarray(np.vstack(_thermal_tables(v, rt_c, rt_f))),
    )
    return CompiledVehicle(params, tables, rt_c, rt_f)


def _thermal_params(v: Vehicle) -> dict[str, Any]:
    """The heat balances' parameters of :data:`evsim.core.layouts.PARAMS` (zeros and the
    flags off for a vehicle without them)."""
    out: dict[str, Any] = {}
    bt, dt = v.battery_thermal, v.drivetrain_thermal
    if bt is not None:
        out.update(
            pack_thermal=True,
            pack_heat_capacity_j_per_k=bt.heat_capacity_j_per_k,
            pack_ua_ambient_w_per_k=bt.ua_ambient_w_per_k,
            pack_entropic_coefficient_v_per_k=bt.entropic_coefficient_v_per_k,
            pack_heater_w=bt.heater_w,
            pack_heater_on_below_c=bt.heater_on_below_c,
            pack_heater_off_above_c=bt.heater_off_above_c,
            pack_cooler_w=bt.cooler_w,
            pack_cooler_cop=bt.cooler_cop,
            pack_cooler_on_above_c=bt.cooler_on_above_c,
            pack_cooler_off_below_c=bt.cooler_off_below_c,
        )
    if dt is not None:
        _, b_n, _ = coastdown_si_from_lbf(0.0, dt.viscous_b_lbf_per_mph, 0.0)
        out.update(
            drivetrain_thermal=True,
            drivetrain_viscous_b_n_per_mps=b_n,
            drivetrain_heat_capacity_j_per_k=dt.heat_capacity_j_per_k,
            drivetrain_ua_ambient_w_per_k=dt.ua_ambient_w_per_k,
        )
    return out


def _share(table: list[tuple[float, float]], grid: np.ndarray) -> np.ndarray:
    """A derating table on the thermal grid (1 everywhere when empty; held at its ends)."""
    if not table:
        return np.ones(grid.size)
    t = np.array([a for a, _ in table], dtype=np.float64)
    f = np.array([b for _, b in table], dtype=np.float64)
    return np.interp(grid, t, f)


def _thermal_tables(v: Vehicle, rt_c: np.ndarray, rt_f: np.ndarray) -> list[np.ndarray]:
    """The tables of the heat balances on :data:`evsim.physics.thermal.THERMAL_GRID_C`:
    cell resistance factor, charge and discharge shares, drivetrain drag factor."""
    grid = THERMAL_GRID_C
    r = resistance_temperature_factor(grid, rt_c, rt_f) if rt_c.size >= 2 else np.ones(grid.size)
    bt, dt = v.battery_thermal, v.drivetrain_thermal
    charge = _share(bt.charge_limit_by_temperature_c if bt else [], grid)
    discharge = _share(bt.discharge_limit_by_temperature_c if bt else [], grid)
    drag = np.ones(grid.size)
    if dt is not None:
        ratio = vogel_viscosity_ratio(grid, dt.reference_temperature_c, dt.vogel_b_k, dt.vogel_c_k)
        # warmer than the reference, the road load holds (the factor's floor is 1)
        drag = np.clip(viscous_drag_factor(ratio, dt.viscosity_exponent), 1.0, dt.max_drag_factor)
    return [np.ascontiguousarray(x, dtype=np.float64) for x in (grid, r, charge, discharge, drag)]
