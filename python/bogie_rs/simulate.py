"""Time responses: the linear model (eq 15) and the nonlinear Kalker model (section 4).

``simulate(p, V, t_end, dt)`` integrates the equations of motion on the output grid
``t_k = k dt``:

- ``contact="simplified"`` (default): the linear model ``d(eta)/dt = A(V) eta`` of eq 15;
- ``contact="kalker"``: eqs 1-4 with Kalker's creep forces on a Hertz ellipse evaluated
  per wheel at every right-hand side (rolling radii follow the state).

Methods: ``"rk4"``, the classical fixed-step fourth-order Runge-Kutta method (the paper's
integrator, step ``dt``); ``"dopri5"`` (alias ``"RK45"``), adaptive Dormand-Prince 5(4)
with ``rtol``/``atol`` and dense output at the grid points; ``"analytic"`` (linear model
only), the exact ``eta(t) = expm(A t) eta(0)`` (the paper's "analytical solution",
section 3), evaluated as repeated multiplication by ``expm(A dt)``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _checks, _core
from .model import STATE_NAMES, STATE_UNITS
from .params import BogieParams

__all__ = ["DEFAULT_X0", "METHODS", "ContactHistory", "Simulation", "simulate"]

METHODS = ("rk4", "dopri5", "analytic")
"""Integration methods ("analytic" only for the linear model; "RK45" is accepted for
"dopri5")."""
_ALIASES = {"RK45": "dopri5", "rk45": "dopri5"}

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
class ContactHistory:
    """Per-wheel contact data along a response, each array of shape (n, 4) for wheels
    1..4 (1, 4 front; 2, 3 rear; 1, 2 on one side)."""

    radius: np.ndarray
    """Rolling radius, m."""
    a: np.ndarray
    """Contact ellipse semi-axis in the rolling direction, m."""
    b: np.ndarray
    """Lateral semi-axis, m."""
    f11: np.ndarray
    """Longitudinal creep coefficient, N."""
    f22: np.ndarray
    """Lateral creep coefficient, N."""
    f23: np.ndarray
    """Lateral/spin creep coefficient, N m."""
    U: np.ndarray
    """Longitudinal creep force, N (sign convention of eqs 1-4)."""
    S: np.ndarray
    """Lateral creep force, N."""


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
    """"rk4", "dopri5" or "analytic"."""
    params: BogieParams = field(repr=False)
    """The bogie simulated."""
    contact: str = "simplified"
    """"simplified" (linear model) or "kalker" (nonlinear model)."""
    hertz: str = "exact"
    """Hertz coefficients of the Kalker contact."""
    stats: dict[str, int] | None = None
    """For "dopri5": accepted and rejected steps and right-hand-side evaluations."""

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

    def to_dict(self) -> dict[str, np.ndarray]:
        """Columns ``t`` and every state variable (SI units), as 1-D arrays."""
        out = {"t": self.t}
        out.update({name: self.y[:, i] for i, name in enumerate(STATE_NAMES)})
        return out

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the response: ``.csv`` (a header row ``t,y_f,...``, SI units) or ``.npz``
        (arrays ``t``, ``y`` and the metadata ``V``, ``method``, ``contact``, ``hertz``,
        ``params``)."""
        from pathlib import Path

        path = Path(path)
        if path.suffix == ".csv":
            data = np.column_stack([self.t, self.y])
            header = ",".join(("t", *STATE_NAMES))
            np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.17g")
        elif path.suffix == ".npz":
            np.savez(
                path,
                t=self.t,
                y=self.y,
                V=self.V,
                method=self.method,
                contact=self.contact,
                hertz=self.hertz,
                params=self.params.to_array(),
            )
        else:
            raise ValueError(f"unknown file type {path.suffix!r}: use .csv or .npz")

    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame`` indexed by ``t`` (s), one column per state (needs pandas)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_pandas() needs pandas: pip install pandas") from None
        d = self.to_dict()
        t = d.pop("t")
        return pd.DataFrame(d, index=pd.Index(t, name="t"))

    def to_xarray(self) -> Any:
        """An ``xarray.Dataset`` over ``t`` (s), one variable per state with its unit (needs
        xarray)."""
        try:
            import xarray as xr
        except ImportError:
            raise ImportError("to_xarray() needs xarray: pip install xarray") from None
        data = {
            name: ("t", self.y[:, i], {"units": unit})
            for i, (name, unit) in enumerate(zip(STATE_NAMES, STATE_UNITS, strict=True))
        }
        return xr.Dataset(
            data,
            coords={"t": ("t", self.t, {"units": "s"})},
            attrs={"V_m_s": self.V, "method": self.method, "contact": self.contact},
        )

    def contact_history(self) -> ContactHistory:
        """Contact ellipses and creep forces of the four wheels at every sample, from
        Kalker's theory (exact Hertz solution, or the fit if ``hertz="shabana"``).

        For a ``contact="kalker"`` simulation these are the forces that drove it; for a
        simplified one, the Kalker forces the same motion would meet.
        """
        data = _core.contact_history(
            self.params.to_array(), self.V, np.ascontiguousarray(self.y), self.hertz
        )
        return ContactHistory(**data)


