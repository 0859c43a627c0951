# 2014 BMW i3 60 Ah without range extender (BEV): the paper's powertrain with the
# US EPA coast-down road load and test weight. Everything not set here is taken
# from bmw-i3-2014-rex (and keeps its source there).
extends: bmw-i3-2014-rex
name: bmw-i3-2014-bev
description: >-
  2014 BMW i3 60 Ah BEV: the paper's powertrain, road load F = A + B v + C v^2
  from the US EPA test car list (MY2014) at the 3125 lb equivalent test weight.
reference: "US EPA Test Car List MY2014 (road load, test weight); powertrain as bmw-i3-2014-rex"

body:
  mass_kg: 1417.5
  test_mass_kg:
    nedc: 1270.0
    epa: 1417.5
    wltp: 1343.75
  rotating_inertia_factor: 1.072
  wheel_radius_m: 0.3498

transmission:
  gear_ratio: 9.665

auxiliaries:
  base_load_w: 250.0

road_load:
  model: coastdown
  coastdown:
    a_lbf: 22.9
    b_lbf_per_mph: 0.346
    c_lbf_per_mph2: 0.01626

sources:
  body.test_mass_kg.wltp: "GTR 15 para 3.2.25-3.2.30: mass in running order 1270 kg + 25 kg + 15 % of the maximum vehicle load, with BMW i3 (2013) technical data, permissible total weight 1620 kg: 1270 + 25 + 0.15 x (1620 - 1270 - 25) = 1343.75 kg"
  body.mass_kg: "US EPA Test Car List MY2014, BMW I3 BEV: equivalent test weight 3125 lb = 1417.5 kg"
  body.test_mass_kg.epa: "US EPA Test Car List MY2014, BMW I3 BEV: equivalent test weight 3125 lb"
  body.test_mass_kg.nedc: "BMW i3 (2013) technical data, unladen weight EU 1270 kg (DIN 1195 kg + 75 kg)"
  body.rotating_inertia_factor: "1 + J/(M r^2) with rotating inertia J = 12.5 kg m2 (SUMO MMPEVEM BMW_i3 model), M = 1417.5 kg, r = 0.3498 m"
  body.wheel_radius_m: "155/70 R19 tyre of the BEV: (19 x 25.4 mm + 2 x 0.70 x 155 mm) / 2 = 0.3498 m, as the SUMO MMPEVEM BMW_i3 model"
  transmission.gear_ratio: "BMW i3 single-speed reduction 9.665:1 (SUMO MMPEVEM BMW_i3 model)"
  auxiliaries.base_load_w: "12 V system with climate off (control units, pumps, through the DC/DC converter): the HV draw of a 2014 i3 at standstill before Argonne D3 tests is 240-340 W; 250 W taken"
  road_load: "US EPA Test Car List MY2014, BMW I3 BEV target coefficients A = 22.9 lbf, B = 0.346 lbf/mph, C = 0.01626 lbf/mph2; the car coasts with its drive connected, so they hold the drive's no-load loss (includes_drive_no_load_loss, default true)"
