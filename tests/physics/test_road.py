"""Real roads (evsim.physics.road, eq R1-R3): tyres, surface and wind."""

from __future__ import annotations

import math

import numpy as np
import pytest

import evsim
from evsim.physics.road import (
    direction_averaged_air_speed_square_mps2,
    road_rolling_factor,
    wind_along_path_mps,
)

BEV = "bmw-i3-2014-bev"


def test_factors_by_hand():
    # R1: winter tyres (9.8/8.4 = 1.17) on a wet road (1.15): 1.3455
    assert road_rolling_factor("winter", "wet") == pytest.approx(1.17 * 1.15)
    assert road_rolling_factor("summer", "dry") == 1.0
    # R2: 10 m/s head-on is -10 along the path (eq 28 counts a tailwind positive)
    assert wind_along_path_mps(10.0, 0.0) == pytest.approx(-10.0)
    assert wind_along_path_mps(10.0, 180.0) == pytest.approx(10.0)
    assert wind_along_path_mps(10.0, 90.0) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("speed", [0.0, 1.0, 2.5, 5.0, 7.5, 9.0, 10.0, 15.0, 30.0])
def test_direction_average_is_the_mean_over_a_uniform_angle(speed):
    # R3 against the mean over 200,000 angles of (V - W cos t)|V - W cos t|, W = 10 m/s;
    # the quadrature is exact to about 1e-8 of W^2
    w = 10.0
    t = np.linspace(0.0, 2.0 * math.pi, 200_000, endpoint=False)
    x = speed - w * np.cos(t)
    assert direction_averaged_air_speed_square_mps2(speed, w) == pytest.approx(
        float(np.mean(x * np.abs(x))), abs=1e-5 * w * w
    )
    assert direction_averaged_air_speed_square_mps2(speed, 0.0) == speed * speed


def _cruise(speed_mps: float) -> evsim.Cycle:
    t = np.arange(0.0, 301.0)
    return evsim.Cycle("cruise", t, np.full(t.size, speed_mps))


def test_the_options_reach_the_road_load():
    v = evsim.load_vehicle(BEV)
    c = _cruise(20.0)

    def steady(**kw):
        r = evsim.simulate(v, c, **kw)
        return r.channel("aero_force_n")[-50:-1].mean(), r.channel("rolling_force_n")[-50:-1].mean()

    aero0, roll0 = steady()
    # winter tyres on snow: the rolling force times 1.17 * 1.5 (the speed held within
    # the driver's 0.1 %, so 0.5 % on the force)
    _, roll = steady(tyres="winter", road="snow")
    assert roll == pytest.approx(roll0 * 1.17 * 1.5, rel=5e-3)
    # 5 m/s head-on: C (20 + 5)^2 against C 20^2
    aero, _ = steady(wind_mps=5.0, wind_deg=0.0)
    assert aero == pytest.approx(aero0 * (25.0 / 20.0) ** 2, rel=5e-3)
    # 5 m/s from any direction at 20 m/s: 20^2 + 5^2/2 over 20^2
    aero, _ = steady(wind_mps=5.0)
    assert aero == pytest.approx(aero0 * (400.0 + 12.5) / 400.0, rel=5e-3)
    with pytest.raises(evsim.EvsimInputError, match="tyres"):
        evsim.simulate(v, c, tyres="spiked")
