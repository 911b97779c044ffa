"""Time responses of the linear model: the paper's RK4 and its analytical solution.

``simulate(p, V, t_end, dt)`` integrates ``d(eta)/dt = A(V) eta`` (eq 15) on the grid
``t_k = k dt``. ``method="rk4"`` is the classical fixed-step fourth-order Runge-Kutta
method (the paper's integrator); ``method="analytic"`` is the exact solution
``eta(t) = expm(A t) eta(0)`` (the paper's "analytical solution", section 3), evaluated
as repeated multiplication by ``expm(A dt)``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from . import _checks, _core
from .model import STATE_NAMES, STATE_UNITS
from .params import BogieParams

__all__ = ["DEFAULT_X0", "METHODS", "Simulation", "simulate"]

METHODS = ("rk4", "analytic")
"""Integration methods of the linear model."""

DEFAULT_X0: np.ndarray = np.array([1e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
"""Default initial state: the front wheelset displaced laterally by 1 mm, everything else
at rest (the paper does not give its initial conditions)."""
DEFAULT_X0.setflags(write=False)

_BYTES_PER_SAMPLE = 9 * 8  # 8 states + the time, float64


def _memory_limit() -> int:
    """Bytes one simulation may return: half the physical memory, and the core's cap."""
    try:
        phys = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        phys = 8 << 30
    return min(phys // 2, int(_core.MAX_SAMPLES) * _BYTES_PER_SAMPLE)


@dataclass(frozen=True)
class Simulation:
    """A time response: ``y[k]`` is the state at ``t[k]``."""

    t: np.ndarray
    """Times, s, shape (n,)."""
    y: np.ndarray
    """States, shape (n, 8), columns :data:`STATE_NAMES` in :data:`STATE_UNITS`."""
    V: float
    """Speed, m/s."""
    method: str
    """"rk4" or "analytic"."""
    params: BogieParams = field(repr=False)
    """The bogie simulated."""

    state_names: tuple[str, ...] = STATE_NAMES
    state_units: tuple[str, ...] = STATE_UNITS

    def __getitem__(self, name: str) -> np.ndarray:
        """One state variable over time by name, e.g. ``sim["psi_f"]``."""
        try:
            return self.y[:, STATE_NAMES.index(name)]
        except ValueError:
            raise KeyError(f"unknown state {name!r}; known: {', '.join(STATE_NAMES)}") from None

    def __len__(self) -> int:
        return len(self.t)


def simulate(
    p: BogieParams,
    V: float,
    t_end: float,
    dt: float,
    x0: np.ndarray | None = None,
    method: str = "rk4",
) -> Simulation:
    """Time response of the linear (simplified-contact) model at constant speed.

    Parameters
    ----------
    p : BogieParams
        The bogie.
    V : float
        Speed, m/s (> 0).
    t_end : float
        End time, s (>= 0). The grid is ``t_k = k dt`` for ``k = 0..N`` with
        ``N = floor(t_end / dt)`` (a relative slack of 1e-9 absorbs rounding, so
        ``t_end=10, dt=1e-4`` gives exactly 100 001 samples).
    dt : float
        Time step (and output spacing), s (> 0).
    x0 : array_like of 8 floats, optional
        Initial state ``[y_f, y_r, psi_f, psi_r, y_f', y_r', psi_f', psi_r']``
        (m, rad, m/s, rad/s). Default :data:`DEFAULT_X0` (front wheelset 1 mm aside).
    method : {"rk4", "analytic"}
        Fixed-step classical Runge-Kutta, or the exact ``expm(A t) x0``.

    Returns
    -------
    Simulation
        With ``t`` (n,) and ``y`` (n, 8).

    Raises
    ------
    ValueError
        Invalid speed, time span, step, initial state or method; or an output that would
        not fit in memory (the message gives the size needed).
    NonFiniteError
        The response overflowed (an unstable case run for too long).
    """
    p = _checks.params(p)
    V = _checks.positive("V", V, "m/s")
    t_end = _checks.real("t_end", t_end, "s")
    if t_end < 0.0:
        raise ValueError(f"t_end = {t_end!r} is invalid: it must be >= 0 (s)")
    dt = _checks.positive("dt", dt, "s")
    if not isinstance(method, str) or method not in METHODS:
        raise ValueError(f"method = {method!r} is invalid: it must be one of {', '.join(METHODS)}")
    if x0 is None:
        state0 = DEFAULT_X0.copy()
    else:
        state0 = np.asarray(x0, dtype=np.float64)
        if state0.shape != (8,):
            raise ValueError(
                f"x0 must have shape (8,) [y_f, y_r, psi_f, psi_r and their rates], "
                f"got shape {state0.shape}"
            )
        if not np.all(np.isfinite(state0)):
            raise ValueError(f"x0 = {state0.tolist()} is invalid: all entries must be finite")
    n_steps_f = math.floor(t_end / dt * (1.0 + 1e-9))
    need = (n_steps_f + 1) * _BYTES_PER_SAMPLE
    limit = _memory_limit()
    if need > limit:
        raise ValueError(
            f"t_end / dt = {t_end!r} / {dt!r} gives {n_steps_f + 1} samples, which would need "
            f"{need / 2**30:.3g} GiB; the limit is {limit / 2**30:.3g} GiB "
            f"(increase dt or shorten t_end)"
        )
    n_steps = int(n_steps_f)
    y = _core.simulate_linear(p.to_array(), V, np.ascontiguousarray(state0), dt, n_steps, method)
    t = np.arange(n_steps + 1, dtype=np.float64) * dt
    return Simulation(t=t, y=y, V=V, method=method, params=p)
