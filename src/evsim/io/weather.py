"""Road conditions from a trip's metadata: the road surface from its weather notes, the
tyres from its date (:mod:`evsim.physics.road`).

A logged trip rarely says which tyres the car had or whether the road was wet, but its
notes often say what the weather was (the TU Munich ``Overview.csv`` has a ``Weather``
column: ``sunny``, ``dark, little rainy``...) and always when it was driven. evsim
reads:

- **the surface**: ``snow`` where the weather mentions snow, sleet or slush; ``wet``
  where it mentions rain, drizzle, showers or a wet road; ``dry`` where it names dry
  weather (sunny, clear, cloudy, dry); else nothing (the road load's dry road);
- **the tyres**: ``winter`` for a trip in Germany (the TU Munich trips, around
  Munich) between November and March. German law asks for winter tyres in wintry
  conditions (StVO section 2(3a)), and the custom, which the ADAC's rule of thumb
  "von O bis O" (October to Easter) states, is to fit them for the whole season;
  October and April are left to the user (``--tyres``).

A run's ``--road`` and ``--tyres`` win over what is read here.
"""

from __future__ import annotations

import datetime as _dt
import re

_SNOW = re.compile(r"snow|sleet|slush|icy|ice\b", re.IGNORECASE)
_WET = re.compile(r"rain|drizzle|shower|wet|storm", re.IGNORECASE)
_DRY = re.compile(r"sunny|sun\b|clear|cloudy|overcast|dry|fair", re.IGNORECASE)
#: Months in which a car in Germany is taken to run on winter tyres.
WINTER_TYRE_MONTHS_DE = (11, 12, 1, 2, 3)


def surface_from_weather(weather: str | None) -> str | None:
    """The road surface a weather note implies: ``"snow"``, ``"wet"``, ``"dry"`` or None
    (nothing said). Snow wins over rain, rain over sun ("sunny after rain" is wet)."""
    if not weather or not isinstance(weather, str):
        return None
    if _SNOW.search(weather):
        return "snow"
    if _WET.search(weather):
        return "wet"
    if _DRY.search(weather):
        return "dry"
    return None


def tyres_from_date(date: _dt.date | None, country: str = "DE") -> str | None:
    """The tyres a car in ``country`` runs on at ``date``: ``"winter"`` in
    :data:`WINTER_TYRE_MONTHS_DE` for Germany, ``"summer"`` from May to September,
    else None (not known: October, April, another country, no date)."""
    if date is None or country != "DE":
        return None
    if date.month in WINTER_TYRE_MONTHS_DE:
        return "winter"
    if 5 <= date.month <= 9:
        return "summer"
    return None


def parse_trip_date(text: str | None) -> _dt.date | None:
    """The date of a trip from a time stamp such as ``2019-06-25_13-21-14`` or
    ``2019_12_08_09-38-26`` (the TU Munich overview's two spellings); None if it does
    not read as one."""
    if not text or not isinstance(text, str):
        return None
    m = re.match(r"\s*(\d{4})[-_.](\d{1,2})[-_.](\d{1,2})", text)
    if not m:
        return None
    try:
        return _dt.date(int(m.group(1)), int(m.group(2)), int(m.group(3)))
    except ValueError:
        return None
