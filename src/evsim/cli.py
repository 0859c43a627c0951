"""The ``evsim`` command line: a thin layer over the Python API.

Every user error (bad file, unknown name, out-of-range value) ends with a
one-line message on stderr and exit code 1; output files are written whole or
not at all.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shutil
import signal
import sys
import threading
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .errors import EvsimInputError, MeasuredDataWarning, one_line
from .limits import limit
from .textfile import is_file


def _float_arg(text: str, what: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise EvsimInputError("not a number", field=what, value=text) from None
    if not math.isfinite(x):
        raise EvsimInputError("must be a finite number", field=what, value=text)
    return x


def _int_arg(text: str, what: str, lo: int, hi: int) -> int:
    try:
        x = int(text)
    except ValueError:
        raise EvsimInputError(
            f"not an integer (must be within {lo}..{hi})", field=what, value=text
        ) from None
    if not lo <= x <= hi:
        raise EvsimInputError(f"must be within {lo}..{hi}", field=what, value=text)
    return x


def _samples_and_seed(args: argparse.Namespace) -> tuple[int, int | None]:
    """``--samples`` (0..the max_samples limit) and ``--seed`` (optional)."""
    samples = _int_arg(args.samples, "--samples", 0, limit("max_samples"))
    seed = _int_arg(args.seed, "--seed", 0, 2**63 - 1) if args.seed is not None else None
    return samples, seed


def _workers(args: argparse.Namespace) -> int | None:
    """``--workers`` (a local Dask cluster's processes), refused beside ``--scheduler``."""
    workers = None if args.workers is None else _int_arg(args.workers, "--workers", 1, 1024)
    if workers is not None and args.scheduler:
        raise EvsimInputError("give --workers or --scheduler, not both", field="--scheduler")
    return workers


def _parse_set(items: list[str]) -> dict[str, Any]:
    """``--set key=value`` pairs, each value read as strict YAML (decimal numbers,
    true/false; ``0x10`` or ``yes`` stay text and a number field refuses them)."""
    from .yamlfile import load_yaml_text

    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise EvsimInputError("expected dotted.param=value", field="--set", value=item)
        key, raw = item.split("=", 1)
        try:
            out[key.strip()] = load_yaml_text(raw, source="--set")
        except EvsimInputError:
            raise EvsimInputError("value is not readable", field=key, value=raw) from None
    return out


def _parse_coastdown(text: str) -> dict[str, Any]:
    parts = text.split(",")
    if len(parts) != 3:
        raise EvsimInputError(
            "expected A,B,C (lbf, lbf/mph, lbf/mph^2)", field="--coastdown-lbf", value=text
        )
    a, b, c = (_float_arg(p, "--coastdown-lbf") for p in parts)
    return {
        "road_load.model": "coastdown",
        "road_load.coastdown": {"a_lbf": a, "b_lbf_per_mph": b, "c_lbf_per_mph2": c},
    }


PLOT_FORMATS = ("png", "pdf", "svg", "jpg", "jpeg", "eps", "ps", "tif", "tiff", "webp")


def _plot_format(path: str, what: str) -> str:
    """The file format of a plot output, from its extension (PNG for a stream or none)."""
    fmt = Path(path).suffix[1:].lower() if path != "-" else ""
    fmt = fmt or "png"
    if fmt not in PLOT_FORMATS:
        raise EvsimInputError(
            f"unsupported plot format (use one of {', '.join(PLOT_FORMATS)})",
            source=path,
            field=what,
            value=Path(path).suffix,
        )
    return fmt


def _run_inputs(args: argparse.Namespace) -> list[str]:
    """The files a command reads (an output must not be one of them)."""
    found: list[str] = []
    for name in ("vehicle", "cycle", "file", "uncertainty", "spec"):
        value = getattr(args, name, None)
        if isinstance(value, str) and is_file(value):
            found.append(value)
    for name in ("files", "holdout"):
        found.extend(getattr(args, name, None) or [])
    return found


def _check_outputs(args: argparse.Namespace, *outputs: tuple[str | None, str]) -> dict[str, Any]:
    """Check a command's output paths before any work (:func:`evsim.output.check_outputs`);
    returns the checked targets by option."""
    from .output import check_outputs

    given = [(path, field) for path, field in outputs if path]
    try:
        targets = check_outputs(given, _run_inputs(args))
    except OSError as exc:  # a path the system refuses to look up (a name too long)
        raise EvsimInputError(
            f"cannot use the output path: {exc.strerror or exc}", source=exc.filename
        ) from None
    return {t.field: t for t in targets}


def _write_all_or_none(outputs: list[tuple[Any, Callable[[str], None]]]) -> None:
    """Write every output, all or none (:func:`evsim.output.write_all`)."""
    from .output import write_all

    write_all(outputs)


def _print_result(result: Any, as_json: bool, **extra: Any) -> None:
    """Print a result (:mod:`evsim.protocol`): its summary as JSON (with ``extra`` keys
    added), or its text."""
    if as_json:
        print(json.dumps({**result.summary, **extra}, indent=2, allow_nan=False))
    else:
        print(result.format())


def _vehicle_overrides(args: argparse.Namespace) -> dict[str, Any]:
    overrides = _parse_set(args.set or [])
    if args.coastdown_lbf:
        overrides.update(_parse_coastdown(args.coastdown_lbf))
    if args.test_mass_kg is not None:
        overrides["body.mass_kg"] = _float_arg(args.test_mass_kg, "--test-mass-kg")
    return overrides


def _vehicle_from_args(args: argparse.Namespace) -> Any:
    from .vehicle.loading import load_vehicle

    overrides = _vehicle_overrides(args)
    return load_vehicle(args.vehicle, overrides or None)


def _run_options(args: argparse.Namespace) -> Any:
    """The run options of every command, from its arguments (the one place they are built;
    an option a command does not offer keeps its default)."""
    from .simulation import RunOptions

    def number(name: str, flag: str) -> float | None:
        text = getattr(args, name, None)
        return None if text is None else _float_arg(text, flag)

    changes: dict[str, Any] = {
        "dt_s": number("dt", "--dt"),
        "soc_start": number("soc_start", "--soc-start"),
        "aux_power_w": number("aux_power_w", "--aux-power-w"),
        "ambient_c": number("ambient_c", "--ambient-c"),
        "cabin_setpoint_c": number("cabin_setpoint_c", "--cabin-setpoint-c"),
        "rolling_scale": number("rolling_scale", "--rolling-scale"),
        "cabin_start_c": number("cabin_start_c", "--cabin-start-c"),
        "battery_start_c": number("battery_start_c", "--battery-start-c"),
        "drivetrain_start_c": number("drivetrain_start_c", "--drivetrain-start-c"),
        "solar_w_per_m2": number("solar_w_per_m2", "--solar-w-per-m2"),
        "relative_humidity": number("relative_humidity", "--relative-humidity"),
        "fan": getattr(args, "fan", None),
        "air": getattr(args, "air", None),
        "thermal": getattr(args, "thermal", None),
        "tyres": getattr(args, "tyres", None),
        "road": getattr(args, "road", None),
        "wind_mps": number("wind_mps", "--wind-mps"),
        "wind_deg": number("wind_deg", "--wind-deg"),
        "aux": getattr(args, "aux", None),
        "hvac": getattr(args, "hvac", None),
        "mode": getattr(args, "mode", None),
        "record": getattr(args, "record", None),
    }
    return RunOptions().replace(**{k: v for k, v in changes.items() if v is not None})


def _cmd_run(args: argparse.Namespace) -> int:
    from .simulation import simulate

    vehicle = _vehicle_from_args(args)
    opts = _run_options(args)
    if args.trace and opts.record == "summary":
        raise EvsimInputError("a trace needs the full record", field="--record", value="summary")
    if args.plot and opts.record == "summary":
        raise EvsimInputError("a plot needs the full record", field="--record", value="summary")
    plot_fmt = _plot_format(args.plot, "--plot") if args.plot else ""
    targets = _check_outputs(args, (args.trace, "--trace"), (args.plot, "--plot"))
    res = simulate(vehicle, args.cycle, opts)
    outputs: list[tuple[Any, Callable[[str], None]]] = []
    if args.trace:
        outputs.append(
            (targets["--trace"], lambda p: res.to_pandas().to_csv(p, float_format="%.6g"))
        )
    if args.plot:
        outputs.append((targets["--plot"], lambda p: res.plot(p, fmt=plot_fmt)))
    _write_all_or_none(outputs)
    _print_result(res, args.json)
    return 0


def _parse_phases(text: str | None) -> list[int] | None:
    if text is None:
        return None
    out = []
    for part in text.split(","):
        part = part.strip()
        try:
            out.append(int(part))
        except ValueError:
            raise EvsimInputError(
                "expected phase numbers like 1 or 1,2,3", field="--phases", value=text
            ) from None
    return out


def _batch_failed(failures: list[Any], total: int, where: str) -> int:
    """The exit status of a batch: 0, or 1 with one line on stderr saying how many of the
    ``total`` files failed (their errors are in the results, ``where``)."""
    if not failures:
        return 0
    sys.stdout.flush()
    print(f"evsim: error: {len(failures)} of {total} files failed ({where})", file=sys.stderr)
    return 1


def _cmd_validate(args: argparse.Namespace) -> int:
    from .studies.validation import ValidationResult, compare_files

    vehicle = _vehicle_from_args(args)
    opts = _run_options(args)
    phases = _parse_phases(args.phases)
    samples, seed, spec = 0, None, None
    if args.samples is not None:
        from .studies.band import load_band_uncertainty

        samples, seed = _samples_and_seed(args)
        spec = load_band_uncertainty(args.uncertainty) if samples else None
    else:
        for given, flag in ((args.seed, "--seed"), (args.uncertainty, "--uncertainty")):
            if given is not None:
                raise EvsimInputError("needs --samples (the band)", field=flag, value=given)
    plot_dir = None
    if args.plot_dir:
        plot_dir = Path(args.plot_dir)
        try:
            exists = plot_dir.exists()
        except OSError as exc:  # a path the system refuses to look up (a name too long)
            raise EvsimInputError(
                f"cannot use the folder: {exc.strerror or exc}",
                source=args.plot_dir,
                field="--plot-dir",
            ) from None
        if exists and not plot_dir.is_dir():
            raise EvsimInputError("not a folder", source=args.plot_dir, field="--plot-dir")
        parent = plot_dir.parent if str(plot_dir.parent) else Path(".")
        if not parent.is_dir():
            raise EvsimInputError(
                "its parent folder does not exist", source=args.plot_dir, field="--plot-dir"
            )
    # several files: one that cannot be read or simulated is listed with its error
    comps, failures = compare_files(
        vehicle, args.files, opts, phases, keep_going=len(args.files) > 1
    )
    if plot_dir is not None and comps:
        created = not plot_dir.exists()
        plot_dir.mkdir(exist_ok=True)
        names = _unique_stems([c.trip.name for c in comps])
        try:
            from .output import check_outputs

            pngs = [(str(plot_dir / f"{n}.png"), "--plot-dir") for n in names]
            targets = check_outputs(pngs, _run_inputs(args))
            _write_all_or_none(
                [
                    (t, lambda p, c=c: c.plot(p, fmt="png"))
                    for t, c in zip(targets, comps, strict=True)
                ]
            )
        except BaseException:
            if created:
                shutil.rmtree(plot_dir, ignore_errors=True)
            raise
    if samples:
        from .studies.band import validation_band

        validation_band(vehicle, comps, opts, samples=samples, seed=seed, spec=spec)
    result = ValidationResult(
        vehicle.name, comps, failures=failures, band_samples=samples, band_seed=seed
    )
    _print_result(result, args.json)
    return _batch_failed(
        failures, len(args.files), "see the JSON" if args.json else "see the table"
    )


def _unique_stems(names: list[str]) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for n in names:
        k = seen.get(n, 0)
        seen[n] = k + 1
        out.append(n if k == 0 else f"{n}-{k + 1}")
    return out


def _cmd_calibrate(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from .studies.calibration import (
        calibrate,
        calibrated_vehicle_yaml,
        parse_params,
        usable_trips,
    )

    params = parse_params(args.params)
    base = _vehicle_from_args(args)
    opts = _run_options(args)
    phases = _parse_phases(args.phases)
    out_path = args.out or f"{base.name}-calibrated.yaml"
    targets = _check_outputs(args, (out_path, "--out"))
    # several files: one that cannot be used is left out and reported
    given = len(args.files) + len(args.holdout or [])
    fit, fit_failed = usable_trips(base, args.files, opts, phases, keep_going=given > 1)
    if not fit:
        if len(fit_failed) == 1:  # the one file to fit on: its own error
            raise EvsimInputError(fit_failed[0].error)
        raise EvsimInputError(
            f"no file left to fit on: all {len(fit_failed)} failed; the first: "
            f"{fit_failed[0].error}",
            field="FILE",
        )
    holdout, holdout_failed = usable_trips(
        base, args.holdout or [], opts, phases, fit=False, keep_going=given > 1
    )
    res = calibrate(base, params, fit, holdout, opts)
    res = replace(res, fit_failures=fit_failed, holdout_failures=holdout_failed)
    text = calibrated_vehicle_yaml(
        res,
        args.vehicle,
        _vehicle_overrides(args),
        [t.source for t in fit],
        [t.source for t in holdout],
    )

    def _write(p: str) -> None:
        Path(p).write_text(text, encoding="utf-8")

    _write_all_or_none([(targets["--out"], _write)])
    failed = fit_failed + holdout_failed
    if args.json:
        _print_result(res, True, output=out_path)
        return _batch_failed(failed, given, "left out; see the JSON")
    _print_result(res, False)
    print(f"calibrated vehicle written to {out_path}")
    return _batch_failed(failed, given, "left out; see the report")


def _cmd_estimate(args: argparse.Namespace) -> int:
    from .simulation import DT_MAX_S, DT_MIN_S
    from .studies.estimation import EstimateBatch, OnlineEstimate, check_every, replay
    from .studies.validation import each_file, load_trip

    vehicle = _vehicle_from_args(args)
    opts = _run_options(args)
    every = _float_arg(args.every, "--every")
    phases = _parse_phases(args.phases)
    files = list(args.files)
    plot_fmt = _plot_format(args.plot, "--plot") if args.plot else ""
    targets = _check_outputs(args, (args.plot, "--plot"))

    def one(file: str | Path) -> OnlineEstimate:
        trip = load_trip(file, phases)
        if DT_MIN_S <= opts.dt_s <= DT_MAX_S:  # else the simulation reports the time step
            check_every(every, opts.dt_s, trip.duration_s, field="--every")
        return replay(vehicle, trip, opts, every_s=every)

    # several files: one that cannot be read, simulated or scored is listed with its error
    done, failures = each_file(files, one, keep_going=len(files) > 1)
    res: Any = done[0] if len(files) == 1 else EstimateBatch(vehicle.name, done, failures)
    if args.plot and done:
        _write_all_or_none([(targets["--plot"], lambda p: res.plot(p, fmt=plot_fmt))])
    _print_result(res, args.json)
    return _batch_failed(failures, len(files), "see the JSON" if args.json else "see the table")


def _cmd_paper(args: argparse.Namespace) -> int:
    from .procedures.paper import reproduce

    _print_result(reproduce(args.vehicle, dt_s=_float_arg(args.dt, "--dt")), args.json)
    return 0


def _cmd_range(args: argparse.Namespace) -> int:
    from .studies.montecarlo import load_uncertainty, range_uncertainty

    vehicle = _vehicle_from_args(args)
    samples, seed = _samples_and_seed(args)
    spread = _float_arg(args.spread_scale, "--spread-scale")
    if spread < 0.0:
        raise EvsimInputError("must be >= 0", field="--spread-scale", value=args.spread_scale)
    plot_fmt = _plot_format(args.plot, "--plot") if args.plot else ""
    targets = _check_outputs(args, (args.samples_csv, "--samples-csv"), (args.plot, "--plot"))
    workers = _workers(args)
    spec = load_uncertainty(args.uncertainty).scaled(spread)
    rd = range_uncertainty(
        vehicle,
        args.cycle,
        _run_options(args),
        samples=samples,
        seed=seed,
        spec=spec,
        dask_workers=workers,
        scheduler=args.scheduler or None,
    )
    outputs: list[tuple[Any, Callable[[str], None]]] = []
    if args.samples_csv:
        outputs.append(
            (
                targets["--samples-csv"],
                lambda p: rd.to_pandas().to_csv(p, index=False, float_format="%.6g"),
            )
        )
    if args.plot:
        outputs.append((targets["--plot"], lambda p: rd.plot(p, fmt=plot_fmt)))
    _write_all_or_none(outputs)
    _print_result(rd, args.json)
    return 0


def _cmd_label(args: argparse.Namespace) -> int:
    from .procedures.label import label

    _print_result(label(_vehicle_from_args(args), dt_s=_float_arg(args.dt, "--dt")), args.json)
    return 0


def _cmd_cycles(args: argparse.Namespace) -> int:
    from .cycles import STANDARD_CYCLES, load_cycle

    rows = []
    for name in STANDARD_CYCLES:
        c = load_cycle(name)
        rows.append(
            {
                "name": name,
                "title": c.title,
                "duration_s": c.duration_s,
                "distance_km": c.distance_km,
                "max_speed_kmh": c.max_speed_kmh,
                "source": c.source,
            }
        )
    if args.json:
        print(json.dumps(rows, indent=2, allow_nan=False))
        return 0
    print(f"{'name':<21s}{'duration s':>11s}{'distance km':>13s}{'top km/h':>10s}  source")
    for r in rows:
        print(
            f"{r['name']:<21s}{r['duration_s']:>11.0f}{r['distance_km']:>13.3f}"
            f"{r['max_speed_kmh']:>10.1f}  {r['source']}"
        )
    return 0


def _cmd_vehicles(args: argparse.Namespace) -> int:
    from .vehicle.loading import list_presets, load_vehicle

    rows = []
    for name in list_presets():
        v = load_vehicle(name)
        rows.append(
            {
                "name": name,
                "description": " ".join(v.description.split()),
                "make": v.spec.get("make"),
                "model": v.spec.get("model"),
                "year": v.spec.get("year"),
                "built": bool(v.spec),
                "mass_kg": v.body.mass_kg,
                "road_load": v.road_load.model,
                "motor_power_kw": v.motor.max_power_w / 1000.0,
                "battery_usable_kwh": v.spec.get("battery_usable_kwh"),
                "source": v.reference,
            }
        )
    if args.json:
        print(json.dumps({"vehicles": rows}, indent=2, allow_nan=False))
        return 0
    width = max(len(r["name"]) for r in rows) + 1
    print(f"{'name':<{width}s} {'mass kg':>8s} {'kW':>6s}  {'road load':<10s} source")
    for r in rows:
        print(
            f"{r['name']:<{width}s} {r['mass_kg']:8.1f} {r['motor_power_kw']:6.0f}  "
            f"{r['road_load']:<10s} {r['source']}"
        )
    return 0


def _write_vehicle_file(args: argparse.Namespace, text: str) -> None:
    targets = _check_outputs(args, (args.out, "--out"))
    _write_all_or_none([(targets["--out"], lambda p: Path(p).write_text(text, encoding="utf-8"))])
    print(f"wrote {args.out}", file=sys.stderr)


def _cmd_import_epa(args: argparse.Namespace) -> int:
    from .vehicle.importers import import_epa

    year = None if args.year is None else _int_arg(args.year, "--year", 1990, 2100)
    _check_outputs(args, (args.out, "--out"))
    text = import_epa(
        args.file, make=args.make, model=args.model, year=year, test_number=args.test_number
    )
    _write_vehicle_file(args, text)
    return 0


def _cmd_import_fastsim(args: argparse.Namespace) -> int:
    from .vehicle.fastsim_import import import_fastsim, to_yaml_text

    _check_outputs(args, (args.out, "--out"))
    imported = import_fastsim(args.file)
    _write_vehicle_file(args, to_yaml_text(imported))
    for field, why in imported.unmapped:
        print(f"evsim: not mapped: {field}: {why}", file=sys.stderr)
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from .studies.sweep import load_spec, run_sweep

    workers = _workers(args)
    spec = load_spec(args.spec)
    targets = _check_outputs(args, (args.plot, "--plot"))
    plot_fmt = _plot_format(args.plot, "--plot") if args.plot else None
    res = run_sweep(
        spec,
        args.out,
        workers=workers,
        scheduler=args.scheduler,
        overwrite=args.overwrite,
        progress=None if not args.json else False,
    )
    if args.plot:
        _write_all_or_none([(targets["--plot"], lambda p: res.plot(path=p, fmt=plot_fmt))])
    _print_result(res, args.json)
    return 0


def _cmd_validate_epa(args: argparse.Namespace) -> int:
    from .studies.epa_validation import validate_epa

    dt = _float_arg(args.dt, "--dt")
    targets = _check_outputs(args, (args.plot, "--plot"))
    plot_fmt = _plot_format(args.plot, "--plot") if args.plot else None
    res = validate_epa(args.files, dt_s=dt)
    if args.plot:
        _write_all_or_none([(targets["--plot"], lambda p: res.plot(p, fmt=plot_fmt))])
    _print_result(res, args.json)
    return 0


#: The default vehicle of ``run`` and ``paper``: the paper's case-study car.
PAPER_VEHICLE = ("bmw-i3-2014-rex", "the paper's case-study car, with range extender")
#: The default vehicle of the commands on measured data and labels: the car the TUM
#: trips and the Argonne tests measured.
MEASURED_VEHICLE = ("bmw-i3-2014-bev", "the battery-only i3 that the shipped tests measured")


def _add_vehicle_arg(p: argparse.ArgumentParser, default: tuple[str, str]) -> None:
    name, why = default
    p.add_argument(
        "--vehicle",
        default=name,
        help=f"preset name (see evsim vehicles) or vehicle file (default: {name}, {why})",
    )


def _add_vehicle_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--set",
        action="append",
        metavar="dotted.param=value",
        help="override a vehicle parameter (repeatable)",
    )
    p.add_argument(
        "--coastdown-lbf",
        metavar="A,B,C",
        help="road load F = A + B v + C v^2 in lbf, lbf/mph, lbf/mph^2",
    )
    p.add_argument("--test-mass-kg", default=None, help="simulated vehicle mass, kg")


def _add_condition_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--ambient-c",
        default=None,
        help="ambient temperature in degC (when the file has no ambient_c)",
    )
    p.add_argument(
        "--cabin-setpoint-c",
        default=None,
        help="cabin set point in degC: switches the climate-control model on",
    )
    p.add_argument(
        "--hvac",
        choices=("auto", "off"),
        default="auto",
        help="off: no modelled climate control (measured HVAC power given as aux_power_w)",
    )
    p.add_argument(
        "--rolling-scale",
        default=None,
        metavar="K",
        help="a factor on the rolling resistance (tyres, road surface), 0.2..5 (default 1)",
    )
    p.add_argument(
        "--cabin-start-c",
        default=None,
        help="cabin temperature at the start in degC (default: soaked at ambient)",
    )
    p.add_argument(
        "--battery-start-c",
        default=None,
        help="pack temperature at the start in degC (default: measured, else ambient)",
    )
    p.add_argument(
        "--drivetrain-start-c",
        default=None,
        help="drivetrain temperature at the start in degC (default: ambient, soaked)",
    )
    p.add_argument(
        "--solar-w-per-m2", default=None, help="sun on the glazing in W/m2 (default: none)"
    )
    p.add_argument(
        "--fan",
        default=None,
        metavar="LEVEL",
        help="climate fan level, e.g. low, mid, high (default: the vehicle's hvac.fan)",
    )
    p.add_argument(
        "--air",
        choices=("fresh", "recirculation"),
        default=None,
        help="climate air intake (default fresh)",
    )
    p.add_argument(
        "--relative-humidity",
        default=None,
        metavar="RH",
        help="ambient relative humidity 0..1, for the A/C's latent load (default 0.4)",
    )
    p.add_argument(
        "--tyres",
        choices=("summer", "all-season", "winter"),
        default=None,
        help="the tyres (default: the trip's metadata, else summer: the road load's)",
    )
    p.add_argument(
        "--road",
        choices=("dry", "wet", "snow"),
        default=None,
        help="the road surface (default: the trip's weather, else dry)",
    )
    p.add_argument("--wind-mps", default=None, help="wind speed in m/s (default 0)")
    p.add_argument(
        "--wind-deg",
        default=None,
        help="the wind's angle to the direction of travel, 0 head-on (default: any direction)",
    )
    p.add_argument(
        "--thermal",
        choices=("auto", "off"),
        default=None,
        help="off: no pack or drivetrain heat balance (pack at ambient, drivetrain warm)",
    )


