"""The generic BEV builder (evsim.vehicle.builder): its scaling laws, worked by hand,
and the vehicles it builds."""

from __future__ import annotations

import numpy as np
import pytest

import evsim
from evsim.errors import EvsimInputError
from evsim.vehicle import build_vehicle
from evsim.vehicle.builder import (
    ETW_OVER_CURB_KG,
    cell_capacity_ah,
    corner_torque_nm,
    gear_ratio_for_top_speed,
    rotating_inertia_factor,
    series_cells,
    tyre_radius_m,
)
from evsim.vehicle.compile import scaled_cell, scaled_map
from evsim.vehicle.components import EfficiencyMap

#: The 2014 i3 BEV as the EPA test car list gives it (MY2014, test EBMX10031153).
I3_ROW = {
    "test_weight_lb": 3125,
    "coastdown": {"a_lbf": 22.9, "b_lbf_per_mph": 0.346, "c_lbf_per_mph2": 0.01626},
    "tyre": "155/70 R19",
    "motor_power_kw": 125.0,
    "driven_axles": "rear",
    "battery_usable_kwh": 18.8,
}


def test_tyre_radius_from_its_size():
    # (19 in x 25.4 mm + 2 x 0.70 x 155 mm) / 2 = (482.6 + 217.0) / 2 = 349.8 mm
    assert tyre_radius_m("155/70 R19") == pytest.approx(0.3498, abs=1e-12)
    # (16 x 25.4 + 2 x 0.55 x 205) / 2 = (406.4 + 225.5) / 2 = 315.95 mm; ZR and spaces
    assert tyre_radius_m(" 205/55ZR16 ") == pytest.approx(0.31595, abs=1e-12)
    with pytest.raises(ValueError, match="205/55 R16"):
        tyre_radius_m("R16 205")


def test_rotating_inertia_factor_is_the_i3s_at_its_mass():
    # 1 + 12.5 / (1417.5 x 0.3498^2) = 1 + 12.5 / 173.45 = 1.07207
    assert rotating_inertia_factor(1417.5, 0.3498) == pytest.approx(1.07207, abs=1e-5)
    # J grows with M, so delta depends on the radius only
    assert rotating_inertia_factor(2500.0, 0.3498) == pytest.approx(1.07207, abs=1e-5)


def test_gear_ratio_for_top_speed():
    # 11400 rpm = 1193.8 rad/s; x 0.3498 m / (150/3.6 m/s) = 10.022
    assert gear_ratio_for_top_speed(11400.0, 0.3498, 150.0) == pytest.approx(10.022, abs=1e-3)


def test_corner_torque():
    # 125 kW at 0.4189 of 11400 rpm (4775 rpm, 500 rad/s): 250 N m
    assert corner_torque_nm(125e3, 11400.0, 500.0 / (11400 * np.pi / 30)) == pytest.approx(250.0)


def test_pack_sizing():
    assert series_cells(360.0, 3.68) == 98  # 97.8 rounds up
    assert series_cells(10.0, 3.68) == 3
    # 18.8 kWh over 96 cells x 3.7 V x 0.95 of the SoC range: 18800 / 337.44 = 55.714 Ah
    assert cell_capacity_ah(18800.0, 96, 3.7, 0.05, 1.0) == pytest.approx(55.7136, abs=1e-4)


def test_a_scaled_map_keeps_the_efficiency_at_the_same_per_unit_point():
    m = EfficiencyMap(
        np.array([0.0, 100.0]), np.array([0.0, 500.0]), np.array([[0.5, 0.8], [0.6, 0.9]])
    )
    s = scaled_map(m, 2.0, 1.5)
    assert np.array_equal(s.torque_nm, [0.0, 200.0]) and np.array_equal(s.speed_radps, [0.0, 750.0])
    assert s.efficiency is m.efficiency
    # the loss P (1/eta - 1) at the corner grows with the power: 200 x 750 / (100 x 500) = 3
    loss = lambda t, w, e: t * w * (1.0 / e - 1.0)  # noqa: E731
    assert loss(200.0, 750.0, 0.9) / loss(100.0, 500.0, 0.9) == pytest.approx(3.0)
    assert scaled_map(m, 1.0, 1.0) is m


def test_a_larger_cell_of_one_design():
    cell = np.array([[3.7, 1e-3, 2e-3, 3e4]])  # ocv, r0, r1, c1: tau = 60 s
    big = scaled_cell(cell, 2.0)
    assert big[0, 0] == 3.7 and big[0, 1] == 5e-4 and big[0, 2] == 1e-3 and big[0, 3] == 6e4
    assert big[0, 2] * big[0, 3] == pytest.approx(cell[0, 2] * cell[0, 3])  # tau kept
    assert cell[0, 1] == 1e-3  # a copy


