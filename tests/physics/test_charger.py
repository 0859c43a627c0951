"""On-board charger (evsim.physics.charger) and the preset's table."""

from __future__ import annotations

import numpy as np
import pytest

from evsim import load_vehicle
from evsim.physics.charger import charger_efficiency, wall_energy_wh

T = np.array([-17.0, -4.0, 4.0, 22.0, 35.0])
E = np.array([0.8260, 0.8591, 0.8692, 0.8818, 0.8745])


def test_efficiency_interpolates_and_holds_at_the_ends():
    # Halfway between 4 and 22 degC (13 degC): (0.8692 + 0.8818)/2 = 0.8755.
    assert charger_efficiency(13.0, T, E) == pytest.approx(0.8755, abs=1e-12)
    assert charger_efficiency(-40.0, T, E) == pytest.approx(0.8260)
    assert charger_efficiency(50.0, T, E) == pytest.approx(0.8745)


def test_wall_energy():
    # 18564 Wh of DC energy at 22 degC took 21053 Wh from the wall (the D3 recharge the
    # table comes from); the 4-digit efficiency reproduces it to 1 Wh.
    assert wall_energy_wh(18564.0, 0.8818) == pytest.approx(21053.0, abs=1.0)
    assert wall_energy_wh(-50.0, 0.88) == 0.0  # net regeneration: nothing to recharge


def test_preset_table_matches_the_recharge_ratios():
    ch = load_vehicle("bmw-i3-2014-bev").charger
    assert ch is not None
    for t, dc, ac in (
        (22, 18564, 21053),
        (35, 18834, 21538),
        (4, 18025, 20737),
        (-4, 17635, 20527),
        (-17, 16626, 20128),
    ):
        # 4 decimals in the file: within 5e-5 of the ratio.
        assert ch.efficiency(t) == pytest.approx(dc / ac, abs=5e-5)
