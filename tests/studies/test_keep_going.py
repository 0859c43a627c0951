"""A batch keeps going past a file it cannot use: ``evsim validate``, ``evsim estimate``
and ``evsim calibrate`` on two good sample files beside broken ones (a truncated copy, an
empty file, a file with NaN in its speed, a path that does not exist).

Each broken file is listed with its one-line error in the table and in the JSON (an entry
of ``files`` with ``file``, ``name`` and ``error``), the good files' figures are those of
a run without the broken files, the exit status is 1 and stderr has one line saying how
many failed. Only :class:`~evsim.errors.EvsimInputError` is caught per file: an interrupt
or a bug still stops the command. The figures compared are evsim's own, from two runs
in one process, so that they are compared on the same code.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from evsim import cli
from evsim.errors import EvsimInputError
from evsim.studies import validation
from evsim.studies.validation import Failure, each_file, in_order

MEASURED = Path(__file__).resolve().parents[2] / "data" / "measured"
TUM = MEASURED / "tum_bmw_i3_trips"
GOOD = (str(TUM / "TripA01.csv.gz"), str(TUM / "TripA04.csv.gz"))

#: What each broken file's error says.
SAYS = {
    "truncated": "not a valid gzip file",
    "empty": "the file is empty",
    "nan": "non-numeric or missing value in row 3",
    "absent": "no such file",
}


def _broken(folder: Path) -> dict[str, str]:
    """The broken files, by kind."""
    folder.mkdir(exist_ok=True)
    trunc = folder / "TripA02.csv.gz"  # a download cut short
    trunc.write_bytes((TUM / "TripA02.csv.gz").read_bytes()[:30000])
    empty = folder / "empty.csv"
    empty.write_bytes(b"")
    nan = folder / "speeds.csv"
    nan.write_text("time_s,speed_kmh,battery_power_w\n0,0,100\n1,nan,100\n2,5,100\n")
    return {
        "truncated": str(trunc),
        "empty": str(empty),
        "nan": str(nan),
        "absent": str(folder / "absent.csv"),
    }


@pytest.fixture(scope="module")
def broken(tmp_path_factory) -> dict[str, str]:
    return _broken(tmp_path_factory.mktemp("broken"))


def _strict_json(text: str) -> dict:
    """JSON as the standard has it: NaN and Infinity are refused."""

    def refuse(name: str) -> None:
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def _main(capsys, *argv: str) -> tuple[int, str, str]:
    code = cli.main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def _error_lines(stderr: str) -> list[str]:
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    assert "Traceback" not in stderr
    assert all(ln.startswith(("evsim: warning: ", "evsim: error: ")) for ln in lines), stderr
    return [ln for ln in lines if ln.startswith("evsim: error: ")]


def _batch(broken: dict[str, str], kinds=tuple(SAYS)) -> list[str]:
    """The good files with the broken ones between them."""
    return [GOOD[0], *(broken[k] for k in kinds), GOOD[1]]


# --------------------------------------------------------------------------- the helpers


def test_each_file_catches_input_errors_only():
    def work(f):
        if f == "bad":
            raise EvsimInputError("no such file", source=f)
        if f == "bug":
            raise RuntimeError("a bug")
        return f.upper()

    done, failed = each_file(["a", "bad", "b"], work)
    assert done == ["A", "B"]
    assert failed == [Failure("bad", "bad: no such file", 1)]
    assert failed[0].row() == {"file": "bad", "name": "bad", "error": "bad: no such file"}
    assert in_order(done, failed) == ["A", failed[0], "B"]
    with pytest.raises(RuntimeError, match="a bug"):
        each_file(["a", "bug"], work)
    with pytest.raises(EvsimInputError, match="no such file"):
        each_file(["a", "bad"], work, keep_going=False)


# --------------------------------------------------------------------------- validate


def test_validate_lists_each_broken_file_and_compares_the_rest(run_cli, broken):
    proc = run_cli("validate", *_batch(broken))
    assert proc.returncode == 1
    assert _error_lines(proc.stderr) == ["evsim: error: 4 of 6 files failed (see the table)"]
    lines = proc.stdout.splitlines()
    for kind, path in broken.items():
        name = Path(path).name.removesuffix(".gz").rsplit(".", 1)[0]
        line = next(ln for ln in lines if ln.startswith(name + " "))
        assert "failed: " in line and path in line and SAYS[kind] in line, line
    for name in ("TripA01", "TripA04"):
        line = next(ln for ln in lines if ln.startswith(name))
        assert "failed" not in line and len(line.split()) == 7  # name and six figures
    assert lines[-1].startswith("2 file(s): mean error ")
    assert lines[-1].endswith("; 4 failed, left out")


def test_validate_json_has_an_error_entry_and_the_same_figures(capsys, broken):
    code, alone, _ = _main(capsys, "validate", *GOOD, "--json")
    assert code == 0
    code, out, err = _main(capsys, "validate", *_batch(broken), "--json")
    assert code == 1
    assert _error_lines(err) == ["evsim: error: 4 of 6 files failed (see the JSON)"]
    d, ref = _strict_json(out), _strict_json(alone)
    files = d["files"]
    assert [f["file"] for f in files] == _batch(broken)
    for kind, entry in zip(SAYS, files[1:-1], strict=True):
        assert set(entry) == {"file", "name", "error"}
        assert entry["file"] == broken[kind] and SAYS[kind] in entry["error"]
        assert "\n" not in entry["error"]
    assert [files[0], files[-1]] == ref["files"]  # the good files exactly as without
    assert d["summary"]["failed"] == 4 and ref["summary"]["failed"] == 0
    assert {k: v for k, v in d["summary"].items() if k != "failed"} == {
        k: v for k, v in ref["summary"].items() if k != "failed"
    }
    assert d["vehicle"] == ref["vehicle"]


@pytest.mark.parametrize("kind", list(SAYS))
def test_validate_each_kind_of_broken_file(capsys, broken, kind):
    code, out, err = _main(capsys, "validate", *_batch(broken, (kind,)), "--json")
    assert code == 1
    assert _error_lines(err) == ["evsim: error: 1 of 3 files failed (see the JSON)"]
    d = _strict_json(out)
    assert SAYS[kind] in d["files"][1]["error"]
    assert d["summary"]["n"] == 2 and d["summary"]["failed"] == 1


def test_validate_plots_only_the_files_that_worked(capsys, broken, tmp_path):
    code, _, _ = _main(capsys, "validate", *_batch(broken), "--plot-dir", tmp_path / "p")
    assert code == 1
    assert sorted(p.name for p in (tmp_path / "p").iterdir()) == ["TripA01.png", "TripA04.png"]


def test_validate_with_no_file_that_works(capsys, broken):
    code, out, err = _main(capsys, "validate", broken["empty"], broken["absent"])
    assert code == 1
    assert _error_lines(err) == ["evsim: error: 2 of 2 files failed (see the table)"]
    assert out.splitlines()[-1] == "no file compared (2 failed)"
    code, out, _ = _main(capsys, "validate", broken["empty"], broken["absent"], "--json")
    d = _strict_json(out)
    assert d["summary"] == {"n": 0, "not_comparable": 0, "failed": 2}


def test_validate_of_one_file_is_its_error_as_before(capsys, broken):
    code, out, err = _main(capsys, "validate", broken["nan"])
    assert code == 1 and out == ""
    assert _error_lines(err) == [
        f"evsim: error: {broken['nan']}: field 'speed_kmh': value 'nan': "
        "non-numeric or missing value in row 3"
    ]


def test_an_interrupt_or_a_bug_still_stops_the_batch(capsys, monkeypatch):
    real = validation.simulate_trip

    def interrupted(vehicle, trip, opts=None):
        if trip.name == "TripA04":
            raise KeyboardInterrupt
        return real(vehicle, trip, opts)

    monkeypatch.setattr(validation, "simulate_trip", interrupted)
    code, out, err = _main(capsys, "validate", *GOOD)
    assert code == 130 and out == "" and "interrupted" in err

    def bug(vehicle, trip, opts=None):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(validation, "simulate_trip", bug)
    with pytest.raises(ZeroDivisionError):
        cli.main(["validate", *GOOD])


# --------------------------------------------------------------------------- estimate


def test_estimate_lists_each_broken_file_and_replays_the_rest(capsys, broken, tmp_path):
    singles = []
    for f in GOOD:
        code, out, _ = _main(capsys, "estimate", f, "--every", "60", "--json")
        assert code == 0
        singles.append(_strict_json(out))
    plot = tmp_path / "est.png"
    code, out, err = _main(
        capsys, "estimate", *_batch(broken), "--every", "60", "--json", "--plot", plot
    )
    assert code == 1
    assert _error_lines(err) == ["evsim: error: 4 of 6 files failed (see the JSON)"]
    d = _strict_json(out)
    files = d["files"]
    assert len(files) == 6
    for kind, entry in zip(SAYS, files[1:-1], strict=True):
        assert set(entry) == {"file", "name", "error"} and SAYS[kind] in entry["error"]
    for entry, single in zip((files[0], files[-1]), singles, strict=True):
        assert entry == {"name": Path(single["file"]).name.split(".")[0], **single}
    assert d["summary"]["n"] == 2 and d["summary"]["failed"] == 4
    means = d["summary"]["mean_mae_pct_from_10pct"]
    for name in ("history", "model", "corrected"):
        per_file = [s["estimators"][name]["mae_pct_from_10pct"] for s in singles]
        assert means[name] == pytest.approx(sum(per_file) / 2, rel=1e-12)
    assert sum(d["summary"]["lowest_mae_from_10pct"].values()) == 2
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_estimate_table_and_stderr(run_cli, broken):
    proc = run_cli("estimate", *_batch(broken, ("nan", "absent")), "--every", "60")
    assert proc.returncode == 1
    assert _error_lines(proc.stderr) == ["evsim: error: 2 of 4 files failed (see the table)"]
    lines = proc.stdout.splitlines()
    assert any(ln.startswith("speeds ") and SAYS["nan"] in ln for ln in lines)
    assert any(ln.startswith("absent ") and SAYS["absent"] in ln for ln in lines)
    assert any(ln.startswith("TripA01 ") and "failed" not in ln for ln in lines)
    assert lines[-1].startswith("2 file(s): mean history ")
    assert lines[-1].endswith("; 2 failed, left out")


def test_estimate_of_one_file_is_as_before(capsys, broken):
    code, out, err = _main(capsys, "estimate", broken["absent"])
    assert code == 1 and out == ""
    assert _error_lines(err) == [f"evsim: error: {broken['absent']}: no such file"]


# --------------------------------------------------------------------------- calibrate


def test_calibrate_fits_on_the_rest_and_says_which_were_left_out(capsys, broken, tmp_path):
    code, alone, _ = _main(
        capsys,
        "calibrate",
        *GOOD,
        "--params",
        "base_load_w",
        "--json",
        "--out",
        tmp_path / "a.yaml",
    )
    assert code == 0
    out_file = tmp_path / "b.yaml"
    code, out, err = _main(
        capsys,
        "calibrate",
        *_batch(broken),
        "--params",
        "base_load_w",
        "--holdout",
        broken["empty"],
        "--json",
        "--out",
        out_file,
    )
    assert code == 1
    assert _error_lines(err) == ["evsim: error: 5 of 7 files failed (left out; see the JSON)"]
    d, ref = _strict_json(out), _strict_json(alone)
    assert d["parameters"] == ref["parameters"]  # the same fit as on the good files alone
    assert d["fit"]["before"] == ref["fit"]["before"] and d["fit"]["after"] == ref["fit"]["after"]
    files = d["fit"]["files"]
    assert [files[0], files[-1]] == ref["fit"]["files"]
    for kind, entry in zip(SAYS, files[1:-1], strict=True):
        assert set(entry) == {"file", "name", "error"} and SAYS[kind] in entry["error"]
    assert d["fit"]["failed"] == 4 and d["holdout"]["failed"] == 1
    assert d["holdout"]["files"][0]["error"].endswith(SAYS["empty"])
    written = out_file.read_text(encoding="utf-8")
    assert "TripA01.csv.gz" in written and "TripA04.csv.gz" in written
    assert "speeds.csv" not in written and "empty.csv" not in written


def test_calibrate_report_lists_the_files_left_out(run_cli, broken, tmp_path):
    proc = run_cli("calibrate", GOOD[1], broken["nan"], "--params", "base_load_w", cwd=tmp_path)
    assert proc.returncode == 1
    assert _error_lines(proc.stderr) == [
        "evsim: error: 1 of 2 files failed (left out; see the report)"
    ]
    lines = proc.stdout.splitlines()
    assert lines[0].endswith("; 1 file(s) left out")
    assert f"left out (fit file): {broken['nan']}: field 'speed_kmh'" in proc.stdout
    assert lines[-1].startswith("calibrated vehicle written to ")


def test_calibrate_with_no_file_left_is_one_line(run_cli, broken, tmp_path):
    proc = run_cli(
        "calibrate", broken["nan"], broken["absent"], "--params", "base_load_w", cwd=tmp_path
    )
    assert proc.returncode == 1 and proc.stdout == ""
    (line,) = _error_lines(proc.stderr)
    assert line.startswith("evsim: error: field 'FILE': no file left to fit on: all 2 failed")
    assert broken["nan"] in line
    assert list(tmp_path.iterdir()) == []


def test_an_option_every_file_refuses_is_one_error(capsys):
    # a time step of 0 is no file's fault: said once, as for one file
    code, out, err = _main(capsys, "validate", *GOOD, "--dt", "0")
    assert code == 1 and out == ""
    assert _error_lines(err) == [
        "evsim: error: field 'dt': value 0.0: time step must be at least 0.001 s"
    ]