def test_the_i3_built_from_its_epa_row_against_the_hand_made_preset():
    built = build_vehicle(I3_ROW, name="i3-from-row")
    hand = evsim.load_vehicle("bmw-i3-2014-bev")
    # the reference machine at its own rating: the maps unscaled
    assert built.motor.max_torque_nm == pytest.approx(250.0, rel=1e-9)
    assert built.motor.map_torque_scale == 1.0 and built.motor.map_speed_scale == 1.0
    assert built.body.mass_kg == pytest.approx(hand.body.mass_kg, abs=0.05)  # 3125 lb
    assert built.body.wheel_radius_m == pytest.approx(hand.body.wheel_radius_m)
    # 98 cells of the reference 60 Ah NMC cell table: 360 V / 3.68 V mean OCV
    assert built.battery.cells_series in (97, 98)
    assert built.battery.cell_table_capacity_ah == 60.0
    b, h = built.road_load.coastdown, hand.road_load.coastdown
    assert (b.a_lbf, b.b_lbf_per_mph, b.c_lbf_per_mph2) == (
        h.a_lbf,
        h.b_lbf_per_mph,
        h.c_lbf_per_mph2,
    )
    # the coast-down holds the machine's share of the no-load loss (DATA.md: 0.70)
    assert b.drive_no_load_loss_share == 0.70 and h.drive_no_load_loss_share == 1.0
    assert built.spec["motor_power_kw"] == 125.0
    assert built.sources["road_load"].startswith("spec.coastdown")


def test_every_built_value_says_where_it_came_from():
    v = build_vehicle(I3_ROW, name="i3-from-row")
    for key in (
        "body.mass_kg",
        "body.wheel_radius_m",
        "transmission.gear_ratio",
        "motor.max_torque_nm",
        "motor.efficiency_map",
        "battery.cells_series",
        "battery.cell_capacity_ah",
        "regen.max_power_at_wheels_w",
        "charger.efficiency_by_grid_power_w",
        "charger.curve_includes_base_load",
        "auxiliaries.base_load_w",
    ):
        assert v.sources.get(key), key


def test_a_built_car_takes_the_reference_curve_not_its_measured_recharges():
    # the i3's recharge ratios are a measurement of the i3: a built car gets the
    # charger curve and a session finds its recharge; one measured ratio of its own
    # (spec.charger_efficiency) is used as given
    v = build_vehicle(I3_ROW, name="i3-from-row")
    assert v.charger is not None and not v.charger.measured
    assert v.charger.efficiency_by_grid_power_w
    own = build_vehicle({**I3_ROW, "charger_efficiency": 0.85}, name="i3-own-ratio")
    assert own.charger is not None and own.charger.efficiency(10.0) == 0.85


def test_a_curb_mass_gives_the_test_weight_by_the_300_lb_rule():
    spec = {**I3_ROW, "curb_mass_kg": 1195.0}
    spec.pop("test_weight_lb")
    v = build_vehicle(spec, name="x")
    assert v.body.mass_kg == pytest.approx(1195.0 + ETW_OVER_CURB_KG, abs=0.01)
    assert abs(ETW_OVER_CURB_KG - 136.08) < 0.01  # 300 lb x 0.45359237 = 136.078 kg


def test_a_physical_road_load_instead_of_a_coastdown():
    spec = {**I3_ROW, "drag_coefficient": 0.29, "frontal_area_m2": 2.38}
    spec.pop("coastdown")
    spec["rolling_resistance"] = 0.0085
    v = build_vehicle(spec, name="x")
    assert v.road_load.model == "paper"
    assert v.road_load.rolling_base_coefficient == 0.0085
    assert v.body.drag_coefficient == 0.29


@pytest.mark.parametrize(
    ("change", "field", "says"),
    [
        ({"test_weight_lb": None}, "spec", "test_weight_lb or spec.curb_mass_kg"),
        ({"coastdown": None}, "spec", "spec.coastdown"),
        ({"tyre": "big"}, "spec", "205/55 R16"),
        ({"motor_power_kw": True}, "spec.motor_power_kw", "number"),
        ({"motor_power_kw": "125"}, "spec.motor_power_kw", "number"),
        ({"battery_usable_kwh": 1e9}, "spec.battery_usable_kwh", "300"),
        ({"chemistry": "lead"}, "spec.chemistry", "lfp"),
        ({"wings": 2}, "spec.wings", "Extra"),
    ],
)
def test_bad_specifications_name_the_field(change, field, says):
    spec = {k: v for k, v in {**I3_ROW, **change}.items() if v is not None}
    with pytest.raises(EvsimInputError) as info:
        build_vehicle(spec, name="bad")
    assert info.value.field == field
    assert says in str(info.value)


