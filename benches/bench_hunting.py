"""The nonlinear critical speed by a sweep: the Rust core against SciPy, in one run.

    python benches/bench_hunting.py              # after `pip install .`; a few minutes
    python benches/bench_hunting.py --repeats 5

The task: the down-and-up sweep of the default bogie with Kalker's contact, SHE saturation
and the flange (flange_stiffness 1.46e7 N/m, clearance 9.1 mm, smoothing width 1e-4 m)
from 62 m/s in steps of 0.5 m/s, each run 10 s of settling and a 2 s window, hunting when
the peak |y_f| of the window is >= 1 mm and not decaying. ``bogie_rs`` runs it with
``hunting_methods.sweep_critical_speed`` (RK4 at dt = 1e-3 s in the Rust core); the
baseline ``benches/scipy_sweep.py`` with ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6)
on the NumPy reference's right-hand side. Prints the median wall time of the Rust sweep
over several repeats, the SciPy sweep's time (one run), their ratio (SciPy / Rust), and
whether both found the same V_nl and the same hunting flags. Machines are noisy: compare
ratios within one run, not absolute times across runs. Nothing here is asserted.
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
from bogie_rs.hunting_methods import sweep_critical_speed

sys.path.insert(0, str(Path(__file__).resolve().parent))
from scipy_sweep import RTOL, scipy_sweep  # the baseline beside this file

FLANGE = {"flange_stiffness": 1.46e7, "flange_clearance": 9.1e-3}
SWEEP = {"v_high": 62.0, "v_low": 50.0, "step": 0.5, "settle": 10.0, "measure": 2.0, "dt": 1e-3}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="Rust sweeps (median)")
    args = parser.parse_args()
    p = br.BogieParams(**FLANGE)

    def rust() -> dict:
        return sweep_critical_speed(p, creep_law="she", flange_width=1e-4, **SWEEP)

    ours = rust()  # warm-up, and the result compared below
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        rust()
        times.append(time.perf_counter() - t0)
    t_rust = statistics.median(times)

    t0 = time.perf_counter()
    theirs = scipy_sweep(p, creep_law="she", flange_width=1e-4, **SWEEP)
    t_scipy = time.perf_counter() - t0

    details = ours["details"]
    flags = np.concatenate([details["down"]["hunting"], details["up"]["hunting"]])
    their_flags = np.array([r["hunting"] for r in theirs["down"] + theirs["up"]])
    their_amp = np.array([r["amplitude"] for r in theirs["down"] + theirs["up"]])
    our_amp = np.concatenate([details["down"]["amplitude"], details["up"]["amplitude"]])
    same = flags.shape == their_flags.shape and bool((flags == their_flags).all())
    gap = float(np.max(np.abs(our_amp - their_amp) / our_amp)) if same else float("nan")
    print(
        f"bogie_rs {br.__version__} on {platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, NumPy {np.__version__}, SciPy {scipy.__version__}"
    )
    print(
        f"Kalker + 'she' + flange (k0 {FLANGE['flange_stiffness']:.3g} N/m, clearance "
        f"{FLANGE['flange_clearance'] * 1e3:g} mm, width 1e-4 m), sweep from "
        f"{SWEEP['v_high']:g} m/s by {SWEEP['step']:g} m/s, runs of "
        f"{SWEEP['settle']:g} + {SWEEP['measure']:g} s ({details['runs']} runs); linear "
        f"V_cr = {ours['linear_speed']:.4g} m/s"
    )
    print(
        f"  Rust sweep (RK4, dt = {SWEEP['dt']:g} s, median of {args.repeats}): "
        f"{t_rust:.3f} s, V_nl = {ours['speed']:g} m/s, up again at "
        f"{details['up_speed']:g} m/s"
    )
    print(
        f"  SciPy sweep (solve_ivp RK45, rtol {RTOL:g}, {theirs['evaluations']} right-hand "
        f"sides): {t_scipy:.1f} s, V_nl = {theirs['speed']:g} m/s, up again at "
        f"{theirs['up_speed']:g} m/s"
    )
    print(f"  ratio (SciPy / Rust): {t_scipy / t_rust:.0f}")
    print(f"  same hunting flags at every speed: {same}; amplitudes {gap:.1e} relative apart")


if __name__ == "__main__":
    main()
