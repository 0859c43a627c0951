"""The simulation loop against cases solved by hand.

Each test drives a small custom cycle through the public API (``evsim.simulate`` on an
``evsim.Cycle``) and checks the time series (``Result.to_pandas()``), the energy
breakdown and the summary against figures derived here from the vehicle's own
parameters (read from the loaded ``Vehicle``), not from earlier runs:

* a ramp from standstill: inertia energy = 1/2 delta m v^2; Newton's law per step;
* a coast-down with the driver's gains at zero: the speed follows the closed-form
  solution of delta m dv/dt = -(a + b v + c v^2);
* a load pulse at standstill (``aux_power_w``): the Thevenin cell, its polarisation
  voltage and its relaxation, and the SoC by coulomb counting with the coulombic
  efficiency of ``evsim.physics.battery`` (discharge draws I/eta, charge stores I*eta);
* a grade at constant speed: grade energy = m g sin(atan(grade)) distance, and the
  steady battery power of the road load;
* the PI driver aims at the schedule's next point;
* the transmission efficiency and the machine x inverter efficiency each once per
  direction of power flow (flat efficiency maps written to tmp files);
* the SoC drop and the range of a steady cruise, by hand.

Component tables that make the hand derivation exact (flat efficiency maps, a cell
with constant OCV, R0, R1, C1, a constant no-load loss) are written to a temporary
folder and named in the vehicle by ``Vehicle.with_overrides``.

Conventions of the time series used below (docs/model.md): row k holds the state at
the start of step k (speed, SoC) and the forces and powers of step k; the last row
is the final state. Forces are evaluated at the speed at the start of a step,
powers and energies use the mean speed over the step.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import evsim

DT = 0.1
J_PER_WH = 3600.0
# Exact unit definitions (lbf, mph), for the coast-down coefficients of the BEV preset.
LBF_N = 4.4482216152605
MPH_MPS = 0.44704

# Flat component tables: machine and inverter efficiency, and a cell whose parameters do
# not move with SoC (tau = R1*C1 = 30 s).
ETA_MACHINE = 0.92
ETA_INVERTER = 0.96
CELL_OCV_V = 3.7
CELL_R0 = 1.0e-3
CELL_R1 = 1.5e-3
CELL_C1 = 20_000.0
NO_LOAD_LOSS_W = 300.0

# Round-off tolerance. Every identity checked with it is exact in real arithmetic: the
# simulation and the hand formula differ only by float rounding in a few hundred to a
# few thousand additions, far below 1e-9 relative.
ROUND = 1e-9


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def rex() -> evsim.Vehicle:
    return evsim.load_vehicle("bmw-i3-2014-rex")


@pytest.fixture(scope="module")
def bev() -> evsim.Vehicle:
    return evsim.load_vehicle("bmw-i3-2014-bev")


@pytest.fixture(scope="module")
def parts(tmp_path_factory) -> dict[str, str]:
    """Flat component tables in a temporary folder: {name: absolute path}."""
    d = tmp_path_factory.mktemp("flat_parts")

    def _map(name: str, eta: float) -> str:
        p = d / name
        p.write_text(
            f"torque_nm\\speed_rpm,0,12000\n-300,{eta},{eta}\n300,{eta},{eta}\n", encoding="utf-8"
        )
        return str(p)

    cell = d / "cell.csv"
    row = f"{CELL_OCV_V},{CELL_R0},{CELL_R1},{CELL_C1}"
    cell.write_text(f"soc,ocv_v,r0_ohm,r1_ohm,c1_f\n0,{row}\n1,{row}\n", encoding="utf-8")
    no_load = d / "no_load.csv"
    no_load.write_text(
        f"speed_rpm,loss_w\n0,{NO_LOAD_LOSS_W}\n12000,{NO_LOAD_LOSS_W}\n", encoding="utf-8"
    )
    return {
        "machine": _map("machine.csv", ETA_MACHINE),
        "inverter": _map("inverter.csv", ETA_INVERTER),
        "cell": str(cell),
        "no_load": str(no_load),
    }


def flat(vehicle: evsim.Vehicle, parts: dict[str, str], **extra) -> evsim.Vehicle:
    """The vehicle with flat maps, the constant cell and no resistance-temperature table."""
    ov = {
        "motor.efficiency_map": parts["machine"],
        "motor.inverter_efficiency_map": parts["inverter"],
        "battery.cell_table": parts["cell"],
        "battery.resistance_temperature_table": None,
    }
    ov.update(extra)
    return vehicle.with_overrides(ov)


def drive(
    vehicle: evsim.Vehicle,
    time_s,
    speed_mps,
    *,
    grade_pct=None,
    aux_w=None,
    dt_s: float = DT,
    **kwargs,
):
    """Simulate a custom cycle; return the result and its time series."""
    cyc = evsim.Cycle(
        "hand_case",
        np.asarray(time_s, dtype=float),
        np.asarray(speed_mps, dtype=float),
        grade_pct=None if grade_pct is None else np.asarray(grade_pct, dtype=float),
        aux_power_w=None if aux_w is None else np.asarray(aux_w, dtype=float),
    )
    res = evsim.simulate(vehicle, cyc, dt_s=dt_s, **kwargs)
    return res, res.to_pandas()


def col(df, name: str) -> np.ndarray:
    return df[name].to_numpy()


def steps(df) -> dict[str, np.ndarray]:
    """Per-step arrays (the rows of the steps driven, the final state row left out), with
    the speeds at both ends of each step and their mean."""
    v = col(df, "speed_mps")
    out = {name: col(df, name)[:-1] for name in df.columns}
    out["v0"], out["v1"], out["v_avg"] = v[:-1], v[1:], 0.5 * (v[:-1] + v[1:])
    return out


def delta_m(v: evsim.Vehicle) -> float:
    return v.body.rotating_inertia_factor * v.body.mass_kg


# ------------------------------------------------------------------- inertia (ramp)


@pytest.mark.parametrize("preset", ["rex", "bev"])
@pytest.mark.parametrize("accel", [0.5, 1.5, 2.5])
def test_ramp_from_standstill_inertia_energy_is_half_delta_m_v2(preset, accel, request):
    v = request.getfixturevalue(preset)
    t_ramp = 8.0
    res, df = drive(v, [0.0, t_ramp, t_ramp + 10.0], [0.0, accel * t_ramp, accel * t_ramp])
    v_end = col(df, "speed_mps")[-1]
    # The car did follow the ramp (the PI driver ends within a few tenths of a m/s).
    assert v_end == pytest.approx(accel * t_ramp, abs=0.3)
    # The work of the inertia force delta*m*a over ds = v_avg*dt is delta*m*(v1^2 - v0^2)/2
    # step by step, so the sum telescopes to 1/2 delta m v_end^2 exactly (round-off only).
    expected_j = 0.5 * delta_m(v) * v_end**2
    assert res.breakdown_wh["inertia"] * J_PER_WH == pytest.approx(expected_j, rel=ROUND)


@pytest.mark.parametrize("preset", ["rex", "bev"])
def test_newton_per_step_with_the_rotating_inertia_factor(preset, request):
    v = request.getfixturevalue(preset)
    # Up, hold, down to a stop: traction, regeneration and friction all act.
    _, df = drive(v, [0, 10, 20, 32, 40], [0, 20, 20, 4, 0])
    s = steps(df)
    net = (
        s["tractive_force_n"]
        - s["regen_force_n"]
        - s["friction_force_n"]
        - s["aero_force_n"]
        - s["rolling_force_n"]
        - s["grade_force_n"]
    )
    scale = np.max(np.abs(s["tractive_force_n"])) + np.max(np.abs(s["friction_force_n"]))
    # Eq 26: the net force accelerates the mass together with its rotating parts.
    np.testing.assert_allclose(delta_m(v) * s["accel_mps2"], net, rtol=0, atol=ROUND * scale)
    # and the speed advances by a*dt (explicit step).
    np.testing.assert_allclose(s["v1"], s["v0"] + s["accel_mps2"] * DT, rtol=0, atol=ROUND * 20.0)
    assert np.any(s["regen_force_n"] > 0) and np.any(s["tractive_force_n"] > 0)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    delta=st.floats(1.0, 2.0),
    mass=st.floats(900.0, 2500.0),
    speeds=st.lists(st.floats(0.0, 30.0), min_size=3, max_size=20),
)
def test_inertia_energy_telescopes_on_any_trace(rex, delta, mass, speeds):
    """Whatever the trace (stops included), the inertia energy is 1/2 delta m (v_end^2 - v_0^2)."""
    v = rex.with_overrides({"body.rotating_inertia_factor": delta, "body.mass_kg": mass})
    t = 4.0 * np.arange(len(speeds))
    res, df = drive(v, t, speeds)
    vel = col(df, "speed_mps")
    expected_j = 0.5 * delta * mass * (vel[-1] ** 2 - vel[0] ** 2)
    # Round-off relative to the largest kinetic energy of the run (the sum telescopes).
    scale = 0.5 * delta * mass * max(float(np.max(vel)) ** 2, 1.0)
    assert abs(res.breakdown_wh["inertia"] * J_PER_WH - expected_j) <= ROUND * scale


# ---------------------------------------------------------------------- coast-down


def road_load_abc(v: evsim.Vehicle) -> tuple[float, float, float]:
    """Road load F = a + b*V + c*V^2 [N] of a vehicle on the flat, from its parameters."""
    rl, env, b = v.road_load, v.environment, v.body
    assert env.wind_speed_mps == 0.0
    if rl.model == "coastdown":
        cd = rl.coastdown
        # The C term follows the air density relative to the one it was corrected to;
        # a run without an ambient temperature uses that same reference density.
        return (
            cd.a_lbf * LBF_N,
            cd.b_lbf_per_mph * LBF_N / MPH_MPS,
            cd.c_lbf_per_mph2 * LBF_N / MPH_MPS**2,
        )
    # Eq 24 and 28: C_RR = c0 (1 + V/V_s), on the flat; eq 25: 1/2 rho A C_d V^2.
    mg = b.mass_kg * env.gravity_mps2
    c0 = rl.rolling_base_coefficient
    return (
        c0 * mg,
        c0 * mg / rl.rolling_speed_scale_mps,
        0.5 * env.air_density_kgpm3 * b.frontal_area_m2 * b.drag_coefficient,
    )


def coast_speed(t: np.ndarray, v0: float, a: float, b: float, c: float, m_eff: float):
    """Closed-form solution of m_eff dv/dt = -(a + b v + c v^2) with 4ac > b^2.

    integral dv / (c v^2 + b v + a) = (2/q) atan((2 c v + b)/q), q = sqrt(4ac - b^2).
    """
    q = math.sqrt(4.0 * a * c - b * b)
    phase = math.atan((2.0 * c * v0 + b) / q) - q * t / (2.0 * m_eff)
    return (q * np.tan(phase) - b) / (2.0 * c)


@pytest.mark.parametrize("preset", ["rex", "bev"])
@pytest.mark.parametrize("v0", [15.0, 35.0])
def test_coast_down_follows_the_road_load_ode(preset, v0, request):
    # With both driver gains at zero no pedal is ever pressed: the car coasts from the
    # schedule's first speed (the rest of the schedule is then irrelevant).
    v = request.getfixturevalue(preset).with_overrides({"driver.p_gain": 0.0, "driver.i_gain": 0.0})
    duration = 60.0
    res, df = drive(v, [0.0, duration], [v0, v0])
    assert np.all(col(df, "accel_cmd") == 0.0) and np.all(col(df, "brake_cmd") == 0.0)
    t = df.index.to_numpy()
    a, b, c = road_load_abc(v)
    m_eff = delta_m(v)
    exact = coast_speed(t, v0, a, b, c, m_eff)
    sim = col(df, "speed_mps")
    assert np.all(exact > 1.0)  # the car is still rolling at the end
    # Error bound of the explicit step (forces at the speed at the start of a step):
    # f(v) = -(a + b v + c v^2)/m_eff has f' < 0 and dt*|f'| < 1, so errors are not
    # amplified and the global error is at most t * dt/2 * max|v''|, with
    # v'' = f'(v) f(v) = (b + 2cv)(a + bv + cv^2)/m_eff^2 largest at the start speed.
    v2_max = (b + 2 * c * v0) * (a + b * v0 + c * v0 * v0) / m_eff**2
    bound = t * DT / 2.0 * v2_max
    assert np.all(np.abs(sim - exact) <= bound + 1e-9)
    # For scale: the bound is under 1 % of the speed lost over the run, so a decay off
    # by more than that fails (leaving out delta = 1.072 or 1.15 changes it by 7 or 15 %).
    assert bound[-1] < 0.01 * (v0 - exact[-1])
    # No energy enters: the kinetic energy given up is the road load's work.
    br = res.breakdown_wh
    assert br["inertia"] == pytest.approx(-(br["aero"] + br["rolling"]), rel=ROUND)
    assert br["inertia"] * J_PER_WH == pytest.approx(
        0.5 * m_eff * (sim[-1] ** 2 - v0**2), rel=ROUND
    )


# ------------------------------------------------------------- battery (load pulse)


def pulse_case(rex, parts, cells_parallel: int, p_pack_w: float, t_on: float, t_end: float):
    v = flat(
        rex, parts, **{"battery.cells_parallel": cells_parallel, "auxiliaries.base_load_w": 0.0}
    )
    # The load is on for the steps that start before t_on (the edge falls within 10 ms).
    t = np.array([0.0, t_on - 0.01, t_on, t_end])
    aux = np.array([p_pack_w, p_pack_w, 0.0, 0.0])
    res, df = drive(v, t, np.zeros(4), aux_w=aux, soc_start=0.8)
    return v, res, df


@pytest.mark.parametrize("cells_parallel", [1, 2])
def test_constant_power_pulse_at_standstill_thevenin_cell(rex, parts, cells_parallel):
    p_pack, t_on, t_end = 20_000.0, 120.0, 240.0
    v, res, df = pulse_case(rex, parts, cells_parallel, p_pack, t_on, t_end)
    bat = v.battery
    n_s, n_p = bat.cells_series, bat.cells_parallel
    tau = CELL_R1 * CELL_C1
    t = df.index.to_numpy()
    assert np.all(col(df, "speed_mps") == 0.0)  # the car stands still throughout
    on = t < t_on - 1e-9  # the steps of the pulse (the last row draws nothing)
    on[-1] = False
    p_bat = col(df, "battery_power_w")
    np.testing.assert_allclose(p_bat[on], p_pack, rtol=ROUND)
    assert np.all(p_bat[~on] == 0.0)

    # Pack scaling, eq 15-16.
    i_cell = col(df, "battery_current_a") / n_p
    v_cell = col(df, "battery_voltage_v") / n_s
    # The cell delivers the power asked of it: P_cell = V_t * I.
    np.testing.assert_allclose(v_cell[on] * i_cell[on], p_pack / (n_s * n_p), rtol=ROUND)
    assert np.all(i_cell[~on] == 0.0)
    # The pulse's energy is auxiliary energy; inside the cell the OCV delivers E I/eta
    # (the chemical side of eq 18), so the battery's own loss is (E I/eta - V_t I) dt
    # per cell.
    eta = bat.coulombic_efficiency
    assert res.summary["aux_energy_wh"] * J_PER_WH == pytest.approx(p_pack * t_on, rel=ROUND)
    loss_j = n_s * n_p * np.sum((CELL_OCV_V / eta - v_cell[on]) * i_cell[on]) * DT
    assert res.breakdown_wh["battery_losses"] * J_PER_WH == pytest.approx(loss_j, rel=ROUND)

    # First step, V1 = 0: eq 17, I = (V_OC - sqrt(V_OC^2 - 4 R0 P))/(2 R0).
    p_cell = p_pack / (n_s * n_p)
    i0 = (CELL_OCV_V - math.sqrt(CELL_OCV_V**2 - 4 * CELL_R0 * p_cell)) / (2 * CELL_R0)
    assert i_cell[0] == pytest.approx(i0, rel=ROUND)
    assert v_cell[0] == pytest.approx(CELL_OCV_V - CELL_R0 * i0, rel=ROUND)

    # Eq 13 with eq 14 solved for the current held over each step: V1 at the start of
    # step k is the RC pair's response to the currents before it,
    # V1_k = sum_j R1 I_j (1 - e^(-dt/tau)) e^(-(k-1-j) dt/tau).
    decay = math.exp(-DT / tau)
    k = np.arange(t.size)
    weights = CELL_R1 * (1 - decay) * decay ** (k[:, None] - 1 - k[None, :])
    weights[k[None, :] >= k[:, None]] = 0.0
    v1 = weights @ i_cell
    np.testing.assert_allclose(v_cell, CELL_OCV_V - CELL_R0 * i_cell - v1, rtol=0, atol=1e-9)

    # Against the constant-current closed form V_t = OCV - I R0 - I R1 (1 - e^(-t/tau)):
    # the current rises a little as V1 builds up, so V1 lies between the closed form at
    # the smallest and at the largest current of the pulse (its weights sum to
    # R1 (1 - e^(-t/tau))).
    i_lo, i_hi = i_cell[on].min(), i_cell[on].max()
    rise = CELL_R1 * (1 - np.exp(-t[on] / tau))
    v_rc = CELL_OCV_V - CELL_R0 * i_cell[on] - v_cell[on]
    assert np.all(v_rc >= i_lo * rise - 1e-12) and np.all(v_rc <= i_hi * rise + 1e-12)
    # The band is narrow against the polarisation voltage itself (under 5 % of it), so
    # the check fails if V1 is left out or builds with another time constant.
    assert (i_hi - i_lo) * CELL_R1 < 0.05 * v_rc[-1]

    # After the pulse (I = 0) the cell relaxes: V_t = OCV - V1(t_on) e^(-(t - t_on)/tau).
    off = t >= t_on - 1e-9
    gap = CELL_OCV_V - v_cell[off]
    np.testing.assert_allclose(gap, gap[0] * np.exp(-(t[off] - t[off][0]) / tau), rtol=1e-9)
    rise_end = CELL_R1 * (1 - math.exp(-t_on / tau))
    assert i_lo * rise_end - 1e-12 <= gap[0] <= i_hi * rise_end + 1e-12

    # SoC by coulomb counting (eq 18), the discharge drawing I/eta from the stored
    # charge (evsim.physics.battery.effective_current_a).
    assert eta < 1.0
    soc = col(df, "soc")
    drawn_ah = np.concatenate([[0.0], np.cumsum(i_cell[:-1]) * DT / 3600.0])
    np.testing.assert_allclose(soc, 0.8 - drawn_ah / eta / bat.cell_capacity_ah, rtol=0, atol=1e-12)
    # Hand bracket of the charge drawn: the current lies between the first step's and
    # the steady-state one, I_ss = (V_OC - sqrt(V_OC^2 - 4 (R0+R1) P))/(2 (R0+R1)).
    r_sum = CELL_R0 + CELL_R1
    i_ss = (CELL_OCV_V - math.sqrt(CELL_OCV_V**2 - 4 * r_sum * p_cell)) / (2 * r_sum)
    drop = soc[0] - soc[-1]
    scale = t_on / 3600.0 / eta / bat.cell_capacity_ah
    assert i0 * scale <= drop <= i_ss * scale
    # and the first-order estimate: the current reaches I_ss with the RC time constant,
    # short of it by (I_ss - I0) tau over the pulse. The current rising with V1 slows
    # that approach a little (by R1 dI/dV1, about 2.5 % here), so the estimate holds to
    # 5 % of the shortfall, which is itself under 1 % of the drop.
    shortfall = (i_ss - i0) * tau * (1 - math.exp(-t_on / tau)) * scale / t_on
    assert shortfall < 0.01 * drop
    assert drop == pytest.approx(i_ss * scale - shortfall, abs=0.05 * shortfall)


def test_coulombic_efficiency_on_charge_and_discharge(rex, parts):
    """Discharge draws I/eta, charge stores I*eta (evsim.physics.battery)."""
    v = flat(rex, parts)
    eta = v.battery.coulombic_efficiency
    _, df = drive(v, [0, 15, 25, 45, 50], [0, 25, 25, 4, 0], soc_start=0.6)
    s = steps(df)
    i = s["battery_current_a"] / v.battery.cells_parallel
    assert np.any(i > 1.0) and np.any(i < -1.0)
    stored_ah = np.where(i >= 0.0, i / eta, i * eta) * DT / 3600.0
    soc = col(df, "soc")
    expected = soc[0] - np.concatenate([[0.0], np.cumsum(stored_ah)]) / v.battery.cell_capacity_ah
    np.testing.assert_allclose(soc, expected, rtol=0, atol=1e-12)


# --------------------------------------------------------------- grade, steady speed


@pytest.mark.parametrize("grade_pct", [5.0, -5.0, 2.0])
def test_grade_at_constant_speed(rex, parts, grade_pct):
    v = flat(rex, parts)
    speed = 50.0 / 3.6
    duration = 400.0
    res, df = drive(v, [0.0, duration], [speed, speed], grade_pct=[grade_pct, grade_pct])
    m, g = v.body.mass_kg, v.environment.gravity_mps2
    alpha = math.atan(grade_pct / 100.0)
    dist_m = res.summary["distance_km"] * 1000.0
    # Eq 23 on a constant grade: the grade force is constant, so its work is
    # m g sin(atan(grade)) times the distance driven, exactly (round-off).
    expected = m * g * math.sin(alpha) * dist_m
    assert res.breakdown_wh["grade"] * J_PER_WH == pytest.approx(expected, rel=ROUND)
    # The distance is the schedule's, less what the PI driver loses while it settles
    # (its error starts at the force needed / P and decays with I/P = 1/30 s: about
    # 0.5 m/s x 30 s = 15 m of the 5.6 km); 0.5 % holds it.
    assert dist_m == pytest.approx(speed * duration, rel=5e-3)

    # Steady state (the last 100 s): the tractive or braking force balances eq 23-25
    # at the scheduled speed, and the battery power is that road load's power through
    # the gearbox and the drive once each (traction: divided, regeneration: times).
    s = steps(df)
    late = df.index.to_numpy()[:-1] >= duration - 100.0
    crr = v.road_load.rolling_base_coefficient * (1 + speed / v.road_load.rolling_speed_scale_mps)
    env, body = v.environment, v.body
    f_road = (
        crr * m * g * math.cos(alpha)
        + m * g * math.sin(alpha)
        + 0.5 * env.air_density_kgpm3 * body.frontal_area_m2 * body.drag_coefficient * speed**2
    )
    eta_g = v.transmission.efficiency
    eta_mi = ETA_MACHINE * ETA_INVERTER
    p_wheel = f_road * speed
    p_expected = p_wheel / (eta_g * eta_mi) if f_road > 0 else p_wheel * eta_g * eta_mi
    # The driver's residual error after 300 s is below 1e-4 m/s (exp(-300/30) of its
    # start), a 1e-5 relative change of the power; 1e-4 holds it.
    np.testing.assert_allclose(s["speed_mps"][late], speed, rtol=1e-4)
    np.testing.assert_allclose(s["battery_power_w"][late], p_expected, rtol=1e-4)
    force = s["tractive_force_n"] - s["regen_force_n"] - s["friction_force_n"]
    np.testing.assert_allclose(force[late], f_road, rtol=1e-4)
    np.testing.assert_allclose(s["grade_force_n"], m * g * math.sin(alpha), rtol=ROUND)


# ------------------------------------------------------------------- driver timing


def schedule(time_s, speed_mps, n: int) -> np.ndarray:
    """The schedule's points on the simulation grid (linear interpolation)."""
    return np.interp(np.arange(n) * DT, time_s, speed_mps)


