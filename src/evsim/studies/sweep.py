"""Studies at fleet scale: every combination of vehicles x cycles x conditions
(``evsim sweep``, :func:`sweep`; docs/sweeps.md).

A sweep spec (YAML) names vehicles (presets or files), cycles (names or files,
measured trips too) and a ``grid`` of run options and vehicle parameters; every
combination is one run::

    vehicles: [bmw-i3-2014-bev, nissan-leaf-2014-24kwh]
    cycles: [udds, hwfet, us06]
    grid:
      ambient_c: [-10, 0, 25, 35]     # any run option (GRID_OPTIONS)
      aux_power_w: [0, 500, 1000]
      set:                            # vehicle parameters by dotted path
        body.mass_kg: [1300, 1450, 1600]
    range: false                      # true: range to depletion per run
    batch_size: 200                   # runs per task

A file path in ``vehicles`` or ``cycles`` is taken relative to the spec's folder. The
whole spec is checked before anything runs: every vehicle and cycle is loaded, every
option value is tried on every cycle (and vehicle, for ``aux``) and every parameter
value on every vehicle; a bad one ends in one line naming the spec and the key. A run
that fails only in its combination (a start SoC below a ``set`` minimum) is a row with
its ``error``, not the end of the sweep.

Runs are numbered in a fixed order (vehicle, cycle, then the grid keys as written,
``set`` last, the last one fastest) and cut into batches of ``batch_size`` consecutive
runs; a batch is one task, run in threads of this process, in the worker processes of a
local Dask cluster (``workers``) or on an existing one (``scheduler``). Each finished
batch is written at once to the output folder as one Parquet file
(``part-NNNNNN.parquet``, atomically), beside ``_sweep.json`` (the spec, a fingerprint of
the loaded vehicles and cycles, the evsim version and the columns, and their digest): a
sweep stopped at any moment, even by SIGKILL, started again with the same spec and
folder runs only the batches without a file; a changed spec (or changed vehicle or
cycle files, or another evsim version) is refused unless told to overwrite.

The dataset has one row per run: ``run``, ``vehicle``, ``cycle``, a column per grid key
under its own name (``ambient_c``, ``body.mass_kg``...; the value asked for, which wins
over a summary key of the same name), then every key of the run's summary (``evsim run
--json``, or ``evsim range --json`` with ``range: true``; nested ones as
``breakdown_wh.aero``...), ``steps`` (time steps simulated) and ``error`` (the reason a
run failed, else null).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import EvsimInputError, one_line
from ..protocol import PlotPath, finish_plot, json_ready, open_plot
from .engines import DaskEngine, ThreadEngine, cached, uses_dask
from .threads import check

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from ..cycles import Cycle
    from ..simulation import Prepared, RunOptions
    from ..vehicle.schema import Vehicle

#: Run options a grid may vary (fields of :class:`evsim.RunOptions`).
GRID_OPTIONS = (
    "ambient_c",
    "aux_power_w",
    "soc_start",
    "dt_s",
    "cabin_setpoint_c",
    "hvac",
    "rolling_scale",
    "mode",
    "aux",
    "cabin_start_c",
    "battery_start_c",
    "drivetrain_start_c",
    "solar_w_per_m2",
    "fan",
    "air",
    "relative_humidity",
    "tyres",
    "road",
    "wind_mps",
    "wind_deg",
    "thermal",
)
#: Keys of a sweep spec.
SPEC_KEYS = ("vehicles", "cycles", "grid", "range", "samples", "seed", "uncertainty", "batch_size")
#: Most Monte Carlo samples in a sweep's ``sample`` axis.
MAX_SWEEP_SAMPLES = 100_000
#: Most runs in one sweep.
MAX_RUNS = 10_000_000
#: Runs per task when the spec does not say: big enough that scheduling costs little
#: (a task of 200 UDDS runs is about half a second of work).
DEFAULT_BATCH = 200
#: Most runs per task.
MAX_BATCH = 100_000
MANIFEST = "_sweep.json"


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: the axes, in run order, and how many runs they make.

    ``inputs`` is a fingerprint (SHA-256) of the loaded vehicles and cycles, set by
    :func:`parse_spec`: a vehicle or cycle file edited between two calls gives another
    :attr:`digest`, so that a resumed sweep does not mix results of both.
    """

    vehicles: tuple[str, ...]
    cycles: tuple[str, ...]
    options: tuple[tuple[str, tuple[Any, ...]], ...]
    parameters: tuple[tuple[str, tuple[Any, ...]], ...]
    range: bool = False
    batch_size: int = DEFAULT_BATCH
    source: str = "spec"
    inputs: str = ""
    #: Monte Carlo samples: the ``sample`` axis, innermost (0: none).
    samples: int = 0
    seed: int | None = None
    #: The distributions' file (absolute), else the shipped ones.
    uncertainty: str | None = None

    @property
    def axes(self) -> list[tuple[str, tuple[Any, ...]]]:
        """(column, values) of every axis, outermost first."""
        return [
            ("vehicle", self.vehicles),
            ("cycle", self.cycles),
            *self.options,
            *self.parameters,
            *([("sample", tuple(range(self.samples)))] if self.samples else []),
        ]

    @property
    def runs(self) -> int:
        """Number of runs: the product of the axes' lengths."""
        return math.prod(len(v) for _, v in self.axes)

    @property
    def batches(self) -> int:
        """Number of tasks."""
        return -(-self.runs // self.batch_size)

    def batch_runs(self, batch: int) -> range:
        """The runs of batch ``batch``."""
        start = batch * self.batch_size
        return range(start, min(start + self.batch_size, self.runs))

    def indices(self, i: int) -> tuple[int, ...]:
        """The index into every axis's values of run ``i`` (the last axis fastest)."""
        out = []
        for _, values in reversed(self.axes):
            i, k = divmod(i, len(values))
            out.append(k)
        return tuple(reversed(out))

    def run(self, i: int) -> dict[str, Any]:
        """The values of every axis for run ``i`` (the last axis fastest)."""
        if not 0 <= i < self.runs:
            raise IndexError(f"run {i} of a sweep of {self.runs}")
        return {
            name: values[k] for (name, values), k in zip(self.axes, self.indices(i), strict=True)
        }

    def as_dict(self) -> dict[str, Any]:
        """The spec as a plain mapping (what ``_sweep.json`` records; a valid spec)."""
        grid: dict[str, Any] = {k: list(v) for k, v in self.options}
        if self.parameters:
            grid["set"] = {k: list(v) for k, v in self.parameters}
        return {
            "vehicles": list(self.vehicles),
            "cycles": list(self.cycles),
            "grid": grid,
            "range": self.range,
            "batch_size": self.batch_size,
            **(
                {"samples": self.samples, "seed": self.seed, "uncertainty": self.uncertainty}
                if self.samples
                else {}
            ),
        }

    @property
    def digest(self) -> str:
        """SHA-256 of :meth:`as_dict` and :attr:`inputs`: a changed spec has another."""
        text = json.dumps([self.as_dict(), self.inputs], sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()


# ---- the spec ------------------------------------------------------------------------
def _same_key(x: Any) -> Any:
    """What makes two grid values the same run: 1 and 1.0 are, 1 and True are not."""
    if isinstance(x, bool):
        return ("bool", x)
    if isinstance(x, (int, float)):
        return ("number", float(x))
    return ("other", repr(x))


def _values(raw: Any, key: str, source: str) -> tuple[Any, ...]:
    if not isinstance(raw, list) or not raw:
        raise EvsimInputError("must be a non-empty list of values", source=source, field=key)
    seen = set()
    for x in raw:
        if isinstance(x, dict):
            raise EvsimInputError(
                "a value must be a number, a string, true/false, null or a list",
                source=source,
                field=key,
                value=x,
            )
        k = _same_key(x)
        if k in seen:
            raise EvsimInputError("a value is given twice", source=source, field=key, value=x)
        seen.add(k)
    return tuple(raw)


def parse_spec(data: Any, *, source: str = "spec", base_dir: str | Path | None = None) -> SweepSpec:
    """A sweep spec (a mapping, as read from YAML) checked, before anything runs.

    Every vehicle and cycle is loaded, every option value is tried on every cycle (and
    vehicle) and every vehicle parameter on each vehicle, so that a bad spec ends in one
    line naming the spec and the key. Vehicle and cycle files are taken relative to
    ``base_dir`` (default: the working folder) and recorded by absolute path.

    Raises
    ------
    EvsimInputError
        An unknown key, an empty list, a value given twice, an unknown vehicle or
        cycle, a bad value.
    """
    if not isinstance(data, dict):
        raise EvsimInputError("a sweep spec must be a mapping", source=source)
    for key in data:
        if key not in SPEC_KEYS:
            raise EvsimInputError(
                f"unknown key (known: {', '.join(SPEC_KEYS)})", source=source, field=str(key)
            )
    for key in ("vehicles", "cycles"):
        if key not in data:
            raise EvsimInputError("missing", source=source, field=key)
    options, parameters = _grid_axes(data.get("grid") or {}, source)
    rng = data.get("range", False)
    if not isinstance(rng, bool):
        raise EvsimInputError("must be true or false", source=source, field="range", value=rng)
    batch = data.get("batch_size", DEFAULT_BATCH)
    if isinstance(batch, bool) or not isinstance(batch, int) or not 1 <= batch <= MAX_BATCH:
        raise EvsimInputError(
            f"must be a whole number in 1..{MAX_BATCH}",
            source=source,
            field="batch_size",
            value=batch,
        )
    base = Path(base_dir) if base_dir is not None else None
    samples, seed, uncertainty = _monte_carlo(data, source, base)
    spec = SweepSpec(
        _inputs(_values(data["vehicles"], "vehicles", source), "vehicles", source, base),
        _inputs(_values(data["cycles"], "cycles", source), "cycles", source, base),
        options,
        parameters,
        rng,
        batch,
        source,
        samples=samples,
        seed=seed,
        uncertainty=uncertainty,
    )
    if spec.runs > MAX_RUNS:
        raise EvsimInputError(
            f"{spec.runs:,} runs: more than {MAX_RUNS:,} in one sweep", source=source, field="grid"
        )
    return dataclasses.replace(spec, inputs=_check_values(spec))


def _monte_carlo(
    data: dict[str, Any], source: str, base: Path | None
) -> tuple[int, int | None, str | None]:
    """The spec's ``samples``, ``seed`` and ``uncertainty`` (its file, loaded once here
    to check it), checked."""
    from .montecarlo import load_uncertainty

    samples = data.get("samples", 0)
    if (
        isinstance(samples, bool)
        or not isinstance(samples, int)
        or not (0 <= samples <= MAX_SWEEP_SAMPLES)
    ):
        raise EvsimInputError(
            f"must be a whole number in 0..{MAX_SWEEP_SAMPLES:,}",
            source=source,
            field="samples",
            value=samples,
        )
    seed = data.get("seed")
    if seed is not None and (
        isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63
    ):
        raise EvsimInputError(
            "must be a whole number >= 0", source=source, field="seed", value=seed
        )
    unc = data.get("uncertainty")
    for key in ("seed", "uncertainty"):
        if data.get(key) is not None and not samples:
            raise EvsimInputError("needs samples: N", source=source, field=key)
    if unc is not None:
        if not isinstance(unc, str) or not unc.strip():
            raise EvsimInputError("must be a file path", source=source, field="uncertainty")
        p = Path(unc).expanduser()
        if not p.is_absolute() and base is not None:
            p = base / p
        unc = str(p.resolve()) if p.is_file() else unc
        try:
            load_uncertainty(unc)
        except EvsimInputError as exc:
            own = exc.source in (None, unc)
            msg = _reason(exc) if own else str(exc)
            raise EvsimInputError(msg, source=source, field="uncertainty", value=unc) from None
    return samples, seed, unc


def _inputs(names: tuple[Any, ...], key: str, source: str, base: Path | None) -> tuple[str, ...]:
    """Vehicle or cycle names as given, a file as its absolute path (so that a worker in
    another folder finds it)."""
    from ..cycles import STANDARD_CYCLES
    from ..vehicle.loading import list_presets

    shipped = set(list_presets()) if key == "vehicles" else set(STANDARD_CYCLES)
    out = []
    for name in names:
        if not isinstance(name, str) or not name.strip():
            raise EvsimInputError(
                "must be a shipped name or a file path", source=source, field=key, value=name
            )
        if (name.lower() if key == "cycles" else name) in shipped:
            out.append(name)
            continue
        p = Path(name).expanduser()
        if not p.is_absolute() and base is not None:
            p = base / p
        out.append(str(p.resolve()) if p.is_file() else name)  # else: loading says why
    if len(set(out)) != len(out):
        raise EvsimInputError("a file is given twice", source=source, field=key)
    return tuple(out)


Axes = tuple[tuple[str, tuple[Any, ...]], ...]


def _grid_axes(grid: Any, source: str) -> tuple[Axes, Axes]:
    """The run-option axes and the vehicle-parameter axes of a spec's ``grid``."""
    if not isinstance(grid, dict):
        raise EvsimInputError("must be a mapping of option: [values]", source=source, field="grid")
    options, parameters = [], []
    for key, raw in grid.items():
        if key == "set":
            if not isinstance(raw, dict) or not raw:
                raise EvsimInputError(
                    "must be a mapping of dotted.parameter: [values]",
                    source=source,
                    field="grid.set",
                )
            parameters = [(str(k), _values(v, f"grid.set.{k}", source)) for k, v in raw.items()]
        elif key in GRID_OPTIONS:
            options.append((key, _values(raw, f"grid.{key}", source)))
        else:
            raise EvsimInputError(
                f"not a run option one can vary (known: {', '.join(GRID_OPTIONS)}, set)",
                source=source,
                field=f"grid.{key}",
            )
    return tuple(options), tuple(parameters)


def _reason(exc: EvsimInputError) -> str:
    """The message of an error without its own source, field and value."""
    full = str(exc)
    prefix = str(EvsimInputError("", source=exc.source, field=exc.field, value=exc.value))
    return full[len(prefix) :] if prefix and full.startswith(prefix) else full


def _check_soc(value: Any) -> None:
    if value is not None and not (
        isinstance(value, (int, float)) and not isinstance(value, bool) and 0.0 <= value <= 1.0
    ):
        raise EvsimInputError("initial SoC must be within 0..1")


def _check_option(key: str, value: Any, vehicles: list[Vehicle], cycles: list[Cycle]) -> None:
    """A run option's value tried on every cycle (and, for ``aux``, vehicle)."""
    from ..simulation import RunOptions, _check, resolve_aux

    opts = RunOptions().replace(**{key: value})
    for c in cycles:
        _check(opts, c)
        if key == "aux":
            for v in vehicles:
                v.aux_devices_power_w(resolve_aux(v, c, value))
    if key == "soc_start":
        _check_soc(value)


def _check_values(spec: SweepSpec) -> str:
    """Load every vehicle and cycle, try every option value and parameter; the
    fingerprint of the loaded vehicles and cycles (:attr:`SweepSpec.inputs`)."""
    from ..cycles import load_cycle
    from ..vehicle.loading import load_vehicle

    src = spec.source

    def loaded(key: str, name: str, load: Callable[[str], Any]) -> Any:
        try:
            return load(name)
        except EvsimInputError as exc:
            # an unknown name says so; a file that does not load names its own field
            own = exc.source in (None, name)
            msg = _reason(exc) if own else str(exc)
            raise EvsimInputError(msg, source=src, field=key, value=name) from None

    cycles = [loaded("cycles", name, load_cycle) for name in spec.cycles]
    vehicles = [loaded("vehicles", name, load_vehicle) for name in spec.vehicles]
    for key, values in spec.options:
        for value in values:
            try:
                _check_option(key, value, vehicles, cycles)
            except EvsimInputError as exc:
                raise EvsimInputError(
                    _reason(exc), source=src, field=f"grid.{key}", value=value
                ) from None
    for name, v in zip(spec.vehicles, vehicles, strict=True):
        for path, values in spec.parameters:
            for value in values:
                try:
                    v.with_overrides({path: value})
                except EvsimInputError as exc:
                    raise EvsimInputError(
                        f"{_reason(exc)} (vehicle {name})",
                        source=src,
                        field=f"grid.set.{path}",
                        value=value,
                    ) from None
    h = hashlib.sha256()
    for v in vehicles:
        h.update(_vehicle_fingerprint(v))
    for c in cycles:
        h.update(_cycle_fingerprint(c))
    return h.hexdigest()


def _array_bytes(x: Any) -> bytes:
    import numpy as np

    a = np.ascontiguousarray(x)
    return f"{a.dtype.str}{a.shape}".encode() + a.tobytes()


def _vehicle_fingerprint(v: Vehicle) -> bytes:
    """The vehicle's parameters and the tables it compiles to (component files too)."""
    cv = v.compile()
    parts = [v.model_dump_json().encode(), _array_bytes(cv.params)]
    parts += [_array_bytes(t) for t in cv.tables]
    parts += [_array_bytes(cv.resistance_temperature_c), _array_bytes(cv.resistance_factor)]
    return hashlib.sha256(b"\0".join(parts)).digest()


def _cycle_fingerprint(c: Cycle) -> bytes:
    import numpy as np

    h = hashlib.sha256()
    for f in dataclasses.fields(c):
        x = getattr(c, f.name)
        h.update(f.name.encode())
        h.update(_array_bytes(x) if isinstance(x, np.ndarray) else repr(x).encode())
    return h.digest()


def load_spec(path: str | Path) -> SweepSpec:
    """:func:`parse_spec` of a YAML file (read by the strict loader); its vehicle and
    cycle files relative to its folder."""
    from ..yamlfile import load_yaml

    return parse_spec(load_yaml(path), source=str(path), base_dir=Path(path).parent)


# ---- one batch ---------------------------------------------------------------------
def _flat(summary: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in summary.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        elif isinstance(v, (list, tuple)):
            out[f"{prefix}{k}"] = ",".join(map(str, v))
        else:
            out[f"{prefix}{k}"] = v
    return out


class _Runner:
    """Runs of one sweep, one after the other. A run that differs from the one before
    only in ``soc_start`` reuses its prepared inputs (:class:`evsim.simulation.Prepared`:
    the start SoC is no input of :func:`evsim.simulation.prepare` but the loop's initial
    state), so that it costs the compiled loop alone."""

    def __init__(self, spec: SweepSpec) -> None:
        from ..simulation import RunOptions

        self.spec = spec
        self.base = RunOptions(record="summary")
        names = [name for name, _ in spec.axes]
        self.soc_axis = names.index("soc_start") if "soc_start" in names else None
        self.n_options = len(spec.options)
        self.last: tuple[tuple[int, ...], Prepared] | None = None
        # the run options and vehicles of this runner's runs, by their axis indices
        self.options: dict[tuple[int, ...], RunOptions] = {}
        self.vehicles: dict[tuple[int, ...], Vehicle] = {}

    def group(self, i: int) -> tuple[int, ...]:
        """Run ``i``'s axis indices but for the start SoC: runs with the same group share
        their prepared inputs."""
        ix = self.spec.indices(i)
        if self.soc_axis is None:
            return ix
        return ix[: self.soc_axis] + ix[self.soc_axis + 1 :]

    def vehicle(self, name: str, sets: dict[str, Any]) -> Vehicle:
        from ..vehicle.loading import load_vehicle

        inputs = self.spec.inputs
        base = cached(("vehicle", name, inputs), lambda: load_vehicle(name))
        if not sets:
            return base
        key = ("vehicle", name, inputs, json.dumps(sets, sort_keys=True, default=str))
        return cached(key, lambda: base.with_overrides(sets))

    def cycle(self, name: str) -> Cycle:
        from ..cycles import load_cycle

        return cached(("cycle", name, self.spec.inputs), lambda: load_cycle(name))

    def draw(self, k: int) -> dict[str, float]:
        """Monte Carlo sample ``k``'s draws (made once per process for the whole axis)."""
        from .montecarlo import draw_samples, load_uncertainty

        spec = self.spec
        draws = cached(
            ("draws", spec.samples, spec.seed, spec.uncertainty, spec.inputs),
            lambda: draw_samples(load_uncertainty(spec.uncertainty), spec.samples, spec.seed),
        )
        return {name: float(values[k]) for name, values in draws.items()}

    def simulate(self, i: int, params: dict[str, Any]) -> tuple[dict[str, Any], int]:
        """Run ``i``'s summary and the steps it simulated."""
        from ..simulation import execute, prepare
        from .depletion import range_to_depletion

        spec = self.spec
        ix = spec.indices(i)
        vkey = (ix[0], *ix[2 + self.n_options : 2 + self.n_options + len(spec.parameters)])
        vehicle = self.vehicles.get(vkey)
        if vehicle is None:
            sets = {k: params[k] for k, _ in spec.parameters}
            vehicle = self.vehicles[vkey] = self.vehicle(params["vehicle"], sets)
        cycle = self.cycle(params["cycle"])
        okey = ix[2 : 2 + self.n_options]
        opts = self.options.get(okey)
        if opts is None:
            changes = {k: params[k] for k, _ in spec.options}
            opts = self.options[okey] = self.base.replace(**changes)
        if spec.samples:
            from .montecarlo import perturbed

            vehicle, cycle, opts = perturbed(vehicle, cycle, opts, self.draw(params["sample"]))
        if spec.range:
            rr = range_to_depletion(vehicle, cycle, opts)
            return rr.summary, int(rr.result.time_s.size)
        group = self.group(i)
        if self.last is not None and self.last[0] == group:
            prev = self.last[1]
            soc0 = vehicle.battery.soc_start if opts.soc_start is None else opts.soc_start
            _check_soc(soc0)
            prep = dataclasses.replace(prev, options=opts, soc_start=float(soc0))
        else:
            self.last = None  # (its arrays freed before the next are built)
            prep = prepare(vehicle, cycle, opts)
            self.last = (group, prep)
        res = execute(prep)
        return res.summary, int(res.time_s.size)

    def run(self, i: int) -> dict[str, Any]:
        """Run ``i``: its axis values, its summary and steps, or its ``error``."""
        params = self.spec.run(i)
        row: dict[str, Any] = {"run": i, **params}
        if self.spec.samples:
            row.update({f"mc_{k}": x for k, x in self.draw(params["sample"]).items()})
        try:
            summary, steps = self.simulate(i, params)
        except EvsimInputError as exc:
            return {**row, "steps": 0, "error": str(exc)}
        except Exception as exc:  # a run that breaks the model is a row, not the sweep's end
            return {**row, "steps": 0, "error": one_line(f"{type(exc).__name__}: {exc}")}
        for k, v in _flat(summary).items():
            if k not in params and k not in ("vehicle", "cycle"):
                row[k] = v
        row["steps"] = steps
        row["error"] = None
        return row


def run_one(spec: SweepSpec, i: int) -> dict[str, Any]:
    """Run ``i`` of the sweep: its axis values and summary, or its ``error``."""
    return _Runner(spec).run(i)


def run_batch(
    spec_data: dict[str, Any] | SweepSpec, batch: int, stop: threading.Event | None = None
) -> list[dict[str, Any]]:
    """The rows of batch ``batch`` of the sweep ``spec_data`` (a :class:`SweepSpec`, or
    its :meth:`~SweepSpec.as_dict` with ``"inputs"`` added): the task a thread or a Dask
    worker runs. With ``stop``, the batch ends before its next run once the event is set
    (raising :class:`evsim.studies.threads.StopRequestedError`)."""
    if isinstance(spec_data, SweepSpec):
        spec = spec_data
    else:
        spec = cached(
            ("spec", json.dumps(spec_data, sort_keys=True, default=str)),
            lambda: _spec_from_dict(spec_data),
        )
    runner = _Runner(spec)
    # the runs that differ only in their start SoC one after the other
    order = sorted(spec.batch_runs(batch), key=runner.group)
    rows = []
    for i in order:
        if stop is not None:
            check(stop)
        rows.append(runner.run(i))
    rows.sort(key=lambda r: r["run"])
    return rows


def _task_data(spec: SweepSpec) -> dict[str, Any]:
    return {**spec.as_dict(), "inputs": spec.inputs}


def _spec_from_dict(data: dict[str, Any]) -> SweepSpec:
    grid = dict(data.get("grid") or {})
    sets = grid.pop("set", {}) or {}
    return SweepSpec(
        tuple(data["vehicles"]),
        tuple(data["cycles"]),
        tuple((k, tuple(v)) for k, v in grid.items()),
        tuple((k, tuple(v)) for k, v in sets.items()),
        bool(data.get("range", False)),
        int(data.get("batch_size", DEFAULT_BATCH)),
        inputs=str(data.get("inputs", "")),
        samples=int(data.get("samples", 0)),
        seed=data.get("seed"),
        uncertainty=data.get("uncertainty"),
    )


# ---- the columns ---------------------------------------------------------------------
def _probe(spec: SweepSpec) -> dict[str, Any]:
    """A row whose keys are every run's: run 0, else (it failed) the first vehicle on the
    first cycle with the default options, else the first run that does not fail."""
    row = run_one(spec, 0)
    if row["error"] is None:
        return row
    plain = dataclasses.replace(spec, options=(), parameters=())
    row = _Runner(plain).run(0)
    if row["error"] is None:
        return row
    for i in range(1, min(spec.runs, 64)):
        row = run_one(spec, i)
        if row["error"] is None:
            return row
    return row  # every run tried fails: the axes and the error alone


def _schema(spec: SweepSpec, probe: dict[str, Any]) -> Any:
    """The Parquet schema of every part: the axes' types, then the probe run's keys."""
    import pyarrow as pa

    def kind(values: Sequence[Any]) -> Any:
        given = [x for x in values if x is not None]
        if given and all(isinstance(x, bool) for x in given):
            return pa.bool_()
        if given and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in given):
            return pa.float64()
        return pa.string()

    fields = [pa.field("run", pa.int64())]
    fields += [pa.field(name, kind(values)) for name, values in spec.axes]
    names = {f.name for f in fields}
    for k, v in probe.items():
        if k in names or k in ("error", "steps"):
            continue
        if isinstance(v, bool):
            t = pa.bool_()
        elif isinstance(v, (int, float)) or v is None:
            t = pa.float64()
        else:
            t = pa.string()
        fields.append(pa.field(k, t))
        names.add(k)
    fields += [pa.field("steps", pa.int64()), pa.field("error", pa.string())]
    return pa.schema(fields)


def _table(rows: list[dict[str, Any]], schema: Any) -> Any:
    import pyarrow as pa

    cols: dict[str, list[Any]] = {}
    for f in schema:
        name = f.name
        vals = [r.get(name) for r in rows]
        if pa.types.is_string(f.type):
            vals = [None if v is None else str(v) for v in vals]
        elif pa.types.is_floating(f.type):
            vals = [float(v) if isinstance(v, (int, float)) else None for v in vals]
        cols[name] = vals
    return pa.table(cols, schema=schema)


def _to_frame(table: Any) -> pd.DataFrame:
    frame = table.to_pandas()
    return frame.sort_values("run").reset_index(drop=True) if len(frame) else frame


# ---- the output folder ---------------------------------------------------------------
def _part(out: Path, batch: int) -> Path:
    return out / f"part-{batch:06d}.parquet"


def _parts(out: Path) -> dict[int, Path]:
    found = {}
    for p in out.glob("part-*.parquet"):
        try:
            found[int(p.stem.split("-", 1)[1])] = p
        except ValueError:
            continue
    return found


def _manifest(spec: SweepSpec, schema: Any) -> dict[str, Any]:
    from .. import __version__

    columns = [f.name for f in schema]
    ident = {"spec": spec.as_dict(), "inputs": spec.inputs, "evsim": __version__}
    ident["columns"] = columns
    digest = hashlib.sha256(json.dumps(ident, sort_keys=True, default=str).encode()).hexdigest()
    return {"digest": digest, "runs": spec.runs, "batches": spec.batches, **ident}


def _check_folder(out: Path, manifest: dict[str, Any], overwrite: bool) -> bool:
    """Check the output folder before anything is written; whether its parts are of
    this sweep (to keep) or another's (to remove, with ``overwrite``)."""
    if out.exists() and not out.is_dir():
        raise EvsimInputError("not a folder", source=str(out), field="--out")
    if not out.exists():
        return True
    path = out / MANIFEST
    if not path.exists():
        if _parts(out) and not overwrite:
            raise EvsimInputError(
                "holds sweep results without their _sweep.json: give --overwrite or another folder",
                source=str(out),
                field="--out",
            )
        return False
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        old = {}
    if not isinstance(old, dict):
        old = {}
    if old.get("digest") == manifest["digest"]:
        return True
    if not overwrite:
        if old.get("spec") != manifest["spec"]:
            what = "another sweep spec"
        elif old.get("inputs") != manifest["inputs"]:
            what = "this spec on vehicle or cycle files that have changed since"
        else:
            what = f"this spec by another evsim version ({old.get('evsim')})"
        raise EvsimInputError(
            f"holds the results of {what}: give --overwrite to replace them, or another folder",
            source=str(out),
            field="--out",
        )
    return False


def _open_folder(out: Path, manifest: dict[str, Any], keep: bool, batches: int) -> set[int]:
    """Make the folder ready: another sweep's parts removed (unless ``keep``), cut-short
    writes removed, the manifest written; the batches already done."""
    out.mkdir(parents=True, exist_ok=True)
    if not keep:
        for p in _parts(out).values():
            p.unlink()
    for tmp in out.glob(".part-*.tmp"):
        tmp.unlink()  # a write cut short: that batch runs again
    tmp = out / f".{MANIFEST}.tmp"
    tmp.write_text(json.dumps(manifest, indent=2), encoding="utf-8")
    os.replace(tmp, out / MANIFEST)
    return {b for b in _parts(out) if b < batches}


def _write_part(out: Path, batch: int, table: Any) -> None:
    import pyarrow.parquet as pq

    tmp = out / f".part-{batch:06d}.tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, _part(out, batch))


def _read_folder(out: Path, schema: Any, batches: int) -> Any:
    import pyarrow.parquet as pq

    paths = [str(p) for b, p in sorted(_parts(out).items()) if b < batches]
    if not paths:
        return schema.empty_table()
    return pq.ParquetDataset(paths, schema=schema).read()


@dataclass
class SweepResult:
    """A finished sweep: its rows, and how it ran (result protocol of :mod:`evsim.protocol`)."""

    frame: Any
    spec: SweepSpec
    out: str | None
    wall_time_s: float
    ran_batches: int
    workers: int
    engine: str
    #: Steps simulated by this call (a resumed sweep's earlier batches not counted).
    steps_now: int = 0
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def summary(self) -> dict[str, Any]:
        """Runs, failures, wall time and simulated steps per second (and, on Dask, the
        workers' peak memory, ``worker_peak_mb``)."""
        df = self.frame
        failed = int(df["error"].notna().sum()) if len(df) else 0
        steps = self.steps_now
        return json_ready(
            {
                "out": self.out,
                "runs": len(df),
                "failed": failed,
                "ran_batches": self.ran_batches,
                "batches": self.spec.batches,
                "engine": self.engine,
                "workers": self.workers,
                "wall_time_s": self.wall_time_s,
                "simulated_steps": steps,
                "steps_per_s": steps / self.wall_time_s if self.wall_time_s > 0 else None,
                **self.extras,
            }
        )

    def to_pandas(self) -> pd.DataFrame:
        """One row per run (the dataset's columns)."""
        return self.frame

    def format(self) -> str:
        """What ``evsim sweep`` prints at the end."""
        s = self.summary
        rate = f"{s['steps_per_s']:.3g}" if s["steps_per_s"] else "n/a"
        peak = s.get("worker_peak_mb")
        where = f"; results in {s['out']}" if s["out"] else ""
        if not s["ran_batches"]:
            return (
                f"sweep: {s['runs']:,} runs ({s['failed']:,} failed), all {s['batches']} "
                f"batches done before, {s['wall_time_s']:.1f} s{where}"
            )
        return (
            f"sweep: {s['runs']:,} runs ({s['failed']:,} failed), {s['ran_batches']} of "
            f"{s['batches']} batches run now on {s['workers']} {s['engine']} worker(s), "
            f"{s['wall_time_s']:.1f} s, {s['simulated_steps']:,} steps simulated ({rate} steps/s)"
            + (f", worker peak memory {peak:.0f} MB" if peak else "")
            + where
        )

    def plot(
        self, ax: Any = None, *, path: PlotPath | None = None, fmt: str | None = None
    ) -> Figure:
        """:func:`plot_sweep` with its default axes."""
        return plot_sweep(self.frame, ax=ax, path=path, fmt=fmt)


def _grid_columns(df: pd.DataFrame) -> list[str]:
    """The grid's columns of a sweep's frame: as recorded by :func:`run_sweep`, else the
    run options and dotted parameter paths among its columns."""
    axes = df.attrs.get("axes")
    if axes:
        return [c for c in axes if c not in ("vehicle", "cycle")]
    return [
        c
        for c in df.columns
        if c in GRID_OPTIONS or ("." in str(c) and not str(c).startswith("breakdown_wh."))
    ]


def plot_sweep(
    df: pd.DataFrame,
    x: str | None = None,
    y: str | None = None,
    hue: str = "vehicle",
    *,
    ax: Any = None,
    path: PlotPath | None = None,
    fmt: str | None = None,
) -> Figure:
    """Consumption (or range) against one axis of a sweep, one line per ``hue``.

    ``x`` defaults to the first grid column with several values (else ``cycle``), ``y``
    to ``range_km`` for range sweeps, else ``consumption_wh_per_km``; other axes are
    averaged over, and failed runs left out.
    """
    from pandas.api.types import is_numeric_dtype

    if y is None:
        y = "range_km" if "range_km" in df.columns else "consumption_wh_per_km"
    if x is None:
        varied = [c for c in _grid_columns(df) if c in df.columns and df[c].nunique() > 1]
        x = varied[0] if varied else "cycle"
    for col in (x, y, hue):
        if col not in df.columns:
            have = ", ".join(map(str, df.columns[:20])) + ("..." if len(df.columns) > 20 else "")
            raise EvsimInputError(f"no such column (have: {have})", field=col)
    fig, (a,), own, path = open_plot(ax, path, figsize=(7.0, 4.5))
    ok = df[df["error"].isna()] if "error" in df.columns else df
    categories = not is_numeric_dtype(ok[x])
    ticks = list(dict.fromkeys(ok[x])) if categories else []  # in run order
    for key, part in ok.groupby(hue, sort=False):
        line = part.groupby(x, sort=not categories)[y].mean()
        xs = [ticks.index(k) for k in line.index] if categories else line.index
        a.plot(xs, line.values, marker="o", label=str(key))
    if categories:
        a.set_xticks(range(len(ticks)), [str(t) for t in ticks], rotation=30)
    a.set_xlabel(x)
    a.set_ylabel(y)
    a.legend(loc="best", fontsize=8)
    return finish_plot(fig, [a], own, f"{y} against {x}", path, fmt, dpi=100)


def sweep(
    spec: SweepSpec | dict[str, Any] | str | Path,
    out: str | Path | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    overwrite: bool = False,
    progress: bool | None = None,
) -> pd.DataFrame:
    """Run a sweep (module docstring) and return one row per run, as a DataFrame.

    Parameters
    ----------
    spec : SweepSpec, mapping or path
        The sweep; a mapping or a YAML file is checked by :func:`parse_spec` first.
    out : path, optional
        Folder for the Parquet dataset (resumable); None keeps the rows in memory only.
    workers : int, optional
        Start a local Dask cluster of this many worker processes; None runs in threads
        of this process (one per CPU).
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``).
    overwrite : bool
        Replace the results of another spec in ``out``.
    progress : bool, optional
        A progress bar on standard error (default: when it is a terminal).
    """
    return run_sweep(
        spec, out, workers=workers, scheduler=scheduler, overwrite=overwrite, progress=progress
    ).frame


def _run_batches(
    engine: ThreadEngine | DaskEngine,
    spec: SweepSpec,
    todo: list[int],
    schema: Any,
    folder: Path | None,
    tables: dict[int, Any],
    show: bool,
    initial: int,
) -> int:
    """Run the batches ``todo``, each written to ``folder`` as it comes (else kept in
    ``tables``), with a progress bar if ``show``; the steps simulated."""
    bar = None
    if show:
        from tqdm import tqdm

        bar = tqdm(
            total=spec.runs,
            initial=initial,
            unit="run",
            file=sys.stderr,
            smoothing=0.1,
            dynamic_ncols=True,
        )
    steps = 0
    try:
        data = spec if isinstance(engine, ThreadEngine) else _task_data(spec)
        for b, rows in engine.results(run_batch, lambda _b: data, todo):
            steps += sum(r["steps"] for r in rows)
            table = _table(rows, schema)
            if folder is not None:
                _write_part(folder, b, table)
            else:
                tables[b] = table
            if bar is not None:
                bar.update(len(rows))
    finally:
        if bar is not None:
            bar.close()
    return steps


def run_sweep(
    spec: SweepSpec | dict[str, Any] | str | Path,
    out: str | Path | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    overwrite: bool = False,
    progress: bool | None = None,
) -> SweepResult:
    """:func:`sweep`, returning the :class:`SweepResult` (rows, wall time, rate).

    Interrupted (Ctrl-C, SIGTERM), it stops within about a run's time in threads; the
    batches written by then are complete, and the same call again resumes.
    """
    t0 = time.perf_counter()
    if isinstance(spec, (str, Path)):
        spec = load_spec(spec)
    elif isinstance(spec, dict):
        spec = parse_spec(spec)
    dask = uses_dask(workers, scheduler)
    schema = _schema(spec, _probe(spec))
    folder = Path(out) if out is not None else None
    manifest = _manifest(spec, schema)
    keep = _check_folder(folder, manifest, overwrite) if folder is not None else True
    # nothing is written before this point: a refused spec or folder leaves no trace
    engine: ThreadEngine | DaskEngine | None = None
    tables: dict[int, Any] = {}  # the parts, when there is no folder
    steps_now = 0
    extras: dict[str, Any] = {}
    done: set[int] = set()
    todo: list[int] = list(range(spec.batches))
    if folder is not None and keep and folder.exists():
        todo = [b for b in todo if b not in _parts(folder)]
    if todo:
        engine = DaskEngine(workers, scheduler) if dask else ThreadEngine()
    try:
        if folder is not None:
            done = _open_folder(folder, manifest, keep, spec.batches)
            todo = [b for b in range(spec.batches) if b not in done]
        if todo:
            assert engine is not None
            show = sys.stderr.isatty() if progress is None else progress
            initial = sum(len(spec.batch_runs(b)) for b in done)
            steps_now = _run_batches(engine, spec, todo, schema, folder, tables, show, initial)
            peak = engine.peak_mb()
            if peak is not None:
                extras["worker_peak_mb"] = peak
    finally:
        if engine is not None:
            engine.close()
    if folder is not None:
        table = _read_folder(folder, schema, spec.batches)
    else:
        import pyarrow as pa

        table = pa.concat_tables([tables[b] for b in sorted(tables)], promote_options="none")
    frame = _to_frame(table)
    frame.attrs["axes"] = [name for name, _ in spec.axes]
    return SweepResult(
        frame,
        spec,
        None if folder is None else str(folder),
        time.perf_counter() - t0,
        len(todo),
        engine.n if engine is not None else 0,
        DaskEngine.name if dask else ThreadEngine.name,
        steps_now,
        extras,
    )