def simulate(
    p: BogieParams,
    V: float,
    t_end: float,
    dt: float,
    x0: np.ndarray | None = None,
    method: str = "rk4",
    *,
    contact: str = "simplified",
    hertz: str = "exact",
    rtol: float = 1e-8,
    atol: float = 1e-12,
    max_steps: int = 10_000_000,
) -> Simulation:
    """Time response of the bogie at constant speed.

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
    method : {"rk4", "dopri5", "analytic"}
        Fixed-step classical Runge-Kutta (step ``dt``); adaptive Dormand-Prince 5(4)
        (``"RK45"`` is accepted too) reporting at ``t_k``; or the exact ``expm(A t) x0``
        (linear model only).
    contact : {"simplified", "kalker"}
        The linear model of eqs 7-10, or the nonlinear model of section 4 (Kalker's creep
        forces on a state-dependent Hertz ellipse).
    hertz : {"exact", "shabana"}
        Hertz coefficients for ``contact="kalker"``.
    rtol, atol : float
        Tolerances of ``"dopri5"`` (relative, and absolute in m, rad, m/s, rad/s).
    max_steps : int
        Cap on the steps of ``"dopri5"``.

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
        The response blew up: non-finite state, or (Kalker contact) a rolling radius or a
        yaw angle beyond what the model represents. Never a silent NaN.
    ConvergenceError
        ``"dopri5"`` reached ``max_steps``.
    """
    p = _checks.params(p)
    V = _checks.positive("V", V, "m/s")
    t_end = _checks.real("t_end", t_end, "s")
    if t_end < 0.0:
        raise ValueError(f"t_end = {t_end!r} is invalid: it must be >= 0 (s)")
    dt = _checks.positive("dt", dt, "s")
    if isinstance(method, str):
        method = _ALIASES.get(method, method)
    method = _checks.choice("method", method, METHODS)
    contact, hertz = _checks.contact_law(contact, hertz)
    if contact == "kalker" and method == "analytic":
        raise ValueError(
            'method = "analytic" is invalid with contact = "kalker": the analytical '
            'solution exists only for the linear model; use "rk4" or "dopri5"'
        )
    rtol = _checks.positive("rtol", rtol, "-")
    atol = _checks.positive("atol", atol, "state units")
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
        raise ValueError(f"max_steps = {max_steps!r} is invalid: it must be an integer >= 1")
    if x0 is None:
        state0 = DEFAULT_X0.copy()
    else:
        if np.iscomplexobj(x0):
            raise TypeError("x0 must be real (m, rad, m/s, rad/s), got a complex array")
        try:
            state0 = np.asarray(x0, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError(f"x0 must be 8 real numbers (m, rad, m/s, rad/s), got {x0!r}") from None
        if state0.shape != (8,):
            raise ValueError(
                f"x0 must have shape (8,) [y_f, y_r, psi_f, psi_r and their rates], "
                f"got shape {state0.shape}"
            )
        if not np.all(np.isfinite(state0)):
            raise ValueError(f"x0 = {state0.tolist()} is invalid: all entries must be finite")
    ratio = t_end / dt * (1.0 + 1e-9)
    limit = _memory_limit()
    if not math.isfinite(ratio) or (ratio + 1.0) * _BYTES_PER_SAMPLE > limit:
        samples = f"{math.floor(ratio) + 1}" if math.isfinite(ratio) else "more than 1e308"
        need = (ratio + 1.0) * _BYTES_PER_SAMPLE
        raise ValueError(
            f"t_end / dt = {t_end!r} / {dt!r} gives {samples} samples, which would "
            f"need {need / 2**30:.3g} GiB; the limit is {limit / 2**30:.3g} GiB "
            f"(increase dt or shorten t_end)"
        )
    n_steps = math.floor(ratio)
    y, (accepted, rejected, evaluations) = _core.simulate(
        p.to_array(),
        V,
        np.ascontiguousarray(state0),
        dt,
        n_steps,
        method,
        contact,
        hertz,
        rtol,
        atol,
        max_steps,
    )
    t = np.arange(n_steps + 1, dtype=np.float64) * dt
    stats = (
        {"accepted": accepted, "rejected": rejected, "evaluations": evaluations}
        if method == "dopri5"
        else None
    )
    return Simulation(
        t=t, y=y, V=V, method=method, params=p, contact=contact, hertz=hertz, stats=stats
    )
