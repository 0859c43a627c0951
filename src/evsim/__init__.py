"""evsim: forward-looking battery electric vehicle energy and range simulation.

Implements the model of Miri, Fotouhi & Ewin, "Electric vehicle energy
consumption modelling and estimation - A case study", Int J Energy Res 45
(2021) 501-520 (doi:10.1002/er.5700), with its 2014 BMW i3 case study.

>>> import evsim
>>> r = evsim.simulate(evsim.load_vehicle("bmw-i3-2014-rex"), evsim.load_cycle("udds"))
>>> r.summary["consumption_wh_per_km"]  # doctest: +SKIP
"""

from .cycles import Cycle, list_cycles, load_cycle
from .errors import EvsimInputError
from .io import Trip, read_trip
from .results import Result
from .simulate import simulate
from .vehicle import Vehicle, list_presets, load_vehicle

__all__ = [
    "Cycle",
    "EvsimInputError",
    "Result",
    "Trip",
    "Vehicle",
    "list_cycles",
    "list_presets",
    "load_cycle",
    "load_vehicle",
    "read_trip",
    "simulate",
]
__version__ = "0.1.0"
