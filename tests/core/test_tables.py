"""Lookup tables: clamped linear interpolation (find_interval, interp1, interp_at),
clamped bilinear interpolation (interp2) and the grid check (check_grid).
"""

import math

import numpy as np
import pytest

from evsim.core.tables import check_grid, find_interval, interp1, interp2, interp_at
from evsim.errors import EvsimInputError

GRID = np.array([0.0, 1.0, 2.0, 4.0])
VALUES = np.array([10.0, 20.0, 40.0, 0.0])


@pytest.mark.parametrize(
    ("x", "index", "weight"),
    [
        (-1.0, 0, 0.0),  # below the grid: clamped to the first point
        (0.0, 0, 0.0),  # first breakpoint
        (0.25, 0, 0.25),  # (0.25 - 0)/(1 - 0)
        (1.0, 1, 0.0),  # interior breakpoint: start of the next interval
        (3.0, 2, 0.5),  # (3 - 2)/(4 - 2)
        (4.0, 2, 1.0),  # last breakpoint: end of the last interval
        (9.0, 2, 1.0),  # beyond: clamped
    ],
)
def test_find_interval(x, index, weight):
    i, w = find_interval(GRID, x)
    assert i == index
    assert w == weight  # exact: dyadic fractions of small integers


@pytest.mark.parametrize(
    ("x", "expected"),
    [
        (0.0, 10.0),
        (1.0, 20.0),
        (2.0, 40.0),
        (4.0, 0.0),  # exact at breakpoints
        (-5.0, 10.0),
        (100.0, 0.0),  # clamped, not extrapolated
        (0.25, 12.5),  # 10*0.75 + 20*0.25 = 7.5 + 5
        (1.5, 30.0),  # (20 + 40)/2
        (3.0, 20.0),  # (40 + 0)/2
    ],
)
def test_interp1(x, expected):
    assert interp1(GRID, VALUES, x) == expected  # exact: dyadic weights, integer values


def test_interp_at_a_known_interval():
    # two quantities on one grid, read at one found interval: (2, 0.5) -> (7 + 9)/2 = 8
    # and (0, 0.25) -> 1*0.75 + 2*0.25 = 1.25 (exact: dyadic weights)
    a = np.array([1.0, 2.0, 4.0, 8.0])
    b = np.array([3.0, 5.0, 7.0, 9.0])
    assert interp_at(b, 2, 0.5) == 8.0
    assert interp_at(a, 0, 0.25) == 1.25
    # the same as interpolating each on its own
    i, w = find_interval(GRID, 0.7 * GRID[1] + 0.3 * GRID[2])
    assert interp_at(a, i, w) == interp1(GRID, a, 0.7 * GRID[1] + 0.3 * GRID[2])


def test_the_evenly_spaced_guess_finds_the_binary_search_interval():
    # find_interval guesses the interval as if the grid were even, then checks it: on
    # uneven and even grids alike the result is the unique i with g[i] <= x < g[i+1]
    rng = np.random.default_rng(3)
    for grid in (
        np.cumsum(rng.uniform(0.1, 3.0, 40)),
        np.arange(0.0, 50.0, 2.5),
        np.arange(0.0, 50.0, 2.5) * np.pi / 30.0,
    ):
        for x in np.concatenate([grid[1:-1], rng.uniform(grid[0], grid[-1], 500)]):
            i, w = find_interval(grid, x)
            assert grid[i] <= x < grid[i + 1]
            assert w == (x - grid[i]) / (grid[i + 1] - grid[i])


X2 = np.array([0.0, 1.0])
Y2 = np.array([0.0, 10.0, 20.0])
# values[ix, iy]; non-square so that a transposed lookup would fail
V2 = np.array([[1.0, 2.0, 4.0], [3.0, 6.0, 12.0]])


def test_interp2_exact_at_breakpoints():
    for ix, x in enumerate(X2):
        for iy, y in enumerate(Y2):
            assert interp2(X2, Y2, V2, x, y) == V2[ix, iy]


def test_interp2_cell_centre_is_mean_of_corners():
    # centre of cell x in [0,1], y in [10,20]: (2 + 4 + 6 + 12)/4 = 24/4 = 6
    assert interp2(X2, Y2, V2, 0.5, 15.0) == 6.0
    # centre of cell y in [0,10]: (1 + 2 + 3 + 6)/4 = 3
    assert interp2(X2, Y2, V2, 0.5, 5.0) == 3.0


def test_interp2_along_edges_is_linear():
    # x = 0, y = 5: halfway between 1 and 2 = 1.5; x = 0.25, y = 0: 1*0.75 + 3*0.25 = 1.5
    assert interp2(X2, Y2, V2, 0.0, 5.0) == 1.5
    assert interp2(X2, Y2, V2, 0.25, 0.0) == 1.5


def test_interp2_clamped_beyond_grid():
    assert interp2(X2, Y2, V2, 5.0, 30.0) == 12.0  # both beyond the upper ends: corner [1, 2]
    assert interp2(X2, Y2, V2, -1.0, -1.0) == 1.0  # both below: corner [0, 0]
    # x beyond, y inside: x clamped to 1, y = 15 -> (6 + 12)/2 = 9
    assert interp2(X2, Y2, V2, 3.0, 15.0) == 9.0


def test_interp2_reproduces_bilinear_function():
    # f(x, y) = 1 + 2x + 0.5y + 0.1xy is bilinear, so interp2 must reproduce it
    # inside each cell: at (0.3, 12): 1 + 0.6 + 6 + 0.36 = 7.96
    f = np.array([[1 + 2 * x + 0.5 * y + 0.1 * x * y for y in Y2] for x in X2])
    # rel 1e-12: bilinear weights are exact in real arithmetic; round off only
    assert interp2(X2, Y2, f, 0.3, 12.0) == pytest.approx(7.96, rel=1e-12)


def test_check_grid_accepts_increasing():
    g = check_grid([0, 1, 2.5], source="test", field="soc")
    assert g.dtype == np.float64
    assert g.tolist() == [0.0, 1.0, 2.5]


@pytest.mark.parametrize(
    ("grid", "bad"),
    [
        ([0.0, 1.0, 1.0, 2.0], 1.0),  # repeated breakpoint (not strictly increasing)
        ([0.0, 2.0, 1.0], 1.0),  # decreasing
    ],
)
def test_check_grid_rejects_non_increasing(grid, bad):
    with pytest.raises(EvsimInputError, match="strictly increasing") as info:
        check_grid(grid, source="cell.csv", field="soc")
    assert info.value.source == "cell.csv"
    assert info.value.field == "soc"
    assert info.value.value == bad


@pytest.mark.parametrize("grid", [[0.0, math.nan, 1.0], [0.0, math.inf]])
def test_check_grid_rejects_non_finite(grid):
    with pytest.raises(EvsimInputError, match="non-finite"):
        check_grid(grid, source="cell.csv", field="soc")


@pytest.mark.parametrize("grid", [[1.0], [], [[0.0, 1.0], [2.0, 3.0]]])
def test_check_grid_rejects_too_small_or_not_1d(grid):
    with pytest.raises(EvsimInputError, match="at least 2"):
        check_grid(grid, source="cell.csv", field="soc")


def test_input_error_is_value_error():
    # callers that catch ValueError also catch evsim's input errors
    with pytest.raises(ValueError, match="strictly increasing"):
        check_grid([1.0, 0.0], source="s", field="f")
