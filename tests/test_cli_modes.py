"""``evsim run --mode`` and ``--record``, called as a user would."""

from __future__ import annotations

import json

import pytest

BEV_PRESET = "bmw-i3-2014-bev"


def _json(proc) -> dict:
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def forward(run_cli):
    return _json(run_cli("run", "--vehicle", BEV_PRESET, "--cycle", "udds", "--json"))


def test_backward_mode_follows_the_trace(run_cli, forward):
    s = _json(
        run_cli("run", "--vehicle", BEV_PRESET, "--cycle", "udds", "--mode", "backward", "--json")
    )
    assert s["mode"] == "backward" and forward["mode"] == "forward"
    assert s["max_speed_error_kmh"] == 0.0 < forward["max_speed_error_kmh"]
    assert s["trace_short_s"] == 0.0
    # the same components on the same trace: within the 3 % target (measured 0.04 %)
    assert s["battery_energy_wh"] == pytest.approx(forward["battery_energy_wh"], rel=0.03)
    assert s["battery_energy_wh"] != forward["battery_energy_wh"]


def test_summary_record_prints_the_same_summary(run_cli, forward):
    s = _json(
        run_cli("run", "--vehicle", BEV_PRESET, "--cycle", "udds", "--record", "summary", "--json")
    )
    assert s == forward


def test_summary_record_refuses_a_trace_before_any_work(run_cli, tmp_path):
    out = tmp_path / "trace.csv"
    proc = run_cli("run", "--cycle", "udds", "--record", "summary", "--trace", str(out))
    assert proc.returncode == 1
    assert "--record" in proc.stderr and "summary" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not out.exists()


def test_unknown_mode_is_a_usage_error(run_cli):
    proc = run_cli("run", "--cycle", "udds", "--mode", "sideways")
    assert proc.returncode == 1
    assert "sideways" in proc.stderr and "Traceback" not in proc.stderr
