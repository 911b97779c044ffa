"""Side-by-side timings of the Rust core against the pure-NumPy reference, in one run.

    python benches/bench_core.py            # after `pip install .`

Prints, for each task, the median wall time of both implementations over several repeats
and their ratio (reference / Rust). Machines are noisy: compare ratios within one run,
not absolute times across runs. Nothing here is asserted; speed claims live here, not in
the test suite.
"""

from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Callable

import numpy as np

import bogie_rs as br
from bogie_rs import reference as ref


def median_time(fn: Callable[[], object], repeats: int) -> float:
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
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
    ]
    print(
        f"bogie_rs {br.__version__} on {platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, NumPy {np.__version__}"
    )
    print(f"{'task':<72} {'Rust (s)':>10} {'NumPy (s)':>10} {'ratio':>8}")
    for name, fast, slow, repeats in tasks:
        tf = median_time(fast, repeats)
        ts = median_time(slow, max(1, repeats // 2))
        print(f"{name:<72} {tf:10.5f} {ts:10.5f} {ts / tf:8.1f}")


if __name__ == "__main__":
    main()