def test_a_built_file_and_its_errors(tmp_path, run_cli):
    f = tmp_path / "car.yaml"
    f.write_text(
        "name: car\nbuild: bev\nspec:\n  test_weight_lb: 3125\n"
        "  coastdown: {a_lbf: 22.9, b_lbf_per_mph: 0.346, c_lbf_per_mph2: 0.01626}\n"
        "  tyre: 155/70 R19\n  motor_power_kw: 125\n  battery_usable_kwh: 18.8\n"
        "battery:\n  soc_start: 0.8\n"  # a section laid over the built one
    )
    v = evsim.load_vehicle(f)
    assert v.battery.soc_start == 0.8 and v.battery.cells_series in (97, 98)
    proc = run_cli("run", "--vehicle", str(f), "--cycle", "udds", "--json")
    assert proc.returncode == 0, proc.stderr
    (tmp_path / "bad.yaml").write_text("name: b\nbuild: truck\nspec: {}\n")
    with pytest.raises(EvsimInputError, match="unknown builder"):
        evsim.load_vehicle(tmp_path / "bad.yaml")
    (tmp_path / "both.yaml").write_text("name: b\nbuild: bev\nextends: bmw-i3-2014-bev\n")
    with pytest.raises(EvsimInputError, match="drop 'extends'"):
        evsim.load_vehicle(tmp_path / "both.yaml")
    (tmp_path / "nospec.yaml").write_text("name: b\nbuild: bev\n")
    with pytest.raises(EvsimInputError, match="'spec' mapping"):
        evsim.load_vehicle(tmp_path / "nospec.yaml")


def test_the_machine_top_speed_follows_the_car_and_its_gear():
    # 137 km/h = 38.06 m/s x 9.59 / 0.3084 m = 1183.4 rad/s = 11,301 rpm
    from evsim.vehicle.builder import machine_speed_at_top_speed_rpm

    n = machine_speed_at_top_speed_rpm(137.0, 9.59, 0.3084)
    assert n == pytest.approx(11301.0, abs=1.0)
    assert gear_ratio_for_top_speed(n, 0.3084, 137.0) == pytest.approx(9.59)
    spec = {**I3_ROW, "gear_ratio": 9.59, "max_speed_kmh": 137.0, "wheel_radius_m": 0.3084}
    spec.pop("tyre")
    v = build_vehicle(spec, name="x")
    assert v.motor.max_speed_rpm == pytest.approx(11301.0, abs=1.0)
    assert "v_max G / r" in v.sources["motor.max_speed_rpm"]


def test_an_lfp_pack():
    # 360 V over the LFP table's 3.259 V mean OCV: 110 cells
    v = build_vehicle({**I3_ROW, "chemistry": "lfp"}, name="lfp")
    assert v.battery.cells_series == 110
    assert v.battery.cell_table.endswith("lfp_cell.csv")
    assert v.battery.cell_voltage_max_v == 3.65 and v.battery.resistance_temperature_table is None
    assert evsim.simulate(v, "udds", record="summary").stop_reason == "end_of_schedule"


def test_a_built_pack_keeps_its_regenerated_charge_as_a_li_ion_cell_does():
    """A built pack counts charge with a Li-ion cell's coulombic efficiency (0.999, Smith
    et al. 2010), the i3 presets keep the paper's 95 %: an ampere-hour regenerated and
    driven out again comes back as 0.999^2 = 0.998 Ah (the paper's 0.95^2 = 0.9025)."""
    from evsim.physics.battery import effective_current_a

    built = build_vehicle(I3_ROW, name="i3-from-row").battery
    assert built.coulombic_efficiency == 0.999
    assert evsim.load_vehicle("bmw-i3-2014-bev").battery.coulombic_efficiency == 0.95
    # 1 A charging stores 0.999 A of charge; giving it back out draws 1/0.999 per ampere
    stored = -effective_current_a(-1.0, built.coulombic_efficiency)
    back = stored * built.coulombic_efficiency
    assert back == pytest.approx(0.998001, rel=1e-12)  # exact arithmetic, float rounding only
