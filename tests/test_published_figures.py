"""The figures evsim publishes, against the stored copy in tests/data/published_figures.json.

The JSON file holds the paper's Tables 2, 4 and 5 as ``evsim paper`` prints them, the
certification figures of ``evsim label`` for both presets, and the consumption and SoC
drop of both presets on the 15 shipped cycles. It is written by
tests/data/make_published_figures.py, which is run only when a figure changes on
purpose; a failure here means a figure moved, and says which.

Tolerances:

* printed figures (paper, label): the stored value is the figure rounded to its
  printed digits, so the figure must lie within half a unit of the last printed digit
  of it (abs 0.005 for 2 decimals), plus 1e-9 relative for float round-off of the
  loop. None of the stored figures lies within 1e-3 of a unit of a rounding boundary,
  so round-off cannot flip one.
* per-cycle figures: +-1 % (``band_rel`` in the file). A change of the loop's numerics
  as large as halving the time step moves the consumption by up to 0.4 % on these
  cycles (the note on ``DT_MAX_S`` in evsim.simulate); a change of the physics
  (rotating inertia, an efficiency applied twice, the coulombic efficiency for the SoC
  drop) moves them by 3 % and more.

The pages that quote the figures (README.md: Tables 2, 4 and 5; docs/range.md: the
label figures) are checked against the same stored values.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

import evsim

DATA = Path(__file__).resolve().parent / "data" / "published_figures.json"
REPO = Path(__file__).resolve().parents[1]
PRESETS = ("bmw-i3-2014-bev", "bmw-i3-2014-rex")
ROUND_OFF_REL = 1e-9


def lookup(doc: Any, path: str) -> Any:
    """The value at a dotted path (list items by their index)."""
    for part in path.split("."):
        doc = doc[int(part)] if isinstance(doc, list) else doc[part]
    return doc


def half_unit(decimals: int) -> float:
    return 0.5 * 10.0 ** (-decimals)


def mismatches(live: dict, figures: dict[str, dict[str, float]]) -> list[str]:
    """Figures whose live value is not the stored one at its printed digits."""
    bad = []
    for path, fig in figures.items():
        value = float(lookup(live, path))
        tol = half_unit(int(fig["decimals"])) + ROUND_OFF_REL * max(1.0, abs(value))
        if not abs(value - fig["value"]) <= tol:
            bad.append(f"{path}: now {value!r}, stored {fig['value']} ({fig['decimals']} decimals)")
    return bad


@pytest.fixture(scope="module")
def stored() -> dict:
    return json.loads(DATA.read_text(encoding="utf-8"))


def _cli_json(run_cli, *args: str) -> dict:
    proc = run_cli(*args, "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def paper_live(run_cli) -> dict:
    return _cli_json(run_cli, "paper")


@pytest.fixture(scope="module")
def label_live(run_cli) -> dict[str, dict]:
    return {p: _cli_json(run_cli, "label", "--vehicle", p) for p in PRESETS}


@pytest.fixture(scope="module")
def cycles_live(stored) -> dict[str, dict[str, dict[str, float]]]:
    dt = stored["dt_s"]
    out: dict[str, dict[str, dict[str, float]]] = {}
    for preset in PRESETS:
        v = evsim.load_vehicle(preset)
        out[preset] = {}
        for name in evsim.list_cycles():
            s = evsim.simulate(v, name, dt_s=dt).summary
            out[preset][name] = {
                "consumption_wh_per_km": s["consumption_wh_per_km"],
                "soc_drop": s["soc_start"] - s["soc_end"],
            }
    return out


# ------------------------------------------------------------------ the stored file


def test_stored_file_holds_every_figure(stored):
    paper = stored["paper"]["figures"]
    for case in ("case1", "case2"):
        for key in (
            "nedc",
            "ftp75",
            "sc03",
            "us06",
            "hwfet",
            "city_fc",
            "highway_fc",
            "combined_fc",
        ):
            assert f"table4.{case}.{key}" in paper
    for test in ("nedc", "epa"):
        assert f"table5.{test}.case1_error_pct" in paper
        assert f"table5.{test}.case2_error_pct" in paper
    assert {f"table2.{r}.wh_per_km" for r in range(4)} <= set(paper)
    for preset in PRESETS:
        fig = stored["label"][preset]["figures"]
        for key in (
            "epa.city_mpge",
            "epa.highway_mpge",
            "epa.combined_mpge",
            "epa.combined_kwh_per_100mi",
            "epa.range_mi",
            "wltp.combined_wh_per_km",
            "wltp.range_km",
            "nedc.wh_per_km",
            "nedc.range_km",
        ):
            assert key in fig, (preset, key)
        assert set(stored["cycles"]["presets"][preset]) == set(evsim.list_cycles())
    assert stored["dt_s"] == 0.1
    assert stored["cycles"]["band_rel"] <= 0.01


# ------------------------------------------------------------------ paper, label


@pytest.mark.parametrize("table", ["table4", "table5", "table2"])
def test_paper_tables_as_printed(stored, paper_live, table):
    figures = {k: f for k, f in stored["paper"]["figures"].items() if k.startswith(table + ".")}
    assert figures
    bad = mismatches(paper_live, figures)
    assert not bad, "evsim paper moved:\n" + "\n".join(bad)


@pytest.mark.parametrize("preset", PRESETS)
def test_label_figures_as_printed(stored, label_live, preset):
    bad = mismatches(label_live[preset], stored["label"][preset]["figures"])
    assert not bad, f"evsim label --vehicle {preset} moved:\n" + "\n".join(bad)


# ------------------------------------------------------------------ shipped cycles


@pytest.mark.parametrize("quantity", ["consumption_wh_per_km", "soc_drop"])
@pytest.mark.parametrize("preset", PRESETS)
def test_cycle_figures_within_band(stored, cycles_live, preset, quantity):
    band = stored["cycles"]["band_rel"]
    bad = []
    for name, fig in stored["cycles"]["presets"][preset].items():
        now, was = cycles_live[preset][name][quantity], fig[quantity]
        if not abs(now - was) <= band * abs(was):
            bad.append(f"{name}: now {now:.6g}, stored {was:.6g} ({100 * (now / was - 1):+.2f} %)")
    assert not bad, f"{preset} {quantity} outside +-{100 * band:g} %:\n" + "\n".join(bad)


# ------------------------------------------------------------------ the pages quoting them


def _page(name: str) -> str:
    path = REPO / name
    if not path.is_file():
        pytest.skip(f"{name} not beside the tests (installed package)")
    return path.read_text(encoding="utf-8")


def _agrees(quoted: str, stored_fig: dict[str, float]) -> bool:
    """A figure quoted to some digits can be the rounding of a value the stored figure
    (rounded to its own digits) can be the rounding of: the two half-unit intervals
    overlap. Quoted to the same digits, that means equal."""
    decimals = len(quoted.split(".")[1]) if "." in quoted else 0
    gap = abs(float(quoted) - stored_fig["value"])
    return gap < half_unit(decimals) + half_unit(int(stored_fig["decimals"])) - 1e-9


README_TABLE4_ROWS = {
    "NEDC": "nedc",
    "FTP-75": "ftp75",
    "SC03": "sc03",
    "US06": "us06",
    "HWFET": "hwfet",
    "EPA City FC": "city_fc",
    "EPA Highway FC": "highway_fc",
    "EPA Combined FC": "combined_fc",
}
NUM = r"([+-]?\d+(?:\.\d+)?)"


def test_readme_table4_quotes_the_stored_figures(stored):
    text = _page("README.md")
    paper = stored["paper"]["figures"]
    seen = set()
    row_re = re.compile(r"^\| ([^|]+?) \| " + r" \| ".join([NUM, NUM, NUM + " %"] * 2) + r" \|$")
    for line in text.splitlines():
        m = row_re.match(line.strip())
        if not m or m.group(1) not in README_TABLE4_ROWS:
            continue
        key = README_TABLE4_ROWS[m.group(1)]
        seen.add(key)
        for case, (ours, theirs, diff) in (
            ("case1", m.group(2, 3, 4)),
            ("case2", m.group(5, 6, 7)),
        ):
            fig = paper[f"table4.{case}.{key}"]
            assert _agrees(ours, fig), (m.group(1), case, ours, fig)
            # The difference column follows from the stored figure and the paper's.
            expected = 100.0 * (fig["value"] / float(theirs) - 1.0)
            assert abs(float(diff) - expected) < 0.05 + 100 * 0.005 / float(theirs), line
    assert seen == set(README_TABLE4_ROWS.values())


def test_readme_tables_5_and_2_quote_the_stored_figures(stored):
    text = " ".join(_page("README.md").split())
    paper = stored["paper"]["figures"]
    m = re.search(rf"NEDC {NUM} % / {NUM} %, EPA combined {NUM} % / {NUM} %", text)
    assert m, "Table 5 sentence not found in README.md"
    for quoted, key in zip(
        m.groups(), ("nedc.case1", "nedc.case2", "epa.case1", "epa.case2"), strict=True
    ):
        assert _agrees(quoted, paper[f"table5.{key}_error_pct"]), (key, quoted)
    m = re.search(rf"\({NUM}[–-]{NUM} Wh/km\)", text)
    assert m, "Table 2 energy range not found in README.md"
    energies = [paper[f"table2.{r}.wh_per_km"] for r in range(4)]
    assert _agrees(m.group(1), min(energies, key=lambda f: f["value"]))
    assert _agrees(m.group(2), max(energies, key=lambda f: f["value"]))
    m = re.search(rf"{NUM}/{NUM} km/h \(P = 10\) to {NUM}/{NUM} km/h \(P = 100\)", text)
    assert m, "Table 2 speed errors not found in README.md"
    rows = {paper[f"table2.{r}.p"]["value"]: r for r in range(4)}
    quoted = iter(m.groups())
    for p in (10.0, 100.0):
        for side in ("pos", "neg"):
            assert _agrees(next(quoted), paper[f"table2.{rows[p]}.max_speed_error_{side}_kmh"])


# docs/range.md, "Against the published figures": row title -> the stored label figures
# its evsim column quotes, in order.
RANGE_MD_ROWS = {
    "BEV, EPA combined (2-cycle)": (
        "bmw-i3-2014-bev",
        ["epa.combined_mpge", "epa.combined_kwh_per_100mi"],
    ),
    "BEV, EPA city / highway": ("bmw-i3-2014-bev", ["epa.city_mpge", "epa.highway_mpge"]),
    "BEV, EPA raw city / highway": (
        "bmw-i3-2014-bev",
        ["epa.raw_city_mpge", "epa.raw_highway_mpge"],
    ),
    "BEV, EPA range": (
        "bmw-i3-2014-bev",
        ["epa.range_mi", "epa.city_range_mi", "epa.highway_range_mi"],
    ),
    "BEV, NEDC range": ("bmw-i3-2014-bev", ["nedc.range_km", "nedc.wh_per_km"]),
    "BEV, WLTP class 3b": ("bmw-i3-2014-bev", ["wltp.range_km", "wltp.combined_wh_per_km"]),
    "REx, the paper's 5-cycle (case 2, battery energy)": (
        "bmw-i3-2014-rex",
        ["epa_5cycle_paper.combined_wh_per_km", "epa_5cycle_paper.combined_mpge"],
    ),
    "REx, EPA 2-cycle (wall energy)": ("bmw-i3-2014-rex", ["epa.combined_mpge", "epa.range_mi"]),
    "REx, NEDC range": (
        "bmw-i3-2014-rex",
        ["nedc.range_km", "nedc.wh_per_km", "nedc.battery_wh_per_km"],
    ),
}


def test_range_doc_quotes_the_stored_label_figures(stored):
    text = _page("docs/range.md")
    seen = set()
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 2 or cells[0] not in RANGE_MD_ROWS:
            continue
        preset, keys = RANGE_MD_ROWS[cells[0]]
        seen.add(cells[0])
        numbers = re.findall(r"\d+\.\d+", cells[1])
        assert len(numbers) == len(keys), (cells[0], cells[1])
        figs = stored["label"][preset]["figures"]
        for quoted, key in zip(numbers, keys, strict=True):
            assert _agrees(quoted, figs[key]), (cells[0], key, quoted, figs[key])
    assert seen == set(RANGE_MD_ROWS)
