"""The Monte Carlo band over a charging session (evsim.studies.charge_band)."""

from __future__ import annotations

import pytest

import evsim
from evsim.charging import ChargeOptions, charge
from evsim.studies.charge_band import ChargeUncertaintySpec, charge_band

OPTS = ChargeOptions(soc_from=0.3, soc_to=0.5, ac_kw=7.4, ambient_c=23.0, dt_s=10.0)


@pytest.fixture(scope="module")
def i3():
    return evsim.load_vehicle("bmw-i3-2014-bev")


def test_no_spread_gives_the_point(i3):
    band = charge_band(i3, OPTS, 5, seed=1, spec=ChargeUncertaintySpec.load().scaled(0.0))
    point = band["point"]["duration_s"]
    assert band["duration_s"] == {"p10": point, "p50": point, "p90": point}


def test_band_is_ordered_and_reproducible(i3):
    a = charge_band(i3, OPTS, 30, seed=7)
    b = charge_band(i3, OPTS, 30, seed=7)
    assert a.summary == b.summary
    d = a["wall_energy_wh"]
    assert d["p10"] < d["p50"] < d["p90"]
    assert len(a.to_pandas()) == 30


def test_shipped_distributions_name_their_sources():
    spec = ChargeUncertaintySpec.load()
    assert all(getattr(spec, n).source for n in spec.inputs())


def test_charger_loss_scale_by_hand(i3):
    # twice the loss at 23 degC (the curve's reference): the output falls between the
    # curve's last two points, (6290 W grid, 0.8920) and (7030 W, 0.8938), i.e. DC 5610.68
    # and 6283.414 W with losses 679.32 and 746.586 W, slope m = 0.099990; solving
    # dc + 2 (679.32 + m (dc - 5610.68)) = 7400 gives dc = 7163.38 / (1 + 2 m) = 5969.6 W,
    # all of it into the battery: the curve holds the car's own draw (60 equal steps,
    # the slope to 5 digits: rel 1e-5)
    r = charge(
        i3,
        ChargeOptions(
            soc_from=0.4, duration_s=600, ac_kw=7.4, ambient_c=23, dt_s=10, charger_loss_scale=2
        ),
    )
    m = (746.586 - 679.32) / (6283.414 - 5610.68)
    dc_w = (7400 - 2 * 679.32 + 2 * m * 5610.68) / (1 + 2 * m)
    assert dc_w == pytest.approx(5969.6, abs=0.1)
    assert r["battery_energy_in_wh"] == pytest.approx(dc_w * 600 / 3600, rel=1e-5)
