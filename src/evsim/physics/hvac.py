"""Cabin climate control: the heating or cooling load from ambient and set point.

Not part of the paper, whose auxiliaries (eq 12, Table 3) hold a fixed 500 W air
conditioner and no heater. evsim models two thermal masses: the cabin (air,
seats and trim) and, for heating, the coolant loop that the i3's high-voltage
heater warms and that gives its heat to the cabin air through the heater core.

The cabin, heat capacity ``C_cab`` [J/K], exchanges heat with the ambient through
a conductance ``UA`` [W/K] (body and glazing conduction plus fresh-air
ventilation), gains a solar load ``Q_sun`` and the occupants' heat ``Q_occ``, and
is heated by the heater core ``Q_core`` or cooled by the air conditioner
``Q_ac`` (negative)::

    C_cab dT_cab/dt = Q_core + Q_ac + Q_sun + Q_occ - UA (T_cab - T_amb)     (H1)

The automatic climate control asks for the heat that holds the set point in
steady state plus a pull toward it with time constant ``tau``::

    Q_req = UA (T_set - T_amb) - Q_sun - Q_occ + C_cab (T_set - T_cab) / tau (H2)

Cooling (``Q_req < 0``) comes straight from the air conditioner,
``Q_ac = max(Q_req, -Q_ac,max)``. Heating goes through the coolant loop,
heat capacity ``C_loop``, held at the temperature the request needs (at most
``T_loop,max``), through a heater core of conductance ``UA_core``::

    T_loop,target = min(T_cab + Q_req / UA_core, T_loop,max)                 (H3)
    Q_core   = min(max(UA_core (T_loop - T_cab), 0), Q_req)                  (H4)
    Q_heater = min(max(Q_core + C_loop (T_loop,target - T_loop) / tau_loop, 0),
                   Q_heater,max)                                             (H5)
    C_loop dT_loop/dt = Q_heater - Q_core                                    (H6)

The electrical load on the HV battery is the heat over the coefficient of
performance (a PTC heater has COP 1) plus the blower::

    P_el = Q_heater / COP_heat + |Q_ac| / COP_cool + P_blower                (H7)

A soaked car (cabin and loop at ambient) first draws the heater's full power
while the loop and the cabin warm up, as cold-start dynamometer tests show.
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
def hvac_heat_request_w(
    setpoint_c: float,
    cabin_c: float,
    ambient_c: float,
    ua_w_per_k: float,
    solar_w: float,
    occupant_w: float,
    heat_capacity_j_per_k: float,
    tau_s: float,
) -> float:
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
    """A request of eq H2 limited to the heating and cooling capacity [W]
    (``Q_ac = max(Q_req, -Q_ac,max)`` for cooling)."""
    return min(max(request_w, -cooler_max_w), heater_max_w)


@njit(cache=True)
def hvac_electric_power_w(
    heat_w: float, heater_cop: float, cooler_cop: float, blower_w: float
) -> float:
    """Electrical load of one heat flow of the climate system, a term of eq H7 [W].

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
def cabin_temperature_step_c(
    cabin_c: float,
    ambient_c: float,
    heat_w: float,
    solar_w: float,
    occupant_w: float,
    ua_w_per_k: float,
    heat_capacity_j_per_k: float,
    dt_s: float,
) -> float:
    """Advance the cabin temperature by one step of eq H1 (explicit Euler) [degC].

    ``heat_w`` is the climate system's heat into the cabin, ``Q_core + Q_ac``.

    Stable while ``dt_s < C_cab/UA`` (several hundred seconds for a car cabin).
    """
    net = heat_w + solar_w + occupant_w - cabin_heat_loss_w(cabin_c, ambient_c, ua_w_per_k)
    return cabin_c + net * dt_s / heat_capacity_j_per_k


@njit(cache=True)
def loop_target_temperature_c(
    cabin_c: float, request_w: float, core_ua_w_per_k: float, loop_max_c: float
) -> float:
    """Coolant-loop temperature that delivers the heat request, eq H3 [degC]."""
    return min(cabin_c + request_w / core_ua_w_per_k, loop_max_c)


