"""GTR 15 Annex 8 pure electric range (consecutive cycle procedure), worked by hand."""

import numpy as np
import pytest

from evsim.procedures.gtr15 import (
    k_factors,
    per_cycle_split,
    pure_electric_range_km,
    weighted_dc_consumption_wh_per_km,
)


def test_k_factors():
    # dE_1 = 3000 Wh of UBE = 15 000 Wh, four complete cycles: K_1 = 0.2, the rest
    # (1 - 0.2)/3 = 0.26667 each; they sum to 1.
    k = k_factors(3000.0, 15000.0, 4)
    np.testing.assert_allclose(k, [0.2, 0.8 / 3, 0.8 / 3, 0.8 / 3], rtol=1e-12)
    assert k.sum() == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_array_equal(k_factors(3000.0, 3500.0, 1), [1.0])


def test_per_of_a_hand_worked_run():
    # Cycles: 3000 Wh over 23.266 km (128.94 Wh/km), then three of 2800 Wh (120.35 Wh/km);
    # UBE 15 000 Wh with 1600 Wh in the broken-off fifth cycle. EC_DC = 0.2 * 128.944 +
    # 0.8 * 120.347 = 122.067 Wh/km; PER = 15 000 / 122.067 = 122.884 km.
    wh = np.array([3000.0, 2800.0, 2800.0, 2800.0])
    km = np.full(4, 23.266)
    ec = weighted_dc_consumption_wh_per_km(wh, km, k_factors(3000.0, 15000.0, 4))
    assert ec == pytest.approx(0.2 * 3000 / 23.266 + 0.8 * 2800 / 23.266, rel=1e-12)
    assert ec == pytest.approx(122.067, abs=1e-3)
    assert pure_electric_range_km(15000.0, ec) == pytest.approx(122.884, abs=1e-3)


def test_per_cycle_split():
    # 2 complete cycles of 3 steps and one extra step; dt 3600 s so W becomes Wh.
    p = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 0.0])
    v = np.full(8, 1000.0 / 3600.0)  # 1 km per step
    wh, km, total_wh, total_km = per_cycle_split(p, v, 3600.0, 3)
    np.testing.assert_allclose(wh, [6.0, 15.0])
    np.testing.assert_allclose(km, [3.0, 3.0])
    assert total_wh == pytest.approx(28.0) and total_km == pytest.approx(7.0)
