"""Timing benchmark of charging sessions (not a test: it prints figures, asserts nothing).

Figures printed (median of the repeats, warm: the loop compiled and the vehicle loaded):

1. the compiled loop alone, a 1 h AC session at 1 s steps (3600 steps) with the time
   series kept (``evsim.charging.session.run_prepared`` on a prepared session);
2. the same through ``evsim.charge`` (preparing the session each call);
3. ``evsim.charge_to`` (DC, 10 -> 80 %, totals only, 5 s steps), the call a trip planner
   makes for every station and arrival SoC;
4. the recharge of a full depletion (``evsim.charging.recharge.recharge_session``, the
   built Leaf 30 kWh from its depletion point to full at its 6.6 kW charger, 5 s steps):
   the session the label and ``evsim range`` run for a car without measured recharges.

Run: ``python benchmarks/bench_charge.py [--repeat N]``.
"""

from __future__ import annotations

import argparse

from timing import median_timed

from evsim import load_vehicle
from evsim.charging import ChargeOptions, charge, charge_to
from evsim.charging.recharge import recharge_session
from evsim.charging.session import prepare, run_prepared

BEV = "bmw-i3-2014-bev"
BUILT = "nissan-leaf-2016-30kwh"


def _median_s(fn, repeat: int) -> float:
    fn()  # warm
    return median_timed(fn, repeat)[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=50)
    args = ap.parse_args()
    v = load_vehicle(BEV)
    hour = ChargeOptions(soc_from=0.1, duration_s=3600.0, ac_kw=7.4, ambient_c=22.0, dt_s=1.0)
    prep = prepare(v, hour)
    steps = int(run_prepared(prep)[1][0]["steps"])
    t_loop = _median_s(lambda: run_prepared(prep), args.repeat)
    t_charge = _median_s(lambda: charge(v, hour), args.repeat)
    t_to = _median_s(lambda: charge_to(v, 0.1, 0.8, 50.0, 25.0, 25.0), args.repeat)
    print(f"1 h AC session, {steps} steps of 1 s, loop only:  {t_loop * 1e3:8.3f} ms")
    print(f"same through evsim.charge (prepare + run):  {t_charge * 1e3:8.3f} ms")
    built = load_vehicle(BUILT)
    lo, hi = built.battery.soc_min, built.battery.soc_full
    t_re = _median_s(lambda: recharge_session(built, lo, hi, 25.0), args.repeat)
    print(f"evsim.charge_to DC 10 -> 80 %, 5 s steps:     {t_to * 1e3:8.3f} ms")
    print(f"recharge of a full depletion ({BUILT}): {t_re * 1e3:8.3f} ms")


if __name__ == "__main__":
    main()
