"""UN GTR 15 (WLTP) Annex 8: pure electric range by the consecutive cycle procedure.

A pure electric vehicle drives WLTCs back to back from full charge until the
break-off criterion. From the DC energy ``dE_j`` and distance ``d_j`` of each cycle:

* usable battery energy ``UBE = sum_j dE_j``, up to break-off (the last, incomplete
  cycle included);
* ``EC_DC,j = dE_j / d_j`` for each complete cycle ``j = 1..k``;
* weighting factors ``K_1 = dE_1 / UBE`` and ``K_j = (1 - K_1) / (k - 1)`` for
  ``j = 2..k``: the first cycle, driven from full charge, counts by its share of the
  energy, the others equally;
* ``EC_DC = sum_j K_j EC_DC,j`` and the pure electric range ``PER = UBE / EC_DC``;
* the electric energy consumption from the wall ``EC = E_AC / PER``, with ``E_AC`` the
  AC energy to recharge.

(GTR 15 Annex 8, paragraph 4.4.2; the paragraph numbers follow Amendment 4.)
"""

from __future__ import annotations

import numpy as np

from ..units import J_PER_WH


def k_factors(first_cycle_wh: float, ube_wh: float, n_complete: int) -> np.ndarray:
    """Weighting factors ``K_1 = dE_1/UBE``, ``K_j = (1 - K_1)/(k - 1)`` [-].

    Parameters
    ----------
    first_cycle_wh : float
        DC energy of the first cycle, dE_1 [W h].
    ube_wh : float
        Usable battery energy UBE [W h].
    n_complete : int
        Complete cycles k (>= 1); with one, K_1 = 1.
    """
    if n_complete <= 1:
        return np.ones(1)
    k1 = first_cycle_wh / ube_wh
    return np.concatenate([[k1], np.full(n_complete - 1, (1.0 - k1) / (n_complete - 1))])


def weighted_dc_consumption_wh_per_km(
    cycle_wh: np.ndarray, cycle_km: np.ndarray, k: np.ndarray
) -> float:
    """``EC_DC = sum_j K_j dE_j / d_j`` over the complete cycles [W h/km]."""
    return float(np.sum(k * np.asarray(cycle_wh) / np.asarray(cycle_km)))


def pure_electric_range_km(ube_wh: float, ec_dc_wh_per_km: float) -> float:
    """``PER = UBE / EC_DC`` [km]."""
    return ube_wh / ec_dc_wh_per_km


def per_cycle_split(
    power_w: np.ndarray, speed_mps: np.ndarray, dt_s: float, steps_per_cycle: int
) -> tuple[np.ndarray, np.ndarray, float, float]:
    """DC energy and distance of each complete cycle of a run, and of the whole run.

    Parameters
    ----------
    power_w, speed_mps : numpy.ndarray
        Battery power (positive on discharge) and speed at the start of each step; the
        last row is the final state (as :class:`evsim.Result` holds them).
    dt_s : float
        Time step [s].
    steps_per_cycle : int
        Steps in one cycle.

    Returns
    -------
    cycle_wh, cycle_km : numpy.ndarray
        Per complete cycle [W h], [km].
    total_wh, total_km : float
        The whole run, the incomplete last cycle included.
    """
    e = power_w[:-1] * dt_s / J_PER_WH
    d = 0.5 * (speed_mps[:-1] + speed_mps[1:]) * dt_s / 1000.0
    k = e.size // steps_per_cycle
    n = k * steps_per_cycle
    return (
        e[:n].reshape(k, steps_per_cycle).sum(axis=1),
        d[:n].reshape(k, steps_per_cycle).sum(axis=1),
        float(e.sum()),
        float(d.sum()),
    )
