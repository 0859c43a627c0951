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
    wltp: 1463.75
  drag_coefficient: 0.30
  frontal_area_m2: 2.38
  rotating_inertia_factor: 1.15
  wheel_radius_m: 0.3638
  adhesion_coefficient: 0.8

road_load:
  model: paper
  rolling_base_coefficient: 0.01
  rolling_speed_scale_mps: 100.0
  rolling_temperature_coefficient_per_k: 0.008
  reference_temperature_c: 20.0

environment:
  air_density_kgpm3: 1.2
  gravity_mps2: 9.81
  wind_speed_mps: 0.0
  ambient_c: 20.0
  altitude_m: 0.0

transmission:
  gear_ratio: 9.7
  efficiency: 0.97

motor:
  max_torque_nm: 250.0
  max_power_w: 125000.0
  max_speed_rpm: 11400.0
  efficiency_map: ../components/i3_motor_efficiency.csv
  inverter_efficiency_map: ../components/i3_inverter_efficiency.csv
  no_load_loss_table: ../components/i3_drive_no_load_loss.csv
  loss_scale: 1.0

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
  soc_full: 1.0
  resistance_temperature_table: ../components/i3_60ah_cell_resistance_vs_temperature.csv
  reference_temperature_c: 25.0

auxiliaries:
  dcdc_efficiency: 0.90
  lv_battery_efficiency: 0.80
  base_load_w: 0.0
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

# Beyond the paper: cabin climate control (evsim.physics.hvac) and the charger.
# The paper's own runs use neither (climate off, battery energy only).
hvac:
  setpoint_c: null
  ua_w_per_k: 40.0
  heat_capacity_j_per_k: 60000.0
  control_time_constant_s: 300.0
  solar_w: 0.0
  occupant_w: 100.0
  heater_max_w: 5500.0
  heater_cop: 1.0
  cooler_max_w: 4000.0
  cooler_cop: 2.0
  blower_w: 100.0
  loop_heat_capacity_j_per_k: 23000.0
  core_ua_w_per_k: 100.0
  loop_max_c: 85.0
  loop_time_constant_s: 60.0
  loop_off_ua_w_per_k: 5.0
  cabin_start_c: null
  fan_air_kg_per_s: {low: 0.024, mid: 0.048, high: 0.079}
  fan: mid
  recirculation_share: 0.8
  envelope_area_m2: 12.0
  glazing_area_m2: 1.5
  glazing_transmittance: 0.6
  evaporator_c: 5.0
  condenser_approach_k: 15.0
  cooler_second_law_efficiency: 0.4

# Beyond the paper: the pack's heat balance (evsim.physics.thermal); it runs when a
# run has an ambient temperature (the paper's runs have none).
battery_thermal:
  heat_capacity_j_per_k: 230000.0
  ua_ambient_w_per_k: 15.0
  entropic_coefficient_v_per_k: 0.0
  heater_w: 0.0
  cooler_w: 1000.0
  cooler_cop: 2.5
  cooler_on_above_c: 40.0
  cooler_off_below_c: 35.0
  charge_limit_by_temperature_c:
    - [-10.0, 0.0]
    - [10.0, 1.0]
    - [45.0, 1.0]
    - [55.0, 0.0]

charger:
  # [ambient degC, DC battery energy / AC wall energy]
  efficiency_by_ambient_c:
    - [-17.0, 0.8260]
    - [-4.0, 0.8591]
    - [4.0, 0.8692]
    - [22.0, 0.8818]
    - [35.0, 0.8745]
  max_power_w: 7400.0
  # [grid power W, DC out / AC in]: the generic curve at 7.4 kW rated
  efficiency_by_grid_power_w:
    - [2590.0, 0.8731]
    - [3330.0, 0.9027]
    - [4070.0, 0.8943]
    - [4810.0, 0.8777]
    - [5550.0, 0.9004]
    - [6290.0, 0.8920]
    - [7030.0, 0.8938]
  loss_temperature_coefficient_per_k: 0.002
  reference_temperature_c: 23.0
  curve_includes_base_load: true