@njit(cache=True)
def heater_core_heat_w(
    loop_c: float, cabin_c: float, core_ua_w_per_k: float, request_w: float
) -> float:
    """Heat the heater core gives the cabin air, eq H4 [W]: what the loop can give,
    at most the request."""
    return min(max(core_ua_w_per_k * (loop_c - cabin_c), 0.0), max(request_w, 0.0))


@njit(cache=True)
def heater_power_w(
    core_heat_w: float,
    loop_c: float,
    loop_target_c: float,
    loop_heat_capacity_j_per_k: float,
    loop_tau_s: float,
    heater_max_w: float,
) -> float:
    """Heat the HV heater puts into the coolant loop, eq H5 [W]."""
    want = core_heat_w + loop_heat_capacity_j_per_k * (loop_target_c - loop_c) / loop_tau_s
    return min(max(want, 0.0), heater_max_w)


@njit(cache=True)
def hvac_power_trace_w(
    ambient_c: np.ndarray,
    on: np.ndarray,
    setpoint_c: float,
    cabin_start_c: float,
    dt_s: float,
    ua_w_per_k: float,
    heat_capacity_j_per_k: float,
    solar_w: float,
    occupant_w: float,
    tau_s: float,
    heater_max_w: float,
    heater_cop: float,
    cooler_max_w: float,
    cooler_cop: float,
    blower_w: float,
    loop_heat_capacity_j_per_k: float,
    core_ua_w_per_k: float,
    loop_max_c: float,
    loop_tau_s: float,
    power_w: np.ndarray,
    cabin_c: np.ndarray,
) -> None:
    """Electrical HVAC load and cabin temperature over a trip (eq H1-H7).

    The coolant loop starts at the cabin's temperature. Where ``on[k]`` is 0 (the
    vehicle parked and switched off) the system is off: no heat, no power, the
    cabin drifting toward ambient. Fills ``power_w[k]`` [W] and ``cabin_c[k]``
    [degC] for every step ``k`` of the ambient trace (each of the same length,
    preallocated by the caller).
    """
    t_cab = cabin_start_c
    t_loop = cabin_start_c
    for k in range(ambient_c.shape[0]):
        req = hvac_heat_request_w(
            setpoint_c,
            t_cab,
            ambient_c[k],
            ua_w_per_k,
            solar_w,
            occupant_w,
            heat_capacity_j_per_k,
            tau_s,
        )
        q_core = 0.0
        q_heater = 0.0
        q_ac = 0.0
        if on[k] < 0.5:
            power_w[k] = 0.0
            cabin_c[k] = t_cab
            t_cab = cabin_temperature_step_c(
                t_cab,
                ambient_c[k],
                0.0,
                solar_w,
                occupant_w,
                ua_w_per_k,
                heat_capacity_j_per_k,
                dt_s,
            )
            continue
        if req > 0.0:
            target = loop_target_temperature_c(t_cab, req, core_ua_w_per_k, loop_max_c)
            q_core = heater_core_heat_w(t_loop, t_cab, core_ua_w_per_k, req)
            q_heater = heater_power_w(
                q_core, t_loop, target, loop_heat_capacity_j_per_k, loop_tau_s, heater_max_w
            )
        else:
            q_ac = hvac_heat_delivered_w(req, 0.0, cooler_max_w)
        power_w[k] = (
            hvac_electric_power_w(q_heater, heater_cop, cooler_cop, 0.0)
            + hvac_electric_power_w(q_ac, heater_cop, cooler_cop, 0.0)
            + blower_w
        )
        cabin_c[k] = t_cab
        t_loop += (q_heater - q_core) * dt_s / loop_heat_capacity_j_per_k
        t_cab = cabin_temperature_step_c(
            t_cab,
            ambient_c[k],
            q_core + q_ac,
            solar_w,
            occupant_w,
            ua_w_per_k,
            heat_capacity_j_per_k,
            dt_s,
        )
