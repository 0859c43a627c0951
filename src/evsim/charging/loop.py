"""The compiled charging loop: a time loop over small step functions, allocating nothing.

Each step, in order: the pack's state (resistance and the battery management's charge
share at its temperature, eq T1-T4 tables), the cell's Thevenin elements at its SoC
(eq 13-14), the loads on the HV bus while plugged in (base load and the cabin's climate
control, pack heater and cooler by their thermostats), the supply (the on-board
charger's output at its grid limit, or the station's limit), the car's own limit (its
DC curve against SoC, times the temperature share), the charge current (the smallest
of: what the power left for the battery drives, eq 17; the voltage ceiling, eq C1; the
SoC target, eq 18), the grid power that delivers it (the charger's loss against its
output, eq C2), and the state carried on (RC pair eq 14, SoC eq 18 with the charge
efficiency, pack heat eq T1-T3).
"""

from __future__ import annotations

import math

import numpy as np

from ..core.layouts import PACK_CHARGE, PACK_RESISTANCE, THERMAL_GRID
from ..core.tables import find_interval, interp1, interp_at
from ..jit.decorators import compiled, compiled_loop
from ..physics.battery import (
    cell_current_from_power_a,
    effective_current_a,
    polarisation_voltage_step_v,
    soc_step,
    terminal_voltage_v,
)
from ..physics.charger import (
    charge_current_to_soc_a,
    cv_limited_charge_current_a,
    stored_step_energy_wh,
)
from ..physics.thermal import (
    irreversible_heat_w,
    lumped_temperature_step_c,
    reversible_heat_w,
    thermostat,
)
from .layouts import (
    CH_BATTERY,
    CH_CURRENT,
    CH_HEATER,
    CH_SOC,
    CH_TEMP,
    CH_TIME,
    CH_VOLTAGE,
    CH_WALL,
    STOP_DURATION,
    STOP_ENERGY,
    STOP_STALLED,
    STOP_TAPER,
    STOP_TARGET,
)


@compiled
def pack_factors(s, thermal: np.ndarray, pack_temp_c: float) -> tuple[float, float]:
    """Cell resistance factor and the charge share the battery management allows at the
    pack's temperature (held at its start without a pack heat balance)."""
    i, w = find_interval(thermal[THERMAL_GRID], pack_temp_c)
    return interp_at(thermal[PACK_RESISTANCE], i, w), interp_at(thermal[PACK_CHARGE], i, w)


@compiled
def bus_loads_w(
    s, pack_temp_c: float, heater_on: bool, cooler_on: bool
) -> tuple[float, float, bool, bool]:
    """Pack heater and cooler by their thermostats (eq T4): their electric draw [W], the
    net heat they put into the pack [W] (the heater's, less what the cooler takes), and
    their new states."""
    heater_on = s.heater_w > 0.0 and thermostat(
        heater_on, pack_temp_c, s.heater_on_below_c, s.heater_off_above_c
    )
    cooler_on = s.cooler_w > 0.0 and thermostat(
        cooler_on, pack_temp_c, s.cooler_on_above_c, s.cooler_off_below_c
    )
    heater_w = s.heater_w if heater_on else 0.0
    cooled_w = s.cooler_w if cooler_on else 0.0
    return heater_w + cooled_w / s.cooler_cop, heater_w - cooled_w, heater_on, cooler_on


@compiled
def car_limit_w(s, curve_soc: np.ndarray, curve_w: np.ndarray, soc: float, share: float) -> float:
    """The battery power the car accepts [W]: its DC curve at the SoC (no limit without
    one) times the battery management's share at the pack temperature."""
    if s.dc_curve:
        return interp1(curve_soc, curve_w, soc) * share
    return math.inf


@compiled
def charge_current_a(
    s,
    soc: float,
    ocv_v: float,
    v1_v: float,
    r0_ohm: float,
    r1_ohm: float,
    decay: float,
    battery_w: float,
    share: float,
) -> tuple[float, bool]:
    """The cell's charge current (<= 0) and whether the voltage ceiling set it: the
    smallest of the power-driven current (eq 17 with a negative power), the CC-CV limit
    (eq C1; times the temperature share for a car without a DC curve, whose share then
    applies to the voltage-limited current) and the current that meets the SoC target."""
    n = s.cells_series * s.cells_parallel
    i_power = cell_current_from_power_a(ocv_v - v1_v, r0_ohm, -max(battery_w, 0.0) / n)
    i_cv = cv_limited_charge_current_a(ocv_v, v1_v, r0_ohm, r1_ohm, decay, s.cell_voltage_max_v)
    if not s.dc_curve:
        i_cv *= share
    i_soc = charge_current_to_soc_a(
        soc, s.soc_target, s.cell_capacity_ah, s.coulombic_efficiency, s.dt_s
    )
    i = max(i_power, i_cv, i_soc, -1e9)
    return min(i, 0.0), i == i_cv and i_cv > i_power


@compiled
def grid_power_w(s, loss_dc_w: np.ndarray, loss_w: np.ndarray, dc_w: float) -> float:
    """Power drawn from the supply for a DC power on the car's HV bus [W]: through the
    on-board charger, plus its loss at that output (eq C2); DC, the power itself."""
    if s.ac and dc_w > 0.0:
        return dc_w + interp1(loss_dc_w, loss_w, dc_w) * s.charger_loss_factor
    return dc_w


