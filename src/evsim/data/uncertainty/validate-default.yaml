# Uncertain inputs of `evsim validate --samples N` (evsim.studies.band): what a
# validation run cannot know about the real trip. Each entry is the distribution of a
# perturbation of the run's input. Factors: road_load_scale, climate_measured_scale,
# climate_model_scale [-]. Additive: base_load_w [W]. Distributions: normal (mean, sd),
# lognormal (median, sigma of ln x), uniform (low, high), triangular (low, mode, high),
# fixed (value); min / max clip the draw. A file given with --uncertainty replaces the
# entries it names.
#
# Derived from the eight TUM BMW i3 trips of data/measured/tum_bmw_i3_trips with
# tools/derive_validate_uncertainty.py (vehicle bmw-i3-2014-bev: coast-down road load,
# base_load_w 250 W, hvac.blower_w 100 W); the figures below are what it printed. A
# centre other than the neutral one (factor 1, 0 W) is taken only where the mean is
# more than twice its standard error from it. When the vehicle's figures change, run
# the tool again.
#
# The driver: on a measured file the speed trace is given and the simulated driver
# follows it, so there is no driving style to draw.

road_load_scale:
  # Rolling and aerodynamic road load together, one factor per run on coast-down A, B
  # and C (or on the rolling and the drag coefficient of the paper's road load).
  distribution: lognormal
  median: 1.0
  sigma: 0.186
  min: 0.5
  max: 2.0
  source: "TUM trips, logged motor torque: per trip the positive shaft energy (Motor Torque [Nm] x motor speed from the speed, gear ratio 9.665, wheel radius 0.3498 m) against the simulated one (motor_mech_power_w) is 1.098, 1.001, 0.927, 0.926, 1.024, 0.865, 1.111, 1.020 (A01-A06, B02, B03; ln: mean -0.007, sd 0.087); the road-load factor that makes the simulated shaft energy equal the measured one is 1.423, 1.003, 0.886, 0.905, 1.074, 0.797, 1.223, 1.045 (the shaft energy moves by 0.24-0.80 of the road load, the rest is acceleration and climbing); ln k: mean +0.028 (t +0.43, median kept at 1), sd 0.186 taken as sigma; clipped to 0.5-2"

base_load_w:
  # The always-on electrical load (control units, pumps, 12 V system) beyond the
  # vehicle's auxiliaries.base_load_w, added to it (the total at least 0).
  distribution: normal
  mean: 133.0
  sd: 40.0
  source: "TUM trips, standstill (no motion for 2 s either side): the median battery power beyond the measured heating and A/C power is 516, 499, 451, 461, 447, 551, 458 W (A01, A03-A06, B02, B03; A02 never stops), against the vehicle's base_load_w 250 W + hvac.blower_w 100 W = 350 W (what the simulation draws there): +133 W on average (t +8.9: the mean is taken), sd 40 W"

climate_measured_scale:
  # A factor on the file's measured climate power (heating + A/C), when the run takes
  # it as the climate load (the climate model off).
  distribution: lognormal
  median: 1.0
  sigma: 0.069
  min: 0.7
  max: 1.4
  source: "TUM trips, the climate channels against the battery at standstill: the least-squares gain of battery power on heating + A/C power (samples where the climate power does not exceed the battery power: the CAN heating channel reads spikes of up to 6 kW in A04 that the battery does not see) is 1.013, 1.022, 0.887, 1.107, 1.073, 1.018, 1.024 (A01, A03-A06, B02, B03); ln: mean +0.019 (t +0.71, median kept at 1), sd 0.069 taken as sigma. The heating channels agree within 2 % where all three are live (B02: CAN 1551, LIN 1528, requested 1521 Wh); in A03, A05 and A06 the CAN channel is stale and the reader takes the requested heating power"

climate_model_scale:
  # A factor on the modelled climate load, when the run models it (a cabin set point,
  # --cabin-setpoint-c).
  distribution: lognormal
  median: 1.0
  sigma: 0.557
  min: 0.2
  max: 5.0
  source: "TUM trips, the climate model at each trip's target cabin temperature (Overview.csv) against the measured heating + A/C energy: measured over modelled 1.935, 0.543, 0.974, 1.593, 2.607, 0.997, 1.271, 0.565 (A01-A06, B02, B03); ln: mean +0.139 (t +0.71, median kept at 1), sd 0.557 taken as sigma"
