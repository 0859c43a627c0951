"""The simulator: prepare inputs, run the compiled kernel, wrap the result."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from . import kernel
from .cycles import Cycle, load_cycle
from .errors import EvsimInputError
from .results import Result
from .vehicle import Vehicle, load_vehicle

AuxSpec = None | str | Sequence[str]

DT_MIN_S = 0.001
"""Shortest time step accepted [s]."""
DT_MAX_S = 0.5
"""Longest time step accepted [s]: the explicit loop of the PI driver (P = 60 %/(m/s))
and the vehicle's braking authority (0.8 g) stays stable up to about 0.6 s."""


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


def simulate(
    vehicle: Vehicle | str,
    cycle: Cycle | str,
    *,
    dt_s: float = 0.1,
    aux: AuxSpec = None,
    soc_start: float | None = None,
    aux_power_w: float = 0.0,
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
        A further constant electrical load drawn directly from the HV battery [W].

    Returns
    -------
    Result
        Summary, time series, energy breakdown and audit.
    """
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
    devices = resolve_aux(v, c, aux)
    device_w = v.aux_devices_power_w(devices)
    cv = v.compile()
    t, vref, grade = c.resample(dt_s)
    aux_extra = np.full(t.size, float(aux_power_w))
    out, acc = kernel.allocate(t.size)
    mm, im = cv.motor_map, cv.inverter_map
    kernel.run(cv.params, mm.torque_nm, mm.speed_radps, mm.efficiency, im.torque_nm,
               im.speed_radps, im.efficiency, cv.cell_soc, cv.cell_table, vref, grade,
               aux_extra, device_w, float(dt_s), float(soc0), out, acc)
    return Result(vehicle=v, cycle=c, dt_s=float(dt_s), time_s=t, data=out, acc=acc,
                  aux_devices=devices, aux_device_power_w=device_w,
                  aux_power_w=float(aux_power_w))
