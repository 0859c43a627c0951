"""A charging session: from the vehicle and the options to the compiled loop's inputs,
and the run (:func:`charge`, :func:`charge_to`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from ..core.layouts import record
from ..errors import EvsimInputError
from ..physics.charger import charger_loss_temperature_factor
from .layouts import CHANNELS, SESSION, TOTALS

if TYPE_CHECKING:
    from ..vehicle.schema import Vehicle
    from .result import ChargeResult

#: The largest supply power a session takes [W] (1 MW: above any car's charge power).
MAX_SUPPLY_W = 1e6
#: The longest session when no duration is given [s] (48 h: a slow charge of a large pack).
MAX_SESSION_S = 48 * 3600.0
#: The temperatures a session takes for its ambient and its pack at the start [degC].
TEMP_MIN_C, TEMP_MAX_C = -60.0, 70.0
#: The SoC whose time is reported as ``time_to_80_pct_s``.
SOC_MARK = 0.8


@dataclass(frozen=True)
class ChargeOptions:
    """What a charging session is asked for.

    Attributes
    ----------
    soc_from : float or "empty"
        Start SoC, 0..1; ``"empty"``: the battery's depletion point (``battery.soc_min``).
    soc_to : float or "full"
        End SoC, 0..1; ``"full"``: ``battery.soc_full``.
    duration_s : float, optional
        Stop after this long [s].
    energy_wh : float, optional
        Stop once this much has gone into the battery (DC at its terminals) [W h].
    ac_kw, dc_kw : float, optional
        The supply: an AC outlet of this power (through the on-board charger, to its own
        limit) or a DC station of this power [kW]. One of them; neither: AC at the
        on-board charger's limit.
    ambient_c : float, optional
        Ambient temperature [degC]; None: ``environment.ambient_c``.
    pack_temp_c : float, optional
        Pack temperature at the start [degC]; None: the ambient (a soaked car).
    precondition : bool
        Heat the pack toward ``charging.precondition_c`` during the session.
    dt_s : float
        Time step [s].
    record : bool
        Keep the time series (False: the totals only, for many calls).
    charger_loss_scale : float
        A factor on the on-board charger's loss (a Monte Carlo draw; 1: as the vehicle).
    base_load_extra_w : float
        Added to the base load while plugged in (the total at least 0) [W].
    cabin_setpoint_c : float, optional
        Hold the cabin at this set point while plugged in (preconditioning, or someone
        waiting in the car): the vehicle's climate-control model at standstill
        (:mod:`evsim.physics.hvac`) from a cabin soaked at the ambient, its draw in the
        base load [degC]; None: the climate control off.
    solar_w_per_m2 : float, optional
        Sun on the glazing while the cabin is held [W/m2]; None: none.
    """

    soc_from: float | Literal["empty"] = "empty"
    soc_to: float | Literal["full"] = "full"
    duration_s: float | None = None
    energy_wh: float | None = None
    ac_kw: float | None = None
    dc_kw: float | None = None
    ambient_c: float | None = None
    pack_temp_c: float | None = None
    precondition: bool = False
    dt_s: float = 1.0
    record: bool = True
    charger_loss_scale: float = 1.0
    base_load_extra_w: float = 0.0
    cabin_setpoint_c: float | None = None
    solar_w_per_m2: float | None = None


@dataclass(frozen=True)
class Prepared:
    """The loop's inputs for one session."""

    session: np.ndarray
    tables: tuple[np.ndarray, ...]
    supply: str
    supply_kw: float


def _bad(msg: str, option: str, value: object) -> EvsimInputError:
    return EvsimInputError(msg, field=option, value=value)


def _soc(value: float | str, word: str, default: float, option: str) -> float:
    if value == word:
        return default
    if isinstance(value, str) or not 0.0 <= float(value) <= 1.0:
        raise _bad(f"must be a SoC within 0..1 or '{word}'", option, value)
    return float(value)


