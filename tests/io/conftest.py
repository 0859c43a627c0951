"""Fixtures for the measured-data reader tests (tests/io).

The sample files live at the repository root under ``data/measured/`` (gzip copies of the
published files; provenance and the reference figures used here in its SOURCES.md).
Synthetic files are written under ``tmp_path`` by the ``write_*`` fixtures.
"""

from __future__ import annotations

import gzip
from collections.abc import Callable, Sequence
from functools import cache
from pathlib import Path

import pytest

from evsim.io import Trip, read_trip

MEASURED = Path(__file__).resolve().parents[2] / "data" / "measured"
TUM_DIR = MEASURED / "tum_bmw_i3_trips"
D3_DIR = MEASURED / "anl_d3_bmw_i3_2014"

TUM_TRIPS = ("TripA01", "TripA02", "TripA03", "TripA04", "TripA05", "TripA06", "TripB02", "TripB03")
D3_TESTS = ("61505014", "61505016", "61505017")


@cache
def _sample(name: str) -> Trip:
    import warnings

    path = (
        TUM_DIR / f"{name}.csv.gz"
        if name.startswith("Trip")
        else (D3_DIR / f"{name} Test Data.txt.gz")
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # data warnings are tested on their own
        return read_trip(path)


@pytest.fixture(scope="session")
def measured_dir() -> Path:
    """``data/measured`` at the repository root."""
    return MEASURED


@pytest.fixture(scope="session")
def sample_trip() -> Callable[[str], Trip]:
    """``sample_trip("TripA01")`` / ``sample_trip("61505014")``: a sample file, read once."""
    return _sample


def _tum_text(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    lines = [";".join(header)] + [";".join("" if v is None else str(v) for v in r) for r in rows]
    return "\r\n".join(lines) + "\r\n"


@pytest.fixture
def write_tum(tmp_path: Path) -> Callable[..., Path]:
    """Write a TUM-style trip: ``write_tum("TripX01.csv", header, rows)``.

    Semicolons, CRLF, latin-1 (as the dataset); ``gz=True`` gzips it (name gets ``.gz``);
    ``folder`` writes into a sub-folder of tmp_path.
    """

    def _write(
        name: str,
        header: Sequence[str],
        rows: Sequence[Sequence[object]],
        *,
        encoding: str = "latin-1",
        gz: bool = False,
        folder: str = "",
    ) -> Path:
        d = tmp_path / folder
        d.mkdir(parents=True, exist_ok=True)
        data = _tum_text(header, rows).encode(encoding)
        if gz:
            p = d / f"{name}.gz"
            p.write_bytes(gzip.compress(data))
        else:
            p = d / name
            p.write_bytes(data)
        return p

    return _write


@pytest.fixture
def write_d3(tmp_path: Path) -> Callable[..., Path]:
    """Write a D3-style test: tab-separated, CRLF: ``write_d3("1 Test Data.txt", header, rows)``."""

    def _write(name: str, header: Sequence[str], rows: Sequence[Sequence[object]]) -> Path:
        lines = ["\t".join(header)] + ["\t".join(str(v) for v in r) for r in rows]
        p = tmp_path / name
        p.write_bytes(("\r\n".join(lines) + "\r\n").encode("ascii"))
        return p

    return _write


@pytest.fixture
def write_file(tmp_path: Path) -> Callable[[str, str | bytes], Path]:
    """Write text (UTF-8) or bytes under tmp_path: ``write_file("t.csv", "time_s,...")``."""

    def _write(name: str, content: str | bytes) -> Path:
        p = tmp_path / name
        p.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
        return p

    return _write
