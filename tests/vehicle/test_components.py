"""Component tables (``evsim.vehicle.components``): the plain files are read without
pandas, to the very floats the general (pandas) readers give."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from evsim.errors import EvsimInputError
from evsim.numeric_csv import read_plain
from evsim.vehicle import components

COMPONENTS = Path(components.__file__).resolve().parents[1] / "data" / "components"


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def test_every_shipped_component_table_is_plain():
    for p in sorted(COMPONENTS.glob("*.csv")):
        assert read_plain(p, numeric_header="efficiency" in p.name) is not None, p.name


def _same(a: tuple, b: tuple) -> bool:
    return all(np.array_equal(_bits(x), _bits(y)) for x, y in zip(a, b, strict=True))


def test_component_readers_agree_with_the_pandas_readers_bit_for_bit():
    for name in ("i3_motor_efficiency.csv", "i3_inverter_efficiency.csv"):
        a = components.read_efficiency_map(COMPONENTS / name)
        b = components._read_efficiency_map_pandas(COMPONENTS / name)
        assert _same(
            (a.torque_nm, a.speed_radps, a.efficiency), (b.torque_nm, b.speed_radps, b.efficiency)
        )
    pairs = [
        (components.read_cell_table, components._read_cell_table_pandas, "i3_60ah_cell.csv"),
        (
            components.read_no_load_loss,
            components._read_no_load_loss_pandas,
            "i3_drive_no_load_loss.csv",
        ),
        (
            components.read_resistance_temperature,
            components._read_resistance_temperature_pandas,
            "i3_60ah_cell_resistance_vs_temperature.csv",
        ),
    ]
    for fast, general, name in pairs:
        assert _same(fast(COMPONENTS / name), general(COMPONENTS / name)), name


def test_resistance_means_of_the_shipped_table_are_those_of_pandas():
    # The mean over SoC 10..90 % at each temperature (an exactly rounded sum) gives the
    # figures a pandas group mean gives for the shipped table.
    path = COMPONENTS / "i3_60ah_cell_resistance_vs_temperature.csv"
    df = pd.read_csv(path)
    mid = df[(df["soc"] >= 0.1 - 1e-9) & (df["soc"] <= 0.9 + 1e-9)]
    mean = mid.groupby("temperature_c")["r_dch_ohm"].mean().sort_index()
    temps, means = components.read_resistance_temperature(path)
    assert _same((temps, means), (mean.index.to_numpy(np.float64), mean.to_numpy()))


def test_a_bad_table_still_gets_the_readers_message(tmp_path):
    # A blank cell is not plain: the general reader reads it and names the column.
    p = tmp_path / "cells.csv"
    p.write_text(
        "soc,ocv_v,r0_ohm,r1_ohm,c1_f\n0,3.2,0.001,0.001,\n1,4.1,0.001,0.001,3\n", encoding="utf-8"
    )
    with pytest.raises(EvsimInputError, match="must be a finite positive number") as info:
        components.read_cell_table(p)
    assert info.value.field == "c1_f" and str(p) in str(info.value)
