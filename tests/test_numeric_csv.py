"""Plain numeric CSV tables read without pandas (``evsim.numeric_csv``): the same floats
as pandas' reader, and pandas for anything else (the cycle reader as the example)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import evsim
from evsim.cycles import STANDARD_CYCLES, read_cycle_csv
from evsim.errors import EvsimInputError
from evsim.numeric_csv import read_plain

PACKAGE_DIR = Path(evsim.__file__).resolve().parent


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def _same(a: tuple, b: tuple) -> bool:
    return all(np.array_equal(_bits(x), _bits(y)) for x, y in zip(a, b, strict=True))


# A plain decimal: up to 15 digits in all, optional minus and fraction.
_plain = st.tuples(st.booleans(), st.integers(1, 8), st.integers(0, 7)).flatmap(
    lambda t: st.tuples(
        st.just(t[0]),
        st.text("0123456789", min_size=t[1], max_size=t[1]),
        st.text("0123456789", min_size=t[2], max_size=t[2]),
    )
)


def _cell(parts: tuple[bool, str, str]) -> str:
    neg, whole, frac = parts
    s = whole + ("." + frac if frac else "")
    if neg and s.strip("0.") == "" and not frac:
        neg = False  # "-0" is left to pandas (it reads 0, float reads -0.0)
    return ("-" if neg else "") + s


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(rows=st.integers(1, 12), cols=st.integers(1, 5), data=st.data())
def test_plain_table_reads_the_floats_pandas_reads(tmp_path_factory, rows, cols, data):
    cells = [[_cell(data.draw(_plain)) for _ in range(cols)] for _ in range(rows)]
    header = [f"c{j}" for j in range(cols)]
    p = tmp_path_factory.mktemp("t") / "t.csv"
    p.write_text(
        ",".join(header) + "\n" + "\n".join(",".join(r) for r in cells) + "\n", encoding="utf-8"
    )
    table = read_plain(p)
    assert table is not None and table.header == header and table.rows == rows
    df = pd.read_csv(p)
    for name in header:
        assert np.array_equal(_bits(table.column(name)), _bits(df[name].to_numpy(np.float64)))


@pytest.mark.parametrize(
    "text",
    [
        "a,b\n1,2\n\n3,4\n",  # blank line
        "a,b\n1, 2\n",  # space
        'a,b\n1,"2"\n',  # quotes
        "a,b\n1,2,3\n",  # ragged
        "a,b\n1,\n",  # blank cell
        "a,b\n1,nan\n",  # not a plain number
        "a,b\n1,1e5\n",  # exponent
        "a,b\n1,1234567890.1234567\n",  # more than 15 digits
        "a,b\n1,-0\n",  # integer negative zero
        "a,a\n1,2\n",  # duplicate names
        "a,\n1,2\n",  # empty name
        "\ufeffa,b\n1,2\n",  # byte-order mark
        "a,b\n",  # header only
        "",  # empty
    ],
)
def test_anything_else_is_left_to_pandas(tmp_path, text):
    p = tmp_path / "t.csv"
    p.write_text(text, encoding="utf-8")
    assert read_plain(p) is None


def test_only_csv_files_are_read(tmp_path):
    p = tmp_path / "t.txt"
    p.write_text("a,b\n1,2\n", encoding="utf-8")
    assert read_plain(p) is None
    assert read_plain(tmp_path / "missing.csv") is None


@pytest.mark.parametrize("name", list(STANDARD_CYCLES))
def test_every_shipped_cycle_is_plain(name):
    assert read_plain(PACKAGE_DIR / "data" / "cycles" / f"{name}.csv") is not None


def test_a_shipped_cycle_reads_as_with_pandas(tmp_path):
    # The same file, once plain and once with a space after a comma (pandas reads it).
    src = (PACKAGE_DIR / "data" / "cycles" / "udds.csv").read_text(encoding="utf-8")
    plain = tmp_path / "udds.csv"
    plain.write_text(src, encoding="utf-8")
    spaced = tmp_path / "spaced.csv"
    spaced.write_text(src.replace(",", ", "), encoding="utf-8")
    assert read_plain(spaced) is None
    a, b = read_cycle_csv(plain), read_cycle_csv(spaced)
    assert _same((a.time_s, a.speed_mps), (b.time_s, b.speed_mps))


def test_a_bad_cycle_still_gets_the_readers_message(tmp_path):
    # Plain but failing a check: the general reader reports it.
    q = tmp_path / "cycle.csv"
    q.write_text("time_s,speed_kmh\n0,0\n1,-5\n", encoding="utf-8")
    with pytest.raises(EvsimInputError, match="speed must not be negative"):
        read_cycle_csv(q)
