# Uncertain inputs of `evsim range` (evsim.montecarlo): each entry is the distribution
# of a perturbation of the run's nominal input. Additive: aux_power_w [W],
# ambient_c [K], payload_kg [kg]. Factors: rolling_scale, speed_scale, aggressiveness
# [-]. Distributions: normal (mean, sd), lognormal (median, sigma of ln x), uniform
# (low, high), triangular (low, mode, high), fixed (value); min / max clip the draw.
# A file given with --uncertainty replaces the entries it names.

aux_power_w:
  # Accessories beyond the vehicle's base load (lamps, audio, seat and window
  # heating, phone charging): a few tens to a few hundred W. Never below zero in
  # total. Climate control is the separate model (--cabin-setpoint-c).
  distribution: normal
  mean: 0.0
  sd: 150.0
  source: "evsim choice: the paper's Table 3 devices that a driver switches at will (lamps 120-170 W, audio 35 W, defroster 250 W, wipers 40 W) span 0-450 W; sd 150 W"

ambient_c:
  # Day-to-day spread of the temperature around the nominal one.
  distribution: normal
  mean: 0.0
  sd: 5.0
  source: "evsim choice: the standard deviation of daily mean temperature about its monthly mean is 2-5 K in mid-latitude climates (e.g. DWD station records); 5 K taken"

payload_kg:
  # Passengers and luggage beyond the test mass (which holds a 136 kg EPA or 75 kg EU
  # load already).
  distribution: normal
  mean: 0.0
  sd: 60.0
  min: -75.0
  max: 400.0
  source: "evsim choice: a second occupant (~75 kg) about as often as not, luggage; at least the driver stays in the car"

rolling_scale:
  # Tyres and road: pressure, wear, wet or rough surface.
  distribution: lognormal
  median: 1.0
  sigma: 0.08
  min: 0.7
  max: 1.6
  source: "evsim choice: a tyre 0.5 bar under-inflated rolls ~6-10 % harder, a wet road ~10-20 %, rough asphalt ~10 %; sigma 0.08"

speed_scale:
  # Driving style: faster or slower than the schedule everywhere.
  distribution: normal
  mean: 1.0
  sd: 0.04
  min: 0.8
  max: 1.2
  source: "evsim choice: drivers keep cruising speeds within a few percent of a common pace; sd 4 %"

aggressiveness:
  # Driving style: speed fluctuations about a 20 s moving average scaled by this
  # factor (harder acceleration and braking above 1, smoother below).
  distribution: lognormal
  median: 1.0
  sigma: 0.15
  min: 0.5
  max: 2.0
  source: "evsim choice: calm to sporty drivers differ by tens of percent in the positive kinetic energy per km of the same route; sigma 0.15"
