"""Unit conversions (``evsim.units``): exact definitions, and one definition each."""

import math
import tokenize
from pathlib import Path

import numpy as np
import pytest

import evsim
from evsim.units import (
    J_PER_WH,
    KMH_TO_MPS,
    LBF_TO_N,
    M_PER_MI,
    MPH_TO_MPS,
    MPS_TO_KMH,
    WH_PER_J,
    coastdown_si_from_lbf,
    kwh_per_mi,
    radps_from_rpm,
)

SRC = Path(evsim.__file__).resolve().parent


def test_unit_constants_are_exact_definitions():
    # 1 lbf = 0.45359237 kg * 9.80665 m/s2 = 4.4482216152605 N; 1 mph = 1609.344 m / 3600 s
    assert LBF_TO_N == 4.4482216152605
    assert MPH_TO_MPS == 0.44704
    assert M_PER_MI == 1609.344
    assert J_PER_WH == 3600.0
    assert MPS_TO_KMH == 3.6
    # 1 km/h = 1000 m / 3600 s; rel 1e-15: one division
    assert pytest.approx(1000.0 / 3600.0, rel=1e-15) == KMH_TO_MPS
    assert pytest.approx(1.0 / 3600.0, rel=1e-15) == WH_PER_J
    # 1 mph = 1609.344 m / 3600 s = 0.44704 m/s
    assert pytest.approx(MPH_TO_MPS, rel=1e-15) == M_PER_MI / 3600.0


def test_rpm_to_rad_per_s():
    # 60 rpm = one turn a second = 2 pi rad/s; 11 400 rpm = 1193.805 rad/s
    assert radps_from_rpm(60.0) == pytest.approx(2.0 * math.pi, rel=1e-15)
    assert radps_from_rpm(11_400.0) == pytest.approx(1193.8052, abs=1e-4)
    grid = radps_from_rpm(np.array([0.0, 30.0, 300.0]))
    assert grid == pytest.approx([0.0, math.pi, 10.0 * math.pi], rel=1e-15)


def test_coastdown_unit_conversion():
    # 1 lbf = 4.4482216152605 N; 1 lbf/mph = 4.4482216152605/0.44704 = 9.950388 N/(m/s);
    # 1 lbf/mph2 = 4.4482216152605/0.44704^2 = 4.4482216152605/0.1998447616 = 22.258385 N/(m/s)^2
    a, b, c = coastdown_si_from_lbf(1.0, 1.0, 1.0)
    assert a == pytest.approx(4.4482216152605, rel=1e-15)  # rel 1e-15: single product by 1
    assert b == pytest.approx(9.950388, abs=1e-6)  # abs 1e-6: hand value to 6 decimals
    assert c == pytest.approx(22.258385, abs=1e-6)  # abs 1e-6: hand value to 6 decimals


def test_coastdown_i3_coefficients():
    # EPA MY2014 BMW i3 BEV target coefficients: A = 22.9 lbf, B = 0.346 lbf/mph,
    # C = 0.01626 lbf/mph2. A = 22.9 * 4.4482216152605 = 101.864275 N;
    # B = 0.346 * 9.950388 = 3.442834 N/(m/s); C = 0.01626 * 22.258385 = 0.361921 N/(m/s)^2
    a, b, c = coastdown_si_from_lbf(22.9, 0.346, 0.01626)
    assert a == pytest.approx(101.864275, abs=1e-6)  # abs 1e-6: hand value to 6 decimals
    assert b == pytest.approx(3.442834, abs=1e-6)  # abs 1e-6: hand value to 6 decimals
    assert c == pytest.approx(0.361921, abs=1e-6)  # abs 1e-6: hand value to 6 decimals


def test_consumption_per_mile():
    # 100 Wh/km x 1.609344 km/mi = 160.9344 Wh/mi = 0.1609344 kWh/mi, exact.
    assert kwh_per_mi(100.0) == pytest.approx(0.1609344, rel=1e-15)


#: The numbers that define a conversion, as they would be written again elsewhere.
DEFINING_NUMBERS = {
    "4.4482216152605": "lbf in N",
    "0.44704": "mph in m/s",
    "1609.344": "mile in m",
    "1.609344": "mile in km",
}


def _code_tokens(path: Path) -> list[tokenize.TokenInfo]:
    """The tokens of a module that are code (no strings, no comments)."""
    with path.open("rb") as f:
        toks = list(tokenize.tokenize(f.readline))
    skip = {
        tokenize.STRING,
        tokenize.COMMENT,
        tokenize.NL,
        tokenize.NEWLINE,
        tokenize.INDENT,
        tokenize.DEDENT,
        tokenize.ENCODING,
    }
    return [t for t in toks if t.type not in skip]


def test_each_conversion_is_defined_once():
    # Outside units.py a conversion is imported, not written again: no defining number,
    # no pi/30 (rpm <-> rad/s; rad/s -> rpm is the compiled loop's own,
    # physics.machine.rpm_from_radps). Strings and comments may quote the numbers.
    allowed = {"units.py", "physics/machine.py"}
    hits = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if rel in allowed:
            continue
        toks = _code_tokens(path)
        for i, t in enumerate(toks):
            if t.type == tokenize.NUMBER and t.string in DEFINING_NUMBERS:
                hits.append(f"{rel}:{t.start[0]}: {DEFINING_NUMBERS[t.string]}")
            near = [x.string for x in toks[i : i + 3]]
            if t.string == "pi" and near[1:2] == ["/"] and near[2:3] in (["30"], ["30.0"]):
                hits.append(f"{rel}:{t.start[0]}: rpm in rad/s")
    assert not hits, "conversions written outside evsim.units:\n" + "\n".join(hits)
