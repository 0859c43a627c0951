"""Single-speed transmission (section 2.2.6, eq 19-21)."""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def motor_speed_radps(vehicle_speed_mps: float, gear_ratio: float, wheel_radius_m: float) -> float:
    """Motor speed from vehicle speed through the fixed gear: ``omega_m = G*V/r_d``.

    Parameters
    ----------
    vehicle_speed_mps : float
        Vehicle speed V [m/s].
    gear_ratio : float
        G [-].
    wheel_radius_m : float
        Dynamic tyre radius r_d [m].

    Returns
    -------
    float
        Motor speed [rad/s].
    """
    return vehicle_speed_mps * gear_ratio / wheel_radius_m


@njit(cache=True)
def tractive_force_n(motor_torque_nm: float, gear_ratio: float, gear_efficiency: float,
                     wheel_radius_m: float) -> float:
    """Tractive force at the wheels, eq 21: ``F_T = T_motor*G*eta_G/r_d``.

    Parameters
    ----------
    motor_torque_nm : float
        Motor torque (motoring) [N m].
    gear_ratio : float
        G [-].
    gear_efficiency : float
        eta_G [-]; the paper assumes 0.97.
    wheel_radius_m : float
        r_d [m].

    Returns
    -------
    float
        F_T [N].
    """
    return motor_torque_nm * gear_ratio * gear_efficiency / wheel_radius_m


@njit(cache=True)
def efficiency_traction(wheel_torque_nm: float, wheel_speed_radps: float, motor_torque_nm: float,
                        motor_speed_radps: float) -> float:
    """Transmission efficiency in traction, eq 19: ``(T_w*omega_w)/(T_m*omega_m)``."""
    return (wheel_torque_nm * wheel_speed_radps) / (motor_torque_nm * motor_speed_radps)


@njit(cache=True)
def efficiency_regenerative(wheel_torque_nm: float, wheel_speed_radps: float,
                            motor_torque_nm: float, motor_speed_radps: float) -> float:
    """Transmission efficiency in regeneration, eq 20: ``(T_m*omega_m)/(T_w*omega_w)``."""
    return (motor_torque_nm * motor_speed_radps) / (wheel_torque_nm * wheel_speed_radps)
