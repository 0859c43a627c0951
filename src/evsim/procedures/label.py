"""Certification figures: the EPA label (2-cycle), WLTP (GTR 15) and NEDC (R101) range.

Each procedure drives its cycles on the dynamometer (the road load as set, climate
control off, no Table 3 device) from a full charge (``battery.soc_full``) to
depletion (:func:`evsim.simulation.depletion.range_to_depletion`), at its test mass
(``body.test_mass_kg``) and test-cell temperature. Energy "from the wall" is the AC
energy to recharge what was used (:mod:`evsim.charging.recharge`): the car's measured
recharge ratio at that temperature (``charger.efficiency_by_ambient_c``) where its file
gives one, else a Level 2 charging session from the end SoC back to full.

**EPA, 2-cycle method for BEVs** (40 CFR 600.116-12 (a) with SAE J1634): the
single-cycle full-depletion test, UDDS and HWFET each repeated from full charge
until the battery is depleted. Raw consumption = AC recharge energy / distance;
label consumption = raw / 0.7, label range = 0.7 x raw range; combined = 0.55 city +
0.45 highway (consumptions and ranges); MPGe = 33.705 kW h / (kW h per mile).

**EPA, 5-cycle formula of the paper** (eq 30-34, Table 4), beside it: FTP-75, US06,
SC03 and HWFET driven once each, battery (DC) energy, the paper's case 2 devices,
as the paper compares with the label's 179 W h/km. It is the paper's method, not
EPA's 5-cycle rule (which adds cold and hot tests, and needs wall energy).

**WLTP** (UN GTR 15, Annex 8, consecutive cycle procedure, class 3b): the WLTC
repeated from full charge until the break-off criterion, the car unable to follow
the trace (here: the battery at its usable minimum, or its power limit holding the
car below the tolerance band for 4 s). From the DC energy and distance of each cycle
(:mod:`evsim.procedures.gtr15`): UBE, the K-weighted EC_DC of the complete cycles,
PER = UBE / EC_DC, and the combined consumption from the wall EC = E_AC / PER. Test
mass: mass in running order + 25 kg + 15 % of the maximum vehicle load (GTR 15 para
3.2.25-3.2.30).

**NEDC** (UN R101 Annex 9): the NEDC repeated from full charge until the car can no
longer follow it; range = distance, consumption = AC recharge energy / range.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..errors import EvsimInputError
from ..simulation.depletion import RangeResult, range_to_depletion
from ..simulation.protocol import PlotPath, ReportMapping, finish_plot, open_plot
from ..units import M_PER_MI, kwh_per_mi
from ..vehicle.loading import load_vehicle
from ..vehicle.schema import Vehicle
from . import epa, gtr15
from .paper import EPA_CYCLES, at_test_mass, epa_test

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

#: Test-cell temperatures [degC]: SAE J1634 / 40 CFR 86.130 (20-30 degC), GTR 15 Type 1
#: (23 +- 5 degC), R101 (20-30 degC): the middle of each band.
EPA_AMBIENT_C = 25.0
WLTP_AMBIENT_C = 23.0
NEDC_AMBIENT_C = 25.0


def _deplete(vehicle: Vehicle, test: str, cycle: str, ambient_c: float, dt_s: float) -> RangeResult:
    return range_to_depletion(
        at_test_mass(vehicle, test),
        cycle,
        ambient_c=ambient_c,
        dt_s=dt_s,
        hvac="off",
        # the test cell's temperature holds the pack and drivetrain at it (20-30 degC)
        thermal="off",
    )


def _wall_wh_per_km(r: RangeResult) -> float:
    s = r.summary
    if s["wall_wh_per_km"] is None:
        raise EvsimInputError(
            "the certification figures need the recharge: a 'charger' section (its "
            "efficiency_by_grid_power_w, or measured efficiency_by_ambient_c)",
            source=r.result.vehicle.origin,
            field="charger",
        )
    return float(s["wall_wh_per_km"])


def _run_facts(r: RangeResult) -> dict[str, Any]:
    s = r.summary
    return {
        "range_km": s["range_km"],
        "stop_reason": s["stop_reason"],
        "battery_wh_per_km": s["consumption_wh_per_km"],
        "wall_wh_per_km": s["wall_wh_per_km"],
        "battery_energy_wh": s["battery_energy_wh"],
        "wall_energy_wh": s["wall_energy_wh"],
        "charger_efficiency": s["charger_efficiency"],
        "cycles_driven": s["cycles_driven"],
        "energy_closure_pct": s["energy_closure_pct"],
    }


#: The EPA procedures of a BEV (SAE J1634 single-cycle tests) and their cycles.
EPA_PROCEDURES = {"udds": "udds", "hwfet": "hwfet"}


def epa_raw_mpge(vehicle: Vehicle, procedure: str, dt_s: float = 0.1) -> float:
    """Raw (unadjusted) MPGe of one EPA charge-depleting test (SAE J1634 single-cycle
    full depletion, UDDS or HWFET, at the EPA test mass and 25 degC): miles per
    33.705 kWh of AC energy from the wall. As the EPA test car lists give it."""
    if procedure not in EPA_PROCEDURES:
        raise EvsimInputError(
            f"expected one of {', '.join(EPA_PROCEDURES)}", field="procedure", value=procedure
        )
    r = _deplete(vehicle, "epa", EPA_PROCEDURES[procedure], EPA_AMBIENT_C, dt_s)
    return epa.mpge(kwh_per_mi(_wall_wh_per_km(r)))


def epa_two_cycle(vehicle: Vehicle, dt_s: float = 0.1) -> dict[str, Any]:
    """The EPA label by the 2-cycle method (module docstring)."""
    city = _deplete(vehicle, "epa", "udds", EPA_AMBIENT_C, dt_s)
    hwy = _deplete(vehicle, "epa", "hwfet", EPA_AMBIENT_C, dt_s)
    raw_c = kwh_per_mi(_wall_wh_per_km(city))
    raw_h = kwh_per_mi(_wall_wh_per_km(hwy))
    adj_c, adj_h = epa.adjusted_consumption(raw_c), epa.adjusted_consumption(raw_h)
    comb = epa.combined(adj_c, adj_h)
    mi = 1000.0 / M_PER_MI
    rng_c = epa.adjusted_range(city.distance_km * mi)
    rng_h = epa.adjusted_range(hwy.distance_km * mi)
    return {
        "method": "EPA 2-cycle (40 CFR 600.116-12(a), SAE J1634 full-depletion UDDS and "
        "HWFET): wall energy, label = raw x 0.7, combined 55/45",
        "city_mpge": epa.mpge(adj_c),
        "highway_mpge": epa.mpge(adj_h),
        "combined_mpge": epa.mpge(comb),
        "city_kwh_per_100mi": 100.0 * adj_c,
        "highway_kwh_per_100mi": 100.0 * adj_h,
        "combined_kwh_per_100mi": 100.0 * comb,
        "range_mi": epa.combined(rng_c, rng_h),
        "city_range_mi": rng_c,
        "highway_range_mi": rng_h,
        "raw_city_mpge": epa.mpge(raw_c),
        "raw_highway_mpge": epa.mpge(raw_h),
        "adjustment_factor": epa.TWO_CYCLE_FACTOR,
        "test_mass_kg": at_test_mass(vehicle, "epa").body.mass_kg,
        "ambient_c": EPA_AMBIENT_C,
        "usable_battery_energy_wh": city.usable_energy_wh,
        "udds": _run_facts(city),
        "hwfet": _run_facts(hwy),
    }


def epa_five_cycle_paper(vehicle: Vehicle, dt_s: float = 0.1) -> dict[str, Any]:
    """The paper's 5-cycle formula (eq 30-34) on battery energy, case 2 devices."""
    wh = {
        c: epa_test(vehicle, c, "case2", dt_s).summary["consumption_wh_per_km"] for c in EPA_CYCLES
    }
    f = epa.five_cycle(wh["ftp75"], wh["us06"], wh["sc03"], wh["hwfet"])
    return {
        "method": "the paper's eq 30-34 (5-cycle formula) on battery (DC) energy, FTP-75, "
        "US06, SC03, HWFET once each, case 2 devices",
        "cycle_wh_per_km": wh,
        "city_wh_per_km": f["city_fc"],
        "highway_wh_per_km": f["highway_fc"],
        "combined_wh_per_km": f["combined_fc"],
        "combined_mpge": epa.mpge(kwh_per_mi(f["combined_fc"])),
    }


