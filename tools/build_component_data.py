"""Build evsim's shipped component parameter tables from public reference data.

Run from anywhere as::

    python tools/build_component_data.py [--shared PATH] [--out PATH]

``--shared`` is the reference-data folder (default ``../shared/data/components``
relative to the repository root; see ``SOURCES.md`` there) and ``--out`` the
destination (default ``src/evsim/data/components``). The script writes:

* ``i3_motor_efficiency.csv`` and ``i3_inverter_efficiency.csv``: 2-D efficiency
  tables (rows = torque in Nm, negative = generating; columns = speed in rpm),
  derived from the combined machine + inverter loss map of the SUMO MMPEVEM BMW i3
  model, split into a motor and an inverter share and rescaled to published peak
  efficiencies.
* ``i3_drive_no_load_loss.csv``: the drive's loss at zero torque (machine +
  inverter, the same scaling) against speed, the part of the drive loss that a
  coast-down road load already contains.
* ``i3_60ah_cell.csv``: 1-RC Thevenin cell parameters vs SoC at 25 degC (OCV, R0, R1,
  C1), from the Samsung SDI 94 Ah cell data of SimSES scaled to 60 Ah, with the
  R0/R1 split and time constant of PyBaMM's ``ECM_Example`` parameter set.
* ``i3_60ah_cell_resistance_vs_temperature.csv``: total DC resistance of the
  60 Ah cell (charge and discharge, 1 C) vs SoC at the four source temperatures.

Efficiency convention (both tables, both power-flow directions): eta = P_out / P_in.
The simulator uses P_elec = P_mech / (eta_m * eta_i) when motoring and
P_elec = P_mech * eta_m * eta_i when generating.

The output is deterministic: fixed grids, fixed column order, floats written with
6 significant digits. See ``src/evsim/data/components/DATA.md`` for the data note.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import numpy as np
import pandas as pd

# ----------------------------------------------------------------------------------
# Paths
# ----------------------------------------------------------------------------------
REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_SHARED = (REPO_ROOT / ".." / "shared" / "data" / "components").resolve()
DEFAULT_OUT = REPO_ROOT / "src" / "evsim" / "data" / "components"

# ----------------------------------------------------------------------------------
# BMW i3 (2014) drive envelope used to clip the loss map
# ----------------------------------------------------------------------------------
T_MAX_NM = 250.0  # peak torque, available up to ~4775 rpm
P_MAX_W = 125_000.0  # peak power, limits torque above ~4775 rpm
N_MAX_RPM = 11_400.0  # maximum motor speed

# Output grids of the efficiency tables
# Torque breakpoints are dense near zero, where efficiency changes fastest (it falls
# to zero as the torque vanishes while the no-load losses remain): linear interpolation
# of efficiency between 0 and 10 Nm would otherwise overstate light-load efficiency.
_TORQUE_MAG_NM = np.array([1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 25, 30, *range(40, 251, 10)])
TORQUE_GRID_NM = np.concatenate([-_TORQUE_MAG_NM[::-1], [0], _TORQUE_MAG_NM])
SPEED_GRID_RPM = np.arange(0, int(N_MAX_RPM) + 1, 300)  # 39 columns, 0..11400

# ----------------------------------------------------------------------------------
# Loss split and scaling
# ----------------------------------------------------------------------------------
INVERTER_LOSS_FRACTION = 0.30  # share of the combined source loss given to the inverter
MOTOR_LOSS_FRACTION = 1.0 - INVERTER_LOSS_FRACTION  # 0.70, share given to the machine
TARGET_MOTOR_PEAK = 0.95  # motoring peak of the motor table
TARGET_INVERTER_PEAK = 0.975  # motoring peak of the inverter table

# Constant factors applied to the motor and inverter loss shares. They are the values
# that reach the two target peaks on the output grid; build_drive_tables() re-derives
# them from the source and the targets and stops if they no longer agree.
MOTOR_LOSS_SCALE = 0.765416
INVERTER_LOSS_SCALE = 0.915882
SCALE_RTOL = 1e-5

EFFICIENCY_FLOOR = 0.05  # lowest efficiency written to either table

# Reference points reported in the summary: (torque Nm, speed rpm)
REFERENCE_POINTS = ((100, 3000), (50, 6000), (-50, 3000), (200, 2400), (-100, 6000))

# ----------------------------------------------------------------------------------
# Cell
# ----------------------------------------------------------------------------------
SOURCE_CAPACITY_AH = 94.0  # Samsung SDI 94 Ah cell (SimSES data)
TARGET_CAPACITY_AH = 60.0  # 2014 i3 cell
RESISTANCE_SCALE = SOURCE_CAPACITY_AH / TARGET_CAPACITY_AH  # R inversely prop. to capacity
CELL_TEMPERATURE_K = 298.15  # 25 degC
CELL_C_RATE = 1.0
R0_FRACTION = 0.40  # R0 share of the DC resistance (PyBaMM ECM_Example)
R1_FRACTION = 1.0 - R0_FRACTION  # 0.60
TAU_RC_S = 30.0  # R1 * C1 (PyBaMM ECM_Example)
SOC_GRID = np.round(np.arange(21) * 0.05, 10)  # 0..1 step 0.05

FLOAT_FORMAT = "%.6g"
KELVIN_OFFSET = 273.15


# ==================================================================================
# Helpers
# ==================================================================================
def rpm_to_rad_s(speed_rpm: np.ndarray | float) -> np.ndarray:
    """Convert a speed in rpm to rad/s."""
    return np.asarray(speed_rpm, dtype=float) * (2.0 * np.pi / 60.0)


def envelope_torque(speed_rpm: np.ndarray | float) -> np.ndarray:
    """Peak torque magnitude (Nm) at a speed: min(T_MAX, P_MAX / omega)."""
    omega = rpm_to_rad_s(speed_rpm)
    with np.errstate(divide="ignore"):
        t_power = np.where(omega > 0.0, P_MAX_W / np.where(omega > 0.0, omega, 1.0), np.inf)
    return np.minimum(T_MAX_NM, t_power)


def _bracket(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Interval index and weight of ``x`` on ``grid``, clamped to the grid ends."""
    xc = np.clip(x, grid[0], grid[-1])
    i = np.clip(np.searchsorted(grid, xc, side="right") - 1, 0, grid.size - 2)
    w = (xc - grid[i]) / (grid[i + 1] - grid[i])
    return i, w


