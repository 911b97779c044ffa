"""The sweep of the nonlinear critical speed with SciPy: the baseline of the benchmark.

The same sweep as ``bogie_rs.hunting_methods.sweep_critical_speed`` (constant-speed runs
from ``v_high`` down by ``step`` until one stops hunting, then back up; each run
``settle + measure`` s from the last state of the one before, the first from the front
wheelset displaced by the flange clearance; hunting when the peak ``|y_f|`` over the last
``measure`` s is >= 1e-3 m and >= 0.99 times the peak over the ``measure`` s before), with
``scipy.integrate.solve_ivp`` (RK45, dense output at the grid ``t_k = k dt`` that the
criterion reads) on the right-hand side of the NumPy reference
(``bogie_rs.reference.hunting.rhs``). Nothing of the Rust core runs here.

    python benches/scipy_sweep.py            # prints the sweep of the default bogie
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

import bogie_rs as br
from bogie_rs.reference import hunting as ref_hunting

THRESHOLD, DECAY = 1e-3, 0.99
"""The hunting criterion: least peak |y_f| of the last window (m), least ratio to the
window before (-); those of bogie_rs.hunting."""
RTOL, ATOL = 1e-6, 1e-9
"""solve_ivp's tolerances (-, state units): with them the sweep of the default bogie finds
the same hunting flags at every speed, hence the same V_nl, as the Rust RK4 sweep at
dt = 1e-3 s (amplitudes 1.3e-5 relative apart, measured)."""


def _run(
    p: br.BogieParams,
    v: float,
    x0: np.ndarray,
    model: ref_hunting.HuntingModel,
    settle: float,
    measure: float,
    dt: float,
    rtol: float,
) -> tuple[dict[str, Any] | None, np.ndarray, int]:
    """One constant-speed run: its record (None if it left the model's range), the last
    state, and the right-hand-side evaluations."""
    window = math.floor(measure / dt * (1.0 + 1e-9))
    n = math.floor(settle / dt * (1.0 + 1e-9)) + window
    t_eval = np.arange(n + 1) * dt
    try:
        sol = solve_ivp(
            lambda _t, x: ref_hunting.rhs(p, v, x, model),
            (0.0, t_eval[-1]),
            x0,
            method="RK45",
            t_eval=t_eval,
            rtol=rtol,
            atol=ATOL,
        )
    except ref_hunting.ModelRangeError:
        return None, x0, 0
    if sol.status != 0:
        return None, x0, int(sol.nfev)
    y_f = np.abs(sol.y[0])
    amplitude, previous = float(y_f[-window:].max()), float(y_f[-2 * window : -window].max())
    record = {
        "speed": v,
        "amplitude": amplitude,
        "previous": previous,
        "hunting": amplitude >= THRESHOLD and amplitude >= DECAY * previous,
    }
    return record, sol.y[:, -1].copy(), int(sol.nfev)


def scipy_sweep(
    params: br.BogieParams,
    *,
    creep_law: str = "she",
    flange_width: float = 1e-4,
    v_high: float = 62.0,
    v_low: float = 50.0,
    step: float = 0.5,
    settle: float = 10.0,
    measure: float = 2.0,
    dt: float = 1e-3,
    rtol: float = RTOL,
) -> dict[str, Any]:
    """The down-and-up sweep of the nonlinear critical speed with SciPy's RK45.

    Parameters
    ----------
    params : BogieParams
        The bogie (with the flange).
    creep_law : {"linear", "she", "polach"}
        The creep law of the Kalker contact (exact Hertz, the paper's creepages).
    flange_width : float
        The smoothing width of the flange dead band, m.
    v_high, v_low, step : float
        The first speed, the lowest speed and the step of the sweep, m/s.
    settle, measure : float
        The settling time and the measuring window of each run, s.
    dt : float
        The output grid the criterion reads, s.
    rtol : float
        solve_ivp's relative tolerance.

    Returns
    -------
    dict
        ``speed`` (V_nl, m/s, NaN if none), ``up_speed`` (m/s, NaN if none), ``down`` and
        ``up`` (lists of run records: speed m/s, amplitude m, previous m, hunting),
        ``evaluations`` (right-hand sides), ``left_range`` (m/s, NaN if not).
    """
    model = ref_hunting.HuntingModel(
        contact="kalker", creep_law=creep_law, flange_width=flange_width
    )
    count = math.floor((v_high - v_low) / step * (1.0 + 1e-9)) + 1
    out: dict[str, Any] = {
        "speed": math.nan,
        "up_speed": math.nan,
        "down": [],
        "up": [],
        "evaluations": 0,
        "left_range": math.nan,
    }
    x = np.zeros(8)
    x[0] = params.flange_clearance if params.flange_clearance > 0.0 else 1e-3
    stopped = None
    for k in range(count):
        v = v_high - k * step
        record, x, nfev = _run(params, v, x, model, settle, measure, dt, rtol)
        out["evaluations"] += nfev
        if record is None:
            out["speed"], out["left_range"] = math.nan, v
            return out
        out["down"].append(record)
        if not record["hunting"]:
            stopped = k
            break
        out["speed"] = v
    if stopped is None or stopped == 0:  # hunting down to v_low, or not at v_high
        return out
    for k in range(stopped - 1, -1, -1):
        v = v_high - k * step
        record, x, nfev = _run(params, v, x, model, settle, measure, dt, rtol)
        out["evaluations"] += nfev
        if record is None:
            out["left_range"] = v
            return out
        out["up"].append(record)
        if record["hunting"]:
            out["up_speed"] = v
            break
    return out


def main() -> None:
    p = br.BogieParams(flange_stiffness=1.46e7)
    t0 = time.perf_counter()
    result = scipy_sweep(p)
    elapsed = time.perf_counter() - t0
    for direction in ("down", "up"):
        for r in result[direction]:
            amplitude = r["amplitude"] * 1e3
            print(f"  {direction:4s} {r['speed']:6.2f} m/s  {amplitude:7.3f} mm  {r['hunting']}")
    print(f"V_nl {result['speed']} m/s, up {result['up_speed']} m/s, {elapsed:.1f} s")


if __name__ == "__main__":
    main()
