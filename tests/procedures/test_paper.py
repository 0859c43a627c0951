"""``evsim paper``: the reproduction of Tables 2, 4 and 5 of Miri, Fotouhi & Ewin (2021).

The paper's numbers are transcribed here from the paper itself
(Int J Energy Res 45 (2021) 501-520, Tables 2, 4 and 5), not from evsim.
"""

from __future__ import annotations

import json

import pytest

REX_PRESET = "bmw-i3-2014-rex"

# Paper, Table 4 "Simulation results on NEDC and EPA cycles" [Wh/km].
PAPER_TABLE4 = {
    "case1": {
        "nedc": 130.67,
        "ftp75": 114.58,
        "sc03": 111.69,
        "us06": 191.69,
        "hwfet": 139.99,
        "city_running": 118.44,
        "city_fc": 130.87,
        "highway_running": 176.30,
        "highway_fc": 194.81,
        "combined_fc": 159.6,
    },
    "case2": {
        "nedc": 142.66,
        "ftp75": 130.95,
        "sc03": 147.42,
        "us06": 201.93,
        "hwfet": 146.28,
        "city_running": 137.52,
        "city_fc": 151.96,
        "highway_running": 187.18,
        "highway_fc": 206.83,
        "combined_fc": 176.6,
    },
}
TABLE4_KEYS = (
    "nedc",
    "ftp75",
    "sc03",
    "us06",
    "hwfet",
    "city_running",
    "city_fc",
    "highway_running",
    "highway_fc",
    "combined_fc",
)

# Paper, section 3.3 and Table 5: the published figures, 135 Wh/km on the NEDC and
# 117 mpg-e = 179 Wh/km on the EPA cycles; and the paper's rounded results.
PUBLISHED_NEDC = 135.0
PUBLISHED_EPA = 179.0
PAPER_TABLE5 = {
    "nedc": {"case1": 131.0, "case2": 143.0, "case1_error_pct": -3.0, "case2_error_pct": 5.9},
    "epa": {"case1": 158.0, "case2": 176.0, "case1_error_pct": -15.6, "case2_error_pct": -2.2},
}

# Paper, Table 2 "Driver controller sensitivity analysis":
# (P, I, distance km, Wh/km, max speed error + km/h, max speed error - km/h).
PAPER_TABLE2 = [
    (10.0, 1.0, 11.02, 129.44, 7.15, -8.35),
    (60.0, 1.0, 11.02, 126.97, 1.36, -1.57),
    (60.0, 2.0, 11.02, 127.64, 1.42, -1.52),
    (100.0, 1.0, 11.02, 127.12, 0.86, -0.95),
]

# The reproduction target: +-5 % of the paper's Table 4. The paper's model rests on
# efficiency maps and a battery table read off its figures, which evsim rebuilds from
# other public sources (data/components/DATA.md), and on set-up details the paper leaves
# open (test masses, initial SoC); 5 % is the spread those choices allow, and is the
# same size as the paper's own model error against the published NEDC figure (3-6 %).
REPRO_TOL = 0.05

# NEDC distance (src/evsim/data/cycles/SOURCES.md): 11.013 km.
NEDC_KM = 11.013


@pytest.fixture(scope="module")
def paper_json(run_cli) -> dict:
    proc = run_cli("paper", "--json")
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def paper_text(run_cli) -> str:
    proc = run_cli("paper")
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_paper_json_keys(paper_json):
    assert {"table4", "table5", "table2"} <= set(paper_json)
    assert paper_json["vehicle"] == REX_PRESET
    assert set(paper_json["table4"]) == {"case1", "case2"}
    for case in ("case1", "case2"):
        assert set(paper_json["table4"][case]) == set(TABLE4_KEYS)
        assert all(isinstance(v, float) for v in paper_json["table4"][case].values())
    assert set(paper_json["table5"]) == {"nedc", "epa"}
    assert isinstance(paper_json["table2"], list) and len(paper_json["table2"]) == 4
    for row in paper_json["table2"]:
        assert set(row) >= {
            "p",
            "i",
            "distance_km",
            "wh_per_km",
            "max_speed_error_pos_kmh",
            "max_speed_error_neg_kmh",
        }


# --------------------------------------------------------------------------- Table 4


@pytest.mark.parametrize("case, key", [(c, k) for c in ("case1", "case2") for k in TABLE4_KEYS])
def test_table4_within_5_percent_of_the_paper(paper_json, case, key):
    ours, theirs = paper_json["table4"][case][key], PAPER_TABLE4[case][key]
    assert ours == pytest.approx(theirs, rel=REPRO_TOL), f"{case} {key}: {ours} vs {theirs}"