# Beyond the paper: what the car accepts while charging (evsim.charging).
charging:
  # [SoC, DC charge power kW]
  dc_power_kw_by_soc:
    - [0.00, 43.0]
    - [0.30, 47.0]
    - [0.33, 44.0]
    - [0.62, 44.0]
    - [1.00, 3.0]
  heater_w: 1000.0
  heater_on_below_c: 5.0
  heater_off_above_c: 10.0
  base_load_w: 250.0
  precondition_c: 25.0
  cutoff_c_rate: 0.05
  coulombic_efficiency: 0.999

sources:
  body.test_mass_kg.wltp: "GTR 15 para 3.2.25-3.2.30: mass in running order 1390 kg + 25 kg + 15 % of the maximum vehicle load; evsim estimate with the permissible mass taken as the DIN weight 1315 kg + 425 kg payload of the i3 (1740 kg): 1390 + 25 + 0.15 x 325 = 1463.75 kg"
  body.mass_kg: "paper Table 1, curb weight (EU)"
  body.test_mass_kg.nedc: "paper Table 1, curb weight (EU); the paper does not state the NEDC test mass"
  body.test_mass_kg.epa: "paper Table 1, curb weight (US); the paper does not state the EPA test mass"
  body.drag_coefficient: "paper Table 1"
  body.frontal_area_m2: "paper Table 1"
  body.rotating_inertia_factor: "paper section 2.2.7 (delta ~ 1.15, typical value)"
  body.wheel_radius_m: "paper Table 1 (175/70 R19 tyre radius)"
  body.adhesion_coefficient: "paper section 2.2.2 (phi ~ 0.8, dry or wet asphalt)"
  road_load: "paper eq 24, 25 and 28: C_RR = 0.01*(1 + V/100), V in m/s as the paper defines V"
  road_load.rolling_temperature_coefficient_per_k: "ISO 28580 clause 10.2, K_t = 0.008 /K for passenger-car (C1) tyres; used on the road when an ambient temperature is known"
  road_load.reference_temperature_c: "SAE J2263 / J1263 coast-down results are corrected to 20 degC; the paper's eq 24 gives no temperature"
  environment.air_density_kgpm3: "dry air at 20 degC and 101.325 kPa (ideal gas, 287.05 J/(kg K)): 1.204 kg/m3; the paper gives no value"
  environment.gravity_mps2: "standard gravity 9.80665 m/s2, rounded"
  environment.wind_speed_mps: "dynamometer tests have no wind (paper section 3.1)"
  environment.ambient_c: "evsim choice: 20 degC, the temperature of the dry-air density above; used only for HVAC, cell resistance and charger when a run gives no ambient"
  environment.altitude_m: "evsim choice: sea level unless a run says otherwise"
  transmission.gear_ratio: "paper Table 1"
  transmission.efficiency: "paper section 2.2.6 (eta_G = 0.97)"
  motor.max_torque_nm: "paper Table 1"
  motor.max_power_w: "paper Table 1"
  motor.max_speed_rpm: "paper Table 1 (0-11 400 rpm)"
  motor.efficiency_map: "data/components/DATA.md: built from the SUMO MMPEVEM BMW i3 loss map (Koch et al. 2021), scaled to the paper's Figure 2 peak"
  motor.inverter_efficiency_map: "data/components/DATA.md: as the motor map, inverter share of the loss"
  motor.loss_scale: "evsim choice: the maps as built (1.0); evsim calibrate may fit it to measured data"
  motor.map_torque_scale: "the maps are this machine's own (data/components/DATA.md): unscaled, 1.0"
  motor.map_speed_scale: "the maps are this machine's own (data/components/DATA.md): unscaled, 1.0"
  battery.cell_table_capacity_ah: "the cell table is built for this 60 Ah cell (data/components/DATA.md): none given, no scaling"
  motor.no_load_loss_table: "data/components/DATA.md: zero-torque row of the same SUMO MMPEVEM loss map with the same scaling; used only with a coast-down road load"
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
  battery.soc_min: "paper section 2.1 (the range extender starts below 6 % SoC); the usable minimum a run to depletion stops at"
  battery.soc_full: "paper section 3.1.1 (the NEDC test starts fully charged, SoC = 1); the chemical energy 0.06..1 of the cell table is 20.3 kWh, 19.3 kWh after the 95 % discharge efficiency, against 18.8 kWh usable that BMW states for the 60 Ah pack"
  battery.resistance_temperature_table: "data/components/DATA.md: Samsung SDI 94 Ah cell DC resistance at 5/15/25/35 degC (SimSES, TU Munich), scaled by 94/60"
  battery.reference_temperature_c: "the cell table is built at 25 degC (data/components/DATA.md)"
  auxiliaries.dcdc_efficiency: "paper section 2.2.3 (90 %)"
  auxiliaries.lv_battery_efficiency: "paper section 2.2.5 (lead acid 80 %)"
  auxiliaries.base_load_w: "paper case 1: no auxiliary load beyond the devices switched on"
  auxiliaries.moving_load_w: "paper: none (the drive's losses are those of the machine and inverter maps)"
  hvac.setpoint_c: "evsim choice: climate control off unless a run gives a set point"
  hvac.ua_w_per_k: "evsim estimate for a compact cabin at standstill: conduction ~40 W/K (glazing ~3 m2 x 5 W/(m2 K), body ~9 m2 x 2.5 W/(m2 K)); the fresh air is hvac.fan_air_kg_per_s (eq H8); docs/model.md"
  hvac.fan_air_kg_per_s: "low: derived from the TUM winter trips B02/B03 (automatic, level 1), heater power over c_p times the heater-core outlet air above the ambient in their second halves, 0.022-0.026 kg/s; mid and high: the low flow times 2 and 3.3, the ratios of an estimate for a compact car's blower (about 100, 200 and 330 m3/h). Checked, not fitted, on Argonne D3 test 61505044, whose warm phases give 0.036-0.037 kg/s at the middle level (docs/measured.md, The pull-down after the soak)"
  hvac.fan: "evsim choice: the middle level when a run names none (the automatic program's usual level)"
  hvac.recirculation_share: "evsim estimate: recirculation keeps about a fifth fresh air (leaks, demisting)"
  hvac.envelope_area_m2: "evsim estimate: glazing ~3 m2 and body ~9 m2, as hvac.ua_w_per_k"
  hvac.glazing_area_m2: "evsim estimate: about half of the i3's ~3 m2 of glazing faces the sun"
  hvac.glazing_transmittance: "evsim estimate: solar transmittance of tinted automotive glazing, 0.5-0.7"
  hvac.evaporator_c: "evsim estimate: evaporator air held a little above freezing (the usual anti-icing set point)"
  hvac.condenser_approach_k: "evsim estimate: the condenser about 15 K above the ambient air"
  hvac.cooler_second_law_efficiency: "evsim estimate: an electric A/C compressor reaches a COP of about 2.5 at 35 degC, 0.4 of the Carnot COP between a 5 degC evaporator and a 50 degC condenser (eq H13); automotive systems span about 1.5-3"
  hvac.heat_capacity_j_per_k: "evsim estimate: cabin air ~3.5 kJ/K plus ~50 kg of seats and trim at ~1.1 kJ/(kg K) that warm with the air in the first half hour; docs/model.md"
  hvac.control_time_constant_s: "evsim choice: automatic climate control pulls the cabin to the set point in a few minutes, the heater at full power meanwhile"
  hvac.solar_w: "evsim choice: no fixed solar load; a run gives the sun as --solar-w-per-m2 (eq H10)"
  hvac.occupant_w: "ASHRAE Handbook Fundamentals, sensible heat of one seated adult ~70-100 W"
  hvac.heater_max_w: "BMW i3 (I01) high-voltage electric heater, 5.5 kW; the TUM i3 logs show heating power up to about 5.8 kW"
  hvac.heater_cop: "resistive (PTC) heater: all electrical power becomes heat; the 2014 i3 without the heat-pump option"
  hvac.cooler_max_w: "evsim estimate: 4 kW cooling capacity, typical of a compact car's electric A/C compressor"
  hvac.cooler_cop: "evsim estimate: COP ~2 for an R134a vehicle A/C at 25-35 degC ambient (used only without hvac.cooler_second_law_efficiency)"
  hvac.blower_w: "evsim estimate: the cabin blower at the middle fan level, ~100 W drawn through the DC/DC converter (the fan laws give the other levels, eq H14)"
  hvac.loop_heat_capacity_j_per_k: "evsim estimate: ~4 L of water-glycol (4.3 kg x 3.6 kJ/(kg K)) plus ~8 kg of heater, heater core and pipes (~7 kJ/K)"
  hvac.core_ua_w_per_k: "evsim estimate: a heater core that gives ~6.5 kW with the loop at 85 degC and the cabin air at 20 degC"
  hvac.loop_max_c: "the TUM i3 logs' requested coolant temperature at full heating, 85 degC"
  hvac.loop_off_ua_w_per_k: "evsim estimate: the loop's hoses and heater housing, about 0.5 m2 at about 10 W/(m2 K) of natural convection and radiation, 5 W/K (eq H19): with the pump stopped the loop keeps most of its heat through a ten-minute soak (time constant 23 kJ/K / 5 W/K, about 77 min)"
  hvac.loop_time_constant_s: "evsim choice: the heater brings the loop to its target within about a minute, power permitting"
  hvac.cabin_start_c: "evsim choice: a soaked car starts with the cabin at ambient"
  hvac.interior_heat_capacity_j_per_k: "evsim choice: 0, the one-mass cabin (eq H15-H18 off); with an interior mass the -17 degC Argonne test's phase after the soak came out worse (docs/measured.md, Climate control, round two)"
  hvac.interior_ua_w_per_k: "evsim estimate (used only with an interior mass): 200 W/K, about 20 m2 of interior surfaces at about 10 W/(m2 K) (docs/measured.md)"
  charger.max_power_w: "BMW i3 (2014) 60 Ah: 7.4 kW on-board AC charger (Open EV Data record e67dc450, ac_max_kw 7.4, single phase)"
  charging.dc_power_kw_by_soc: "Open EV Data (https://github.com/KilowattApp/open-ev-data), BMW i3 60 Ah (2013) record e67dc450: 43 kW at 0 %, 47 at 30, 44 at 33, 44 at 62, 3 kW at 100 % SoC"
  charging.heater_w: "evsim estimate: the i3 heats its pack from the supply while plugged in (a coolant heater, about 1 kW); it switches on below 5 degC and off at 10 degC, where the battery_thermal charge share reaches 1"
  charging.heater_on_below_c: "as charging.heater_w"
  charging.base_load_w: "the HV draw of a 2014 i3 awake at standstill, 240-340 W before the Argonne D3 tests (bmw-i3-2014-bev auxiliaries.base_load_w, 250 W): control units, coolant pump and the 12 V system through the DC/DC converter stay on while charging"
  charging.precondition_c: "evsim choice: 25 degC, the cell table's reference temperature, inside the range where battery_thermal.charge_limit_by_temperature_c allows the full charge power"
  charging.cutoff_c_rate: "IEC 61960 (secondary lithium cells): the constant-voltage phase of a charge ends once the current falls to 0.05 It"
  charging.coulombic_efficiency: "coulombic efficiency of commercial Li-ion cells in high-precision coulometry, 0.999 and above (A. J. Smith, J. C. Burns, J. R. Dahn, Electrochem. Solid-State Lett. 13 (2010) A177); the paper's 95 % (battery.coulombic_efficiency) lumps the energy losses that the session counts in R0 and R1"
  charger.efficiency_by_grid_power_w: "no measurement of the i3's own charger is public: the generic on-board charger curve (data/components/onboard_charger_generic_curve.csv, the median of six measured chargers against their share of rated power, TransiEnt records of DTU measurements, BSD-3; tools/build_charger_curve.py) at the i3's 7.4 kW"
  charger.loss_temperature_coefficient_per_k: "evsim estimate: about half of an on-board charger's loss is conduction in copper and silicon, whose resistance rises 0.393 %/K (copper, IEC 60028) to 0.4-0.8 %/K (MOSFET on-resistance); 0.5 x 0.4 %/K = 0.2 %/K"
  charger.curve_includes_base_load: "the measurements behind the generic curve are of whole production cars, from the grid to their battery (data/components/ac_charger_efficiency): at a 100 W grid request the Peugeot iOn's battery gets 0.9 W and the Renault Zoe R110's 3.5 W, and the Nissan Leaf loses 223 W at 1.4 kW, so the loss holds the car's own draw while it charges (control units, pump, 12 V); an AC session adds no charging.base_load_w on top (DC sessions do)"
  charger.reference_temperature_c: "the DTU laboratory measurements behind the curve, at room temperature (Sevdari et al., Sustainable Energy Technologies and Assessments 60 (2023) 103512), taken as 23 degC"
  charging.heater_off_above_c: "as charging.heater_w"
  charger.efficiency_by_ambient_c: "Argonne D3 BMW i3 (2014) recharges after the day's tests: DC energy used / AC wall energy = 18564/21053 at 22 degC, 18834/21538 at 35, 18025/20737 at 4, 17635/20527 at -4, 16626/20128 at -17 degC"
  drivetrain_thermal: "evsim choice: none for the paper's car, whose road load (eq 24-28) is the paper's, not a measured coast-down holding the running losses; bmw-i3-2014-bev has one"
  battery_thermal.heat_capacity_j_per_k: "BMW i3 (2013) technical data: high-voltage battery 230 kg; x about 1.0 kJ/(kg K), the specific heat of Li-ion cells (0.8-1.1 kJ/(kg K), e.g. Maleki et al., J. Electrochem. Soc. 146 (1999) 947) and of the aluminium housing (0.9)"
  battery_thermal.ua_ambient_w_per_k: "evsim estimate: the closed underfloor housing, about 4 m2 at about 4 W/(m2 K) to the air beneath: a soaked pack's time constant C/UA of about 4 h"
  battery_thermal.entropic_coefficient_v_per_k: "evsim choice: 0; an NMC/graphite cell's dU/dT is of the order of +-0.1 mV/K and changes sign with SoC, its heat a few per cent of the Joule heat at these currents"
  battery_thermal.heater_w: "from the measured channels: at -17 degC the car draws its 250 W base load alone during the 600 s soak of Argonne D3 test 61505044 and only the cabin heater's 5.5 kW at standstill after the cold start, so no pack heating while driving"
  battery_thermal.heater_on_below_c: "evsim choice, with no heater while driving (battery_thermal.heater_w 0): a thermostat at 0..5 degC"
  battery_thermal.heater_off_above_c: "as battery_thermal.heater_on_below_c"
  battery_thermal.cooler_cop: "as battery_thermal.cooler_w"
  battery_thermal.cooler_on_above_c: "as battery_thermal.cooler_w"
  battery_thermal.cooler_off_below_c: "as battery_thermal.cooler_w"
  battery_thermal.discharge_limit_by_temperature_c: "evsim choice: no derating of discharge beyond the voltage limits of the cold cell's resistance"
  battery_thermal.regen_aux_follows_charge_limit: "evsim choice: false; eq B1 is a vehicle's choice (docs/measured.md, The cold start while driving): the i3's derating between -15 and -10 degC is known from no source"
  battery_thermal.cooler_w: "evsim estimate: the refrigerant cooling of the i3's pack, 1 kW of heat at a COP of 2.5, on above 40 degC and off below 35 degC"
  battery_thermal.charge_limit_by_temperature_c: "evsim estimate of a battery management's derating of charge power: NMC cells are charged within 0..45 degC (lithium plating below); short regeneration pulses allowed from -10 degC rising to the full voltage-limited power at +10 degC, and none above 55 degC"
  auxiliaries.devices_w: "paper Table 3"
  auxiliaries.case2: "paper section 3.1 (devices active in each test)"