def _add_measured_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dt", default="0.1", help="time step in s (default 0.1)")
    p.add_argument(
        "--phases",
        default=None,
        metavar="N[,N...]",
        help="ANL D3 test phases to keep (default: all)",
    )
    _add_condition_options(p)


class _Parser(argparse.ArgumentParser):
    """argparse with evsim's error contract: one line on stderr, exit code 1."""

    def error(self, message: str) -> None:  # type: ignore[override]
        print(f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(1)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``evsim`` command."""
    from ._version import __version__

    p = _Parser(
        prog="evsim",
        description="Forward-looking EV energy simulation (Miri, Fotouhi & Ewin 2021).",
    )
    p.add_argument("--version", action="version", version=f"evsim {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="simulate a vehicle on a drive cycle")
    _add_vehicle_arg(r, PAPER_VEHICLE)
    r.add_argument(
        "--cycle",
        required=True,
        help="shipped cycle name, or a file: cycle/generic CSV, TUM, ANL D3, GPX",
    )
    r.add_argument("--dt", default="0.1", help="time step in s (default 0.1)")
    r.add_argument(
        "--aux",
        default="none",
        help="none | case2 | comma-separated device names of the paper's Table 3",
    )
    r.add_argument(
        "--aux-power-w", default="0", help="extra constant load drawn from the HV battery, W"
    )
    r.add_argument("--soc-start", default=None, help="initial state of charge, 0..1")
    r.add_argument(
        "--mode",
        choices=("forward", "backward"),
        default="forward",
        help="forward: a PI driver follows the trace (the paper's model); "
        "backward: the speed is the trace and the wheel force comes from it",
    )
    r.add_argument(
        "--record",
        choices=("full", "summary"),
        default="full",
        help="summary: keep no time series (faster; no --trace or --plot)",
    )
    _add_vehicle_options(r)
    _add_condition_options(r)
    r.add_argument("--json", action="store_true", help="print the summary as JSON")
    r.add_argument("--trace", metavar="OUT.csv", help="write the time series as CSV")
    r.add_argument("--plot", metavar="OUT.png", help="write a plot of speed, power and SoC")
    r.set_defaults(func=_cmd_run)

    va = sub.add_parser(
        "validate",
        help="simulate measured trips or dyno tests and compare "
        "the battery energy with the measured one",
    )
    va.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="measured files: TUM trip, ANL D3 test, generic CSV (optionally .gz)",
    )
    _add_vehicle_arg(va, MEASURED_VEHICLE)
    _add_vehicle_options(va)
    _add_measured_options(va)
    va.add_argument("--json", action="store_true", help="print the comparison as JSON")
    va.add_argument(
        "--plot-dir",
        metavar="DIR",
        help="write an overlay plot (speed, battery power, SoC) per file here",
    )
    va.add_argument(
        "--samples",
        default=None,
        metavar="N",
        help="uncertainty band: N Monte Carlo samples per file, the P10-P90 of the "
        "simulated battery energy (default and 0: no band)",
    )
    va.add_argument("--seed", default=None, metavar="S", help="random seed of the band")
    va.add_argument(
        "--uncertainty",
        default=None,
        metavar="FILE",
        help="YAML distributions of the band, replacing the shipped ones they name",
    )
    va.set_defaults(func=_cmd_validate)

    ca = sub.add_parser("calibrate", help="fit vehicle parameters to measured files")
    ca.add_argument("files", nargs="+", metavar="FILE", help="measured files to fit on")
    ca.add_argument(
        "--params",
        required=True,
        metavar="NAME,...",
        help="parameters to fit: base_load_w, rolling_scale, aero_scale, "
        "loss_scale, transmission_efficiency, mass_kg",
    )
    ca.add_argument(
        "--holdout",
        nargs="+",
        metavar="FILE",
        help="measured files to report on, not fitted (give it after the files to fit)",
    )
    _add_vehicle_arg(ca, MEASURED_VEHICLE)
    ca.add_argument(
        "--out",
        metavar="OUT.yaml",
        help="calibrated vehicle file (default: <vehicle>-calibrated.yaml)",
    )
    _add_vehicle_options(ca)
    _add_measured_options(ca)
    ca.add_argument("--json", action="store_true", help="print the fit report as JSON")
    ca.set_defaults(func=_cmd_calibrate)

    es = sub.add_parser(
        "estimate",
        help="replay a measured trip and estimate the energy it "
        "still needs at each moment (history, model, corrected model)",
    )
    es.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="measured trips with battery power: TUM trip, ANL D3 test, generic CSV",
    )
    _add_vehicle_arg(es, MEASURED_VEHICLE)
    es.add_argument(
        "--every", default="1", metavar="S", help="estimate every S seconds of the trip (default 1)"
    )
    _add_vehicle_options(es)
    _add_measured_options(es)
    es.add_argument("--json", action="store_true", help="print the scores as JSON")
    es.add_argument(
        "--plot",
        metavar="OUT.png",
        help="write a plot of the remaining energy, true and estimated, and the errors",
    )
    es.set_defaults(func=_cmd_estimate)

    rg = sub.add_parser(
        "range", help="range to depletion on a cycle or trip, with a Monte Carlo band (P10/P50/P90)"
    )
    _add_vehicle_arg(rg, MEASURED_VEHICLE)
    rg.add_argument(
        "--cycle",
        required=True,
        help="shipped cycle name, or a file: cycle/generic CSV, TUM, ANL D3, GPX",
    )
    rg.add_argument(
        "--soc-start",
        default=None,
        help="start state of charge, 0..1 (default: full charge, battery.soc_full)",
    )
    rg.add_argument(
        "--aux",
        default="none",
        help="none | case2 | comma-separated device names of the paper's Table 3",
    )
    rg.add_argument(
        "--aux-power-w", default="0", help="nominal extra load drawn from the HV battery, W"
    )
    rg.add_argument("--samples", default="1000", help="Monte Carlo samples (0: point only)")
    rg.add_argument("--seed", default=None, help="random seed, for a reproducible band")
    rg.add_argument(
        "--uncertainty",
        metavar="FILE.yaml",
        default=None,
        help="distributions replacing the shipped ones (evsim.studies.montecarlo)",
    )
    rg.add_argument(
        "--spread-scale",
        default="1",
        metavar="K",
        help="multiply every distribution's spread by K (default 1)",
    )
    rg.add_argument("--dt", default="0.2", help="time step in s (default 0.2)")
    rg.add_argument(
        "--workers",
        default=None,
        metavar="N",
        help="run the samples on a local Dask cluster of N processes (default: threads)",
    )
    rg.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run the samples on an existing Dask cluster, e.g. tcp://host:8786",
    )
    _add_vehicle_options(rg)
    _add_condition_options(rg)
    rg.add_argument("--json", action="store_true", help="print the result as JSON")
    rg.add_argument(
        "--samples-csv", metavar="OUT.csv", help="write the samples drawn and their ranges as CSV"
    )
    rg.add_argument(
        "--plot",
        metavar="OUT.png",
        help="write a histogram of the ranges and each input's correlation",
    )
    rg.set_defaults(func=_cmd_range)

    lb = sub.add_parser(
        "label", help="EPA label (2-cycle, and the paper's 5-cycle), WLTP and NEDC figures"
    )
    _add_vehicle_arg(lb, MEASURED_VEHICLE)
    lb.add_argument("--dt", default="0.1", help="time step in s (default 0.1)")
    _add_vehicle_options(lb)
    lb.add_argument("--json", action="store_true", help="print the figures as JSON")
    lb.set_defaults(func=_cmd_label)

    pp = sub.add_parser("paper", help="reproduce the paper's Tables 2, 4 and 5")
    _add_vehicle_arg(pp, PAPER_VEHICLE)
    pp.add_argument("--dt", default="0.1", help="time step in s (default 0.1, the paper's)")
    pp.add_argument("--json", action="store_true", help="print the tables as JSON")
    pp.set_defaults(func=_cmd_paper)

    c = sub.add_parser("cycles", help="list the shipped drive cycles")
    c.add_argument(
        "--json", action="store_true", help="print the cycles (name, duration, distance...) as JSON"
    )
    c.set_defaults(func=_cmd_cycles)

    v = sub.add_parser(
        "vehicles", help="list the shipped vehicle presets, or import a vehicle file"
    )
    v.add_argument("--json", action="store_true", help="print the presets as JSON")
    v.set_defaults(func=_cmd_vehicles)
    vsub = v.add_subparsers(dest="action")
    ie = vsub.add_parser(
        "import-epa", help="a vehicle file from a row of an EPA test car list (CSV or XLSX)"
    )
    ie.add_argument("file", metavar="FILE", help="EPA test car list (.csv, .csv.gz, .xlsx)")
    ie.add_argument("--make", required=True, help="Represented Test Veh Make (any case)")
    ie.add_argument("--model", required=True, help="Represented Test Veh Model (any case)")
    ie.add_argument("--year", default=None, help="model year, when the list holds several")
    ie.add_argument("--test-number", default=None, help="the test, when a model has several")
    ie.add_argument("--out", required=True, metavar="F.yaml", help="vehicle file to write")
    ie.set_defaults(func=_cmd_import_epa)
    ifs = vsub.add_parser("import-fastsim", help="a vehicle file from a FASTSim 3 BEV file")
    ifs.add_argument("file", metavar="FILE.yaml", help="FASTSim 3 vehicle (Vehicle.to_file)")
    ifs.add_argument("--out", required=True, metavar="F.yaml", help="vehicle file to write")
    ifs.set_defaults(func=_cmd_import_fastsim)

    sw = sub.add_parser(
        "sweep",
        help="every combination of vehicles x cycles x conditions of a spec, as a Parquet "
        "dataset (threads, or Dask), resumable",
    )
    sw.add_argument("spec", metavar="SPEC.yaml", help="the sweep (docs/sweeps.md)")
    sw.add_argument("--out", required=True, metavar="DIR", help="folder of the Parquet dataset")
    sw.add_argument(
        "--workers", default=None, metavar="N", help="start a local Dask cluster of N processes"
    )
    sw.add_argument("--scheduler", default=None, metavar="ADDRESS", help="use this Dask scheduler")
    sw.add_argument(
        "--overwrite", action="store_true", help="replace another spec's results in DIR"
    )
    sw.add_argument("--json", action="store_true", help="print the summary as JSON")
    sw.add_argument("--plot", metavar="OUT.png", help="consumption against the first grid axis")
    sw.set_defaults(func=_cmd_sweep)

    ve = sub.add_parser(
        "validate-epa",
        help="simulate every battery-electric test of EPA test car lists from its own row "
        "and compare the raw MPGe",
    )
    ve.add_argument(
        "files", nargs="+", metavar="FILE", help="EPA test car lists (.csv, .csv.gz, .xlsx)"
    )
    ve.add_argument("--dt", default="0.1", help="time step in s (default 0.1)")
    ve.add_argument("--json", action="store_true", help="print rows, skipped and summary as JSON")
    ve.add_argument(
        "--plot", metavar="OUT.png", help="write simulated against measured MPGe as a plot"
    )
    ve.set_defaults(func=_cmd_validate_epa)
    return p


class _Terminated(BaseException):
    """SIGTERM, raised in the main thread so that a command stops as on Ctrl-C."""


def _on_sigterm(signum: int, frame: Any) -> None:
    raise _Terminated


def _show_warning(message: Warning | str, category: type[Warning], *args: Any, **kw: Any) -> None:
    """A warning as one line on stderr, at once: before the results, and kept when an
    error follows."""
    print(f"evsim: warning: {one_line(str(message))}", file=sys.stderr, flush=True)


_NEGATIVE = re.compile(r"-[0-9.]")


def _negative_values(argv: list[str]) -> list[str]:
    """``--option -100,0,0`` as ``--option=-100,0,0``: a value that starts with a minus
    sign and a digit (no evsim option does) belongs to the option before it, which
    argparse sees only for a single negative number."""
    out: list[str] = []
    for tok in argv:
        prev = out[-1] if out else ""
        if _NEGATIVE.match(tok) and prev.startswith("--") and "=" not in prev:
            out[-1] = f"{prev}={tok}"
        else:
            out.append(tok)
    return out


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``evsim`` console script."""
    parser = build_parser()
    args = parser.parse_args(_negative_values(sys.argv[1:] if argv is None else argv))
    on_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _on_sigterm) if on_main else None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", MeasuredDataWarning)
            warnings.showwarning = _show_warning
            return int(args.func(args))
    except EvsimInputError as exc:
        print(f"evsim: error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        print("evsim: interrupted", file=sys.stderr)
        return 130
    except _Terminated:
        print("evsim: terminated", file=sys.stderr)
        return 143
    finally:
        if on_main:
            signal.signal(signal.SIGTERM, previous or signal.SIG_DFL)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
