"""Cabin climate control: the heating or cooling load from ambient and set point.

Not part of the paper, whose auxiliaries (eq 12, Table 3) hold a fixed 500 W air
conditioner and no heater. evsim models the cabin as one lumped thermal mass
``C_cab`` [J/K] that exchanges heat with the ambient through a conductance ``UA``
[W/K] (body and glazing conduction plus fresh-air ventilation), gains a solar
load ``Q_sun`` and the occupants' heat ``Q_occ``, and is heated or cooled by the
climate system ``Q_hvac``::

    C_cab dT_cab/dt = Q_hvac + Q_sun + Q_occ - UA (T_cab - T_amb)          (H1)

The automatic climate control asks for the heat that holds the set point in
steady state plus a pull toward it with time constant ``tau``::

    Q_req = UA (T_set - T_amb) - Q_sun - Q_occ + C_cab (T_set - T_cab) / tau (H2)

limited to the heater's and the air conditioner's thermal capacity. The
electrical load on the HV battery is the heat over the coefficient of
performance (a PTC heater has COP 1) plus the blower::

    P_hvac = Q_hvac / COP_heat        (Q_hvac > 0)
    P_hvac = -Q_hvac / COP_cool       (Q_hvac < 0)                          (H3)
    P_el   = P_hvac + P_blower

A cabin that starts at ambient (a soaked car) first draws the heater's full
power for several minutes, as measured on cold-start dynamometer tests.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def cabin_heat_loss_w(cabin_c: float, ambient_c: float, ua_w_per_k: float) -> float:
    """Heat flowing from the cabin to the ambient, the last term of eq H1 [W].

    ``Q_loss = UA (T_cab - T_amb)``; negative when the ambient is warmer.
    """
    return ua_w_per_k * (cabin_c - ambient_c)


@njit(cache=True)
def hvac_heat_request_w(setpoint_c: float, cabin_c: float, ambient_c: float,
                        ua_w_per_k: float, solar_w: float, occupant_w: float,
                        heat_capacity_j_per_k: float, tau_s: float) -> float:
    """Heat the climate control asks for, eq H2 [W] (positive = heating, negative = cooling).

    Parameters
    ----------
    setpoint_c, cabin_c, ambient_c : float
        Set point, cabin and ambient temperatures [degC].
    ua_w_per_k : float
        Cabin-to-ambient conductance [W/K].
    solar_w, occupant_w : float
        Solar and occupant heat gains [W].
    heat_capacity_j_per_k : float
        Lumped cabin heat capacity [J/K].
    tau_s : float
        Time constant of the pull toward the set point [s].
    """
    steady = ua_w_per_k * (setpoint_c - ambient_c) - solar_w - occupant_w
    return steady + heat_capacity_j_per_k * (setpoint_c - cabin_c) / tau_s


@njit(cache=True)
def hvac_heat_delivered_w(request_w: float, heater_max_w: float, cooler_max_w: float) -> float:
    """The request of eq H2 limited to the heater's and air conditioner's capacity [W]."""
    return min(max(request_w, -cooler_max_w), heater_max_w)


@njit(cache=True)
def hvac_electric_power_w(heat_w: float, heater_cop: float, cooler_cop: float,
                          blower_w: float) -> float:
    """Electrical load of the climate system, eq H3 [W].

    Parameters
    ----------
    heat_w : float
        Heat delivered to the cabin, positive heating, negative cooling [W].
    heater_cop, cooler_cop : float
        Coefficients of performance of heating and cooling [-].
    blower_w : float
        Blower power, as drawn from the HV battery [W].
    """
    if heat_w >= 0.0:
        return heat_w / heater_cop + blower_w
    return -heat_w / cooler_cop + blower_w


@njit(cache=True)
def cabin_temperature_step_c(cabin_c: float, ambient_c: float, heat_w: float,
                             solar_w: float, occupant_w: float, ua_w_per_k: float,
                             heat_capacity_j_per_k: float, dt_s: float) -> float:
    """Advance the cabin temperature by one step of eq H1 (explicit Euler) [degC].

    Stable while ``dt_s < C_cab/UA`` (several hundred seconds for a car cabin).
    """
    net = heat_w + solar_w + occupant_w - cabin_heat_loss_w(cabin_c, ambient_c, ua_w_per_k)
    return cabin_c + net * dt_s / heat_capacity_j_per_k


@njit(cache=True)
def hvac_power_trace_w(ambient_c: np.ndarray, setpoint_c: float, cabin_start_c: float,
                       dt_s: float, ua_w_per_k: float, heat_capacity_j_per_k: float,
                       solar_w: float, occupant_w: float, tau_s: float, heater_max_w: float,
                       heater_cop: float, cooler_max_w: float, cooler_cop: float,
                       blower_w: float, power_w: np.ndarray, cabin_c: np.ndarray) -> None:
    """Electrical HVAC load and cabin temperature over a trip (eq H1-H3).

    Fills ``power_w[k]`` [W] and ``cabin_c[k]`` [degC] for every step ``k`` of the
    ambient trace (each of the same length, preallocated by the caller).
    """
    t_cab = cabin_start_c
    for k in range(ambient_c.shape[0]):
        req = hvac_heat_request_w(setpoint_c, t_cab, ambient_c[k], ua_w_per_k, solar_w,
                                  occupant_w, heat_capacity_j_per_k, tau_s)
        q = hvac_heat_delivered_w(req, heater_max_w, cooler_max_w)
        power_w[k] = hvac_electric_power_w(q, heater_cop, cooler_cop, blower_w)
        cabin_c[k] = t_cab
        t_cab = cabin_temperature_step_c(t_cab, ambient_c[k], q, solar_w, occupant_w,
                                         ua_w_per_k, heat_capacity_j_per_k, dt_s)
