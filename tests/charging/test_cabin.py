"""The cabin held at a set point while plugged in (``--cabin-setpoint-c``): the vehicle's
climate model at standstill, its draw part of the base load."""

from __future__ import annotations

import json

import numpy as np
import pytest

import evsim
from evsim.charging import ChargeOptions, charge
from evsim.physics.hvac import CP_AIR_J_PER_KG_K
from evsim.simulation.climate import hvac_trace_w
from evsim.simulation.options import RunOptions


@pytest.fixture(scope="module")
def i3():
    return evsim.load_vehicle("bmw-i3-2014-bev")


def _held(i3, duration_s: float, ac_kw: float = 7.4, **kw) -> dict:
    opts = ChargeOptions(
        soc_from=0.06, soc_to=1.0, ac_kw=ac_kw, ambient_c=-10.0, duration_s=duration_s, **kw
    )
    return charge(i3, opts).summary


def test_the_held_cabin_settles_at_the_steady_load_worked_by_hand(i3):
    # the i3's cabin is one mass: once it holds 21 degC at -10 degC the heater makes up the
    # body's 40 W/K and the fresh air at the middle fan level, 0.048 kg/s x 1006
    # J/(kg K), over 31 K, less the occupant's 100 W, at a COP of 1, plus the 100 W blower:
    # (40 + 48.288) x 31 - 100 + 100 = 2736.93 W. The fourth hour of a session (the
    # difference of a 4 h and a 3 h one, the 7.4 kW supply covering it and still charging)
    # draws it within 0.1 % (the pull-down is over in minutes)
    h = i3.hvac
    m = h.fan_air_kg_per_s[h.fan]
    steady_w = (h.ua_w_per_k + m * CP_AIR_J_PER_KG_K) * 31.0 - h.occupant_w + h.blower_w
    assert steady_w == pytest.approx((40.0 + 0.048 * CP_AIR_J_PER_KG_K) * 31.0, rel=1e-12)
    three, four = (_held(i3, d * 3600.0, cabin_setpoint_c=21.0) for d in (3, 4))
    assert three["stop_reason"] == four["stop_reason"] == "duration"
    assert four["cabin_energy_wh"] - three["cabin_energy_wh"] == pytest.approx(steady_w, rel=1e-3)


def test_the_cabins_draw_is_the_climate_models_trace_and_in_the_base_load(i3):
    # 30 min at 1 s steps: the session's cabin energy is the standstill trace of the drive's
    # climate model from a soaked cabin, summed (the same numbers: rel 1e-12)
    on = _held(i3, 1800.0, cabin_setpoint_c=21.0, solar_w_per_m2=300.0)
    off = _held(i3, 1800.0)
    power, _ = hvac_trace_w(
        i3,
        np.full(1801, -10.0),
        1.0,
        21.0,
        options=RunOptions(solar_w_per_m2=300.0),
    )
    assert on["cabin_energy_wh"] == pytest.approx(power[:1800].sum() / 3600.0, rel=1e-12)
    assert off["cabin_energy_wh"] == 0.0
    # it is a part of the base load; the books close with it
    assert on["losses_wh"]["base_load"] - off["losses_wh"]["base_load"] == pytest.approx(
        on["cabin_energy_wh"], rel=1e-12
    )
    assert on["wall_energy_wh"] == pytest.approx(
        on["stored_energy_wh"] + sum(on["losses_wh"].values()), rel=1e-9
    )
    # the supply covers the cabin first: less goes into the battery
    assert on["battery_energy_in_wh"] < off["battery_energy_in_wh"]


def test_cli_cabin_held_while_charging(run_cli):
    proc = run_cli(
        "charge", "--from", "0.5", "--to", "0.6", "--ambient-c", "35",
        "--cabin-setpoint-c", "22", "--json",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["cabin_setpoint_c"] == 22.0 and out["cabin_energy_wh"] > 0.0


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (["--cabin-setpoint-c", "50"], ["--cabin-setpoint-c", "50", "5..35"]),
        (["--cabin-setpoint-c", "nan"], ["--cabin-setpoint-c", "nan"]),
        (["--solar-w-per-m2", "300"], ["--solar-w-per-m2", "--cabin-setpoint-c"]),
        (
            ["--cabin-setpoint-c", "21", "--solar-w-per-m2", "-5"],
            ["--solar-w-per-m2", "-5"],
        ),
    ],
)
def test_cli_cabin_bad_input(run_cli, one_line_error, args, needles):
    proc = run_cli("charge", "--from", "0.5", "--to", "0.6", *args)
    assert proc.returncode == 1
    one_line_error(proc.stderr, *needles)


def test_the_held_cabin_is_followed_for_six_hours_then_held(i3):
    # beyond CABIN_HORIZON_S (6 h) the loop holds the settled draw: at 5 kW from the wall
    # (about 1.7 kW left for the battery) a 7 h session is still charging, and its seventh
    # hour draws the steady 2736.93 W of the test above (rel 1e-3); a 600 s step over
    # 40 h allocates no more than 6 h of the cabin's draw (36 steps)
    from evsim.charging.session import CABIN_HORIZON_S, prepare

    assert CABIN_HORIZON_S == 6 * 3600.0
    six, seven = (_held(i3, d * 3600.0, ac_kw=5.0, cabin_setpoint_c=21.0) for d in (6, 7))
    assert six["stop_reason"] == seven["stop_reason"] == "duration"
    steady_w = (40.0 + 0.048 * CP_AIR_J_PER_KG_K) * 31.0
    assert seven["cabin_energy_wh"] - six["cabin_energy_wh"] == pytest.approx(steady_w, rel=1e-3)
    long = prepare(
        i3,
        ChargeOptions(soc_from=0.5, duration_s=40 * 3600.0, dt_s=600.0, cabin_setpoint_c=21.0),
    )
    assert long.tables[-1].shape == (36,)