def wltp(vehicle: Vehicle, dt_s: float = 0.1) -> dict[str, Any]:
    """WLTP class 3b by the consecutive cycle procedure of GTR 15 (module docstring)."""
    r = _deplete(vehicle, "wltp", "wltc_class3b", WLTP_AMBIENT_C, dt_s)
    res = r.result
    steps = round(r.cycle.duration_s / res.dt_s)
    cyc_wh, cyc_km, ube, dist = gtr15.per_cycle_split(
        res.channel("battery_power_w"), res.channel("speed_mps"), res.dt_s, steps
    )
    if cyc_wh.size == 0:
        raise EvsimInputError(
            "the battery did not last one WLTC: no pure electric range",
            source=vehicle.origin,
            field="battery",
        )
    k = gtr15.k_factors(float(cyc_wh[0]), ube, cyc_wh.size)
    ec_dc = gtr15.weighted_dc_consumption_wh_per_km(cyc_wh, cyc_km, k)
    per = gtr15.pure_electric_range_km(ube, ec_dc)
    facts = _run_facts(r)
    wall = _wall_wh_per_km(r) * r.distance_km  # the AC energy to recharge
    return {
        "method": "UN GTR 15 Annex 8 consecutive cycle procedure, WLTC class 3b to "
        "break-off: PER = UBE / EC_DC (K-weighted cycles), EC = E_AC / PER",
        "combined_wh_per_km": wall / per,
        "range_km": per,
        "ube_wh": ube,
        "ec_dc_wh_per_km": ec_dc,
        "k1": float(k[0]),
        "complete_cycles": int(cyc_wh.size),
        "cycle_dc_wh_per_km": [float(x) for x in cyc_wh / cyc_km],
        "distance_to_break_off_km": dist,
        "test_mass_kg": at_test_mass(vehicle, "wltp").body.mass_kg,
        "ambient_c": WLTP_AMBIENT_C,
        **{k_: v for k_, v in facts.items() if k_ != "range_km"},
    }


