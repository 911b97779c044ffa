"""A hand-made bifurcation diagram in the layout of the core's dictionary, for the tests of
the nonlinear-hunting results and the ``nonlinear`` command (which do not need the core's
continuation).

Two branches. Branch 0 leaves a Hopf point and is S-shaped: its speed rises (stable
orbits), turns back at a fold and falls (unstable ones), then turns again at a second fold
and rises (stable ones). Branch 1, started from a simulation, is stable until a period
doubling and unstable after it. The numbers are not short decimals, so a file that kept
fewer digits would not read them back bitwise.
"""

from __future__ import annotations

from typing import Any

import numpy as np

#: The speeds of branch 0 (m/s): rising, falling, rising; then those of branch 1.
SPEEDS = (
    np.array(
        [
            *(60.0, 61.5, 63.0, 64.0, 64.5),
            *(64.3, 60.0, 55.0, 50.0, 46.0),
            *(46.5, 50.0, 60.0, 70.0, 80.0),
            *(70.0, 75.0, 80.0, 85.0, 90.0),
        ]
    )
    + np.arange(20) / 7.0e3
)
#: Stability of each orbit.
STABLE = np.array([True] * 5 + [False] * 5 + [True] * 5 + [True, True, False, False, False])
#: The branch of each orbit.
BRANCH = np.array([0] * 15 + [1] * 5, dtype=np.int64)
#: The special points: (kind, speed, row, amplitude, branch).
SPECIAL = [
    ("hopf", 60.0, 0, 0.0, 0),
    ("fold", 64.55 + 1.0 / 3.0e3, 4, 2.1e-3 + 1e-7 / 3.0, 0),
    ("fold", 45.8 + 1.0 / 7.0e3, 10, 6.8e-3 + 1e-7 / 7.0, 0),
    ("flange_contact", 52.0 + 1.0 / 9.0e3, 12, 9.1e-3, 0),
    ("period_doubling", 77.5 + 1.0 / 11.0e3, 17, 1.2e-2, 1),
]
#: The linear critical speed, m/s (the Hopf point of branch 0).
LINEAR_SPEED = 60.0


def diagram_dict(with_newton: bool = False) -> dict[str, Any]:
    """The core's dictionary of the diagram (``with_newton``: also the per-orbit Newton
    iterations and residuals)."""
    rng = np.random.default_rng(20261220)
    n = SPEEDS.size
    pieces = [(0.0, 2.0e-3), (2.2e-3, 6.6e-3), (7e-3, 9.5e-3), (1.0e-2, 1.4e-2)]
    y_f = np.concatenate([np.linspace(a, b, 5) for a, b in pieces]) + rng.uniform(0.0, 1e-6, n)
    amplitude = np.column_stack([y_f, 0.8 * y_f, 0.31 * y_f, 0.27 * y_f])
    state0 = rng.normal(0.0, 1e-3, (n, 8))
    state0[:, 0] = y_f
    state0[:, 4] = 0.0  # the section: y_f' = 0 at t = 0
    lead = np.where(STABLE, 0.9, 1.2) + rng.uniform(-0.05, 0.05, n)
    rest = rng.uniform(0.01, 0.5, (n, 6))
    moduli = np.column_stack([lead, np.sort(rest, axis=1)[:, ::-1]])
    phases = rng.uniform(-np.pi, np.pi, (n, 7))
    d: dict[str, Any] = {
        "speed": SPEEDS.copy(),
        "period": 1.0 / (3.0 + SPEEDS / 40.0 + rng.uniform(0.0, 1e-3, n)),
        "state0": state0,
        "amplitude": amplitude,
        "multipliers": moduli * np.exp(1j * phases),
        "trivial": 1.0 + rng.normal(0.0, 1e-9, n) + 1j * rng.normal(0.0, 1e-9, n),
        "stable": STABLE.copy(),
        "branch": BRANCH.copy(),
        "steps": 400,
        "special": list(SPECIAL),
        "hopf_speeds": np.array([LINEAR_SPEED, 119.2215 + 1.0 / 3.0]),
        "linear_speed": LINEAR_SPEED,
        "hopf_type": ["supercritical", ""],
        "v_range": (40.0 + 1.0 / 3.0, 90.0 + 1.0 / 7.0),
    }
    if with_newton:
        d["iterations"] = rng.integers(2, 9, n).astype(np.int64)
        d["residual"] = rng.uniform(1e-13, 1e-10, n)
    return d


def orbit_dict() -> dict[str, Any]:
    """The core's dictionary of one orbit (row 12 of the diagram, with Newton's data)."""
    d = diagram_dict()
    k = 12
    return {
        "speed": float(d["speed"][k]),
        "period": float(d["period"][k]),
        "state0": d["state0"][k],
        "amplitude": d["amplitude"][k],
        "multipliers": d["multipliers"][k],
        "trivial": complex(d["trivial"][k]),
        "stable": bool(d["stable"][k]),
        "steps": d["steps"],
        "iterations": 5,
        "residual": 3.0e-12 + 1e-14 / 3.0,
    }
