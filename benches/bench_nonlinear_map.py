"""A nonlinear stability map: V_nl over a 20 x 20 grid of k_y and friction, timed.

    python benches/bench_nonlinear_map.py              # after `pip install .`; ~1 minute
    python benches/bench_nonlinear_map.py --n 10 --threads 1
    python benches/bench_nonlinear_map.py --v-factors 0.7 1.05

The task: ``stability_map(..., kind="nonlinear")`` on the default bogie with Kalker's
contact and Shen-Hedrick-Elkins saturation, k_y from 5e4 to 5e5 N/m (geometric; the soft
end is subcritical, the stiff end supercritical) by friction from 0.15 to 0.4, each
point's bifurcation diagram over (0.7, 1.3) V_cr with the map's continuation settings.
Prints the wall time, the points per second, the subcritical and failed points and the
V_nl range; the target is under 60 s on two cores. Machines are noisy (and shared): the
time is one run's. Nothing here is asserted.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

import bogie_rs as br

TARGET_TIME = 60.0  # s, for the 20 x 20 map on two cores


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=20, help="values per axis")
    parser.add_argument("--threads", type=int, default=None, help="worker threads")
    parser.add_argument(
        "--v-factors",
        type=float,
        nargs=2,
        default=(0.7, 1.3),
        metavar=("LO", "HI"),
        help="each point's speed range in factors of its V_cr",
    )
    args = parser.parse_args()
    ky = np.geomspace(5e4, 5e5, args.n)
    friction = np.linspace(0.15, 0.4, args.n)
    start = time.perf_counter()
    m = br.stability_map(
        br.BogieParams(),
        "k_y",
        ky,
        "friction",
        friction,
        kind="nonlinear",
        contact="kalker",
        creep_law="she",
        threads=args.threads,
        v_factors=tuple(args.v_factors),
    )
    elapsed = time.perf_counter() - start
    assert isinstance(m, br.NonlinearStabilityMap)
    n = m.vnl.size
    threads = args.threads or os.cpu_count()
    print(f"bogie_rs {br.__version__}, {platform.machine()}, {threads} threads")
    lo, hi = args.v_factors
    print(
        f"{args.n} x {args.n} nonlinear map over ({lo:g}, {hi:g}) V_cr: {elapsed:.1f} s, "
        f"{n / elapsed:.2f} points/s"
    )
    target = TARGET_TIME * (n / 400)
    verdict = "meets" if elapsed < target else "misses"
    print(f"  {verdict} the target of {target:.0f} s")
    sub = int(np.count_nonzero(m.hopf_type == "subcritical"))
    print(f"  subcritical points: {sub} of {n}; failed: {m.failed}")
    found = m.vnl[np.isfinite(m.vnl)]
    if found.size:
        print(f"  V_nl in [{found.min():.4f}, {found.max():.4f}] m/s")
        print(f"  largest margin V_cr - V_nl: {np.nanmax(m.margin):.4f} m/s")


if __name__ == "__main__":
    main()