def _five_cycle(ftp: float, us06: float, sc03: float, hwfet: float) -> dict[str, float]:
    """Paper eq 30-34, transcribed from the paper (section 3.2)."""
    city_running_fe = (
        0.82 * (0.89 / ftp + 0.11 / us06) + 0.18 / ftp + 0.133 * 1.083 * (1 / sc03 - 1 / ftp)
    )  # eq 30
    city_fc = 1 / 0.905 * (1 / city_running_fe)  # eq 31
    highway_running_fe = 1.007 * (0.79 / us06 + 0.21 / hwfet) + 0.133 * 0.377 * (
        1 / sc03 - 1 / ftp
    )  # eq 32
    highway_fc = 1 / 0.905 * (1 / highway_running_fe)  # eq 33
    return {
        "city_running": 1 / city_running_fe,
        "city_fc": city_fc,
        "highway_running": 1 / highway_running_fe,
        "highway_fc": highway_fc,
        "combined_fc": 0.55 * city_fc + 0.45 * highway_fc,
    }  # eq 34


@pytest.mark.parametrize("case", ["case1", "case2"])
def test_our_transcription_of_eq_30_34_reproduces_the_papers_table4(case):
    # Checks the formulas above against the paper's own numbers: Table 4 prints two
    # decimals (combined one), so agreement to 0.01 Wh/km (0.05 for combined) is expected.
    t = PAPER_TABLE4[case]
    derived = _five_cycle(t["ftp75"], t["us06"], t["sc03"], t["hwfet"])
    for key, value in derived.items():
        assert value == pytest.approx(t[key], abs=0.05 if key == "combined_fc" else 0.01)


@pytest.mark.parametrize("case", ["case1", "case2"])
def test_table4_epa_rows_follow_eq_30_34(paper_json, case):
    t = paper_json["table4"][case]
    derived = _five_cycle(t["ftp75"], t["us06"], t["sc03"], t["hwfet"])
    for key, value in derived.items():
        assert t[key] == pytest.approx(value, rel=1e-9), key


def test_table4_auxiliaries_raise_every_figure(paper_json):
    # Case 2 switches devices on (section 3.1): every consumption goes up, as in the paper.
    for key in TABLE4_KEYS:
        assert paper_json["table4"]["case2"][key] > paper_json["table4"]["case1"][key], key
    # SC03 adds the 500 W air conditioner (Table 3): the largest step of the five cycles,
    # as in the paper (111.69 -> 147.42).
    steps = {
        k: paper_json["table4"]["case2"][k] - paper_json["table4"]["case1"][k]
        for k in ("nedc", "ftp75", "sc03", "us06", "hwfet")
    }
    assert max(steps, key=steps.get) == "sc03"


# --------------------------------------------------------------------------- Table 5


def test_table5_is_measured_against_135_and_179(paper_json):
    t4, t5 = paper_json["table4"], paper_json["table5"]
    assert t5["nedc"]["measured_wh_per_km"] == PUBLISHED_NEDC
    assert t5["epa"]["measured_wh_per_km"] == PUBLISHED_EPA
    for test, key, published in (
        ("nedc", "nedc", PUBLISHED_NEDC),
        ("epa", "combined_fc", PUBLISHED_EPA),
    ):
        for case in ("case1", "case2"):
            sim = t4[case][key]
            assert t5[test][case] == sim
            # error = 100 * (sim / published - 1)
            assert t5[test][f"{case}_error_pct"] == pytest.approx(
                100.0 * (sim / published - 1.0), rel=1e-12
            )


def test_table5_error_formula_on_the_papers_numbers():
    # The formula reproduces the paper's NEDC errors from its rounded results:
    # 100 * (131/135 - 1) = -2.96 -> -3.0; 100 * (143/135 - 1) = +5.93 -> +5.9.
    for case in ("case1", "case2"):
        r = PAPER_TABLE5["nedc"]
        assert round(100.0 * (r[case] / PUBLISHED_NEDC - 1.0), 1) == r[f"{case}_error_pct"]
    # The paper's EPA errors are not what its own numbers give: 100 * (158/179 - 1) =
    # -11.7 (printed -15.6) and 100 * (176/179 - 1) = -1.7 (printed -2.2); its text says
    # 10.6 % and 1.1 %. So the test above checks evsim's formula, not the printed errors.
    assert round(100.0 * (158.0 / PUBLISHED_EPA - 1.0), 1) == -11.7
    assert round(100.0 * (176.0 / PUBLISHED_EPA - 1.0), 1) == -1.7