@compiled_loop
def charge_loop(
    s,
    cell_soc: np.ndarray,
    cell_ocv_v: np.ndarray,
    cell_r0_ohm: np.ndarray,
    cell_r1_ohm: np.ndarray,
    cell_c1_f: np.ndarray,
    thermal: np.ndarray,
    loss_dc_w: np.ndarray,
    loss_w: np.ndarray,
    curve_soc: np.ndarray,
    curve_w: np.ndarray,
    cabin_w: np.ndarray,
    out: np.ndarray,
    tot,
) -> None:
    """Run a session: ``s`` one record of :data:`~evsim.charging.layouts.SESSION`,
    ``cabin_w`` the cabin's climate-control draw per step [W] (its last value held on;
    one 0 without one), ``out`` the per-step record (rows of
    :data:`~evsim.charging.layouts.CHANNELS`; one row, overwritten, when only the totals
    are wanted), ``tot`` one record of :data:`~evsim.charging.layouts.TOTALS`, filled
    in."""
    s = s[0]
    tot = tot[0]
    dt = s.dt_s
    n = s.cells_series * s.cells_parallel
    keep = out.shape[0] > 1
    soc, v1, temp = s.soc_start, 0.0, s.pack_start_c
    heater_on, cooler_on = False, False
    tot.time_to_mark_s = 0.0 if s.soc_start >= s.soc_mark else -1.0
    tot.stop = STOP_DURATION
    k = 0
    while k < s.max_steps:
        if soc >= s.soc_target - 1e-12:
            tot.stop = STOP_TARGET
            break
        if s.energy_target_wh > 0.0 and tot.battery_in_wh >= s.energy_target_wh:
            tot.stop = STOP_ENERGY
            break
        rf, share = pack_factors(s, thermal, temp)
        j, w = find_interval(cell_soc, soc)
        ocv = interp_at(cell_ocv_v, j, w)
        r0 = interp_at(cell_r0_ohm, j, w) * rf
        r1 = interp_at(cell_r1_ohm, j, w) * rf
        c1 = interp_at(cell_c1_f, j, w)
        decay = math.exp(-dt / (r1 * c1))
        thermal_w, pack_heat_w, heater_on, cooler_on = bus_loads_w(s, temp, heater_on, cooler_on)
        cabin = cabin_w[min(k, cabin_w.shape[0] - 1)]
        loads_w = s.base_load_w + cabin + thermal_w
        want_w = min(s.supply_dc_w - loads_w, car_limit_w(s, curve_soc, curve_w, soc, share))
        i, on_ceiling = charge_current_a(s, soc, ocv, v1, r0, r1, decay, want_w, share)
        v_cell = terminal_voltage_v(ocv, r0, i, v1)
        battery_w = -v_cell * i * n
        dc_w = battery_w + loads_w
        grid_w = grid_power_w(s, loss_dc_w, loss_w, dc_w)
        i_eff = effective_current_a(i, s.coulombic_efficiency)
        soc_next = soc_step(soc, i_eff, s.cell_capacity_ah, dt)
        ocv_next = interp1(cell_soc, cell_ocv_v, soc_next)
        stored_wh = stored_step_energy_wh(soc, soc_next, ocv, ocv_next, s.cell_capacity_ah, n)
        if keep:
            row = out[k]
            row[CH_TIME] = k * dt
            row[CH_SOC] = soc
            row[CH_TEMP] = temp
            row[CH_WALL] = grid_w
            row[CH_BATTERY] = battery_w
            row[CH_VOLTAGE] = v_cell
            row[CH_CURRENT] = i * s.cells_parallel
            row[CH_HEATER] = thermal_w
        h = dt / 3600.0
        tot.wall_wh += grid_w * h
        tot.charger_loss_wh += (grid_w - dc_w) * h
        tot.battery_in_wh += battery_w * h
        tot.stored_wh += stored_wh
        tot.battery_loss_wh += battery_w * h - stored_wh
        tot.base_load_wh += (s.base_load_w + cabin) * h
        tot.cabin_wh += cabin * h
        tot.heater_wh += thermal_w * h
        tot.peak_wall_w = max(tot.peak_wall_w, grid_w)
        if tot.time_to_mark_s < 0.0 and soc_next >= s.soc_mark:
            tot.time_to_mark_s = (k + (s.soc_mark - soc) / (soc_next - soc)) * dt
        if s.pack_thermal:
            heat_w = irreversible_heat_w(-stored_wh / h, -battery_w) + pack_heat_w
            heat_w += reversible_heat_w(
                i * s.cells_parallel, temp, s.pack_entropic_coefficient_v_per_k, s.cells_series
            )
            temp = lumped_temperature_step_c(
                temp,
                heat_w,
                s.ambient_c,
                s.pack_ua_ambient_w_per_k,
                s.pack_heat_capacity_j_per_k,
                dt,
            )
        v1 = polarisation_voltage_step_v(v1, i, r1, c1, dt)
        soc = soc_next
        k += 1
        if on_ceiling and -i < s.cutoff_current_a:
            tot.stop = STOP_TAPER
            break
        if battery_w <= 1e-9 and thermal_w <= 0.0:
            tot.stop = STOP_STALLED
            break
    tot.steps = k
    tot.time_s = k * dt
    tot.soc_end = soc
    tot.pack_temp_end_c = temp
