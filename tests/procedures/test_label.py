"""``evsim label``: EPA 2-cycle, the paper's 5-cycle, WLTP and NEDC (evsim.procedures.label)."""

from __future__ import annotations

import json
import math

import pytest

from evsim.procedures import epa
from evsim.procedures.label import label
from evsim.units import kwh_per_mi

BEV = "bmw-i3-2014-bev"


@pytest.fixture(scope="module")
def bev_label():
    return label(BEV)


def test_the_epa_figures_hang_together(bev_label):
    e = bev_label["epa"]
    # MPGe from kWh/100 mi (33.705 kWh per gallon), the 0.7 adjustment, 55/45 ranges.
    assert e["combined_mpge"] == pytest.approx(
        epa.KWH_PER_GALLON_EQUIVALENT / (e["combined_kwh_per_100mi"] / 100.0), rel=1e-12
    )
    assert e["city_mpge"] == pytest.approx(0.7 * e["raw_city_mpge"], rel=1e-12)
    assert e["highway_mpge"] == pytest.approx(0.7 * e["raw_highway_mpge"], rel=1e-12)
    assert e["range_mi"] == pytest.approx(
        0.55 * e["city_range_mi"] + 0.45 * e["highway_range_mi"], rel=1e-12
    )
    # The label range is 0.7 x the distance the full-depletion UDDS drove.
    assert e["city_range_mi"] == pytest.approx(0.7 * e["udds"]["range_km"] / 1.609344, rel=1e-12)
    # City beats highway for an EV: regeneration and lower drag.
    assert e["city_mpge"] > e["highway_mpge"]
    for run in (e["udds"], e["hwfet"]):
        assert run["stop_reason"] == "soc_min"
        assert abs(run["energy_closure_pct"]) < 0.5


def test_wall_energy_uses_the_charger_at_the_test_temperature(bev_label):
    # 25 degC between the D3 ratios 0.8818 (22 degC) and 0.8745 (35 degC):
    # 0.8818 + 3/13 * (0.8745 - 0.8818) = 0.880115.
    u = bev_label["epa"]["udds"]
    assert u["charger_efficiency"] == pytest.approx(0.880115, abs=1e-6)
    assert u["wall_wh_per_km"] == pytest.approx(u["battery_wh_per_km"] / 0.880115, rel=1e-5)
    w = bev_label["wltp"]
    # WLTP at 23 degC: 0.8818 + 1/13 * (0.8745 - 0.8818) = 0.881238.
    assert w["charger_efficiency"] == pytest.approx(0.881238, abs=1e-6)


def test_test_masses(bev_label):
    # EPA equivalent test weight 3125 lb; GTR 15: 1270 + 25 + 0.15 * 325 kg; EU 1270 kg.
    assert bev_label["epa"]["test_mass_kg"] == pytest.approx(1417.5)
    assert bev_label["wltp"]["test_mass_kg"] == pytest.approx(1343.75)
    assert bev_label["nedc"]["test_mass_kg"] == pytest.approx(1270.0)


def test_bev_figures_are_near_the_published_label(bev_label):
    # A guard against gross errors, not the accuracy target (docs/range.md reports that):
    # the 2014 i3 BEV label is 124 MPGe combined and 81 mi (fueleconomy.gov); the
    # European NEDC range is 190 km (BMW). 10 % bands.
    assert bev_label["epa"]["combined_mpge"] == pytest.approx(124.0, rel=0.10)
    assert bev_label["epa"]["range_mi"] == pytest.approx(81.0, rel=0.10)
    assert bev_label["nedc"]["range_km"] == pytest.approx(190.0, rel=0.10)
    # WLTP (the WLTC has more high speed) uses more per km than NEDC.
    assert bev_label["wltp"]["combined_wh_per_km"] > bev_label["nedc"]["wh_per_km"]


def test_the_paper_5_cycle_sits_beside_the_2_cycle(bev_label):
    f = bev_label["epa_5cycle_paper"]
    assert "eq 30-34" in f["method"] and "2-cycle" in bev_label["epa"]["method"]
    assert f["combined_mpge"] == pytest.approx(
        epa.mpge(kwh_per_mi(f["combined_wh_per_km"])), rel=1e-12
    )
    assert set(f["cycle_wh_per_km"]) == {"ftp75", "us06", "sc03", "hwfet"}


def test_cli_label_json(run_cli):
    proc = run_cli("label", "--vehicle", "bmw-i3-2014-rex", "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    keys = {
        "epa": ("city_mpge", "highway_mpge", "combined_mpge", "combined_kwh_per_100mi", "range_mi"),
        "wltp": ("combined_wh_per_km", "range_km"),
        "nedc": ("wh_per_km", "range_km"),
    }
    for section, names in keys.items():
        for k in names:
            assert isinstance(out[section][k], float) and math.isfinite(out[section][k]), k
    assert out["vehicle"] == "bmw-i3-2014-rex"


def test_cli_label_text_and_errors(run_cli, one_line_error):
    proc = run_cli("label")
    assert proc.returncode == 0, proc.stderr
    for words in ("2-cycle", "5-cycle", "WLTP", "NEDC", "MPGe"):
        assert words in proc.stdout
    bad = run_cli("label", "--vehicle", "no-such-car")
    assert bad.returncode == 1
    one_line_error(bad.stderr, "no-such-car")


def test_wltp_range_by_the_gtr15_weighting(bev_label):
    w = bev_label["wltp"]
    # PER = UBE / EC_DC with EC_DC the K-weighted mean of the complete cycles.
    assert w["range_km"] == pytest.approx(w["ube_wh"] / w["ec_dc_wh_per_km"], rel=1e-12)
    assert w["combined_wh_per_km"] == pytest.approx(w["wall_energy_wh"] / w["range_km"], rel=1e-12)
    n = w["complete_cycles"]
    k_rest = (1.0 - w["k1"]) / (n - 1)
    ec = w["k1"] * w["cycle_dc_wh_per_km"][0] + k_rest * sum(w["cycle_dc_wh_per_km"][1:])
    assert w["ec_dc_wh_per_km"] == pytest.approx(ec, rel=1e-12)
    # The first cycle starts above the 95 % regeneration cut-off: it costs more.
    assert w["cycle_dc_wh_per_km"][0] > w["cycle_dc_wh_per_km"][1]
    # The break-off comes inside the cycle after the last complete one.
    assert n < w["cycles_driven"] < n + 1


def test_cli_label_needs_charger_data(run_cli, write_rex_variant, one_line_error):
    path = write_rex_variant("no_charger.yaml", "charger", delete=True)
    proc = run_cli("label", "--vehicle", str(path))
    assert proc.returncode == 1
    one_line_error(proc.stderr, "no_charger.yaml", "charger")