def nedc(vehicle: Vehicle, dt_s: float = 0.1) -> dict[str, Any]:
    """NEDC range by UN R101 Annex 9 (module docstring)."""
    r = _deplete(vehicle, "nedc", "nedc", NEDC_AMBIENT_C, dt_s)
    return {
        "method": "UN R101 Annex 9: NEDC repeated from full charge to depletion; "
        "consumption = recharge energy / range",
        "wh_per_km": _wall_wh_per_km(r),
        "range_km": r.distance_km,
        "test_mass_kg": at_test_mass(vehicle, "nedc").body.mass_kg,
        "ambient_c": NEDC_AMBIENT_C,
        **{k: v for k, v in _run_facts(r).items() if k != "range_km"},
    }


def label(vehicle: Vehicle | str, dt_s: float = 0.1) -> LabelResult:
    """EPA (2-cycle, and the paper's 5-cycle beside it), WLTP and NEDC figures.

    Returns
    -------
    LabelResult
        Reads like the dict of its ``summary``: ``vehicle``, ``epa`` (``city_mpge``,
        ``highway_mpge``, ``combined_mpge``, ``combined_kwh_per_100mi``, ``range_mi``,
        ...), ``epa_5cycle_paper``, ``wltp`` (``combined_wh_per_km``, ``range_km``, ...)
        and ``nedc`` (``wh_per_km``, ``range_km``, ...).
    """
    v = load_vehicle(vehicle) if not isinstance(vehicle, Vehicle) else vehicle
    return LabelResult(
        {
            "vehicle": v.name,
            "epa": epa_two_cycle(v, dt_s),
            "epa_5cycle_paper": epa_five_cycle_paper(v, dt_s),
            "wltp": wltp(v, dt_s),
            "nedc": nedc(v, dt_s),
        }
    )


#: The tests of :meth:`LabelResult.to_pandas`: name, cycle, section of the report.
LABEL_TESTS = (
    ("EPA city", "udds", "epa"),
    ("EPA highway", "hwfet", "epa"),
    ("WLTP", "wltc_class3b", "wltp"),
    ("NEDC", "nedc", "nedc"),
)


