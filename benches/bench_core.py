"""Side-by-side timings of the Rust core against the pure-NumPy reference, in one run.

    python benches/bench_core.py            # after `pip install .`; ~3 minutes
    python benches/bench_core.py --quick    # the nonlinear task over 1 s instead of 10 s

Prints, for each task, the median wall time of both implementations over several repeats
and their ratio (reference / Rust). Machines are noisy: compare ratios within one run,
not absolute times across runs. Nothing here is asserted; speed claims live here, not in
the test suite.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable

import numpy as np

import bogie_rs as br
from bogie_rs import reference as ref
from bogie_rs.reference import nonlinear as ref_nonlinear


def median_time(fn: Callable[[], object], repeats: int, warm_up: bool = True) -> float:
    if warm_up:
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter nonlinear run")
    args = parser.parse_args()
    t_nl = 1.0 if args.quick else 10.0
    p = br.BogieParams()
    speeds = np.linspace(1.0, 300.0, 1000)
    x0 = br.DEFAULT_X0
    tasks: list[tuple[str, Callable[[], object], Callable[[], object], int]] = [
        (
            "eigenvalues at 1000 speeds",
            lambda: br.eigenvalues(p, speeds),
            lambda: [ref.eigenvalues(p, v) for v in speeds],
            5,
        ),
        (
            "critical speed (Rust exact; reference 2000-point sweep + bisection)",
            lambda: br.critical_speed(p),
            lambda: ref.critical_speed(p),
            5,
        ),
        (
            "linear RK4, 10 s at dt = 1e-4 s (100 000 steps)",
            lambda: br.simulate(p, 55.0, 10.0, 1e-4, method="rk4"),
            lambda: ref.simulate_rk4(p, 55.0, 10.0, 1e-4, x0),
            3,
        ),
        (
            f"nonlinear Kalker RK4, {t_nl:g} s at dt = 1e-4 s ({4 * int(t_nl * 4e4)} contacts)",
            lambda: br.simulate(p, 55.0, t_nl, 1e-4, method="rk4", contact="kalker"),
            lambda: ref_nonlinear.simulate_kalker_rk4(p, 55.0, t_nl, 1e-4, x0),
            3,
        ),
    ]
    print(
        f"bogie_rs {br.__version__} on {platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, NumPy {np.__version__}"
    )
    print(f"{'task':<76} {'Rust (s)':>10} {'NumPy (s)':>10} {'ratio':>8}")
    for name, fast, slow, repeats in tasks:
        tf = median_time(fast, repeats)
        slow_repeats = 1 if "nonlinear" in name else max(1, repeats // 2)
        ts = median_time(slow, slow_repeats, warm_up="nonlinear" not in name)
        print(f"{name:<76} {tf:10.5f} {ts:10.5f} {ts / tf:8.1f}")


if __name__ == "__main__":
    main()
