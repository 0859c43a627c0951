"""Measured data: readers that turn logged drives into :class:`Trip` objects.

>>> from evsim.io import read_trip
>>> trip = read_trip("data/measured/tum_bmw_i3_trips/TripA01.csv.gz")  # doctest: +SKIP
>>> trip.distance_km, trip.measured_battery_energy_wh  # doctest: +SKIP
>>> cycle = trip.to_cycle()  # doctest: +SKIP

Formats (:data:`FORMATS`):

* ``"tum"``: TU Munich BMW i3 trips (:func:`read_tum`);
* ``"anl_d3"``: Argonne D3 dynamometer tests (:func:`read_anl_d3`);
* ``"gpx"``: GPS tracks (:func:`read_gpx`);
* ``"generic"``: a CSV with evsim's column names (:func:`read_generic_csv`).

Any of them may be gzip-compressed (``.gz``).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from ..errors import EvsimInputError, MeasuredDataWarning
from ._common import column_key, first_line, has_unit_bracket, read_bytes
from .anl_d3 import parse_anl_d3, read_anl_d3
from .generic import parse_generic_csv, read_generic_csv
from .gpx import parse_gpx, read_gpx
from .grade import DEFAULT_WINDOW_M, grade_from_elevation
from .trip import FORMATS, Trip, parked_mask
from .tum import parse_tum, read_tum

__all__ = [
    "DEFAULT_WINDOW_M",
    "FORMATS",
    "MeasuredDataWarning",
    "Trip",
    "detect_format",
    "grade_from_elevation",
    "parked_mask",
    "read_anl_d3",
    "read_generic_csv",
    "read_gpx",
    "read_trip",
    "read_tum",
]


def _sniff(path: Path, raw: bytes) -> str:
    name = path.name.lower()
    if name.endswith(".gz"):
        name = name[:-3]
    if name.endswith(".gpx") or raw.lstrip()[:1] == b"<":
        return "gpx"
    # the reader checks the encoding; a UTF-8 byte-order mark is not part of the header
    head = first_line(raw[:65536].removeprefix(b"\xef\xbb\xbf").decode("latin-1"))
    # a time column in seconds with its unit in brackets (as TUM and D3 write it, in any
    # spelling that their readers take), where the generic CSV writes time_s
    timed = any(
        column_key(c) == ("time", "s") and has_unit_bracket(c)
        for c in head.replace("\t", ";").split(";")
    )
    if ";" in head and timed:
        return "tum"
    if "\t" in head and timed:
        return "anl_d3"
    return "generic"


def detect_format(path: str | Path) -> str:
    """The format :func:`read_trip` would read ``path`` as (one of :data:`FORMATS`).

    By extension (``.gpx``, also gzipped) or XML content -> ``"gpx"``; else by the header
    line: semicolons and ``Time [s]`` -> ``"tum"``; tabs and ``Time[sec]`` ->
    ``"anl_d3"`` (the time column in any spelling the readers take, its unit in
    brackets: ``time (sec)``, ``Time [s]]``); anything else -> ``"generic"``.
    """
    return _sniff(Path(path), read_bytes(path))


def read_trip(
    path: str | Path, *, fmt: str | None = None, phases: int | Iterable[int] | None = None
) -> Trip:
    """Read a measured trip in any supported format.

    Parameters
    ----------
    path : str or Path
        The file; ``.gz`` files are decompressed transparently.
    fmt : str, optional
        One of :data:`FORMATS`; detected when omitted (see :func:`detect_format`).
    phases : int, list of int or None
        Test phases to keep; D3 files only (see :func:`read_anl_d3`).

    Returns
    -------
    Trip

    Raises
    ------
    EvsimInputError
        Unknown ``fmt``, ``phases`` for a format without phases, or a file that does not
        pass its reader's validation.
    """
    src = str(path)
    if fmt is not None and fmt not in FORMATS:
        raise EvsimInputError(
            f"unknown format (known: {', '.join(FORMATS)})", source=src, field="fmt", value=fmt
        )
    raw = read_bytes(path)
    kind = fmt or _sniff(Path(path), raw)
    if phases is not None and kind != "anl_d3":
        raise EvsimInputError(
            f"phases apply to D3 dynamometer tests only, not to a '{kind}' file",
            source=src,
            field="phases",
            value=phases,
        )
    if kind == "tum":
        return parse_tum(raw, src)
    if kind == "anl_d3":
        return parse_anl_d3(raw, src, phases=phases)
    if kind == "gpx":
        return parse_gpx(raw, src)
    return parse_generic_csv(raw, src)
