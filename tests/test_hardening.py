"""Bad or hopeless input ends in one line that says what is wrong, never a traceback."""

from __future__ import annotations

import json

import pytest


def _one_line_error(proc) -> str:
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, proc.stderr
    return lines[0]


def test_a_vehicle_that_extends_itself(run_cli, tmp_path):
    (tmp_path / "self.yaml").write_text("extends: self.yaml\n")
    line = _one_line_error(
        run_cli("run", "--cycle", "udds", "--vehicle", "self.yaml", cwd=tmp_path)
    )
    assert "self.yaml" in line and "'extends'" in line and "circle" in line


def test_vehicles_that_extend_each_other(run_cli, tmp_path):
    (tmp_path / "a.yaml").write_text("extends: b.yaml\n")
    (tmp_path / "b.yaml").write_text("extends: a.yaml\n")
    line = _one_line_error(run_cli("run", "--cycle", "udds", "--vehicle", "a.yaml", cwd=tmp_path))
    assert "a.yaml -> b.yaml -> a.yaml" in line


@pytest.mark.parametrize(
    ("dt", "says"),
    [("0", "at least 0.001 s"), ("-1", "at least 0.001 s"), ("0.5", "at most 0.4 s")],
)
def test_the_time_step_message_fits_the_value(run_cli, dt, says):
    line = _one_line_error(run_cli("run", "--cycle", "udds", "--dt", dt))
    assert says in line and "'dt'" in line
    if says.startswith("at least"):
        assert "unstable" not in line  # a step too short is not a stability problem


def test_an_empty_battery_is_reported_not_nan(run_cli):
    text = run_cli("run", "--cycle", "udds", "--soc-start", "0")
    assert text.returncode == 0, text.stderr
    assert "nan" not in text.stdout
    assert "n/a Wh/km" in text.stdout
    assert "short of the trace" in text.stdout
    proc = run_cli("run", "--cycle", "udds", "--soc-start", "0", "--json")
    s = json.loads(proc.stdout)  # strict JSON: no NaN anywhere
    assert s["consumption_wh_per_km"] is None
    assert s["distance_km"] == 0.0
    # the whole schedule is short: 11.99 km of UDDS (trapezoid at 0.1 s)
    assert s["trace_short_km"] == pytest.approx(11.99, abs=0.01)
    assert "NaN" not in proc.stdout


@pytest.mark.parametrize(
    ("sig", "code", "says"), [("SIGINT", 130, "interrupted"), ("SIGTERM", 143, "terminated")]
)
def test_a_long_monte_carlo_stops_within_a_second(sig, code, says, tmp_path):
    # the threads stop before their next sample: no waiting for the queued ones, no
    # traceback, no output
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "evsim",
            "range",
            "--cycle",
            "udds",
            "--samples",
            "100000",
            "--seed",
            "1",
            "--samples-csv",
            str(tmp_path / "samples.csv"),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # a shell may start background jobs with SIGINT ignored: the user's terminal does not
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    time.sleep(3.0)  # past start-up and the point estimate, into the samples
    assert proc.poll() is None
    t0 = time.perf_counter()
    proc.send_signal(getattr(signal, sig))
    try:
        out, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    assert time.perf_counter() - t0 < 1.5  # measured: 0.2 s
    assert proc.returncode == code
    assert err.strip() == f"evsim: {says}"
    assert out == "" and not (tmp_path / "samples.csv").exists()
