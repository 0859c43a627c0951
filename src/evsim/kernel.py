"""The forward simulation kernel: one compiled loop composing the physics blocks.

The loop follows the paper's Figure 1 at every time step:

1. drive cycle -> **driver** (PI, eq 6) -> accelerator / brake commands;
2. **electric machine** torque demand (eq 11) from the torque envelope, and the
   **braking strategy** (eq 4-5, 7-10, Figure 6): series split of the brake
   command between regeneration and friction;
3. **transmission** (eq 21): tractive force at the wheels;
4. **longitudinal dynamics** (eq 23-26, 28, or coast-down): acceleration and the
   new speed;
5. electrical side: machine + inverter efficiency maps, **auxiliaries** (eq 12),
   and the **battery** (eq 13-18): current, voltage, RC state, SoC. Battery
   power limits at the cut-off voltages cut traction or regeneration back.

Nothing is allocated per step: the caller passes preallocated output arrays.
Power terms use the mean speed over the step, ``(v_k + v_k+1)/2``, so that the
integrated energy terms add up exactly to the change of kinetic energy and the
energy audit closes to round-off.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .physics.auxiliaries import aux_power_demand_w
from .physics.battery import (
    cell_current_from_power_a,
    cell_power_limits_w,
    charge_limited_currents_a,
    effective_current_a,
    pack_current_a,
    pack_voltage_v,
    polarisation_voltage_step_v,
    soc_step,
    terminal_power_w,
    terminal_voltage_v,
)
from .physics.braking import (
    available_regen_command,
    brake_force_n,
    max_braking_force_n,
    regen_deceleration_factor,
    regen_motor_torque_nm,
    regen_soc_factor,
    regen_speed_factor,
    regen_torque_limit_nm,
    series_brake_split,
)
from .physics.driver import pi_driver_step, split_pedal_commands
from .physics.dynamics import (
    aerodynamic_drag_n,
    coastdown_force_n,
    grade_angle_rad,
    grade_resistance_n,
    rolling_resistance_coefficient,
    rolling_resistance_n,
)
from .physics.machine import (
    electrical_power_w,
    load_dependent_electrical_power_w,
    motor_torque_demand_nm,
    rpm_from_radps,
    torque_envelope_nm,
)
from .physics.transmission import motor_speed_radps, tractive_force_n
from .tables import find_interval, interp1, interp1_col, interp2
from .vehicle import (
    P_AREA,
    P_BASE_AUX,
    P_CAP,
    P_CD,
    P_CD_A,
    P_CD_B,
    P_CD_C,
    P_CD_RHO,
    P_COAST,
    P_CRR0,
    P_CRR_VS,
    P_DELTA,
    P_ETA_12V,
    P_ETA_COUL,
    P_ETA_DCDC,
    P_ETA_G,
    P_G,
    P_GEAR,
    P_KI,
    P_KP,
    P_LOSS_SCALE,
    P_MASS,
    P_NOLOAD,
    P_NP,
    P_NS,
    P_PHI,
    P_PMAX,
    P_REGEN_DECEL,
    P_REGEN_PMAX_MOTOR,
    P_REGEN_SOC,
    P_REGEN_U1,
    P_REGEN_U2,
    P_RWHEEL,
    P_TMAX,
    P_VMAX,
    P_VMIN,
    P_WIND,
    P_WMAX,
)

# Output channels (columns of the ``out`` array), one row per time step.
CHANNELS = (
    "speed_ref_mps", "speed_mps", "accel_mps2", "driver_command_pct", "accel_cmd",
    "brake_cmd", "regen_brake_cmd", "friction_brake_cmd", "motor_torque_nm", "motor_speed_rpm",
    "motor_mech_power_w", "motor_elec_power_w", "aux_power_w", "battery_power_w",
    "battery_voltage_v", "battery_current_a", "soc", "tractive_force_n", "regen_force_n",
    "friction_force_n", "aero_force_n", "rolling_force_n", "grade_force_n", "grade_pct",
)
(C_VREF, C_V, C_ACC, C_CMD, C_DA, C_DB, C_DBR, C_DBF, C_TQ, C_RPM, C_PMECH, C_PEL, C_PAUX,
 C_PBAT, C_VBAT, C_IBAT, C_SOC, C_FT, C_FREG, C_FFRIC, C_FAERO, C_FROLL, C_FGRADE,
 C_GRADE) = range(len(CHANNELS))
N_CHANNELS = len(CHANNELS)

# Energy accumulators [J], the ``acc`` array.
ACCUMULATORS = (
    "aero", "rolling", "grade", "inertia", "friction_brakes", "motor_inverter_losses",
    "transmission_losses", "battery_losses", "auxiliaries", "traction", "regen",
    "battery_out", "battery_in", "distance_m", "regen_wheel", "released_kinetic_potential",
    "chemical",
)
(A_AERO, A_ROLL, A_GRADE, A_INERTIA, A_FRIC, A_MLOSS, A_TLOSS, A_BLOSS, A_AUX, A_TRAC, A_REGEN,
 A_BOUT, A_BIN, A_DIST, A_REGEN_WHEEL, A_RELEASED, A_CHEM) = range(len(ACCUMULATORS))
N_ACC = len(ACCUMULATORS)

# Per-step inputs (columns of the ``inputs`` array).
INPUTS = ("speed_ref_mps", "grade_pct", "aux_extra_w", "air_density_kgpm3",
          "resistance_factor", "rolling_factor", "vehicle_on")
I_VREF, I_GRADE, I_AUX, I_RHO, I_RFAC, I_ROLL, I_ON = range(len(INPUTS))
N_INPUTS = len(INPUTS)

# Stop conditions (the ``stop`` array), for runs to depletion. A value <= 0 turns one off.
STOPS = ("soc_min", "trace_tolerance_mps", "trace_time_s")
S_SOC_MIN, S_TRACE_TOL, S_TRACE_TIME = range(len(STOPS))
#: Why a run ended (the second value :func:`run` returns).
STOP_REASONS = ("end_of_schedule", "soc_min", "cannot_follow_trace")
STOP_END, STOP_SOC, STOP_TRACE = range(len(STOP_REASONS))


@njit(cache=True)
def _map_efficiency(mm_t: np.ndarray, mm_w: np.ndarray, mm_eta: np.ndarray, im_t: np.ndarray,
                    im_w: np.ndarray, im_eta: np.ndarray, torque_nm: float,
                    speed_radps: float) -> float:
    """Combined machine x inverter efficiency at an operating point (Figure 2A-B)."""
    return (interp2(mm_t, mm_w, mm_eta, torque_nm, speed_radps)
            * interp2(im_t, im_w, im_eta, torque_nm, speed_radps))


@njit(cache=True)
def _drive_power_w(mech_w: float, eta: float, speed_radps: float, no_load: bool,
                   nl_w: np.ndarray, nl_loss: np.ndarray, loss_scale: float) -> float:
    """DC power of the drive: the full map loss, or only the part above the no-load
    loss when the road load already holds that (coast-down road load); the loss
    times ``loss_scale`` (1 unless calibrated)."""
    if no_load:
        p_el = load_dependent_electrical_power_w(mech_w, eta,
                                                 interp1(nl_w, nl_loss, abs(speed_radps)))
    else:
        p_el = electrical_power_w(mech_w, eta)
    return mech_w + loss_scale * (p_el - mech_w)


@njit(cache=True)
def _regen_to_friction(f_regen: float, f_fric: float, p_el: float, p_allowed_w: float,
                       wheel_radius_m: float, gear: float, eta_g: float
                       ) -> tuple[float, float, float]:
    """Scale regeneration so that its DC power (``p_el`` < 0) comes to ``p_allowed_w``;
    the friction brake takes the force shed. Returns the new regen and friction forces
    [N] and the motor torque [N m]."""
    scale = min(max(p_allowed_w / p_el, 0.0), 1.0)
    moved = f_regen * (1.0 - scale)
    f_regen -= moved
    return f_regen, f_fric + moved, -regen_motor_torque_nm(f_regen, wheel_radius_m, gear,
                                                            eta_g)


@njit(cache=True, nogil=True)
def run(p: np.ndarray, mm_t: np.ndarray, mm_w: np.ndarray, mm_eta: np.ndarray,
        im_t: np.ndarray, im_w: np.ndarray, im_eta: np.ndarray, nl_w: np.ndarray,
        nl_loss: np.ndarray, cell_soc: np.ndarray, cell_tab: np.ndarray,
        inputs: np.ndarray, aux_device_w: float, dt_s: float, soc_start: float,
        stop: np.ndarray, out: np.ndarray, acc: np.ndarray) -> tuple[int, int]:
    """Simulate the schedule; fill ``out[n, N_CHANNELS]`` and ``acc[N_ACC]``.

    Parameters
    ----------
    p : numpy.ndarray
        Vehicle parameters, indexed by the ``P_*`` constants of :mod:`evsim.vehicle`.
    mm_t, mm_w, mm_eta : numpy.ndarray
        Machine efficiency map: torque grid [N m], speed grid [rad/s], efficiency [-].
    im_t, im_w, im_eta : numpy.ndarray
        Inverter efficiency map, the same layout.
    nl_w, nl_loss : numpy.ndarray
        Drive no-load loss table: speed grid [rad/s], loss [W] (used when
        ``p[P_NOLOAD]`` is set: the coast-down road load already holds it).
    cell_soc, cell_tab : numpy.ndarray
        Cell table: SoC grid [-] and columns OCV [V], R0 [ohm], R1 [ohm], C1 [F].
    inputs : numpy.ndarray
        Per-step inputs, ``inputs[k, I_*]`` (:data:`INPUTS`): reference speed [m/s],
        grade [%], extra HV load [W], air density [kg/m^3], the cell
        resistance factor for the temperature [-], the rolling-resistance
        factor for the temperature [-] and 1 while the vehicle is on, 0 while it
        is parked and switched off (no base load, no Table 3 devices).
    aux_device_w : float
        Power of the switched-on devices of Table 3, P_Ac of eq 12 [W].
    dt_s, soc_start : float
        Time step [s] and initial SoC [-].
    stop : numpy.ndarray
        Stop conditions (:data:`STOPS`; :func:`no_stop` for none): the run ends
        early once the SoC is down to ``stop[S_SOC_MIN]``, or once the battery's
        power limit has kept the car more than ``stop[S_TRACE_TOL]`` [m/s] below
        the schedule for ``stop[S_TRACE_TIME]`` [s] on end.
    out, acc : numpy.ndarray
        Preallocated outputs (:func:`allocate`).

    Returns
    -------
    n_used, reason : int
        Rows of ``out`` filled, and why the run ended (:data:`STOP_REASONS`).

    Row k of ``out`` holds the state at the start of step k and the step's
    powers and forces (the last row filled: the final state, zero power).
    """
    n = inputs.shape[0]
    mass = p[P_MASS]
    g = p[P_G]
    delta_m = p[P_DELTA] * mass
    r = p[P_RWHEEL]
    gear = p[P_GEAR]
    eta_g = p[P_ETA_G]
    n_cells = p[P_NS] * p[P_NP]
    x_bmax = max_braking_force_n(mass, p[P_PHI], g)
    aux_dev_hv_w = aux_power_demand_w(aux_device_w, p[P_ETA_DCDC], p[P_ETA_12V])
    no_load = p[P_NOLOAD] > 0.5
    loss_scale = p[P_LOSS_SCALE]
    soc_stop = stop[S_SOC_MIN]
    trace_tol = stop[S_TRACE_TOL]
    trace_time = stop[S_TRACE_TIME] if trace_tol > 0.0 else 0.0
    lag_s = 0.0
    reason = STOP_END
    n_used = n

    for j in range(N_ACC):
        acc[j] = 0.0
    v = inputs[0, I_VREF]
    integ = 0.0
    soc = soc_start
    v1 = 0.0

    for k in range(n):
        # ---- cell state at the start of the step (eq 13-17 inputs)
        i_s, w_s = find_interval(cell_soc, soc)
        ocv = interp1_col(cell_soc, cell_tab, i_s, w_s, 0)
        r0 = interp1_col(cell_soc, cell_tab, i_s, w_s, 1) * inputs[k, I_RFAC]
        r1 = interp1_col(cell_soc, cell_tab, i_s, w_s, 2) * inputs[k, I_RFAC]
        c1 = interp1_col(cell_soc, cell_tab, i_s, w_s, 3)
        src_v = ocv - v1
        row = out[k]
        for j in range(N_CHANNELS):
            row[j] = 0.0
        row[C_VREF] = inputs[k, I_VREF]
        row[C_V] = v
        row[C_SOC] = soc
        row[C_GRADE] = inputs[k, I_GRADE]
        if soc_stop > 0.0 and soc <= soc_stop:
            reason = STOP_SOC
        elif trace_time > 0.0 and lag_s >= trace_time:
            reason = STOP_TRACE
        if k == n - 1 or reason != STOP_END:
            row[C_VBAT] = pack_voltage_v(terminal_voltage_v(ocv, r0, 0.0, v1), p[P_NS])
            n_used = k + 1
            break

        # ---- driver (eq 6): aim at the schedule's next point
        err = inputs[k + 1, I_VREF] - v
        cmd, integ = pi_driver_step(err, integ, p[P_KP], p[P_KI], dt_s)
        d_a, d_b = split_pedal_commands(cmd)

        # ---- electric machine torque (eq 11) and braking strategy (eq 4-10)
        w_m = motor_speed_radps(v, gear, r)
        t_env = torque_envelope_nm(w_m, p[P_TMAX], p[P_PMAX], p[P_WMAX])
        torque = motor_torque_demand_nm(t_env, d_a)
        d_b_regen = 0.0
        d_b_fric = 0.0
        if d_b > 0.0:
            t_lim = regen_torque_limit_nm(w_m, p[P_REGEN_PMAX_MOTOR], t_env)
            em_avail = available_regen_command(t_lim, gear, eta_g, r, x_bmax)
            em_avail *= regen_speed_factor(v * 3.6, p[P_REGEN_U1], p[P_REGEN_U2])
            em_avail *= regen_deceleration_factor(x_bmax * d_b / mass, p[P_REGEN_DECEL])
            em_avail *= regen_soc_factor(soc, p[P_REGEN_SOC])
            d_b_regen, d_b_fric = series_brake_split(d_b, em_avail)
        f_regen = brake_force_n(x_bmax, d_b_regen)
        f_fric = brake_force_n(x_bmax, d_b_fric)
        if f_regen > 0.0:
            torque = -regen_motor_torque_nm(f_regen, r, gear, eta_g)

        # ---- electrical demand, limited by the battery's cut-off voltages
        eta_mi = 1.0
        if torque != 0.0:
            eta_mi = _map_efficiency(mm_t, mm_w, mm_eta, im_t, im_w, im_eta, torque, w_m)
        p_aux = (aux_dev_hv_w + p[P_BASE_AUX]) * inputs[k, I_ON] + inputs[k, I_AUX]
        p_max_c, p_min_c = cell_power_limits_w(src_v, r0, p[P_VMIN], p[P_VMAX])
        # Charge left in the cell bounds the current too, so SoC stays within 0..1.
        i_hi, i_lo = charge_limited_currents_a(soc, p[P_CAP], p[P_ETA_COUL], dt_s)
        p_max = min(p_max_c, terminal_power_w(src_v, r0, i_hi)) * n_cells
        p_min = max(p_min_c, terminal_power_w(src_v, r0, i_lo)) * n_cells
        if p_aux > p_max:
            p_aux = max(p_max, 0.0)  # an empty pack cannot feed the auxiliaries either
        # Regeneration beyond what the battery can take goes to the friction brake.
        # (Traction beyond the battery's limit is cut back below, once the step's
        # mean speed is known.)
        if torque < 0.0:
            for _ in range(3):
                p_el = _drive_power_w(torque * w_m, eta_mi, w_m, no_load, nl_w, nl_loss,
                                      loss_scale)
                if p_el + p_aux >= p_min or p_el >= 0.0:
                    break
                f_regen, f_fric, torque = _regen_to_friction(f_regen, f_fric, p_el,
                                                             p_min - p_aux, r, gear, eta_g)
                if torque < 0.0:
                    eta_mi = _map_efficiency(mm_t, mm_w, mm_eta, im_t, im_w, im_eta, torque,
                                             w_m)

        # ---- longitudinal dynamics (eq 23-26, 28): resistances at the present speed
        angle = grade_angle_rad(inputs[k, I_GRADE])
        f_grade = grade_resistance_n(mass, g, angle)
        if p[P_COAST] > 0.5:
            # The C term is aerodynamic: it follows the air density (1 on a dynamometer).
            f_aero = p[P_CD_C] * v * v * inputs[k, I_RHO] / p[P_CD_RHO]
            f_roll = coastdown_force_n(v, p[P_CD_A], p[P_CD_B], 0.0) * inputs[k, I_ROLL]
        else:
            crr = rolling_resistance_coefficient(v, p[P_CRR0], p[P_CRR_VS])
            f_roll = rolling_resistance_n(crr, mass, g, angle) * inputs[k, I_ROLL]
            f_aero = aerodynamic_drag_n(inputs[k, I_RHO], p[P_AREA], p[P_CD], v, p[P_WIND])

        # ---- transmission (eq 21), acceleration and the new speed. The power drawn
        # over the step follows the mean speed; if that exceeds the battery's limit the
        # torque is cut back and the step solved again (up to three times, then with
        # no traction at all).
        limited = False
        for it in range(5):
            f_t = tractive_force_n(torque, gear, eta_g, r) if torque > 0.0 else 0.0
            # At standstill rolling resistance is static: it holds the car, never pushes.
            static = v <= 0.0 and f_t - f_grade <= f_roll
            f_roll_eff = max(f_t - f_grade, 0.0) if static else f_roll
            f_fric_eff = f_fric
            accel = (f_t - f_regen - f_fric - f_aero - f_roll_eff - f_grade) / delta_m
            v_next = v + accel * dt_s
            if v_next < 0.0:
                # The car stops within the step: the friction brake absorbs only what
                # it takes to stop.
                v_next = 0.0
                accel = -v / dt_s
                f_fric_eff = f_t - f_regen - f_aero - f_roll_eff - f_grade - delta_m * accel
            v_avg = 0.5 * (v + v_next)
            w_avg = motor_speed_radps(v_avg, gear, r)
            p_mech = torque * w_avg
            p_el = (_drive_power_w(p_mech, eta_mi, w_avg, no_load, nl_w, nl_loss, loss_scale)
                    if torque != 0.0 else 0.0)
            over = torque > 0.0 and p_el > 0.0 and p_el + p_aux > p_max * (1.0 + 1e-12)
            # Regeneration is checked again at the step's mean speed, which can ask a
            # little more of the battery than the start of the step did.
            under = (torque < 0.0 and p_el < 0.0
                     and p_el + p_aux < p_min - 1e-12 * max(abs(p_min), 1.0))
            limited = limited or over
            if not (over or under) or it == 4:
                break
            if over and it < 3:
                torque = torque * max(p_max - p_aux, 0.0) / p_el
                if torque > 0.0:
                    eta_mi = _map_efficiency(mm_t, mm_w, mm_eta, im_t, im_w, im_eta, torque,
                                             w_m)
            elif over:
                # Scaling did not settle within the limit (the efficiency moves with the
                # torque): no traction this step, so the battery limit always holds.
                torque = 0.0
            elif it < 3:
                f_regen, f_fric, torque = _regen_to_friction(f_regen, f_fric, p_el,
                                                             p_min - p_aux, r, gear, eta_g)
                if torque < 0.0:
                    eta_mi = _map_efficiency(mm_t, mm_w, mm_eta, im_t, im_w, im_eta, torque,
                                             w_m)
            else:
                f_fric += f_regen  # the friction brake takes all of it
                f_regen = 0.0
                torque = 0.0
        f_fric = f_fric_eff

        # ---- battery (eq 13-18)
        p_bat = p_el + p_aux
        i_cell = cell_current_from_power_a(src_v, r0, p_bat / n_cells)
        v_t = terminal_voltage_v(ocv, r0, i_cell, v1)
        i_eff = effective_current_a(i_cell, p[P_ETA_COUL])
        v1 = polarisation_voltage_step_v(v1, i_cell, r1, c1, dt_s)
        # The current limits above keep SoC in 0..1; the clamp only removes round-off.
        soc = min(max(soc_step(soc, i_eff, p[P_CAP], dt_s), 0.0), 1.0)

        # ---- record the step
        row[C_ACC] = accel
        row[C_CMD] = cmd
        row[C_DA] = d_a
        row[C_DB] = d_b
        row[C_DBR] = f_regen / x_bmax
        row[C_DBF] = f_fric / x_bmax
        row[C_TQ] = torque
        row[C_RPM] = rpm_from_radps(w_m)
        row[C_PMECH] = p_mech
        row[C_PEL] = p_el
        row[C_PAUX] = p_aux
        row[C_PBAT] = p_bat
        row[C_VBAT] = pack_voltage_v(v_t, p[P_NS])
        row[C_IBAT] = pack_current_a(i_cell, p[P_NP])
        row[C_FT] = f_t
        row[C_FREG] = f_regen
        row[C_FFRIC] = f_fric
        row[C_FAERO] = f_aero
        row[C_FROLL] = f_roll_eff
        row[C_FGRADE] = f_grade

        # ---- energy accounting [J]
        ds = v_avg * dt_s
        acc[A_DIST] += ds
        acc[A_AERO] += f_aero * ds
        acc[A_ROLL] += f_roll_eff * ds
        acc[A_GRADE] += f_grade * ds
        acc[A_INERTIA] += delta_m * accel * ds
        acc[A_FRIC] += f_fric * ds
        acc[A_MLOSS] += (p_el - p_mech) * dt_s
        if torque > 0.0:
            acc[A_TLOSS] += (p_mech - f_t * v_avg) * dt_s
            acc[A_TRAC] += p_el * dt_s
        elif torque < 0.0:
            acc[A_TLOSS] += (f_regen * v_avg + p_mech) * dt_s
            acc[A_REGEN] -= p_el * dt_s
            acc[A_REGEN_WHEEL] += f_regen * ds
        acc[A_AUX] += p_aux * dt_s
        if p_bat >= 0.0:
            acc[A_BOUT] += p_bat * dt_s
        else:
            acc[A_BIN] -= p_bat * dt_s
        chem = ocv * i_eff * n_cells
        acc[A_CHEM] += chem * dt_s
        acc[A_BLOSS] += (chem - p_bat) * dt_s
        # kinetic + potential energy given up over the step (0 if the car gains energy)
        released = -(delta_m * accel + f_grade) * ds
        if released > 0.0:
            acc[A_RELEASED] += released
        # Held back by the battery's power limit, below the trace's tolerance?
        if limited and inputs[k + 1, I_VREF] - v_next > trace_tol:
            lag_s += dt_s
        else:
            lag_s = 0.0
        v = v_next
    return n_used, reason


def allocate(n_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Output arrays for :func:`run`."""
    return np.empty((n_steps, N_CHANNELS)), np.zeros(N_ACC)


def run_battery_energy_wh(out: np.ndarray, n_used: int, dt_s: float) -> float:
    """Net battery energy of the rows a :func:`run` filled [W h] (eq 2; the last row is
    the final state and draws nothing)."""
    return float(np.sum(out[:n_used - 1, C_PBAT]) * dt_s / 3600.0)


def no_stop() -> np.ndarray:
    """A ``stop`` array for :func:`run` that lets it run to the end of the schedule."""
    return np.zeros(len(STOPS))


def stop_conditions(soc_min: float, trace_tolerance_mps: float = 0.0,
                    trace_time_s: float = 0.0) -> np.ndarray:
    """A ``stop`` array for :func:`run` (see :data:`STOPS`)."""
    return np.array([soc_min, trace_tolerance_mps, trace_time_s], dtype=np.float64)


def allocate_inputs(n_steps: int) -> np.ndarray:
    """The per-step input array for :func:`run` (speed, grade, aux, air density, R factor)."""
    return np.zeros((n_steps, N_INPUTS))