def _supply_w(opts: ChargeOptions) -> tuple[str, float | None]:
    """("ac" or "dc", the asked power [W] or None)."""
    if opts.ac_kw is not None and opts.dc_kw is not None:
        raise _bad("give --ac-kw or --dc-kw, not both", "--dc-kw", opts.dc_kw)
    for kind, kw in (("ac", opts.ac_kw), ("dc", opts.dc_kw)):
        if kw is not None:
            if not (math.isfinite(kw) and 0.0 < kw * 1e3 <= MAX_SUPPLY_W):
                raise _bad("must be above 0 and at most 1000 kW", f"--{kind}-kw", kw)
            return kind, kw * 1e3
    return "ac", None


def _charger_loss_table(vehicle: Vehicle, ambient_c: float) -> tuple[np.ndarray, np.ndarray]:
    """The on-board charger's loss [W] against its DC output [W] (eq C2's table): from its
    efficiency against grid power, else its one efficiency at the ambient."""
    ch = vehicle.charger
    assert ch is not None
    if not ch.efficiency_by_grid_power_w:
        eta = ch.efficiency(ambient_c)
        assert eta is not None  # the schema asks for a curve or measured ratios
        dc = np.array([0.0, MAX_SUPPLY_W])
        return dc, dc * (1.0 / eta - 1.0)
    grid = np.array([p for p, _ in ch.efficiency_by_grid_power_w], dtype=np.float64)
    eta = np.array([e for _, e in ch.efficiency_by_grid_power_w], dtype=np.float64)
    dc = grid * eta
    if np.any(np.diff(dc) <= 0.0):
        raise EvsimInputError(
            "the charger's output must rise with its grid power",
            source=vehicle.origin,
            field="charger.efficiency_by_grid_power_w",
        )
    # beyond the table's top the last efficiency holds
    dc = np.append(dc, MAX_SUPPLY_W * eta[-1])
    loss = np.append(grid - grid * eta, MAX_SUPPLY_W * (1.0 - eta[-1]))
    return dc, loss


def _charger_output_w(dc: np.ndarray, loss: np.ndarray, factor: float, grid_w: float) -> float:
    """The charger's DC output at a grid power: ``dc + f*loss(dc) = grid`` solved by
    bisection (the left side rises with ``dc``)."""
    lo, hi = 0.0, grid_w
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if mid + factor * float(np.interp(mid, dc, loss)) > grid_w:
            hi = mid
        else:
            lo = mid
    return lo


