"""On-board charger: the energy drawn from the wall to put back what the battery gave.

Not part of the paper, which stops at the battery. Label procedures (EPA, WLTP,
NEDC) count the AC energy from the wall, so the charger's losses are part of the
certified consumption.
"""

from __future__ import annotations

import numpy as np


def charger_efficiency(
    ambient_c: float | np.ndarray, table_ambient_c: np.ndarray, table_efficiency: np.ndarray
) -> float | np.ndarray:
    """Battery-to-wall efficiency at an ambient temperature [-].

    Linear interpolation in a table of measured ratios, held constant beyond its
    ends (``numpy.interp``).

    Parameters
    ----------
    ambient_c : float or numpy.ndarray
        Ambient temperature during the recharge [degC].
    table_ambient_c : numpy.ndarray
        Table temperatures, strictly increasing [degC].
    table_efficiency : numpy.ndarray
        DC battery energy over AC wall energy at each table temperature [-].
    """
    out = np.interp(ambient_c, table_ambient_c, table_efficiency)
    return float(out) if np.ndim(out) == 0 else out


def wall_energy_wh(battery_energy_wh: float, efficiency: float) -> float:
    """AC energy from the wall that recharges a given DC battery energy [Wh].

    ``E_wall = max(E_bat, 0) / eta_charger``: a trip that returned more than it
    used needs no recharge.
    """
    return max(battery_energy_wh, 0.0) / efficiency
