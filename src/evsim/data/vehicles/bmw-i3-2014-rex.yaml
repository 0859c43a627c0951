# 2014 BMW i3 60 Ah Range Extender: the case study of Miri, Fotouhi & Ewin (2021).
# The range extender itself is not modelled (the paper: it only acts below 6 % SoC).
# Every value carries its source in `sources` below ("paper" = Miri et al. 2021).
name: bmw-i3-2014-rex
description: >-
  2014 BMW i3 60 Ah REx as modelled by Miri, Fotouhi & Ewin (2021): Table 1,
  road load by eq 24-25 and 28, delta = 1.15, 55 kW regeneration at the wheels.
reference: "Miri, Fotouhi & Ewin, Int J Energy Res 45 (2021) 501-520, Table 1"

body:
  mass_kg: 1390.0
  test_mass_kg:
    nedc: 1390.0
    epa: 1420.0
  drag_coefficient: 0.30
  frontal_area_m2: 2.38
  rotating_inertia_factor: 1.15
  wheel_radius_m: 0.3638
  adhesion_coefficient: 0.8

road_load:
  model: paper
  rolling_base_coefficient: 0.01
  rolling_speed_scale_mps: 100.0

environment:
  air_density_kgpm3: 1.2
  gravity_mps2: 9.81
  wind_speed_mps: 0.0

transmission:
  gear_ratio: 9.7
  efficiency: 0.97

motor:
  max_torque_nm: 250.0
  max_power_w: 125000.0
  max_speed_rpm: 11400.0
  efficiency_map: ../components/i3_motor_efficiency.csv
  inverter_efficiency_map: ../components/i3_inverter_efficiency.csv

regen:
  max_power_at_wheels_w: 55000.0
  speed_off_kmh: 10.0
  speed_full_kmh: 20.0
  max_deceleration_g: 0.7
  max_soc: 0.95

driver:
  p_gain: 60.0
  i_gain: 2.0

battery:
  cells_series: 96
  cells_parallel: 1
  cell_capacity_ah: 60.0
  cell_table: ../components/i3_60ah_cell.csv
  cell_voltage_min_v: 2.7
  cell_voltage_max_v: 4.15
  coulombic_efficiency: 0.95
  soc_start: 0.9
  soc_min: 0.06

auxiliaries:
  dcdc_efficiency: 0.90
  lv_battery_efficiency: 0.80
  devices_w:
    air_conditioner: 500.0
    audio: 35.0
    driving_control: 150.0
    energy_management: 150.0
    head_tail_lamps: 120.0
    parking_turn_interior_lamps: 50.0
    horn: 10.0
    power_steering: 400.0
    power_windows: 80.0
    window_defroster: 250.0
    wipers: 40.0
  case2:
    # NEDC (section 3.1.1): only the devices needed for day-time operation,
    # taken by the paper as driving control and energy management.
    nedc: [driving_control, energy_management]
    # FTP-75, HWFET, US06 (section 3.1.2): head and tail lamps, driving control,
    # energy management.
    ftp75: [head_tail_lamps, driving_control, energy_management]
    hwfet: [head_tail_lamps, driving_control, energy_management]
    us06: [head_tail_lamps, driving_control, energy_management]
    udds: [head_tail_lamps, driving_control, energy_management]
    # SC03: air conditioning on as well.
    sc03: [air_conditioner, head_tail_lamps, driving_control, energy_management]
    # Any other cycle: the US day-time set.
    default: [head_tail_lamps, driving_control, energy_management]

sources:
  body.mass_kg: "paper Table 1, curb weight (EU)"
  body.test_mass_kg.nedc: "paper Table 1, curb weight (EU); the paper does not state the NEDC test mass"
  body.test_mass_kg.epa: "paper Table 1, curb weight (US); the paper does not state the EPA test mass"
  body.drag_coefficient: "paper Table 1"
  body.frontal_area_m2: "paper Table 1"
  body.rotating_inertia_factor: "paper section 2.2.7 (delta ~ 1.15, typical value)"
  body.wheel_radius_m: "paper Table 1 (175/70 R19 tyre radius)"
  body.adhesion_coefficient: "paper section 2.2.2 (phi ~ 0.8, dry or wet asphalt)"
  road_load: "paper eq 24, 25 and 28: C_RR = 0.01*(1 + V/100), V in m/s as the paper defines V"
  environment.air_density_kgpm3: "dry air at 20 degC and 101.325 kPa (ideal gas, 287.05 J/(kg K)): 1.204 kg/m3; the paper gives no value"
  environment.gravity_mps2: "standard gravity 9.80665 m/s2, rounded"
  environment.wind_speed_mps: "dynamometer tests have no wind (paper section 3.1)"
  transmission.gear_ratio: "paper Table 1"
  transmission.efficiency: "paper section 2.2.6 (eta_G = 0.97)"
  motor.max_torque_nm: "paper Table 1"
  motor.max_power_w: "paper Table 1"
  motor.max_speed_rpm: "paper Table 1 (0-11 400 rpm)"
  motor.efficiency_map: "data/components/DATA.md: built from the SUMO MMPEVEM BMW i3 loss map (Koch et al. 2021), scaled to the paper's Figure 2 peak"
  motor.inverter_efficiency_map: "data/components/DATA.md: as the motor map, inverter share of the loss"
  regen.max_power_at_wheels_w: "paper section 2.2.2 (55 kW at the wheels)"
  regen.speed_off_kmh: "paper section 2.2.2, Figure 6 (u1 = 10 km/h)"
  regen.speed_full_kmh: "paper section 2.2.2, Figure 6 (u2 = 20 km/h)"
  regen.max_deceleration_g: "paper section 2.2.2, Figure 6 (0.7 g)"
  regen.max_soc: "paper section 2.2.2, Figure 6 (off above 95 % SoC)"
  driver: "paper section 2.2.1, Table 2 (P = 60, I = 2)"
  battery.cells_series: "paper Table 1 (96 cells in series)"
  battery.cells_parallel: "paper Table 1"
  battery.cell_capacity_ah: "paper Table 1 (60 Ah)"
  battery.cell_table: "data/components/DATA.md: Samsung SDI 94 Ah NMC cell OCV and resistance (SimSES, TU Munich), resistance scaled by 94/60, RC split as PyBaMM ECM_Example"
  battery.cell_voltage_min_v: "Samsung SDI NMC cell window 2.7-4.15 V (data/components/DATA.md)"
  battery.cell_voltage_max_v: "Samsung SDI NMC cell window 2.7-4.15 V (data/components/DATA.md)"
  battery.coulombic_efficiency: "paper section 2.2.5 (Li-ion charge/discharge efficiency 95 %)"
  battery.soc_start: "evsim choice: below the 95 % regeneration cut-off, as a car whose BMS keeps a top buffer; the paper does not state it"
  battery.soc_min: "paper section 2.1 (the range extender starts below 6 % SoC)"
  auxiliaries.dcdc_efficiency: "paper section 2.2.3 (90 %)"
  auxiliaries.lv_battery_efficiency: "paper section 2.2.5 (lead acid 80 %)"
  auxiliaries.devices_w: "paper Table 3"
  auxiliaries.case2: "paper section 3.1 (devices active in each test)"
