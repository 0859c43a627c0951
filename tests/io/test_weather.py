"""Road conditions from a trip's metadata (evsim.io.weather)."""

from __future__ import annotations

import datetime as dt

import pytest

from evsim.io.weather import parse_trip_date, surface_from_weather, tyres_from_date


@pytest.mark.parametrize(
    ("weather", "surface"),
    [
        ("sunny", "dry"),
        ("dark, little rainy", "wet"),
        ("Sunny after rain", "wet"),
        ("light snow", "snow"),
        ("rain turning to sleet", "snow"),
        ("cloudy", "dry"),
        ("dark", None),
        ("", None),
        (None, None),
    ],
)
def test_surface_from_weather(weather, surface):
    assert surface_from_weather(weather) == surface


def test_tyres_and_dates():
    # the two spellings of the TU Munich overview
    assert parse_trip_date("2019-06-25_13-21-14") == dt.date(2019, 6, 25)
    assert parse_trip_date("2019_12_08_09-38-26") == dt.date(2019, 12, 8)
    assert parse_trip_date("2019-13-01") is None and parse_trip_date("noon") is None
    assert tyres_from_date(dt.date(2019, 12, 8)) == "winter"
    assert tyres_from_date(dt.date(2019, 6, 25)) == "summer"
    assert tyres_from_date(dt.date(2019, 10, 15)) is None  # the user's to say
    assert tyres_from_date(dt.date(2019, 12, 8), country="US") is None
    assert tyres_from_date(None) is None