def bilinear(
    row_grid: np.ndarray,
    col_grid: np.ndarray,
    values: np.ndarray,
    row: np.ndarray,
    col: np.ndarray,
) -> np.ndarray:
    """Bilinear interpolation of ``values[row, col]``, flat (clamped) outside the grid."""
    row, col = np.broadcast_arrays(np.asarray(row, float), np.asarray(col, float))
    i, wr = _bracket(row_grid, row)
    j, wc = _bracket(col_grid, col)
    return (
        values[i, j] * (1 - wr) * (1 - wc)
        + values[i + 1, j] * wr * (1 - wc)
        + values[i, j + 1] * (1 - wr) * wc
        + values[i + 1, j + 1] * wr * wc
    )


def round_sig(values: np.ndarray) -> np.ndarray:
    """Round to the precision written to the CSV files (FLOAT_FORMAT)."""
    return np.vectorize(lambda v: float(FLOAT_FORMAT % v))(values)


def write_csv(frame: pd.DataFrame, path: Path, *, index_label: str | None = None) -> None:
    """Write a table with fixed float formatting and Unix line endings."""
    frame.to_csv(
        path,
        index=index_label is not None,
        index_label=index_label,
        float_format=FLOAT_FORMAT,
        lineterminator="\n",
    )
    print(f"wrote {path} ({frame.shape[0]} rows x {frame.shape[1]} columns)")