def test_table5_signs_as_in_the_paper(paper_json):
    # Paper section 3.3: without auxiliaries the model is below both published figures;
    # with them it is above on the NEDC and still (slightly) below on the EPA combined.
    t5 = paper_json["table5"]
    assert t5["nedc"]["case1_error_pct"] < 0.0 < t5["nedc"]["case2_error_pct"]
    assert t5["epa"]["case1_error_pct"] < t5["epa"]["case2_error_pct"] < 0.0
    # Auxiliaries bring the EPA figure much closer (paper: from -15.6 % to -2.2 %).
    assert abs(t5["epa"]["case2_error_pct"]) < abs(t5["epa"]["case1_error_pct"]) / 2


# --------------------------------------------------------------------------- Table 2


def _max_err(row: dict) -> float:
    return max(abs(row["max_speed_error_pos_kmh"]), abs(row["max_speed_error_neg_kmh"]))


def test_table2_gains(paper_json):
    assert [(r["p"], r["i"]) for r in paper_json["table2"]] == [(p, i) for p, i, *_ in PAPER_TABLE2]


def test_table2_energy_varies_little_with_the_gains(paper_json):
    wh = [r["wh_per_km"] for r in paper_json["table2"]]
    # The paper: "the energy consumption varies slightly". Its own spread is
    # (129.44 - 126.97) / 126.97 = 1.9 %; a PI driver that follows the same schedule
    # moves the car through nearly the same kinetic energy, so 3 % is the bound.
    assert (max(wh) - min(wh)) / min(wh) < 0.03
    for r, paper in zip(paper_json["table2"], PAPER_TABLE2, strict=True):
        assert r["wh_per_km"] == pytest.approx(paper[3], rel=REPRO_TOL)


def test_table2_speed_error_falls_as_p_rises(paper_json):
    rows = {(r["p"], r["i"]): r for r in paper_json["table2"]}
    # Same I = 1, P = 10 -> 60 -> 100 (paper: 8.35 > 1.57 > 0.95 km/h).
    assert _max_err(rows[10.0, 1.0]) > _max_err(rows[60.0, 1.0]) > _max_err(rows[100.0, 1.0])
    assert _max_err(rows[10.0, 1.0]) > _max_err(rows[60.0, 2.0]) > _max_err(rows[100.0, 1.0])
    # P = 10 breaks the +-2 km/h band of the test regulation (paper: +7.15 / -8.35).
    assert _max_err(rows[10.0, 1.0]) > 2.0


def test_table2_chosen_gains_stay_within_2_kmh(paper_json):
    # The paper's choice P = 60, I = 2 keeps the driver within the regulation's +-2 km/h
    # (section 2.2.1).
    r = next(r for r in paper_json["table2"] if (r["p"], r["i"]) == (60.0, 2.0))
    assert -2.0 <= r["max_speed_error_neg_kmh"] <= 0.0 <= r["max_speed_error_pos_kmh"] <= 2.0


def test_table2_drives_the_nedc_test(paper_json):
    # evsim's Table 2 uses its NEDC test: two NEDCs back to back (paper section 3.1.1,
    # "run twice over the cycle"), 2 x 11.013 km. Within 0.5 % (110 m): the driver's
    # error is a few km/h at most and changes sign, so the distance lag is tiny.
    for r in paper_json["table2"]:
        assert r["distance_km"] == pytest.approx(2 * NEDC_KM, rel=0.005)


# --------------------------------------------------------------------------- text report

LABELS = {
    "nedc": "NEDC",
    "ftp75": "FTP-75",
    "sc03": "SC03",
    "us06": "US06",
    "hwfet": "HWFET",
    "city_running": "EPA 1/City running FE",
    "city_fc": "EPA City FC",
    "highway_running": "EPA 1/Highway running FE",
    "highway_fc": "EPA Highway FC",
    "combined_fc": "EPA Combined FC",
}


def test_text_report_prints_the_papers_values_beside_ours(paper_text, paper_json):
    lines = paper_text.splitlines()
    for key, label in LABELS.items():
        line = next(ln for ln in lines if ln.strip().startswith(label))
        for case in ("case1", "case2"):
            # The simulation is deterministic: the text run gives the JSON run's numbers.
            assert f"{paper_json['table4'][case][key]:.2f}" in line, (key, case, line)
            assert f"{PAPER_TABLE4[case][key]:.2f}" in line, (key, case, line)


def test_text_report_table5_and_table2(paper_text):
    assert "135.0" in paper_text and "179.0" in paper_text
    for printed in ("-3.0 %", "+5.9 %", "-15.6 %", "-2.2 %"):
        assert printed in paper_text
    for _, _, _, wh, pos, neg in PAPER_TABLE2:
        assert f"({wh:6.2f})" in paper_text
        assert f"({pos:5.2f})" in paper_text and f"({neg:5.2f})" in paper_text
