"""The recharge after a run (evsim.charging.recharge): the measured ratio where the car
has one, else a Level 2 session from the run's end SoC back to its start."""

from __future__ import annotations

import pytest

import evsim
from evsim.charging import ChargeOptions, charge
from evsim.charging.recharge import RECHARGE_DT_S, recharge_after, recharge_session
from evsim.errors import EvsimInputError

BUILT = "nissan-leaf-2016-30kwh"


@pytest.fixture(scope="module")
def i3():
    return evsim.load_vehicle("bmw-i3-2014-bev")


@pytest.fixture(scope="module")
def leaf():
    return evsim.load_vehicle(BUILT)


def test_measured_ratio_is_taken_as_measured(i3):
    # the i3 carries Argonne's recharges: 18564 Wh of DC took 21053 Wh at 22 degC, the
    # ratio 0.8818 (the table's digits); 1000 Wh drawn then cost 1000 / 0.8818 Wh
    rc = recharge_after(i3, 1000.0, 0.5, 0.9, 22.0)
    assert rc is not None and rc.source == "measured" and rc.session is None
    assert rc.ratio == pytest.approx(0.8818, abs=1e-12)
    assert rc.wall_energy_wh == pytest.approx(1000.0 / 0.8818, rel=1e-12)


def test_session_puts_back_the_soc_the_run_took(leaf):
    # a built car has no measured ratio: the wall energy is the session's own, from the
    # end SoC up to the start at the charger's limit, and the ratio is drawn / wall
    rc = recharge_after(leaf, 5000.0, 0.6, 0.9, 25.0)
    assert rc is not None and rc.source == "session"
    direct = charge(
        leaf, ChargeOptions(soc_from=0.6, soc_to=0.9, ambient_c=25.0, dt_s=RECHARGE_DT_S)
    )
    assert rc.wall_energy_wh == pytest.approx(direct["wall_energy_wh"], rel=1e-12)
    assert rc.ratio == pytest.approx(5000.0 / direct["wall_energy_wh"], rel=1e-12)
    assert direct["soc_end"] == pytest.approx(0.9, abs=1e-3)
    # the summary closes: wall = stored + losses by part (the session's books)
    f = rc.session.figures
    assert f["wall_energy_wh"] == pytest.approx(
        f["stored_energy_wh"] + sum(f["losses_wh"].values()), rel=1e-9
    )


def test_nothing_drawn_nothing_to_put_back(leaf):
    # a run that ended above its start (downhill) needs no recharge
    rc = recharge_after(leaf, -200.0, 0.91, 0.9, 25.0)
    assert rc is not None and rc.wall_energy_wh == 0.0 and rc.ratio is None
    assert recharge_session(leaf, 0.91, 0.9, 25.0) is None


@pytest.mark.parametrize("name", ["bmw-i3-2014-bev", BUILT])
@pytest.mark.parametrize("ambient_c", [-10.0, 25.0])
def test_five_second_steps_hold_the_energy_of_one_second_steps(name, ambient_c):
    # the recharge runs at 5 s steps; over a whole refill the wall energy is within
    # 0.05 % of 1 s steps (the CV taper and the heater's thermostat resolve to a step:
    # measured up to 0.023 %, cold, on these cars and the Bolt)
    v = evsim.load_vehicle(name)
    w = [
        charge(v, ChargeOptions(soc_from=0.06, soc_to=1.0, ambient_c=ambient_c, dt_s=dt))[
            "wall_energy_wh"
        ]
        for dt in (1.0, RECHARGE_DT_S)
    ]
    assert w[1] == pytest.approx(w[0], rel=5e-4)


def test_a_run_of_a_built_car_reports_its_session(leaf):
    r = evsim.simulate(leaf, "udds", ambient_c=25.0)
    s = r.summary
    assert s["recharge_source"] == "session"
    # plugged in with the pack as the drive left it
    assert s["pack_temp_end_c"] is not None and s["pack_temp_end_c"] > 25.0
    session = recharge_session(leaf, s["soc_end"], s["soc_start"], 25.0, s["pack_temp_end_c"])
    assert s["wall_energy_wh"] == pytest.approx(session["wall_energy_wh"], rel=1e-12)
    assert s["charger_efficiency"] == pytest.approx(
        s["battery_energy_wh"] / s["wall_energy_wh"], rel=1e-12
    )


def test_range_sets_the_session_beside_the_measured_ratio(i3):
    from evsim.simulation.depletion import range_to_depletion

    rr = range_to_depletion(i3, "udds", ambient_c=22.0, thermal="off", hvac="off", dt_s=0.4)
    s = rr.summary
    assert s["recharge_source"] == "measured"
    assert s["charger_efficiency"] == pytest.approx(0.8818, abs=1e-12)
    rs = s["recharge_session"]
    # the session refills the whole SoC window the drive emptied, 0.06 -> 1.0
    session = recharge_session(i3, s["soc_end"], s["soc_start"], 22.0)
    assert rs["wall_energy_wh"] == pytest.approx(session["wall_energy_wh"], rel=1e-12)
    assert rs["ratio"] == pytest.approx(s["battery_energy_wh"] / rs["wall_energy_wh"], rel=1e-12)
    assert set(rs["losses_wh"]) == {"charger", "battery", "base_load", "heater"}


def test_a_charger_needs_a_curve_or_measured_ratios(tmp_path):
    f = tmp_path / "car.yaml"
    f.write_text(
        "extends: bmw-i3-2014-bev\nname: no-curve\n"
        "charger:\n  efficiency_by_ambient_c: []\n  efficiency_by_grid_power_w: []\n",
        encoding="utf-8",
    )
    with pytest.raises(EvsimInputError) as e:
        evsim.load_vehicle(f)
    msg = str(e.value)
    assert "efficiency_by_grid_power_w" in msg and "efficiency_by_ambient_c" in msg
    assert "car.yaml" in msg


def test_a_pack_the_drive_left_hot_is_held_within_the_sessions_bounds(leaf):
    # a run's own end temperature is no user's option: past 70 degC the recharge starts
    # at 70 degC (the bound of --pack-temp-c) instead of refusing the run's summary
    hot = recharge_session(leaf, 0.5, 0.9, 25.0, pack_temp_c=85.0)
    at_bound = recharge_session(leaf, 0.5, 0.9, 25.0, pack_temp_c=70.0)
    assert hot is not None and at_bound is not None
    assert hot["pack_temp_start_c"] == 70.0
    assert hot["wall_energy_wh"] == at_bound["wall_energy_wh"]
    with pytest.raises(EvsimInputError, match="--pack-temp-c"):
        charge(leaf, ChargeOptions(soc_from=0.5, soc_to=0.9, pack_temp_c=85.0))
