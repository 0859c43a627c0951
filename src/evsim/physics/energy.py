"""Energy consumption accounting (section 2, eq 1-3; section 3.2, eq 29)."""

from __future__ import annotations

import numpy as np


def consumption_wh_per_km(energy_wh: float, distance_km: float) -> float:
    """Energy consumption per distance, eq 1 (and the NEDC form, eq 29): ``E/D``.

    Parameters
    ----------
    energy_wh : float
        Energy out of the battery E_bat [W h].
    distance_km : float
        Distance covered [km].

    Returns
    -------
    float
        E_cons [W h/km]; NaN for a zero distance.
    """
    if distance_km <= 0.0:
        return float("nan")
    return energy_wh / distance_km


def battery_energy_wh(battery_power_w: np.ndarray, dt_s: float) -> tuple[float, float, float]:
    """Battery energy output, eq 2: ``E_bat = (int P_b-out - int P_b-in)/3600``.

    ``P_b-out`` (eq 3) is the power drawn while it is positive, ``P_b-in`` the
    power returned while it is negative (regeneration), each integrated over a
    step held constant (the same rectangle rule as the simulation kernel).

    Parameters
    ----------
    battery_power_w : numpy.ndarray
        Battery terminal power per step, positive on discharge [W].
    dt_s : float
        Time step [s].

    Returns
    -------
    net_wh, out_wh, in_wh : float
        E_bat, the discharged and the recharged energy [W h].
    """
    p = np.asarray(battery_power_w, dtype=np.float64)
    out_wh = float(np.sum(np.where(p > 0.0, p, 0.0)) * dt_s / 3600.0)
    in_wh = float(-np.sum(np.where(p < 0.0, p, 0.0)) * dt_s / 3600.0)
    return out_wh - in_wh, out_wh, in_wh
