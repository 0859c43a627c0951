"""Studies built on the simulator: many runs, or runs against measured data.

===============  ==============================================================
module           what it does (command)
===============  ==============================================================
``validation``   simulate measured trips, compare the battery energy (``validate``)
``calibration``  bounded least-squares fit of named parameters (``calibrate``)
``depletion``    range to depletion: a schedule repeated until the battery is used up
``montecarlo``   range with uncertain inputs: the P10-P90 band (``range``)
``estimation``   online estimates of the energy a trip still needs (``estimate``)
===============  ==============================================================

Each is imported on its own (``from evsim.studies.depletion import
range_to_depletion``); this package imports none of them.
"""
