"""Timing benchmark of the simulator (not a test: it prints figures, asserts nothing).

Figures printed:

1. in-process: one UDDS simulation at dt = 0.1 s after warm-up (``evsim.simulate``,
   everything included: vehicle compilation to arrays, resampling, kernel, result);
   the kernel alone beside it;
2. CLI: ``evsim run --cycle udds --json`` wall time, process start included, for a
   first call and for warm calls; and whether the warm call recompiled anything
   (the numba on-disk cache files must not change).

Run: ``python benchmarks/bench_simulate.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import evsim
from evsim import kernel


def _cache_state() -> dict[str, int]:
    """Modification times of numba's cache files for the evsim package."""
    root = Path(evsim.__file__).parent
    return {str(p): p.stat().st_mtime_ns for p in root.rglob("*.nbi")} | {
        str(p): p.stat().st_mtime_ns for p in root.rglob("*.nbc")}


def bench_in_process(repeat: int) -> None:
    v = evsim.load_vehicle("bmw-i3-2014-rex")
    c = evsim.load_cycle("udds")
    evsim.simulate(v, c)  # warm-up (compiles or loads the cache)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        evsim.simulate(v, c)
        times.append(time.perf_counter() - t0)
    cv = v.compile()
    t, vref, grade = c.resample(0.1)
    out, acc = kernel.allocate(t.size)
    inputs = kernel.allocate_inputs(t.size)
    inputs[:, kernel.I_VREF] = vref
    inputs[:, kernel.I_GRADE] = grade
    inputs[:, kernel.I_RHO] = v.environment.air_density_kgpm3
    inputs[:, kernel.I_RFAC] = 1.0
    inputs[:, kernel.I_ROLL] = 1.0
    inputs[:, kernel.I_ON] = 1.0
    ktimes = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        kernel.run(cv.params, cv.motor_map.torque_nm, cv.motor_map.speed_radps,
                   cv.motor_map.efficiency, cv.inverter_map.torque_nm,
                   cv.inverter_map.speed_radps, cv.inverter_map.efficiency,
                   cv.no_load_speed_radps, cv.no_load_loss_w, cv.cell_soc, cv.cell_table,
                   inputs, 0.0, 0.1, 0.9, kernel.no_stop(), out, acc)
        ktimes.append(time.perf_counter() - t0)
    print(f"in-process UDDS, dt 0.1 s ({t.size} steps), {repeat} runs:")
    print(f"  evsim.simulate   median {1e3 * statistics.median(times):7.2f} ms   "
          f"min {1e3 * min(times):7.2f} ms   (target <= 5 ms)")
    print(f"  kernel only      median {1e3 * statistics.median(ktimes):7.2f} ms   "
          f"({1e9 * statistics.median(ktimes) / t.size:.0f} ns/step)")


def bench_cli(repeat: int) -> None:
    cmd = [sys.executable, "-m", "evsim", "run", "--cycle", "udds", "--json"]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    first = time.perf_counter() - t0
    before = _cache_state()
    warm = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        warm.append(time.perf_counter() - t0)
    after = _cache_state()
    recompiled = before != after
    print("CLI `evsim run --cycle udds --json`, wall time with process start:")
    print(f"  first call       {first:7.2f} s")
    print(f"  warm calls       median {statistics.median(warm):7.2f} s   max {max(warm):7.2f} s"
          f"   (target <= 1.5 s)")
    print(f"  numba cache files changed by the warm calls: {'YES' if recompiled else 'no'} "
          f"({len(after)} cache files)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    bench_in_process(max(args.repeat, 5))
    bench_cli(max(args.repeat // 4, 3))


if __name__ == "__main__":
    main()
