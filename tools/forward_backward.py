"""Forward against backward mode on every shipped cycle (the table in docs/model.md).

For each cycle: the battery energy of the forward model (the PI driver follows the
trace) and of the backward model (the speed is the trace), their difference, and
the forward model's largest speed error and time outside the +-2 km/h, +-1 s band.

Run: ``python tools/forward_backward.py [--vehicle NAME] [--dt 0.1]``.
"""

from __future__ import annotations

import argparse

import evsim


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicle", default="bmw-i3-2014-bev")
    ap.add_argument("--dt", type=float, default=0.1)
    args = ap.parse_args()
    car = evsim.load_vehicle(args.vehicle)
    print(f"vehicle {car.name}, dt = {args.dt} s")
    print(
        "| cycle | forward [Wh/km] | backward [Wh/km] | backward - forward | forward max speed "
        "error [km/h] | forward outside band [s] | backward short of trace [s] |"
    )
    print("|---|---|---|---|---|---|---|")
    for name in evsim.list_cycles():
        fwd = evsim.simulate(car, name, dt_s=args.dt).summary
        bwd = evsim.simulate(car, name, dt_s=args.dt, mode="backward").summary
        diff = 100.0 * (bwd["battery_energy_wh"] / fwd["battery_energy_wh"] - 1.0)
        print(
            f"| {name} | {fwd['consumption_wh_per_km']:.2f} | {bwd['consumption_wh_per_km']:.2f}"
            f" | {diff:+.2f} % | {fwd['max_speed_error_kmh']:.2f} | "
            f"{fwd['speed_tolerance_violation_s']:.1f} | {bwd['trace_short_s']:.1f} |"
        )


if __name__ == "__main__":
    main()
