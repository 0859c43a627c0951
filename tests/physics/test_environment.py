"""Air pressure and density (evsim.physics.environment)."""

from __future__ import annotations

import pytest

from evsim.physics.environment import air_density_kgpm3, barometric_pressure_pa


def test_density_at_standard_conditions():
    # 101325 / (287.05 * 293.15) = 1.2041 kg/m^3 (dry air at 20 degC, sea level);
    # 1e-4 covers the rounding of the hand value.
    assert air_density_kgpm3(20.0, 101_325.0) == pytest.approx(1.2041, abs=1e-4)


def test_density_in_the_cold_and_at_sae_reference():
    # -17 degC: 101325 / (287.05 * 256.15) = 1.3780; SAE J1263 20 degC, 98.21 kPa:
    # 98210 / (287.05 * 293.15) = 1.1671 (hand values, rounded to 1e-4).
    assert air_density_kgpm3(-17.0, 101_325.0) == pytest.approx(1.3780, abs=1e-4)
    assert air_density_kgpm3(20.0, 98_210.0) == pytest.approx(1.1671, abs=1e-4)


def test_pressure_with_altitude():
    # ISO 2533: 101325 Pa at 0 m; 89 875 Pa at 1000 m and 79 495 Pa at 2000 m (standard
    # atmosphere tables). The fitted power law matches them to better than 10 Pa.
    assert barometric_pressure_pa(0.0) == pytest.approx(101_325.0)
    assert barometric_pressure_pa(1000.0) == pytest.approx(89_875.0, abs=10.0)
    assert barometric_pressure_pa(2000.0) == pytest.approx(79_495.0, abs=10.0)
