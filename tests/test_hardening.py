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
