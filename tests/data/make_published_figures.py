"""Write tests/data/published_figures.json: the figures evsim publishes, to their printed digits.

    python tests/data/make_published_figures.py

Regenerate only when a figure changes on purpose (a model change that is meant to move
it), never to make tests/test_published_figures.py pass after an unexplained change.
Then review the diff of the JSON file and bring README.md and docs/range.md in line:
the tests check that the figures those pages quote agree with the stored ones.

What is stored:

* ``paper``: Tables 2, 4 and 5 of ``python -m evsim paper --json`` (vehicle
  ``bmw-i3-2014-rex``, dt = 0.1 s), each to the digits ``python -m evsim paper``
  prints (Table 4 and Table 2: 2 decimals; Table 5: 1 decimal).
* ``label``: ``python -m evsim label --vehicle V --json`` for the BEV and the REx
  presets: the EPA 2-cycle label (city, highway, combined MPGe and kWh/100 mi, range),
  the paper's 5-cycle figures beside it, WLTP and NEDC, to the digits
  ``python -m evsim label`` prints (kWh/100 mi: 2 decimals, as docs/range.md quotes).
* ``cycles``: ``evsim.simulate(preset, cycle, dt_s=0.1)`` (no auxiliary device, the
  preset's start SoC and mass) on each of the 15 shipped cycles: consumption [Wh/km]
  and SoC drop, compared in a relative band (``band_rel``).

Each figure is stored as ``{"value": v, "decimals": d}``: ``v`` is the figure rounded
to ``d`` decimals (negative ``d``: to tens, hundreds, ...).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import evsim

OUT = Path(__file__).resolve().parent / "published_figures.json"
DT_S = 0.1
PRESETS = ("bmw-i3-2014-bev", "bmw-i3-2014-rex")
#: Relative band of the per-cycle figures (see tests/test_published_figures.py).
CYCLE_BAND_REL = 0.01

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

#: Label figures: dotted path in ``evsim label --json`` -> decimals printed.
LABEL_FIGURES = {
    "epa.city_mpge": 1,
    "epa.highway_mpge": 1,
    "epa.combined_mpge": 1,
    "epa.city_kwh_per_100mi": 2,
    "epa.highway_kwh_per_100mi": 2,
    "epa.combined_kwh_per_100mi": 2,
    "epa.range_mi": 1,
    "epa.city_range_mi": 1,
    "epa.highway_range_mi": 1,
    "epa.raw_city_mpge": 1,
    "epa.raw_highway_mpge": 1,
    "epa.usable_battery_energy_wh": -1,
    "epa_5cycle_paper.city_wh_per_km": 1,
    "epa_5cycle_paper.highway_wh_per_km": 1,
    "epa_5cycle_paper.combined_wh_per_km": 1,
    "epa_5cycle_paper.combined_mpge": 1,
    "wltp.combined_wh_per_km": 1,
    "wltp.range_km": 1,
    "wltp.ube_wh": -1,
    "wltp.ec_dc_wh_per_km": 1,
    "wltp.distance_to_break_off_km": 1,
    "wltp.cycles_driven": 2,
    "nedc.wh_per_km": 1,
    "nedc.range_km": 1,
    "nedc.battery_wh_per_km": 1,
    "nedc.cycles_driven": 2,
}


def paper_figures() -> dict[str, int]:
    """Paper figures: dotted path in ``evsim paper --json`` -> decimals printed."""
    spec: dict[str, int] = {}
    for case in ("case1", "case2"):
        for key in TABLE4_KEYS:
            spec[f"table4.{case}.{key}"] = 2
    for test in ("nedc", "epa"):
        spec[f"table5.{test}.measured_wh_per_km"] = 1
        for case in ("case1", "case2"):
            spec[f"table5.{test}.{case}"] = 1
            spec[f"table5.{test}.{case}_error_pct"] = 1
    for row in range(4):
        spec[f"table2.{row}.p"] = 0
        spec[f"table2.{row}.i"] = 0
        for key in (
            "distance_km",
            "wh_per_km",
            "max_speed_error_pos_kmh",
            "max_speed_error_neg_kmh",
        ):
            spec[f"table2.{row}.{key}"] = 2
    return spec


def lookup(doc: Any, path: str) -> Any:
    """The value at a dotted path (list items by their index)."""
    for part in path.split("."):
        doc = doc[int(part)] if isinstance(doc, list) else doc[part]
    return doc


def cli_json(*args: str) -> dict[str, Any]:
    proc = subprocess.run(
        [sys.executable, "-m", "evsim", *args, "--json"], check=True, capture_output=True, text=True
    )
    return json.loads(proc.stdout)


def rounded(doc: dict[str, Any], spec: dict[str, int]) -> dict[str, dict[str, float]]:
    out = {}
    for path, d in spec.items():
        value = float(lookup(doc, path))
        out[path] = {"value": round(value, d), "decimals": d}
        # The tests allow half a unit of the last digit: a figure that sits on a rounding
        # boundary would leave no room for round-off. Say so, to look at before storing.
        margin = 0.5 * 10.0 ** (-d) - abs(value - out[path]["value"])
        if margin < 1e-3 * 10.0 ** (-d):
            print(
                f"warning: {path} = {value!r} is within 1e-3 of a unit of a rounding boundary",
                file=sys.stderr,
            )
    return out


def cycle_figures(preset: str) -> dict[str, dict[str, float]]:
    vehicle = evsim.load_vehicle(preset)
    out = {}
    for name in evsim.list_cycles():
        s = evsim.simulate(vehicle, name, dt_s=DT_S).summary
        out[name] = {
            "consumption_wh_per_km": round(s["consumption_wh_per_km"], 3),
            "soc_drop": round(s["soc_start"] - s["soc_end"], 7),
        }
    return out


def main() -> None:
    doc = {
        "about": "Figures evsim publishes, to their printed digits. Written by "
        "tests/data/make_published_figures.py; regenerate only when a figure "
        "changes on purpose.",
        "evsim_version": evsim.__version__,
        "dt_s": DT_S,
        "paper": {
            "command": "python -m evsim paper --json",
            "figures": rounded(cli_json("paper"), paper_figures()),
        },
        "label": {
            p: {
                "command": f"python -m evsim label --vehicle {p} --json",
                "figures": rounded(cli_json("label", "--vehicle", p), LABEL_FIGURES),
            }
            for p in PRESETS
        },
        "cycles": {
            "settings": "evsim.simulate(preset, cycle, dt_s=0.1): no auxiliary "
            "device, the preset's battery.soc_start and body.mass_kg",
            "band_rel": CYCLE_BAND_REL,
            "presets": {p: cycle_figures(p) for p in PRESETS},
        },
    }
    OUT.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
