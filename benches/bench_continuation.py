"""The nonlinear critical speed by continuation against a SciPy sweep, in one run.

    python benches/bench_continuation.py             # after `pip install .`; a few minutes
    python benches/bench_continuation.py --repeats 5

The task: the nonlinear critical speed V_nl of the default bogie with Kalker's contact,
SHE saturation and the flange (flange_stiffness 1.46e7 N/m, clearance 9.1 mm, exact dead
band). ``bogie_rs`` computes it by continuation of periodic orbits
(``nonlinear_critical_speed``, which follows the whole branch over 0.5-1.5 V_cr: the
nonlinear critical speed and the diagram are one computation); the baseline
(``benches/scipy_sweep.py``) by constant-speed runs with ``scipy.integrate.solve_ivp``
(RK45, rtol 1e-6) on the NumPy reference's right-hand side, stepping down from 62 m/s and up
again in 0.5 m/s steps (10 s of settling and a 2 s window each). Prints the median wall
time of the continuation over several repeats, the SciPy sweep's time (one run), their ratio
(SciPy / continuation) and both V_nl. The continuation is exact to its tolerance, the sweep
to its step. Machines are noisy: compare ratios within one run. Nothing here is asserted.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import scipy

import bogie_rs as br

sys.path.insert(0, str(Path(__file__).resolve().parent))
from scipy_sweep import RTOL, scipy_sweep  # the baseline beside this file

FLANGE = {"flange_stiffness": 1.46e7, "flange_clearance": 9.1e-3}
SWEEP = {"v_high": 62.0, "v_low": 50.0, "step": 0.5, "settle": 10.0, "measure": 2.0, "dt": 1e-3}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="continuations (median)")
    args = parser.parse_args()
    p = br.BogieParams(**FLANGE)

    ours = br.nonlinear_critical_speed(p)  # warm-up, and the result printed below
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        br.nonlinear_critical_speed(p)
        times.append(time.perf_counter() - t0)
    t_ours = statistics.median(times)
    d = ours.diagram
    assert d is not None

    t0 = time.perf_counter()
    theirs = scipy_sweep(p, creep_law="she", flange_width=0.0, **SWEEP)
    t_scipy = time.perf_counter() - t0

    print(
        f"bogie_rs {br.__version__} on {platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, NumPy {np.__version__}, SciPy {scipy.__version__}"
    )
    print(
        f"Kalker + 'she' + flange (k0 {FLANGE['flange_stiffness']:.3g} N/m, clearance "
        f"{FLANGE['flange_clearance'] * 1e3:g} mm, dead band); linear V_cr = "
        f"{ours.linear_speed:.6f} m/s"
    )
    print(
        f"  continuation (median of {args.repeats}): {t_ours:.2f} s, V_nl = {ours.speed:.6f} "
        f"m/s ({ours.hopf_type}), the diagram's {len(d)} orbits over {d.v_range[0]:.1f}-"
        f"{d.v_range[1]:.1f} m/s, {int(np.min(d.steps))}-{int(np.max(d.steps))} RK4 steps an "
        "orbit"
    )
    print(
        f"  SciPy sweep (solve_ivp RK45, rtol {RTOL:g}, {theirs['evaluations']} right-hand "
        f"sides, {len(theirs['down']) + len(theirs['up'])} runs): {t_scipy:.1f} s, V_nl = "
        f"{theirs['speed']:g} m/s (resolution {SWEEP['step']:g} m/s)"
    )
    print(f"  ratio (SciPy sweep / continuation): {t_scipy / t_ours:.1f}")


if __name__ == "__main__":
    main()