@pytest.mark.parametrize("gains", [(60.0, 2.0), (30.0, 0.0), (100.0, 5.0)])
def test_pi_driver_aims_at_the_next_schedule_point(rex, gains):
    p_gain, i_gain = gains
    v = rex.with_overrides({"driver.p_gain": p_gain, "driver.i_gain": i_gain})
    # Gentle slopes keep the command inside +-100 % (no saturation, no anti-windup).
    tt, vv = [0, 30, 40, 70, 75], [0, 15, 15, 0, 0]
    _, df = drive(v, tt, vv)
    n = len(df)
    ref = schedule(tt, vv, n)
    np.testing.assert_allclose(col(df, "speed_ref_mps"), ref, rtol=0, atol=1e-12)
    speed = col(df, "speed_mps")
    cmd = col(df, "driver_command_pct")[:-1]
    assert np.max(np.abs(cmd)) < 100.0
    # Eq 6 at step k with the error against the NEXT point: e_k = V_ref(t_k+1) - V_k,
    # integral_k = sum_{j<=k} e_j dt.
    err = ref[1:] - speed[:-1]
    expected = p_gain * err + i_gain * np.cumsum(err) * DT
    # Aiming one step early or late changes the error by the schedule's step, 0.05 m/s on
    # these slopes: a command off by P x 0.05 = 1.5-5 %; round-off is ~1e-12 %.
    np.testing.assert_allclose(cmd, expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize("t_start", [2.0, 5.0, 7.33])
def test_driver_reacts_on_the_step_before_the_schedule_moves(rex, t_start):
    # Standing until t_start, then a ramp. With k0 the last grid point where the
    # schedule is still zero, the driver, aiming at the next point, presses the
    # accelerator at step k0 and the car first moves in the row after it.
    tt, vv = [0.0, t_start, t_start + 10.0], [0.0, 0.0, 10.0]
    _, df = drive(rex, tt, vv)
    ref = schedule(tt, vv, len(df))
    k0 = int(np.argmax(ref > 0.0)) - 1
    assert abs(k0 * DT - t_start) < DT + 1e-9
    accel = col(df, "accel_cmd")
    assert np.all(accel[:k0] == 0.0)
    assert accel[k0] > 0.0
    speed = col(df, "speed_mps")
    assert np.all(speed[: k0 + 1] == 0.0) and speed[k0 + 1] > 0.0
    # The first command is P times the next point's speed (the integral adds I e dt).
    p, i = rex.driver.p_gain, rex.driver.i_gain
    first = schedule(tt, vv, k0 + 2)[k0 + 1]
    assert col(df, "driver_command_pct")[k0] == pytest.approx(first * (p + i * DT), rel=ROUND)


# ---------------------------------------------------------- efficiencies, once each


@pytest.mark.parametrize("eta_g", [0.9, 0.97])
def test_each_efficiency_once_per_direction(rex, parts, eta_g):
    v = flat(rex, parts, **{"transmission.efficiency": eta_g})
    # Accelerate, cruise, brake at 1 m/s^2 (within regeneration's limits above 20 km/h).
    res, df = drive(v, [0, 16.7, 36.7, 53.4, 60], [0, 16.7, 16.7, 0, 0])
    s = steps(df)
    gear, r = v.transmission.gear_ratio, v.body.wheel_radius_m
    eta_mi = ETA_MACHINE * ETA_INVERTER
    trac = s["motor_torque_nm"] > 0.0
    regen = s["motor_torque_nm"] < 0.0
    assert trac.sum() > 100 and regen.sum() > 100
    w_avg = s["v_avg"] * gear / r
    p_mech, p_el = s["motor_mech_power_w"], s["motor_elec_power_w"]
    np.testing.assert_allclose(p_mech, s["motor_torque_nm"] * w_avg, rtol=ROUND, atol=1e-6)

    # Traction: wheel force F_T = T G eta_G / r (eq 21), battery side P_el = P_mech / eta.
    np.testing.assert_allclose(
        s["tractive_force_n"][trac], s["motor_torque_nm"][trac] * gear * eta_g / r, rtol=ROUND
    )
    np.testing.assert_allclose(p_el[trac], p_mech[trac] / eta_mi, rtol=ROUND)
    wheel_trac = s["tractive_force_n"] * s["v_avg"]
    np.testing.assert_allclose(p_el[trac], wheel_trac[trac] / (eta_g * eta_mi), rtol=ROUND)

    # Regeneration: motor torque T = -X_regen r eta_G / G (eq 4 in the direction power
    # flows), P_el = P_mech * eta; the battery gets eta_G * eta of the wheel power.
    np.testing.assert_allclose(
        s["motor_torque_nm"][regen], -s["regen_force_n"][regen] * r * eta_g / gear, rtol=ROUND
    )
    np.testing.assert_allclose(p_el[regen], p_mech[regen] * eta_mi, rtol=ROUND)
    wheel_regen = s["regen_force_n"] * s["v_avg"]
    np.testing.assert_allclose(-p_el[regen], wheel_regen[regen] * eta_g * eta_mi, rtol=ROUND)

    # The whole run: the summary and the breakdown carry the same ratios.
    e_trac = np.sum(wheel_trac[trac]) * DT
    e_regen = np.sum(wheel_regen[regen]) * DT
    sm, br = res.summary, res.breakdown_wh
    assert sm["traction_energy_wh"] * J_PER_WH == pytest.approx(
        e_trac / (eta_g * eta_mi), rel=ROUND
    )
    assert sm["regen_energy_wh"] * J_PER_WH == pytest.approx(e_regen * eta_g * eta_mi, rel=ROUND)
    assert br["transmission_losses"] * J_PER_WH == pytest.approx(
        e_trac * (1 / eta_g - 1) + e_regen * (1 - eta_g), rel=ROUND
    )
    assert br["motor_inverter_losses"] * J_PER_WH == pytest.approx(
        e_trac / eta_g * (1 / eta_mi - 1) + e_regen * eta_g * (1 - eta_mi), rel=ROUND
    )
    # No auxiliary load on the REx in case 1: the battery pays traction less regeneration.
    assert sm["aux_energy_wh"] == 0.0
    assert sm["battery_energy_wh"] == pytest.approx(
        sm["traction_energy_wh"] - sm["regen_energy_wh"], rel=ROUND
    )


def test_coastdown_road_load_adds_only_the_loss_above_no_load(bev, parts):
    """With a coast-down road load that holds the drive's no-load loss L0, traction pays
    P_mech + max(P_mech (1/eta - 1) - L0, 0) and regeneration pays no loss below L0."""
    v = flat(bev, parts, **{"motor.no_load_loss_table": parts["no_load"]})
    assert v.road_load.coastdown.includes_drive_no_load_loss
    _, df = drive(v, [0, 16.7, 36.7, 53.4, 60], [0, 16.7, 16.7, 0, 0])
    s = steps(df)
    eta_mi = ETA_MACHINE * ETA_INVERTER
    p_mech, p_el = s["motor_mech_power_w"], s["motor_elec_power_w"]
    on = s["motor_torque_nm"] != 0.0
    map_loss = np.where(p_mech >= 0, p_mech / eta_mi, p_mech * eta_mi) - p_mech
    expected = p_mech + np.maximum(map_loss - NO_LOAD_LOSS_W, 0.0)
    np.testing.assert_allclose(p_el[on], expected[on], rtol=ROUND, atol=1e-6)
    # Both sides of the threshold occur: light cruising below it, acceleration above.
    above = map_loss[on] > NO_LOAD_LOSS_W
    assert above.any() and (~above).any()
    # The base load is drawn throughout.
    np.testing.assert_allclose(
        s["battery_power_w"], p_el + v.auxiliaries.base_load_w, rtol=ROUND, atol=1e-6
    )


# --------------------------------------------------- SoC drop and range, by hand


def cruise_current(v: evsim.Vehicle, speed: float) -> tuple[float, float, float]:
    """Pack power [W], first-step and steady cell current [A] of a cruise on the flat."""
    a, b, c = road_load_abc(v)
    p_pack = (a + b * speed + c * speed**2) * speed / (
        v.transmission.efficiency * ETA_MACHINE * ETA_INVERTER
    ) + v.auxiliaries.base_load_w
    p_cell = p_pack / (v.battery.cells_series * v.battery.cells_parallel)
    r_sum = CELL_R0 + CELL_R1
    i0 = (CELL_OCV_V - math.sqrt(CELL_OCV_V**2 - 4 * CELL_R0 * p_cell)) / (2 * CELL_R0)
    i_ss = (CELL_OCV_V - math.sqrt(CELL_OCV_V**2 - 4 * r_sum * p_cell)) / (2 * r_sum)
    return p_pack, i0, i_ss


@pytest.mark.parametrize("speed_kmh", [50.0, 100.0])
def test_soc_drop_and_range_of_a_steady_cruise_by_hand(rex, parts, speed_kmh):
    v = flat(rex, parts)
    bat = v.battery
    speed, soc0, soc_steady = speed_kmh / 3.6, 0.9, 0.8
    p_pack, _, i_ss = cruise_current(v, speed)
    eta, cap = bat.coulombic_efficiency, bat.cell_capacity_ah
    # Eq 18 at the steady current, discharge drawing I/eta: SoC falls at
    # I_ss / (3600 C eta) per second.
    soc_rate = i_ss / (3600.0 * cap * eta)
    t_steady = (soc0 - soc_steady) / soc_rate
    t_empty = t_steady + (soc_steady - bat.soc_min) / soc_rate
    _, df = drive(v, [0.0, t_empty + 60.0], [speed, speed], soc_start=soc0)
    t, soc, vel = df.index.to_numpy(), col(df, "soc"), col(df, "speed_mps")
    # By the time SoC reaches 0.8 (over 400 s in) the transients are spent: the PI
    # driver's slow mode (I/P = 1/30 s) and the RC pair (tau = 30 s) are down by
    # exp(-400/30) ~ 2e-6 of their start, so the current is I_ss to ~1e-7.
    assert t_steady > 400.0
    win = (t >= t_steady) & (t <= t_steady + 300.0)
    slope = -np.polyfit(t[win], soc[win], 1)[0]
    assert slope == pytest.approx(soc_rate, rel=1e-6)
    np.testing.assert_allclose(col(df, "battery_power_w")[win], p_pack, rtol=1e-6)

    # Range: the distance over which the SoC falls from 0.8 to the usable minimum
    # (battery.soc_min), at the scheduled speed.
    k_a = int(np.argmax(soc <= soc_steady))
    k_b = int(np.argmax(soc <= bat.soc_min))
    assert soc[k_b] <= bat.soc_min < soc[k_b - 1]
    dist_km = np.sum(0.5 * (vel[k_a + 1 : k_b + 1] + vel[k_a:k_b])) * DT / 1000.0
    range_km = speed * (soc_steady - bat.soc_min) / soc_rate / 1000.0
    # Each SoC crossing is resolved to one step (speed x dt = 3 m at most, of 80 km or
    # more); 1e-4 holds both ends.
    assert dist_km == pytest.approx(range_km, rel=1e-4)
    # For scale: without the coulombic efficiency the range would be 1/eta = 5 % longer.
    assert abs(dist_km - range_km / eta) > 0.03 * range_km