@dataclass(eq=False)
class LabelResult(ReportMapping):
    """The certification figures of :func:`label` (the result protocol of
    :mod:`evsim.simulation.protocol`); reads like the dict of its ``summary``
    (``label(bev)["epa"]["combined_mpge"]``).

    Attributes
    ----------
    figures : dict
        ``vehicle``, ``epa``, ``epa_5cycle_paper``, ``wltp`` and ``nedc`` (the keys of
        ``evsim label --json``).
    """

    figures: dict[str, Any]

    def to_pandas(self) -> pd.DataFrame:
        """One row per test driven to depletion (EPA city on UDDS, EPA highway on HWFET,
        WLTP, NEDC): ``test``, ``cycle``, ``label_wh_per_km`` (the figure the label
        gives, from the wall: EPA after its 0.7 adjustment), ``label_range_km`` (EPA
        adjusted, WLTP PER, NEDC range), ``distance_km`` (driven to the end of the test),
        ``wall_wh_per_km``, ``battery_wh_per_km``, ``stop_reason``, ``cycles_driven``,
        ``test_mass_kg`` and ``ambient_c``."""
        import pandas as pd

        s = self.summary
        e, w, n = s["epa"], s["wltp"], s["nedc"]
        per_km = 1e4 / M_PER_MI  # kWh/100 mi -> Wh/km
        km = M_PER_MI / 1000.0
        figures = {
            "udds": (
                e["city_kwh_per_100mi"] * per_km,
                e["city_range_mi"] * km,
                e["udds"]["range_km"],
                e["udds"],
            ),
            "hwfet": (
                e["highway_kwh_per_100mi"] * per_km,
                e["highway_range_mi"] * km,
                e["hwfet"]["range_km"],
                e["hwfet"],
            ),
            "wltc_class3b": (
                w["combined_wh_per_km"],
                w["range_km"],
                w["distance_to_break_off_km"],
                w,
            ),
            "nedc": (n["wh_per_km"], n["range_km"], n["range_km"], n),
        }
        rows = []
        for test, cycle, section in LABEL_TESTS:
            wh, rng, dist, run = figures[cycle]
            rows.append(
                {
                    "test": test,
                    "cycle": cycle,
                    "label_wh_per_km": wh,
                    "label_range_km": rng,
                    "distance_km": dist,
                    "wall_wh_per_km": run["wall_wh_per_km"],
                    "battery_wh_per_km": run["battery_wh_per_km"],
                    "stop_reason": run["stop_reason"],
                    "cycles_driven": run["cycles_driven"],
                    "test_mass_kg": s[section]["test_mass_kg"],
                    "ambient_c": s[section]["ambient_c"],
                }
            )
        return pd.DataFrame(rows)

    def format(self) -> str:
        """The text ``evsim label`` prints."""
        return _format_label(self.summary)

    def plot(
        self, ax: Any = None, *, path: PlotPath | None = None, fmt: str | None = None
    ) -> Figure:
        """The label consumption of each test as bars, its range written above. ``ax``, ``path`` and
        ``fmt`` as for :meth:`evsim.simulation.protocol.ResultProtocol.plot`; returns the figure."""
        df = self.to_pandas()
        fig, (a,), own, path = open_plot(ax, path, figsize=(8, 4.5))
        bars = a.bar(df["test"], df["label_wh_per_km"], color="C0")
        a.bar_label(bars, labels=[f"{r:.0f} km" for r in df["label_range_km"]], fontsize=8)
        a.set_ylabel("consumption from the wall [Wh/km]")
        title = f"{self.figures['vehicle']}: certification figures (simulated)"
        return finish_plot(fig, [a], own, title, path, fmt, dpi=100)


def _format_label(rep: dict[str, Any]) -> str:
    """Plain-text report of :func:`label`."""
    e, f, w, n = rep["epa"], rep["epa_5cycle_paper"], rep["wltp"], rep["nedc"]
    return "\n".join(
        [
            f"{rep['vehicle']}: certification figures (simulated)",
            "",
            f"EPA label, 2-cycle method (wall energy, x 0.7; {e['test_mass_kg']:.0f} kg, "
            f"{e['ambient_c']:g} degC)",
            f"  city       {e['city_mpge']:6.1f} MPGe  {e['city_kwh_per_100mi']:5.1f} kWh/100 mi  "
            f"range {e['city_range_mi']:5.1f} mi",
            f"  highway    {e['highway_mpge']:6.1f} MPGe  "
            f"{e['highway_kwh_per_100mi']:5.1f} kWh/100 mi  range {e['highway_range_mi']:5.1f} mi",
            f"  combined   {e['combined_mpge']:6.1f} MPGe  {e['combined_kwh_per_100mi']:5.1f} "
            f"kWh/100 mi  range {e['range_mi']:5.1f} mi",
            f"  raw (unadjusted): city {e['raw_city_mpge']:.1f}, highway "
            f"{e['raw_highway_mpge']:.1f} MPGe; usable battery energy "
            f"{e['usable_battery_energy_wh'] / 1000:.2f} kWh (chemical)",
            "",
            "EPA, the paper's 5-cycle formula (eq 30-34; battery energy, case 2 devices)",
            f"  city {f['city_wh_per_km']:6.1f}  highway {f['highway_wh_per_km']:6.1f}  combined "
            f"{f['combined_wh_per_km']:6.1f} Wh/km  ({f['combined_mpge']:.1f} MPGe)",
            "",
            f"WLTP class 3b, GTR 15 consecutive cycles ({w['test_mass_kg']:.0f} kg, "
            f"{w['ambient_c']:g} degC)",
            f"  combined {w['combined_wh_per_km']:6.1f} Wh/km from the wall; PER "
            f"{w['range_km']:6.1f} km (UBE {w['ube_wh'] / 1000:.2f} kWh / EC_DC "
            f"{w['ec_dc_wh_per_km']:.1f} Wh/km; break-off after {w['distance_to_break_off_km']:.1f}"
            f" km, {w['cycles_driven']:.2f} cycles, stop: {w['stop_reason']})",
            "",
            f"NEDC, R101 ({n['test_mass_kg']:.0f} kg, {n['ambient_c']:g} degC)",
            f"  {n['wh_per_km']:6.1f} Wh/km from the wall; range {n['range_km']:6.1f} km "
            f"({n['cycles_driven']:.2f} cycles, stop: {n['stop_reason']})",
        ]
    )
