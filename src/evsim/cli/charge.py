"""``evsim charge``: a charging session, AC through the on-board charger or DC."""

from __future__ import annotations

import argparse
from typing import Any

from . import args as a
from .html import add_html, html_outputs


def register(commands: Any) -> None:
    """Declare ``evsim charge``."""
    commands.add_command(
        "charge",
        _arguments,
        _cmd_charge,
        help="a charging session (AC or DC): time, wall energy and losses by part",
    )


def _arguments(p: argparse.ArgumentParser) -> None:
    a.add_vehicle_arg(p, a.DEFAULT_VEHICLE)
    p.add_argument(
        "--from",
        dest="soc_from",
        default="empty",
        metavar="SOC",
        help="start SoC 0..1, or 'empty': the depletion point, battery.soc_min (default)",
    )
    p.add_argument(
        "--to",
        dest="soc_to",
        default="full",
        metavar="SOC",
        help="end SoC 0..1, or 'full': battery.soc_full (default)",
    )
    p.add_argument("--duration-s", default=None, metavar="S", help="stop after this long")
    p.add_argument(
        "--energy-wh", default=None, metavar="WH", help="stop once this much is in the battery"
    )
    supply = p.add_mutually_exclusive_group()
    supply.add_argument(
        "--ac-kw",
        default=None,
        metavar="P",
        help="AC supply of P kW through the on-board charger (default: its own limit)",
    )
    supply.add_argument("--dc-kw", default=None, metavar="P", help="DC station of P kW")
    p.add_argument(
        "--ambient-c", default=None, metavar="C", help="ambient (default environment.ambient_c)"
    )
    p.add_argument(
        "--pack-temp-c", default=None, metavar="C", help="pack at the start (default: ambient)"
    )
    p.add_argument(
        "--precondition",
        action="store_true",
        help="heat the pack toward charging.precondition_c during the session",
    )
    p.add_argument(
        "--cabin-setpoint-c",
        default=None,
        metavar="C",
        help="hold the cabin at this set point while plugged in (default: climate off)",
    )
    p.add_argument(
        "--solar-w-per-m2",
        default=None,
        metavar="G",
        help="sun on the glazing while the cabin is held (default: none)",
    )
    p.add_argument("--dt", default="1", metavar="S", help="time step, s (default 1)")
    p.add_argument(
        "--samples",
        default="0",
        help="Monte Carlo samples of the uncertain inputs, for a band (default 0: none)",
    )
    p.add_argument("--seed", default=None, help="random seed, for a reproducible band")
    p.add_argument(
        "--uncertainty",
        metavar="FILE.yaml",
        default=None,
        help="distributions replacing the shipped ones (evsim.studies.charge_band)",
    )
    a.add_vehicle_options(p)
    a.add_json(p, "the summary")
    p.add_argument(
        "--trace", "--csv", dest="trace", metavar="OUT.csv", help="write the time series as CSV"
    )
    p.add_argument("--plot", metavar="OUT.png", help="write a plot of power, SoC, temperature")
    add_html(p)


def _soc_arg(text: str, word: str, option: str) -> float | str:
    return word if text == word else a.float_arg(text, option)


def _opt(text: str | None, option: str) -> float | None:
    return None if text is None else a.float_arg(text, option)


def _cmd_charge(args: argparse.Namespace) -> int:
    from ..charging import ChargeOptions, charge

    vehicle = a.vehicle_from_args(args)
    opts = ChargeOptions(
        soc_from=_soc_arg(args.soc_from, "empty", "--from"),  # type: ignore[arg-type]
        soc_to=_soc_arg(args.soc_to, "full", "--to"),  # type: ignore[arg-type]
        duration_s=_opt(args.duration_s, "--duration-s"),
        energy_wh=_opt(args.energy_wh, "--energy-wh"),
        ac_kw=_opt(args.ac_kw, "--ac-kw"),
        dc_kw=_opt(args.dc_kw, "--dc-kw"),
        ambient_c=_opt(args.ambient_c, "--ambient-c"),
        pack_temp_c=_opt(args.pack_temp_c, "--pack-temp-c"),
        precondition=args.precondition,
        cabin_setpoint_c=_opt(args.cabin_setpoint_c, "--cabin-setpoint-c"),
        solar_w_per_m2=_opt(args.solar_w_per_m2, "--solar-w-per-m2"),
        dt_s=a.float_arg(args.dt, "--dt"),
        record=bool(args.trace or args.plot or args.html),
    )
    plot_fmt = a.plot_format(args.plot, "--plot") if args.plot else ""
    targets = a.checked_outputs(args, (args.trace, "--trace"), (args.plot, "--plot"))
    samples, seed = a.samples_and_seed(args)
    spec = None
    if samples:
        from ..studies.charge_band import ChargeUncertaintySpec

        spec = ChargeUncertaintySpec.load(args.uncertainty)
    res = charge(vehicle, opts)
    outputs: a.Outputs = []
    if args.trace:
        outputs.append(
            (
                targets["--trace"],
                lambda path: res.to_pandas().to_csv(path, index=False, float_format="%.6g"),
            )
        )
    if args.plot:
        outputs.append((targets["--plot"], lambda path: res.plot(path, fmt=plot_fmt)))
    outputs += html_outputs(args, targets, res)
    a.write_all_or_none(outputs)
    if spec is None:
        a.print_result(res, args.json)
        return 0
    from ..studies.charge_band import charge_band

    band = charge_band(vehicle, opts, samples, seed, spec)
    if args.json:
        a.print_result(res, True, band={k: v for k, v in band.summary.items() if k != "point"})
    else:
        print(res.format())
        print(band.format())
    return 0