# ==================================================================================
# Motor and inverter
# ==================================================================================
def load_loss_map(shared: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read the combined loss map and keep its non-negative torque half.

    Returns (torque grid Nm, speed grid rpm, loss W with shape (torque, speed)).
    """
    frame = pd.read_csv(shared / "bmw_i3_motor_map" / "loss_map_W.csv", index_col=0)
    torque = frame.index.to_numpy(dtype=float)
    speed = np.array([float(c) for c in frame.columns])
    loss = frame.to_numpy(dtype=float)
    if np.any(np.diff(torque) <= 0) or np.any(np.diff(speed) <= 0):
        raise ValueError("loss map grids must be strictly increasing")

    # Report how far the map is mirror-symmetric: the negative rows copy the
    # positive ones at low |T|; beyond that the source's own regen limit fills them.
    same = [
        -t
        for t, row in zip(torque, loss, strict=True)
        if t < 0 and np.allclose(row, loss[np.argmin(np.abs(torque + t))])
    ]
    print(f"loss map: negative rows equal mirrored positive rows for |T| <= {max(same):.1f} Nm")

    keep = torque >= -1e-9
    return np.abs(torque[keep]), speed, loss[keep]


def combined_loss_on_grid(
    src_torque: np.ndarray, src_speed: np.ndarray, src_loss: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Loss, shaft power and envelope mask on the output (torque, speed) grid.

    The torque magnitude is clamped to the drive envelope before the lookup, so points
    outside the envelope repeat the envelope-edge operating point at that speed.
    Returns (loss W, |shaft power| W at the evaluated point, mask of grid points
    inside the envelope), each with shape (len(TORQUE_GRID_NM), len(SPEED_GRID_RPM)).
    """
    t_abs = np.abs(TORQUE_GRID_NM.astype(float))[:, None]
    speed = SPEED_GRID_RPM.astype(float)[None, :]
    t_env = envelope_torque(speed)
    inside = t_abs <= t_env + 1e-9
    t_eval = np.minimum(t_abs, t_env)
    loss = bilinear(src_torque, src_speed, src_loss, t_eval, speed)
    power = t_eval * rpm_to_rad_s(speed)
    return loss, power, np.broadcast_to(inside, loss.shape)


def solve_loss_scales(loss: np.ndarray, power: np.ndarray) -> tuple[float, float]:
    """Scale factors that put the motoring table peaks at the two targets.

    Every table point is evaluated at an operating point inside the envelope or on its
    edge, so the peak over all motoring points (T > 0, n > 0) is the in-envelope peak.
    The motoring motor efficiency P / (P + k_m * f_m * L) peaks where f_m * L / P is
    smallest, so k_m follows in closed form; the inverter factor k_i follows the same
    way once the motor loss is fixed.
    """
    motoring = (TORQUE_GRID_NM[:, None] > 0) & (SPEED_GRID_RPM[None, :] > 0)
    p, lc = power[motoring], loss[motoring]
    k_m = (1.0 / TARGET_MOTOR_PEAK - 1.0) / np.min(MOTOR_LOSS_FRACTION * lc / p)
    l_m = k_m * MOTOR_LOSS_FRACTION * lc
    k_i = (1.0 / TARGET_INVERTER_PEAK - 1.0) / np.min(INVERTER_LOSS_FRACTION * lc / (p + l_m))
    return float(k_m), float(k_i)


def raw_efficiencies(
    loss: np.ndarray, power: np.ndarray, k_m: float, k_i: float
) -> tuple[np.ndarray, np.ndarray]:
    """Motor and inverter efficiency from the scaled loss shares; NaN where undefined."""
    l_m = k_m * MOTOR_LOSS_FRACTION * loss
    l_i = k_i * INVERTER_LOSS_FRACTION * loss
    motoring = np.broadcast_to(TORQUE_GRID_NM[:, None] > 0, loss.shape)
    p = np.where(power > 0.0, power, np.nan)  # zero torque or zero speed: undefined
    with np.errstate(divide="ignore", invalid="ignore"):
        # Motoring: DC -> inverter -> machine -> shaft.
        eta_m_mot = p / (p + l_m)
        eta_i_mot = (p + l_m) / (p + l_m + l_i)
        # Generating: shaft -> machine -> inverter -> DC.
        p_ac = p - l_m  # AC power delivered by the machine
        eta_m_gen = p_ac / p
        eta_i_gen = np.where(p_ac > 0.0, (p_ac - l_i) / p_ac, -np.inf)
    eta_m = np.where(motoring, eta_m_mot, eta_m_gen)
    eta_i = np.where(motoring, eta_i_mot, eta_i_gen)
    return eta_m, eta_i


def fill_and_floor(eta: np.ndarray) -> np.ndarray:
    """Apply the floor and fill the zero-speed column and zero-torque row.

    * Defined values below the floor (losses close to or above the power, low speed)
      become the floor.
    * Zero speed (T != 0): copy of the 300 rpm value at the same torque.
    * Zero torque: the floor. Efficiency tends to zero with the torque, since the
      no-load losses remain; the dense torque grid near zero keeps the interpolation
      between 0 and 1 Nm from mattering.
    The neighbours are floored first, so a filled value is never below the floor.
    """
    out = np.where(np.isnan(eta), np.nan, np.maximum(eta, EFFICIENCY_FLOOR))
    i0 = int(np.flatnonzero(TORQUE_GRID_NM == 0)[0])
    j0 = int(np.flatnonzero(SPEED_GRID_RPM == 0)[0])
    nonzero = TORQUE_GRID_NM != 0
    out[nonzero, j0] = out[nonzero, j0 + 1]
    out[i0, :] = EFFICIENCY_FLOOR
    if np.any(np.isnan(out)):
        raise ValueError("undefined efficiency left after filling")
    return out


def efficiency_frame(eta: np.ndarray) -> pd.DataFrame:
    """Efficiency table with torque rows (index) and speed columns (rpm as text)."""
    return pd.DataFrame(
        eta,
        index=pd.Index(TORQUE_GRID_NM, name="torque_nm"),
        columns=[str(int(n)) for n in SPEED_GRID_RPM],
    )


def build_drive_tables(shared: Path, out: Path) -> None:
    """Build, check and write the motor and inverter efficiency tables."""
    src_t, src_n, src_l = load_loss_map(shared)
    loss, power, inside = combined_loss_on_grid(src_t, src_n, src_l)
    motoring = (TORQUE_GRID_NM[:, None] > 0) & (SPEED_GRID_RPM[None, :] > 0)
    generating = (TORQUE_GRID_NM[:, None] < 0) & (SPEED_GRID_RPM[None, :] > 0)

    # Implied combined efficiency of the unscaled source, for the record.
    print(
        f"source combined peak efficiency (motoring, grid): "
        f"{np.max(power[motoring] / (power[motoring] + loss[motoring])):.4f}"
    )

    k_m, k_i = solve_loss_scales(loss, power)
    print(
        f"loss scale factors: motor {k_m:.6f}, inverter {k_i:.6f} "
        f"(constants: {MOTOR_LOSS_SCALE}, {INVERTER_LOSS_SCALE})"
    )
    if not (
        np.isclose(k_m, MOTOR_LOSS_SCALE, rtol=SCALE_RTOL)
        and np.isclose(k_i, INVERTER_LOSS_SCALE, rtol=SCALE_RTOL)
    ):
        raise SystemExit("derived loss scales differ from the constants; update the constants")

    eta_m_raw, eta_i_raw = raw_efficiencies(loss, power, MOTOR_LOSS_SCALE, INVERTER_LOSS_SCALE)
    # Round exactly as written so that the checks below see the shipped numbers.
    eta_m = round_sig(fill_and_floor(eta_m_raw))
    eta_i = round_sig(fill_and_floor(eta_i_raw))

    for name, eta, target in (
        ("motor", eta_m, TARGET_MOTOR_PEAK),
        ("inverter", eta_i, TARGET_INVERTER_PEAK),
    ):
        if eta.shape != (TORQUE_GRID_NM.size, SPEED_GRID_RPM.size):
            raise ValueError(f"{name} table has shape {eta.shape}")
        if not np.all((eta > 0.0) & (eta <= 1.0)):
            raise ValueError(f"{name} efficiency outside (0, 1]")
        if not np.isclose(np.max(eta), target, atol=1e-5):
            raise ValueError(f"{name} table peak {np.max(eta)} is not the target {target}")
        i, j = np.unravel_index(np.argmax(np.where(motoring, eta, -1.0)), eta.shape)
        print(
            f"{name} peak: motoring {eta[i, j]:.4f} at {TORQUE_GRID_NM[i]} Nm / "
            f"{SPEED_GRID_RPM[j]} rpm; generating {np.max(eta[generating]):.4f}; "
            f"strictly inside envelope {np.max(eta[motoring & inside]):.4f}"
        )

    combined = eta_m * eta_i
    i, j = np.unravel_index(np.argmax(np.where(motoring, combined, -1.0)), combined.shape)
    print(
        f"combined peak: motoring {combined[i, j]:.4f} at {TORQUE_GRID_NM[i]} Nm / "
        f"{SPEED_GRID_RPM[j]} rpm; generating {np.max(combined[generating]):.4f}"
    )
    for t, n in REFERENCE_POINTS:
        i = TORQUE_GRID_NM.tolist().index(t)
        j = SPEED_GRID_RPM.tolist().index(n)
        print(
            f"  {t:5d} Nm / {n:5d} rpm: motor {eta_m[i, j]:.4f}, inverter {eta_i[i, j]:.4f}, "
            f"combined {combined[i, j]:.4f}"
        )
    for name, eta in (("motor", eta_m), ("inverter", eta_i)):
        floor = eta <= EFFICIENCY_FLOOR
        rows = sorted({int(TORQUE_GRID_NM[i]) for i in np.flatnonzero(floor.any(axis=1))})
        print(
            f"{name}: {int(floor.sum())} points at the {EFFICIENCY_FLOOR} floor, "
            f"in the rows T = {rows} Nm"
        )

    # No-load loss: the zero-torque row of the scaled loss shares.
    i0 = TORQUE_GRID_NM.tolist().index(0)
    no_load = (
        MOTOR_LOSS_FRACTION * MOTOR_LOSS_SCALE + INVERTER_LOSS_FRACTION * INVERTER_LOSS_SCALE
    ) * loss[i0]
    if np.any(no_load < 0) or no_load[0] != 0.0:
        raise ValueError("no-load loss must be >= 0 and zero at standstill")
    print(
        "no-load loss: "
        + ", ".join(
            f"{n} rpm {w:.0f} W" for n, w in zip(SPEED_GRID_RPM[::8], no_load[::8], strict=True)
        )
    )
    write_csv(
        pd.DataFrame({"speed_rpm": SPEED_GRID_RPM, "loss_w": round_sig(no_load)}),
        out / "i3_drive_no_load_loss.csv",
    )

    label = "torque_nm\\speed_rpm"
    write_csv(efficiency_frame(eta_m), out / "i3_motor_efficiency.csv", index_label=label)
    write_csv(efficiency_frame(eta_i), out / "i3_inverter_efficiency.csv", index_label=label)


# ==================================================================================
# Cell
# ==================================================================================
def load_ocv(shared: Path, temperature_k: float) -> tuple[np.ndarray, np.ndarray]:
    """OCV curve at one temperature; SoC converted from percent to a fraction."""
    frame = pd.read_csv(shared / "samsung_sdi_94ah_cell" / "ocv.csv")
    cols: dict[tuple[str, float], str] = {}
    for col in frame.columns:
        m = re.fullmatch(r"\s*(SOC|OCV)\s*\(T=\s*([\d.\s]+?)\s*K?\s*\)\s*", col)
        if m:
            cols[(m.group(1), float(m.group(2).replace(" ", "")))] = col
    key = round(temperature_k, 2)
    soc_pct = frame[cols[("SOC", key)]].to_numpy(dtype=float)
    ocv = frame[cols[("OCV", key)]].to_numpy(dtype=float)
    ok = ~(np.isnan(soc_pct) | np.isnan(ocv))
    soc_pct, ocv = soc_pct[ok], ocv[ok]
    # SOURCES.md: SoC is in percent. Check instead of trusting it.
    if not (np.isclose(soc_pct.min(), 0.0) and np.isclose(soc_pct.max(), 100.0)):
        raise ValueError(f"OCV SoC column is not 0..100 %: {soc_pct.min()}..{soc_pct.max()}")
    if np.any(np.diff(soc_pct) <= 0):
        raise ValueError("OCV SoC column is not strictly increasing")
    return soc_pct / 100.0, ocv


def load_resistance(shared: Path) -> pd.DataFrame:
    """DC resistance table in long form: soc, kind ('Ch'/'DCh'), temperature_k, c_rate, r_ohm.

    The header names have typos ("278. 15K", "288.15 ,"), so they are parsed with a
    tolerant regular expression. The 'Temp (K)' and 'C_Rate' columns only list the
    axis values and are ignored.
    """
    frame = pd.read_csv(shared / "samsung_sdi_94ah_cell" / "internal_resistance_mohm.csv")
    pattern = re.compile(
        r"\s*R_(?P<kind>Ch|DCh)\s*\(\s*T\s*=\s*(?P<temp>[\d.\s]+?)\s*K?\s*,"
        r"\s*(?P<crate>[\d.]+)\s*C\s*\)\s*"
    )
    records = []
    for col in frame.columns:
        m = pattern.fullmatch(col)
        if not m:
            continue
        temp = float(m.group("temp").replace(" ", ""))
        for soc, r_mohm in zip(frame["SOC"], frame[col], strict=True):
            records.append(
                (
                    round(float(soc), 10),
                    m.group("kind"),
                    temp,
                    float(m.group("crate")),
                    r_mohm * 1e-3,
                )
            )
    long = pd.DataFrame(records, columns=["soc", "kind", "temperature_k", "c_rate", "r_ohm"])
    n_series = long.groupby(["kind", "temperature_k", "c_rate"]).ngroups
    if n_series != 2 * 4 * 6:
        raise ValueError(f"expected 48 resistance series, parsed {n_series}")
    if long["r_ohm"].isna().any():
        raise ValueError("missing resistance values")
    return long


def pybamm_split_check(shared: Path) -> None:
    """Print the R0 share and tau of PyBaMM's ECM_Example, and its DCIR at 25 degC, 0 A."""
    folder = shared / "pybamm_ecm_example"
    keys = ["temperature_c", "current_a", "soc"]
    parts = []
    for name in ("r0", "r1", "c1"):
        frame = pd.read_csv(folder / f"ecm_example_{name}.csv")
        frame.columns = [*keys, name]
        frame["soc"] = frame["soc"].round(10)
        parts.append(frame.set_index(keys))
    ecm = pd.concat(parts, axis=1).reset_index()
    share = ecm["r0"] / (ecm["r0"] + ecm["r1"])
    tau = ecm["r1"] * ecm["c1"]
    print(
        f"PyBaMM ECM_Example, whole grid: R0/(R0+R1) {share.min():.4f}..{share.max():.4f}, "
        f"R1*C1 {tau.min():.3f}..{tau.max():.3f} s"
    )
    # The grid has no 25 degC row: interpolate linearly between 20 and 30 degC at 0 A.
    at0 = ecm[ecm["current_a"] == 0].set_index(["temperature_c", "soc"])
    mid = 0.5 * (at0.loc[20] + at0.loc[30])
    r = mid.loc[0.5]
    print(
        f"PyBaMM ECM_Example at 25 degC (20/30 degC mean), 0 A, 50 % SoC: "
        f"R0 {r['r0'] * 1e3:.4f} mOhm, R1 {r['r1'] * 1e3:.4f} mOhm, "
        f"DCIR {(r['r0'] + r['r1']) * 1e3:.4f} mOhm, R0 share {r['r0'] / (r['r0'] + r['r1']):.4f}"
    )


def build_cell_tables(shared: Path, out: Path) -> None:
    """Build, check and write the 25 degC Thevenin table and the R(T) table."""
    soc_src, ocv_src = load_ocv(shared, CELL_TEMPERATURE_K)
    ocv = np.interp(SOC_GRID, soc_src, ocv_src)
    if np.any(np.diff(ocv) <= 0):
        raise ValueError("resampled OCV is not strictly increasing")

    res = load_resistance(shared)
    res["r_ohm"] *= RESISTANCE_SCALE  # 94 Ah -> 60 Ah
    one_c = res[np.isclose(res["c_rate"], CELL_C_RATE)]

    dch25 = one_c[(one_c["kind"] == "DCh") & np.isclose(one_c["temperature_k"], CELL_TEMPERATURE_K)]
    r_dc = np.interp(SOC_GRID, dch25["soc"].to_numpy(), dch25["r_ohm"].to_numpy())
    r0 = R0_FRACTION * r_dc
    r1 = R1_FRACTION * r_dc
    c1 = TAU_RC_S / r1
    cell = pd.DataFrame({"soc": SOC_GRID, "ocv_v": ocv, "r0_ohm": r0, "r1_ohm": r1, "c1_f": c1})
    if cell.isna().any().any() or len(cell) != SOC_GRID.size:
        raise ValueError("cell table incomplete")
    mid = cell.loc[np.isclose(cell["soc"], 0.5)].iloc[0]
    r_dc_mid = mid["r0_ohm"] + mid["r1_ohm"]
    print(
        f"cell at 50 % SoC: OCV {mid['ocv_v']:.4f} V, R_DC {r_dc_mid * 1e3:.4f}"
        f" mOhm, R0 {mid['r0_ohm'] * 1e3:.4f} mOhm, R1 {mid['r1_ohm'] * 1e3:.4f} mOhm, "
        f"C1 {mid['c1_f']:.0f} F; OCV {ocv[0]:.4f} V at 0 %, {ocv[-1]:.4f} V at 100 %"
    )
    pybamm_split_check(shared)
    write_csv(cell, out / "i3_60ah_cell.csv")

    # Temperature table: long format, sorted by SoC then temperature.
    wide = one_c.pivot_table(index=["soc", "temperature_k"], columns="kind", values="r_ohm")
    wide = wide.reset_index().sort_values(["soc", "temperature_k"])
    rt = pd.DataFrame(
        {
            "soc": wide["soc"].to_numpy(),
            "temperature_c": np.round(wide["temperature_k"].to_numpy() - KELVIN_OFFSET, 6),
            "r_dch_ohm": wide["DCh"].to_numpy(),
            "r_ch_ohm": wide["Ch"].to_numpy(),
        }
    )
    if len(rt) != SOC_GRID.size * 4 or rt.isna().any().any():
        raise ValueError("resistance-vs-temperature table incomplete")
    write_csv(rt, out / "i3_60ah_cell_resistance_vs_temperature.csv")


# ==================================================================================
def main(argv: list[str] | None = None) -> None:
    """Parse the command line and build all tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--shared",
        type=Path,
        default=DEFAULT_SHARED,
        help=f"reference data folder (default: {DEFAULT_SHARED})",
    )
    parser.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help=f"output folder (default: {DEFAULT_OUT})"
    )
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    build_drive_tables(args.shared, args.out)
    build_cell_tables(args.shared, args.out)


if __name__ == "__main__":
    main()
