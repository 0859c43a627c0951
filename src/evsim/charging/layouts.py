"""Named layouts of what the charging loop reads and writes (numpy structured dtypes,
read by field name in the compiled loop, as :mod:`evsim.core.layouts`)."""

from __future__ import annotations

import numpy as np


def _layout(*names: str, flags: tuple[str, ...] = ()) -> np.dtype:
    return np.dtype([(n, np.float64) for n in names] + [(f, np.bool_) for f in flags])


SESSION = _layout(
    # the run
    "dt_s",
    "max_steps",
    "soc_start",
    "soc_target",  # stop once the SoC is up to this
    "energy_target_wh",  # ... or this much has gone into the battery (<= 0: no such stop)
    "ambient_c",
    "pack_start_c",
    # the supply: the DC power it can give the car's HV bus [W] (AC: the charger's output
    # at its grid limit; DC: the station's limit)
    "supply_dc_w",
    "charger_loss_factor",  # eq C2 at the ambient [-]
    # the cells (eq 13-18)
    "cells_series",
    "cells_parallel",
    "cell_capacity_ah",
    "cell_voltage_max_v",
    "coulombic_efficiency",  # charge side
    "cutoff_current_a",  # a cell's current that ends the constant-voltage phase [A]
    # loads while plugged in and the pack heat balance (eq T1-T4)
    "base_load_w",
    "heater_w",
    "heater_on_below_c",
    "heater_off_above_c",
    "cooler_w",
    "cooler_cop",
    "cooler_on_above_c",
    "cooler_off_below_c",
    "pack_heat_capacity_j_per_k",
    "pack_ua_ambient_w_per_k",
    "pack_entropic_coefficient_v_per_k",  # dU_OC/dT of a cell, the reversible heat (eq T3)
    "soc_mark",  # the SoC whose time is reported (time_to_80_pct_s) [-]
    flags=(
        "ac",  # through the on-board charger (its loss table), else DC
        "dc_curve",  # the car has a DC charge curve (tables.curve_*)
        "pack_thermal",  # the pack heat balance runs
    ),
)
"""The session's parameters, one record."""

TOTALS = _layout(
    "steps",
    "time_s",
    "soc_end",
    "pack_temp_end_c",
    "wall_wh",
    "charger_loss_wh",
    "battery_in_wh",
    "stored_wh",
    "battery_loss_wh",
    "base_load_wh",  # the car's own draw, the cabin's climate control in it
    "cabin_wh",  # the cabin's climate control alone, electric
    "heater_wh",  # pack heater and cooler, electric
    "peak_wall_w",
    "time_to_mark_s",  # -1: not reached (or started above it)
    "stop",  # a STOP_* code
)
"""What the session sums up, one record."""

#: Why a session ended.
STOP_TARGET, STOP_DURATION, STOP_ENERGY, STOP_TAPER, STOP_STALLED = range(5)
STOP_NAMES = ("soc reached", "duration", "energy added", "charge current tapered off", "stalled")

CHANNELS = (
    "time_s",
    "soc",
    "pack_temp_c",
    "wall_power_w",
    "battery_power_w",
    "cell_voltage_v",
    "pack_current_a",
    "heater_power_w",
)
"""The columns of the session's record (one row a step, at the step's start)."""
(
    CH_TIME,
    CH_SOC,
    CH_TEMP,
    CH_WALL,
    CH_BATTERY,
    CH_VOLTAGE,
    CH_CURRENT,
    CH_HEATER,
) = range(len(CHANNELS))
