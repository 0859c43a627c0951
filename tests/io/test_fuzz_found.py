"""Inputs that the fuzz tests (tests/test_fuzz.py) found to end in a traceback, a stray
warning or a wrong reading, each reduced to the smallest file that shows it.

Every case is bad (or odd) input that must end in one :class:`EvsimInputError` of one
line, or read as the file means.
"""

from __future__ import annotations

import gzip
import warnings

import pytest

import evsim
from evsim.cli import main
from evsim.cycles import read_cycle_csv
from evsim.errors import EvsimInputError
from evsim.io import detect_format, grade_from_elevation, read_trip

GPX_HEAD = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<gpx version="1.1" creator="t" xmlns="http://www.topografix.com/GPX/1/1"><trk><trkseg>'
)
GPX_TAIL = "</trkseg></trk></gpx>\n"


def _gpx(*times: str) -> str:
    points = "".join(f'<trkpt lat="0" lon="0"><time>{t}</time></trkpt>' for t in times)
    return GPX_HEAD + points + GPX_TAIL


def _one_line(exc: pytest.ExceptionInfo[EvsimInputError]) -> str:
    text = str(exc.value)
    assert "\n" not in text
    return text


# --------------------------------------------------------------------------- CSV rows


@pytest.mark.parametrize(
    ("name", "text"),
    [
        ("trip.csv", "time_s,speed_kmh\n0,1,9\n1,2\n"),
        ("TripA01.csv", "Time [s];Velocity [km/h]\r\n0;1;9\r\n1;2\r\n"),
        ("1 Test Data.txt", "Time[sec]\tDyno_Speed[mph]\r\n0\t1\t9\r\n1\t2\r\n"),
    ],
)
def test_a_first_row_longer_than_the_header_is_an_error_not_a_pandas_warning(
    write_file, name, text
):
    # pandas dropped the extra cell of the first row with a ParserWarning (a traceback
    # under -W error, a stray "evsim: warning" line on the command line) and read on
    p = write_file(name, text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(EvsimInputError, match="row 2 has more cells than the header") as e:
            read_trip(p)
    assert "2 header columns" in _one_line(e)


# --------------------------------------------------------------------------- sniffing


@pytest.mark.parametrize(
    ("name", "text", "fmt"),
    [
        ("TripA01.csv", "Time [s];Velocity [km/h]\r\n0;0\r\n1;3.6\r\n", "tum"),
        ("1 Test Data.txt", "Time[sec]\tDyno_Speed[mph]\r\n0\t0\r\n1\t1\r\n", "anl_d3"),
    ],
)
def test_a_utf8_byte_order_mark_does_not_hide_the_format(write_file, name, text, fmt):
    # the sniffer decoded the mark as latin-1 "ï»¿", so "Time [s]" was not found and
    # the file went to the generic reader: "missing column time_s"
    p = write_file(name, text.encode("utf-8-sig"))
    assert detect_format(p) == fmt
    assert read_trip(p).format == fmt


# --------------------------------------------------------------------------- GPX times


@pytest.mark.parametrize(
    "times",
    [
        # a time in the year 1 east of UTC is in the year 0 in UTC
        ("2000-01-01T00:00:01Z", "2000-01-01T00:00:02Z", "0001-01-01T00:00:00+05:00"),
        ("0001-01-01T00:00:00+05:00", "0001-01-01T00:00:01+05:00"),
        ("9999-12-31T23:59:58-05:00", "9999-12-31T23:59:59-05:00"),
    ],
)
def test_a_gpx_time_outside_the_calendar_in_utc_is_one_line(write_file, times):
    # was ValueError "year 0 is out of range" (or OverflowError) from the message
    # formatting or the start time
    p = write_file("t.gpx", _gpx(*times))
    with pytest.raises(EvsimInputError, match="outside the years 1 to 9999 in UTC") as e:
        read_trip(p)
    assert "field 'time'" in _one_line(e)


def test_a_gpx_time_going_back_near_the_calendar_ends_names_the_time(write_file):
    p = write_file("t.gpx", _gpx("0001-01-01T00:00:02Z", "0001-01-01T00:00:01Z"))
    with pytest.raises(EvsimInputError, match="time goes back") as e:
        read_trip(p)
    assert "0001-01-01T00:00:01+00:00" in _one_line(e)


def test_gpx_start_time_is_the_first_time_in_utc(write_file):
    p = write_file("t.gpx", _gpx("2021-05-04T10:30:00+02:00", "2021-05-04T10:30:01+02:00"))
    assert read_trip(p).meta["start_time"] == "2021-05-04T08:30:00+00:00"


# --------------------------------------------------------------------------- cycle CSV


@pytest.mark.parametrize("suffix", [".zip", ".tar", ".bz2", ".xz"])
def test_a_cycle_csv_named_like_an_archive_is_one_line(write_file, suffix):
    # pandas followed the name into zipfile, tarfile, bz2 or lzma and raised their
    # errors (BadZipFile, ReadError, EOFError, LZMAError)
    p = write_file(f"cycle.csv{suffix}", b"\xad")
    with pytest.raises(EvsimInputError) as e:
        read_cycle_csv(p)
    _one_line(e)


def test_a_gzipped_cycle_csv_still_reads(write_file):
    p = write_file("c.csv.gz", gzip.compress(b"time_s, speed_kmh\n0, 0\n1, 36\n"))
    c = read_cycle_csv(p)
    assert c.speed_mps.tolist() == [0.0, 10.0]


def test_a_plain_cycle_csv_over_the_size_limit_is_refused(write_file, monkeypatch):
    # the plain fast path read the whole file, whatever its size
    p = write_file("c.csv", "time_s,speed_kmh\n" + "".join(f"{i},0\n" for i in range(100)))
    monkeypatch.setenv("EVSIM_MAX_INPUT_BYTES", "200")
    with pytest.raises(EvsimInputError, match="EVSIM_MAX_INPUT_BYTES"):
        read_cycle_csv(p)


# --------------------------------------------------------------------------- huge times


def test_a_trip_of_1e308_seconds_is_one_line_not_an_overflow(write_file, capsys):
    # int(inf) in Cycle.steps: OverflowError
    p = write_file("huge.csv", "time_s,speed_kmh\n0,0\n1.7e308,10\n")
    assert main(["run", "--cycle", str(p), "--record", "summary"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "EVSIM_MAX_STEPS" in err and "more than 1e308 steps" in err


def test_the_grade_grid_of_a_very_long_trip_is_bounded(write_file, capsys):
    # 10 million km at 2 m cells: numpy tried to allocate 37 GiB (MemoryError); with
    # 1.7e308 s the distance overflowed (a RuntimeWarning) and int(inf) raised
    for text in (
        "time_s,speed_mps,elevation_m\n0,100,0\n100000000,100,5\n",
        "time_s,speed_kmh,elevation_m\n0,0,0\n1.7e308,10,1\n",
    ):
        p = write_file("long.csv", text)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with pytest.raises(EvsimInputError, match="grade from elevation") as e:
                evsim.load_cycle(p)
        assert str(p) in _one_line(e) and "EVSIM_MAX_STEPS" in str(e.value)


def test_the_grade_grid_limit_follows_the_step_limit(monkeypatch):
    # 2 km at 2 m cells: 1,001 points
    t, v, z = [0.0, 100.0], [20.0, 20.0], [0.0, 10.0]
    assert grade_from_elevation(t, v, z).shape == (2,)
    monkeypatch.setenv("EVSIM_MAX_STEPS", "1000")
    with pytest.raises(EvsimInputError, match="1,000 points of the 2 m distance grid"):
        grade_from_elevation(t, v, z)


# --------------------------------------------------------------------------- long names


@pytest.mark.parametrize("option", ["--cycle", "--trace", "--plot"])
def test_a_file_name_too_long_for_the_system_is_one_line(tmp_path, capsys, option):
    # Path.is_file() and exists() raise OSError (ENAMETOOLONG) for a name over 255 bytes
    long = str(tmp_path / ("a" * 300))
    argv = ["run", "--cycle", long] if option == "--cycle" else ["run", "--cycle", "udds"]
    if option != "--cycle":
        argv += [option, long + (".png" if option == "--plot" else ".csv")]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("evsim: error: ")
    with pytest.raises(EvsimInputError, match="unknown cycle"):
        evsim.load_cycle(long)


def test_a_plot_folder_name_too_long_is_one_line(tmp_path, capsys, measured_dir):
    d3 = measured_dir / "anl_d3_bmw_i3_2014" / "61505014 Test Data.txt.gz"
    assert main(["validate", str(d3), "--plot-dir", str(tmp_path / ("d" * 300))]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--plot-dir" in err


# --------------------------------------------------------------------------- D3 channels


def test_d3_battery_values_beyond_physics_are_filled_not_multiplied_to_inf(write_d3):
    # 1.7e308 A * 1e308 V overflowed (a RuntimeWarning) to an infinite battery power
    p = write_d3(
        "1 Test Data.txt",
        ["Time[sec]", "Dyno_Speed[mph]", "HV_Battery_Current[A]", "HV_Battery_Voltage[V]"],
        [[0, 0, "1.7e308", "1e308"], [1, 1, 2, 300], [2, 1, 2, 300]],
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        trip = read_trip(p)
    assert trip.battery_power_w.tolist() == [600.0, 600.0, 600.0]
    assert trip.meta["implausible"] == {"HV_Battery_Current[A]": 1, "HV_Battery_Voltage[V]": 1}
    assert trip.meta["filled"] == {"HV_Battery_Current[A]": 1, "HV_Battery_Voltage[V]": 1}


def test_d3_times_across_the_float_range_do_not_overflow(write_d3):
    p = write_d3(
        "1 Test Data.txt",
        ["Time[sec]", "Dyno_Speed[mph]"],
        [["-1.7e308", 0], ["1.7e308", 1], ["1.71e308", 1]],
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        trip = read_trip(p)
    assert trip.time_s[0] == 0.0 and trip.meta["dropped_pre_test_rows"] == 1


def test_gpx_times_that_round_together_far_from_the_first_are_one_line(write_file):
    # microseconds apart two thousand years after the first point: the same float
    # once the first time is subtracted, then a division by a zero time step
    p = write_file(
        "t.gpx",
        _gpx("0001-01-01T00:00:00Z", "2020-01-01T00:00:00.000001Z", "2020-01-01T00:00:00.000002Z"),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(EvsimInputError, match="trkpt 3: too close in time") as e:
            read_trip(p)
    _one_line(e)


# --------------------------------------------------------------------------- line ends


def test_a_header_cell_with_a_latin1_ellipsis_is_one_header_line(write_file):
    # b"\x85" ("..." in cp1252) decodes in latin-1 as NEL, at which str.splitlines (but
    # not pandas) breaks a line: the header lost the columns after it
    p = write_file("trip.csv", b"time_s,note\x85,speed_kmh\n0,a,0\n1,b,36\n")
    trip = read_trip(p)
    assert trip.speed_mps.tolist() == [0.0, 10.0]
    assert trip.meta["header"] == ["time_s", "note", "speed_kmh"]  # names are stripped
    assert trip.meta["columns"] == {"time_s": "time_s", "speed_mps": "speed_kmh"}


@pytest.mark.parametrize("lead", ["\u2028", "\x0c", "\x1e", "\x0b"])
def test_a_line_separator_before_the_header_loses_no_row(write_file, lead):
    # "\u2028time_s,..." counted as two lines: the first data row was skipped with the
    # header, silently
    p = write_file("trip.csv", f"{lead}time_s,speed_kmh\n0,0\n1,36\n2,72\n")
    assert read_trip(p).speed_mps.tolist() == [0.0, 10.0, 20.0]


def test_a_tum_header_with_a_form_feed_in_a_name_reads(write_file):
    p = write_file("TripA01.csv", "Time [s];Not\x0ce;Velocity [km/h]\r\n0;a;0\r\n1;b;3.6\r\n")
    trip = read_trip(p)
    assert trip.format == "tum" and trip.speed_mps.tolist() == [0.0, 1.0]


@pytest.mark.parametrize("phase", ["9.3e18", "1e300", "1001"])
def test_a_d3_phase_number_beyond_any_test_is_one_line(write_d3, phase):
    # 9.3e18 does not fit an int64: "invalid value encountered in cast" (RuntimeWarning)
    p = write_d3(
        "1 Test Data.txt",
        ["Time[sec]", "Dyno_Speed[mph]", "Phase_#"],
        [[0, 0, phase], [0.1, 1, 0.5], [0.2, 1, 0]],
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(EvsimInputError, match="above 1000, not a phase number") as e:
            read_trip(p)
    assert "row 2" in _one_line(e)


@pytest.mark.parametrize("encoding", ["U0TF-8", "rot13", "base64", "utf-7", "idna"])
def test_a_gpx_declaring_an_encoding_that_cannot_be_read_is_one_line(write_file, encoding):
    # the XML parser raised LookupError ("unknown encoding: U0TF-8", "'rot13' is not a
    # text encoding"), UnicodeError or ValueError ("multi-byte encodings are not
    # supported"), not ParseError
    body = _gpx("2021-05-04T08:30:00Z", "2021-05-04T08:30:01Z").split("\n", 1)[1]
    doc = f'<?xml version="1.0" encoding="{encoding}"?>\n{body}'.encode("ascii") + b"\xff"
    with pytest.raises(EvsimInputError, match="field 'encoding'") as e:
        read_trip(write_file("t.gpx", doc))
    _one_line(e)
