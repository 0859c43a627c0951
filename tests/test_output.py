"""Output files: written through links and into streams, never replacing them; refused
before any work when they would overwrite an input or each other."""

from __future__ import annotations

import os
import stat
import threading
from pathlib import Path

import pytest

from evsim.errors import EvsimInputError
from evsim.output import check_outputs, write_all

TUM_TRIP = Path(__file__).resolve().parents[1] / "data/measured/tum_bmw_i3_trips/TripA02.csv.gz"


def _text(content: str):
    def writer(path: str) -> None:
        Path(path).write_text(content)

    return writer


def test_a_symlink_stays_a_link_and_its_target_gets_the_output(tmp_path):
    real = tmp_path / "real.csv"
    real.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    (t,) = check_outputs([(str(link), "--trace")])
    write_all([(t, _text("new"))])
    assert link.is_symlink() and real.read_text() == "new"


def test_an_existing_file_keeps_its_mode_and_a_new_one_follows_the_umask(tmp_path):
    old = tmp_path / "old.csv"
    old.write_text("x")
    old.chmod(0o640)
    new = tmp_path / "new.csv"
    targets = check_outputs([(str(old), "--a"), (str(new), "--b")])
    write_all([(targets[0], _text("1")), (targets[1], _text("2"))])
    assert stat.S_IMODE(old.stat().st_mode) == 0o640
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(new.stat().st_mode) == 0o666 & ~mask
    assert old.read_text() == "1" and new.read_text() == "2"


def test_a_fifo_is_written_into_not_replaced(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    (t,) = check_outputs([(str(fifo), "--trace")])
    write_all([(t, _text("through the pipe"))])
    reader.join(timeout=10)
    assert got == [b"through the pipe"]
    assert stat.S_ISFIFO(fifo.stat().st_mode)


def test_dev_null_is_written_into_not_replaced():
    before = os.stat("/dev/null")
    (t,) = check_outputs([("/dev/null", "--trace")])
    assert t.stream
    write_all([(t, _text("gone"))])
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino


def test_dash_writes_to_standard_output(capfdbinary):
    (t,) = check_outputs([("-", "--trace")])
    write_all([(t, _text("a,b\n1,2\n"))])
    assert capfdbinary.readouterr().out == b"a,b\n1,2\n"


def test_an_output_that_is_an_input_is_refused(tmp_path):
    with pytest.raises(EvsimInputError, match="overwrite an input") as info:
        check_outputs([(str(TUM_TRIP), "--out")], inputs=[str(TUM_TRIP)])
    assert info.value.field == "--out"
    # through a link to it as well
    link = tmp_path / "link.gz"
    link.symlink_to(TUM_TRIP)
    with pytest.raises(EvsimInputError, match="overwrite an input"):
        check_outputs([(str(link), "--out")], inputs=[str(TUM_TRIP)])


def test_two_outputs_to_one_file_are_refused(tmp_path):
    with pytest.raises(EvsimInputError, match="same file as --trace") as info:
        check_outputs([(str(tmp_path / "x.png"), "--trace"), (str(tmp_path / "x.png"), "--plot")])
    assert info.value.field == "--plot"


def test_a_read_only_folder_is_refused_before_any_work(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK):
            pytest.skip("running with permissions that ignore the folder's mode")
        with pytest.raises(EvsimInputError, match="not writable"):
            check_outputs([(str(ro / "out.csv"), "--trace")])
    finally:
        ro.chmod(0o700)


def test_a_failing_writer_leaves_every_output_as_it_was(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    a.write_text("old a")

    def broken(path: str) -> None:
        Path(path).write_text("half")
        raise OSError(28, "No space left on device")

    targets = check_outputs([(str(a), "--a"), (str(b), "--b")])
    with pytest.raises(EvsimInputError, match="No space left on device") as info:
        write_all([(targets[0], _text("new a")), (targets[1], broken)])
    assert info.value.field == "--b"
    assert a.read_text() == "old a" and not b.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]  # no temporary left


def test_the_cli_refuses_to_overwrite_its_input(run_cli, tmp_path):
    # `evsim calibrate F --out F` once destroyed the measured file
    proc = run_cli("calibrate", str(TUM_TRIP), "--params", "base_load_w", "--out", str(TUM_TRIP))
    assert proc.returncode == 1
    assert "overwrite an input" in proc.stderr and "Traceback" not in proc.stderr


def test_the_cli_writes_a_trace_through_a_symlink(run_cli, tmp_path):
    real = tmp_path / "real.csv"
    real.write_text("")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    proc = run_cli("run", "--cycle", "udds", "--record", "full", "--trace", str(link))
    assert proc.returncode == 0, proc.stderr
    assert link.is_symlink()
    assert real.read_text().startswith("time_s,")