def _dc_curve(vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    ch = vehicle.charging
    if ch is None or not ch.dc_power_kw_by_soc:
        return np.array([0.0, 1.0]), np.zeros(2)
    soc = np.array([s for s, _ in ch.dc_power_kw_by_soc], dtype=np.float64)
    kw = np.array([p for _, p in ch.dc_power_kw_by_soc], dtype=np.float64)
    return soc, kw * 1e3


def _supply(
    vehicle: Vehicle, opts: ChargeOptions, ambient_c: float
) -> tuple[str, float, float, np.ndarray, np.ndarray]:
    """(kind, DC power the supply gives the HV bus [W], the supply's power [kW], the
    charger's loss table)."""
    kind, asked_w = _supply_w(opts)
    has_curve = vehicle.charging is not None and bool(vehicle.charging.dc_power_kw_by_soc)
    if kind == "dc":
        if not has_curve:
            raise _bad(
                f"the vehicle {vehicle.name} has no DC charge curve (charging.dc_power_kw_by_soc)",
                "--dc-kw",
                opts.dc_kw,
            )
        assert asked_w is not None
        return kind, asked_w, asked_w / 1e3, np.zeros(2), np.zeros(2)
    ch = vehicle.charger
    if ch is None:
        raise _bad(
            f"the vehicle {vehicle.name} has no on-board charger (charger)", "--ac-kw", opts.ac_kw
        )
    limit_w = ch.max_power_w if ch.max_power_w is not None else math.inf
    if asked_w is None and not math.isfinite(limit_w):
        raise _bad(
            "give the supply: the charger has no power limit (charger.max_power_w)", "--ac-kw", None
        )
    grid_w = min(asked_w if asked_w is not None else math.inf, limit_w)
    dc, loss = _charger_loss_table(vehicle, ambient_c)
    factor = _loss_factor(vehicle, ambient_c) * opts.charger_loss_scale
    return kind, _charger_output_w(dc, loss, factor, grid_w), grid_w / 1e3, dc, loss


def _loss_factor(vehicle: Vehicle, ambient_c: float) -> float:
    """Eq C2 at the ambient for a charger with an efficiency curve (1 with one efficiency
    by ambient, whose table holds the temperature already)."""
    ch = vehicle.charger
    if ch is None or not ch.efficiency_by_grid_power_w:
        return 1.0
    return charger_loss_temperature_factor(
        ambient_c, ch.reference_temperature_c, ch.loss_temperature_coefficient_per_k
    )


def prepare(vehicle: Vehicle, opts: ChargeOptions) -> Prepared:
    """The compiled loop's inputs for a session of ``vehicle`` asked for by ``opts``.

    Raises
    ------
    EvsimInputError
        A supply of 0 or above 1 MW, an end SoC below the start, DC asked of a car
        without a DC curve, AC of one without a charger, a step or temperature out of
        bounds: the message names the option (``--ac-kw``, ``--to``...) and its value.
    """
    bat = vehicle.battery
    soc0 = _soc(opts.soc_from, "empty", bat.soc_min, "--from")
    soc1 = _soc(opts.soc_to, "full", bat.soc_full, "--to")
    if soc1 < soc0:
        raise _bad(f"the end SoC is below the start SoC ({soc0:g})", "--to", opts.soc_to)
    if not (math.isfinite(opts.charger_loss_scale) and 0.0 <= opts.charger_loss_scale <= 10.0):
        raise _bad("must be within 0..10", "charger_loss_scale", opts.charger_loss_scale)
    if not (math.isfinite(opts.dt_s) and 0.0 < opts.dt_s <= 600.0):
        raise _bad("must be above 0 and at most 600 s", "--dt", opts.dt_s)
    for option, x in (("--duration-s", opts.duration_s), ("--energy-wh", opts.energy_wh)):
        if x is not None and not (math.isfinite(x) and x > 0.0):
            raise _bad("must be a positive number", option, x)
    ambient = vehicle.environment.ambient_c if opts.ambient_c is None else opts.ambient_c
    pack0 = ambient if opts.pack_temp_c is None else opts.pack_temp_c
    for option, x in (("--ambient-c", ambient), ("--pack-temp-c", pack0)):
        if not (math.isfinite(x) and TEMP_MIN_C <= x <= TEMP_MAX_C):
            raise _bad(f"must be within {TEMP_MIN_C:g}..{TEMP_MAX_C:g} degC", option, x)
    kind, supply_dc_w, supply_kw, loss_dc, loss = _supply(vehicle, opts, ambient)
    cv = vehicle.compile()
    p = cv.params[0]
    charging = vehicle.charging
    bt = vehicle.battery_thermal
    heater_w, on_c, off_c = _heater(vehicle, opts)
    duration = opts.duration_s if opts.duration_s is not None else MAX_SESSION_S
    _check_steps(duration, opts)
    curve_soc, curve_w = _dc_curve(vehicle)
    cabin_w = _cabin_w(vehicle, opts, ambient, duration)
    session = record(
        SESSION,
        dt_s=opts.dt_s,
        max_steps=math.ceil(duration / opts.dt_s - 1e-9),
        soc_start=soc0,
        soc_target=soc1,
        energy_target_wh=opts.energy_wh or 0.0,
        ambient_c=ambient,
        pack_start_c=pack0,
        supply_dc_w=supply_dc_w,
        charger_loss_factor=_loss_factor(vehicle, ambient) * opts.charger_loss_scale,
        cells_series=p["cells_series"],
        cells_parallel=p["cells_parallel"],
        cell_capacity_ah=p["cell_capacity_ah"],
        cell_voltage_max_v=p["cell_voltage_max_v"],
        coulombic_efficiency=(
            charging.coulombic_efficiency
            if charging is not None and charging.coulombic_efficiency is not None
            else p["coulombic_efficiency"]
        ),
        cutoff_current_a=(charging.cutoff_c_rate if charging else 0.05) * p["cell_capacity_ah"],
        base_load_w=max(_base_load_w(vehicle, kind) + opts.base_load_extra_w, 0.0),
        heater_w=heater_w,
        heater_on_below_c=on_c,
        heater_off_above_c=off_c,
        cooler_w=bt.cooler_w if bt else 0.0,
        cooler_cop=bt.cooler_cop if bt else 1.0,
        cooler_on_above_c=bt.cooler_on_above_c if bt else 100.0,
        cooler_off_below_c=bt.cooler_off_below_c if bt else 90.0,
        pack_heat_capacity_j_per_k=bt.heat_capacity_j_per_k if bt else 1.0,
        pack_ua_ambient_w_per_k=bt.ua_ambient_w_per_k if bt else 0.0,
        pack_entropic_coefficient_v_per_k=bt.entropic_coefficient_v_per_k if bt else 0.0,
        soc_mark=SOC_MARK,
        ac=kind == "ac",
        dc_curve=bool(curve_w.any()),
        pack_thermal=bt is not None,
    )
    tb = cv.tables
    tables = (
        tb.cell_soc,
        tb.cell_ocv_v,
        tb.cell_r0_ohm,
        tb.cell_r1_ohm,
        tb.cell_c1_f,
        tb.thermal,
        np.ascontiguousarray(loss_dc),
        np.ascontiguousarray(loss),
        curve_soc,
        curve_w,
        cabin_w,
    )
    return Prepared(session, tables, kind, supply_kw)


#: The climate control's own step while the cabin is held [s] (its trace is averaged
#: onto the session's steps): the drive's cabin model is stepped at a second or less.
CABIN_DT_S = 1.0
#: How long the held cabin's draw is followed [s]; beyond, its last value holds: at a
#: constant ambient the cabin and its interior settle within an hour (the slowest, an
#: interior of ~100 kJ/K on ~40 W/K, in about 2500 s), and the work stays bounded.
CABIN_HORIZON_S = 6 * 3600.0


def _cabin_w(
    vehicle: Vehicle, opts: ChargeOptions, ambient_c: float, duration_s: float
) -> np.ndarray:
    """The cabin's climate-control draw per session step [W] (``opts.cabin_setpoint_c``;
    one 0 without it): the vehicle's climate model at standstill from a cabin soaked at
    the ambient (:func:`evsim.simulation.climate.hvac_trace_w`), stepped at
    :data:`CABIN_DT_S` and averaged onto the session's steps, over the first
    :data:`CABIN_HORIZON_S` (the loop holds the last value beyond)."""
    if opts.cabin_setpoint_c is None:
        if opts.solar_w_per_m2 is not None:
            raise _bad(
                "needs --cabin-setpoint-c (the sun matters to a held cabin)",
                "--solar-w-per-m2",
                opts.solar_w_per_m2,
            )
        return np.zeros(1)
    from ..simulation.climate import hvac_trace_w
    from ..simulation.options import RunOptions, option_specs

    t, sun = opts.cabin_setpoint_c, opts.solar_w_per_m2
    specs = option_specs()  # the run options' own bounds and messages
    for name, value in (("cabin_setpoint_c", t), ("solar_w_per_m2", sun)):
        spec = specs[name]
        if not spec.valid(value):
            raise _bad(spec.error(value), spec.flag or name, value)
    dt = opts.dt_s
    steps = math.ceil(min(duration_s, CABIN_HORIZON_S) / dt - 1e-9)
    fine = min(dt, CABIN_DT_S)
    n = math.ceil(steps * dt / fine) + 1
    power, _ = hvac_trace_w(
        vehicle, np.full(n, ambient_c), fine, t, options=RunOptions(solar_w_per_m2=sun)
    )
    # the mean over each session step: the trace's energy at the step boundaries
    energy_j = np.concatenate(([0.0], np.cumsum(power[:-1]) * fine))
    t_fine = np.arange(n) * fine
    at = np.interp(np.arange(steps + 1) * dt, t_fine, energy_j)
    return np.ascontiguousarray(np.diff(at) / dt)


def _check_steps(duration_s: float, opts: ChargeOptions) -> None:
    """The session's most steps within the ``max_steps`` limit (:mod:`evsim.limits`): it
    bounds the record's memory and the loop's work."""
    from ..limits import exceeded, limit

    steps = duration_s / opts.dt_s
    if steps > limit("max_steps"):
        given = opts.duration_s is not None
        raise exceeded(
            "max_steps",
            f"up to {steps:,.0f} steps ({duration_s:,.0f} s"
            f"{'' if given else ', the longest session'} at dt {opts.dt_s:g} s)",
            field="--duration-s" if given else "--dt",
        )


def _base_load_w(vehicle: Vehicle, kind: str) -> float:
    """The car's draw while plugged in: ``charging.base_load_w``, else the base load;
    none on AC where the charger's curve was measured on the whole car and so holds it
    (``charger.curve_includes_base_load``)."""
    oc = vehicle.charger
    if (
        kind == "ac"
        and oc is not None
        and oc.efficiency_by_grid_power_w
        and oc.curve_includes_base_load
    ):
        return 0.0
    ch = vehicle.charging
    if ch is not None and ch.base_load_w is not None:
        return ch.base_load_w
    return vehicle.auxiliaries.base_load_w


def _heater(vehicle: Vehicle, opts: ChargeOptions) -> tuple[float, float, float]:
    """The pack heater while plugged in: its heat [W] and its thermostat's points [degC]
    (preconditioning: on below ``precondition_c`` less 5 K, off at it)."""
    ch = vehicle.charging
    bt = vehicle.battery_thermal
    heater_w = ch.heater_w if ch is not None and ch.heater_w > 0.0 else (bt.heater_w if bt else 0.0)
    if opts.precondition:
        if heater_w <= 0.0 or bt is None:
            raise _bad(
                f"the vehicle {vehicle.name} has no pack heater (charging.heater_w)",
                "--precondition",
                True,
            )
        target = ch.precondition_c if ch is not None else 25.0
        return heater_w, target - 5.0, target
    if ch is not None:
        return ch.heater_w, ch.heater_on_below_c, ch.heater_off_above_c
    return 0.0, 0.0, 5.0


def run_prepared(prep: Prepared, record_steps: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Run the loop: (the per-step record, the totals record)."""
    from .loop import charge_loop

    s = prep.session[0]
    rows = int(s["max_steps"]) if record_steps else 1
    out = np.zeros((max(rows, 1), len(CHANNELS)))
    tot = np.zeros(1, dtype=TOTALS)
    charge_loop(prep.session, *prep.tables, out, tot)
    n = int(tot[0]["steps"])
    return (out[:n] if record_steps else out[:0]), tot


def charge(vehicle: Vehicle, options: ChargeOptions | None = None) -> ChargeResult:
    """A charging session of ``vehicle`` (:class:`ChargeOptions`; default: from the
    depletion point to full at the on-board charger's limit).

    Returns
    -------
    ChargeResult
        Energies, losses by part, times and the time series (:mod:`evsim.charging.result`).
    """
    from .result import ChargeResult

    opts = options or ChargeOptions()
    prep = prepare(vehicle, opts)
    out, tot = run_prepared(prep, opts.record)
    return ChargeResult(vehicle.name, prep, out, tot[0], opts.cabin_setpoint_c)


def charge_to(
    vehicle: Vehicle,
    soc_from: float,
    soc_to: float,
    dc_kw: float,
    pack_temp_c: float | None = None,
    ambient_c: float | None = None,
    *,
    dt_s: float = 5.0,
) -> ChargeResult:
    """A DC session from ``soc_from`` to ``soc_to`` with only its totals kept: the call a
    trip planner makes for every station and arrival SoC (about half a millisecond each
    once the vehicle is compiled; :func:`charge` for the time series).

    Parameters
    ----------
    vehicle : Vehicle
        The car (its ``charging.dc_power_kw_by_soc`` is its limit).
    soc_from, soc_to : float
        Arrival and departure SoC, 0..1.
    dc_kw : float
        The station's power [kW].
    pack_temp_c : float, optional
        Pack temperature on arrival [degC]; None: the ambient.
    ambient_c : float, optional
        Ambient temperature [degC]; None: ``environment.ambient_c``.
    dt_s : float
        Time step [s] (5 s: the time within a few seconds of 1 s steps).

    Returns
    -------
    ChargeResult
        ``duration_s``, ``wall_energy_wh``, ``losses_wh`` ... (no time series).
    """
    opts = ChargeOptions(
        soc_from=soc_from,
        soc_to=soc_to,
        dc_kw=dc_kw,
        pack_temp_c=pack_temp_c,
        ambient_c=ambient_c,
        dt_s=dt_s,
        record=False,
    )
    return charge(vehicle, opts)


__all__ = ["ChargeOptions", "charge", "charge_to", "prepare"]
