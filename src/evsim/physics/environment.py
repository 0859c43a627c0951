"""Ambient air: pressure with altitude and density with temperature.

Not part of the paper, which takes the air density as a constant. evsim uses it
when an ambient temperature is known (a measured trip, ``--ambient-c``), so that
aerodynamic drag follows the air the car drives through.
"""

from __future__ import annotations

import numpy as np

from ..units import ZERO_C_K

#: Specific gas constant of dry air [J/(kg K)] (ISO 2533).
R_DRY_AIR_J_PER_KG_K = 287.05
#: Sea-level standard pressure [Pa] (ISO 2533).
P_SEA_LEVEL_PA = 101_325.0
KELVIN_OFFSET = ZERO_C_K


def barometric_pressure_pa(altitude_m: float | np.ndarray) -> float | np.ndarray:
    """Static air pressure at an altitude, ISO 2533 standard atmosphere (troposphere).

    ``p = p0 * (1 - 2.25577e-5 * h)^5.25588``, with ``p0`` = 101 325 Pa and the
    altitude ``h`` [m] above sea level (valid below 11 km).

    Parameters
    ----------
    altitude_m : float or numpy.ndarray
        Altitude above sea level [m].

    Returns
    -------
    float
        Pressure [Pa].
    """
    return P_SEA_LEVEL_PA * (1.0 - 2.25577e-5 * altitude_m) ** 5.25588


def air_density_kgpm3(
    ambient_c: float | np.ndarray, pressure_pa: float | np.ndarray
) -> float | np.ndarray:
    """Density of dry air by the ideal gas law: ``rho = p / (R_air * T)``.

    Parameters
    ----------
    ambient_c : float or numpy.ndarray
        Air temperature [degC].
    pressure_pa : float or numpy.ndarray
        Static pressure [Pa].

    Returns
    -------
    float
        Density [kg/m^3]; 1.204 at 20 degC and 101 325 Pa, 1.377 at -17 degC.
    """
    return pressure_pa / (R_DRY_AIR_J_PER_KG_K * (ambient_c + KELVIN_OFFSET))
