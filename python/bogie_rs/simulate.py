"""Time responses: the linear model (eq 15) and the nonlinear models (section 4).

``simulate(params, V, t_end, dt)`` integrates the equations of motion on the output grid
``t_k = k dt``:

- the linear model ``d(eta)/dt = A(V) eta`` of eq 15: the simplified contact (default),
  the linear creep law, no flange (``flange_stiffness = 0``) and a constant speed;
- otherwise eqs 1-4 with the creep forces evaluated per wheel at every right-hand side:
  Kalker's coefficients on the Hertz ellipse of the current position
  (``contact="kalker"``: rolling radii follow the state) or the constants of eq 6,
  saturated by a creep law (``creep_law="she"``, ``"polach"``), with the flange force of
  each wheelset beyond its clearance, at a speed that may follow a ramp or a schedule.

Methods: ``"rk4"``, the classical fixed-step fourth-order Runge-Kutta method (the paper's
integrator, step ``dt``); ``"dopri5"`` (alias ``"RK45"``), adaptive Dormand-Prince 5(4)
with ``rtol``/``atol`` and dense output at the grid points; ``"analytic"`` (linear model
only), the exact ``eta(t) = expm(A t) eta(0)`` (the paper's "analytical solution",
section 3), evaluated as repeated multiplication by ``expm(A dt)``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _checks, _core
from .creep_law import CreepLaw
from .errors import FlangeClearanceWarning, NonFiniteError
from .params import BogieParams
from .results.simulation import (
    METHODS,
    STATS_KEYS,
    STATUS_REACHED_END,
    ContactHistory,
    Simulation,
)

__all__ = [
    "DEFAULT_X0",
    "METHODS",
    "ContactHistory",
    "Simulation",
    "contact_history",
    "simulate",
]

SpeedInput = float | tuple[float, float, float] | Sequence[float] | np.ndarray
"""What ``simulate`` takes for ``V``: a constant speed (m/s), a ramp ``(v_start, v_end,
rate)`` (m/s, m/s, m/s^2) or the speeds at the grid points (m/s)."""

METHOD_ALIASES = {"RK45": "dopri5", "rk45": "dopri5"}
"""Other names accepted for a method: scipy's ``"RK45"`` (and ``"rk45"``) is ``"dopri5"``."""

DEFAULT_X0: np.ndarray = np.array([1e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
"""Default initial state: the front wheelset displaced laterally by 1 mm, everything else
at rest (the paper does not give its initial conditions)."""
DEFAULT_X0.setflags(write=False)

_BYTES_PER_SAMPLE = 10 * 8  # 8 states, the time and the speed, float64


def _memory_limit() -> int:
    """Bytes one simulation may return: :func:`_checks.memory_limit` (half the physical
    memory), and the core's cap of ``_core.MAX_SAMPLES`` samples."""
    return min(_checks.memory_limit(), int(_core.MAX_SAMPLES) * _BYTES_PER_SAMPLE)


def _speed_kind(V: object) -> tuple[str, np.ndarray]:
    """``V`` checked as far as it can be without the grid: ``("constant", [V])``,
    ``("ramp", [v_start, v_end, rate])`` or ``("samples", speeds)`` (length unchecked)."""
    if isinstance(V, tuple):
        if len(V) != 3:
            raise ValueError(
                f"V = {V!r} is invalid: a ramp is a tuple (v_start, v_end, rate) of 3 numbers "
                "(m/s, m/s, m/s^2); give a list or an array for the speeds at the grid points"
            )
        start = _checks.positive("v_start", V[0], "m/s")
        end = _checks.positive("v_end", V[1], "m/s")
        rate = _checks.real("rate", V[2], "m/s^2")
        if rate == 0.0:
            raise ValueError(
                f"rate = {rate!r} is invalid: the ramp V = (v_start, v_end, rate) needs a rate "
                "!= 0 (m/s^2); give a float V for a constant speed"
            )
        if start != end and (end - start) * rate < 0.0:
            need = "> 0 (accelerating)" if end > start else "< 0 (braking)"
            raise ValueError(
                f"rate = {rate!r} is invalid: from v_start = {start!r} to v_end = {end!r} m/s "
                f"it must be {need}, m/s^2"
            )
        return "ramp", np.array([start, end, rate], dtype=np.float64)
    try:
        scalar = np.ndim(V) == 0  # type: ignore[arg-type]
    except ValueError:  # a ragged list: refused as an array below
        scalar = False
    if scalar:
        return "constant", np.array([_checks.positive("V", V, "m/s")])
    return "samples", _checks.speed_array(V, "V")


def _refuse_analytic(contact: str, law: CreepLaw, p: BogieParams, kind: str) -> None:
    """``method="analytic"`` exists only for the linear model at a constant speed."""
    if contact != "simplified":
        why = f'contact = "{contact}"'
    elif law.name != "linear":
        why = f'creep_law = "{law.name}"'
    elif p.flange_stiffness != 0.0:
        why = f"flange_stiffness = {p.flange_stiffness!r} (a flange)"
    elif kind != "constant":
        why = "a speed that varies (V a ramp or an array)"
    else:
        return
    raise ValueError(
        f'method = "analytic" is invalid with {why}: the analytical solution exists only '
        "for the linear model (simplified contact, linear creep law, no flange, constant "
        'speed); use "rk4" or "dopri5"'
    )


def _warn_past_clearance(sim: Simulation) -> None:
    """:class:`FlangeClearanceWarning` once if a response without a flange has a wheelset
    beyond the flange clearance: the first wheelset and time, and the other's if it passes
    too."""
    clearance = sim.params.flange_clearance
    passed = sim.clearance_passes()
    if not passed:
        return
    t, wheelset, name, y = passed[0]
    also = ""
    if len(passed) > 1:
        also = f"; the {passed[1][1]} wheelset at t = {passed[1][0]:.6g} s"
    warnings.warn(
        f"the {wheelset} wheelset passes the flange clearance {clearance:.6g} m at t = "
        f"{t:.6g} s ({name} = {y:.6g} m{also}), and the model has no flange "
        "(flange_stiffness = 0): set flange_stiffness, e.g. 1.46e7 N/m, for the flange contact",
        FlangeClearanceWarning,
        stacklevel=3,
    )


def simulate(
    params: BogieParams,
    V: SpeedInput,
    t_end: float,
    dt: float,
    *,
    x0: np.ndarray | None = None,
    method: str = "rk4",
    contact: str = "simplified",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "linear",
    flange_width: float = 0.0,
    rtol: float = 1e-8,
    atol: float = 1e-12,
    max_steps: int = 10_000_000,
) -> Simulation:
    """Time response of the bogie, at a constant speed or one that follows a ramp or a
    schedule.

    The speed and the time grid are positional; every option is keyword-only. The linear
    model of eq 15 (simplified contact, linear creep law, ``flange_stiffness = 0``,
    constant speed) integrates ``A(V) eta``; everything else integrates eqs 1-4 with the
    creep forces of each wheel through the creep law, the flange force of each wheelset
    (eqs 1 and 2: ``m y'' = ... - F(y)``, :func:`bogie_rs.flange_force`) and the speed
    ``V(t)`` in every ``1/V`` term; the equations and the integrators' handling of the
    flange are in docs/model.md, "The nonlinear model in the time domain".

    Ctrl-C stops a run within about 0.1 s: the core checks for a signal between chunks of
    steps and raises :class:`KeyboardInterrupt` (or the exception that another signal's
    handler raised) without a partial result; a run that is not stopped is not changed.

    Parameters
    ----------
    params : BogieParams
        The bogie (or a dict of overrides to the defaults). ``friction`` (Coulomb mu)
        saturates the creep laws; ``flange_clearance`` and ``flange_stiffness`` (0: no
        flange) make the flange law.
    V : float, tuple of 3 floats, or array_like
        The speed: a float, m/s (> 0), constant; a tuple ``(v_start, v_end, rate)`` (m/s,
        m/s, m/s^2), the ramp ``V(t) = v_start + rate t`` until it reaches ``v_end``, then
        held at ``v_end`` (``rate`` != 0, of the sign that leads from ``v_start`` to
        ``v_end``; both speeds > 0); or a list or array of the ``n`` speeds at the grid
        points ``t_k`` (each > 0, m/s; linear in t between them).
    t_end : float
        End time, s (>= 0). The grid is ``t_k = k dt`` for ``k = 0..N`` with
        ``N = floor(t_end / dt)`` (a relative slack of 1e-9 absorbs rounding, so
        ``t_end=10, dt=1e-4`` gives exactly 100 001 samples, ``n = N + 1``).
    dt : float
        Time step (and output spacing), s (> 0).
    x0 : array_like of 8 floats, optional
        Initial state ``[y_f, y_r, psi_f, psi_r, y_f', y_r', psi_f', psi_r']``
        (m, rad, m/s, rad/s). Default :data:`DEFAULT_X0` (front wheelset 1 mm aside).
    method : {"rk4", "dopri5", "analytic"}
        Fixed-step classical Runge-Kutta (step ``dt``; in the nonlinear model the
        piecewise laws are evaluated at each stage); adaptive Dormand-Prince 5(4)
        (``"RK45"`` is accepted too) reporting at ``t_k``, whose steps end on every
        crossing of a flange clearance when ``flange_width = 0``; or the exact
        ``expm(A t) x0`` (the constant-speed linear model only).
    contact : {"simplified", "kalker"}
        The creep coefficients: the constants of eq 6, or Kalker's on the Hertz ellipse
        of the current position (section 4; rolling radii follow the state).
    hertz : {"exact", "shabana"}
        Hertz coefficients for ``contact="kalker"``.
    creepage : {"paper", "classical"}
        The reading of the creepages of eq 5 (docs/model.md, "Two readings of the
        creepages").
    creep_law : {"linear", "she", "polach"} or CreepLaw
        The creep-force law of each wheel: the linear forces (the paper's) or a law that
        saturates them at ``friction`` times the wheel load.
    flange_width : float
        Smoothing width of the flange law, m (>= 0; 0: the exact dead band).
    rtol, atol : float
        Tolerances of ``"dopri5"`` (relative, and absolute in m, rad, m/s, rad/s).
    max_steps : int
        Cap on the steps of ``"dopri5"``.

    Returns
    -------
    Simulation
        With ``t`` (n,), ``y`` (8, n): one row per state, as ``solve_ivp``'s ``y``
        (``sim["y_f"]`` is ``sim.y[0]``), and ``speed`` (n,), m/s.

    Warns
    -----
    FlangeClearanceWarning
        A response without a flange (``flange_stiffness = 0``) in which ``|y_f|`` or
        ``|y_r|`` passes ``flange_clearance``: once per call, naming the wheelset, the
        time and the clearance (not for a run that raises :class:`NonFiniteError`, whose
        message says why it stopped).

    Raises
    ------
    ValueError
        Invalid speed (or ramp, or schedule), time span, step, initial state, method,
        contact, creepage, creep law or flange width; or an output that would not fit in
        memory (the message gives the size needed).
    NonFiniteError
        The response left the model's range: a non-finite state, or (Kalker contact) a
        rolling radius <= 0, or a yaw beyond pi/4 (the small-angle model). Never a silent
        NaN. Its ``partial`` is the :class:`Simulation` up to the last good sample
        (``status`` -1, ``message`` why) and its ``time`` the time of that sample, s.
    ConvergenceError
        ``"dopri5"`` reached ``max_steps``.
    KeyboardInterrupt
        Ctrl-C (SIGINT) during the run.
    """
    p = _checks.params(params)
    kind, speed_values = _speed_kind(V)
    t_end = _checks.real("t_end", t_end, "s")
    if t_end < 0.0:
        raise ValueError(f"t_end = {t_end!r} is invalid: it must be >= 0 (s)")
    dt = _checks.positive("dt", dt, "s")
    if isinstance(method, str):
        method = METHOD_ALIASES.get(method, method)
    method = _checks.choice("method", method, METHODS)
    spec = _checks.contact_spec(contact, hertz, creepage, creep_law)
    law = CreepLaw.of(creep_law)
    width = _checks.real("flange_width", flange_width, "m")
    if width < 0.0:
        raise ValueError(
            f"flange_width = {width!r} is invalid: it must be finite and >= 0 (m; 0 is the "
            "exact dead band)"
        )
    if method == "analytic":
        _refuse_analytic(spec[0], law, p, kind)
    rtol = _checks.positive("rtol", rtol, "-")
    atol = _checks.positive("atol", atol, "state units")
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
        raise ValueError(f"max_steps = {max_steps!r} is invalid: it must be an integer >= 1")
    state0 = _initial_state(x0)
    n_steps = _steps(t_end, dt)
    if kind == "samples" and speed_values.size != n_steps + 1:
        raise ValueError(
            f"V has {speed_values.size} speeds, but the grid t_k = k dt of t_end = {t_end!r} s, "
            f"dt = {dt!r} s has n = {n_steps + 1} points: give one speed per point (m/s)"
        )
    rows, speeds, counts, status, message = _core.simulate(
        p.to_array(),
        kind,
        np.ascontiguousarray(speed_values),
        np.ascontiguousarray(state0),
        dt,
        n_steps,
        method,
        spec,
        width,
        rtol,
        atol,
        max_steps,
    )
    t = np.arange(rows.shape[0], dtype=np.float64) * dt
    stats = dict(zip(STATS_KEYS, counts, strict=True)) if method == "dopri5" else None
    # The core returns one row per sample; Simulation.y is its transpose, a view (no copy):
    # one row per state, in Fortran order.
    sim = Simulation(
        t=t,
        y=rows.T,
        V=float(speed_values[0]) if kind == "constant" else None,
        method=method,
        params=p,
        contact=spec[0],
        hertz=spec[1],
        stats=stats,
        creepage=spec[2],
        creep_law=law,
        flange_width=width,
        speed=speeds,
        status=int(status),
        message=str(message),
    )
    if sim.status != STATUS_REACHED_END:
        exc = NonFiniteError(sim.message)
        exc.partial = sim
        exc.time = float(t[-1]) if t.size else None
        raise exc
    if p.flange_stiffness == 0.0:
        _warn_past_clearance(sim)
    return sim


def _initial_state(x0: Any) -> np.ndarray:
    """The checked initial state: :data:`DEFAULT_X0` or 8 finite real numbers."""
    if x0 is None:
        return DEFAULT_X0.copy()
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
    return state0


def _steps(t_end: float, dt: float) -> int:
    """``N = floor(t_end / dt)`` (with a relative slack of 1e-9), refused where the
    output would not fit in memory."""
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
    return math.floor(ratio)


def contact_history(sim: Simulation) -> ContactHistory:
    """Contact ellipses, creep forces and flange forces at every sample of a response.

    For a ``contact="kalker"`` simulation the creep forces are the ones that drove it
    (its creep law and creepage reading included); for a simplified one, Kalker's
    ellipses and forces (exact Hertz solution, or the fit if ``sim.hertz == "shabana"``)
    that the same motion would meet, through the run's creep law and creepage reading.
    Each sample is taken at its own speed ``sim.speed[k]``.

    Parameters
    ----------
    sim : Simulation
        A response from :func:`simulate` or :meth:`Simulation.load` (or the ``partial``
        of a :class:`NonFiniteError`).

    Returns
    -------
    ContactHistory
        Arrays of shape (n, 4), wheels 1..4, and the flange force of each wheelset
        (n, 2), N.
    """
    if not isinstance(sim, Simulation):
        raise TypeError(f"sim must be a Simulation, got {type(sim).__name__}")
    spec = _checks.contact_spec(sim.contact, sim.hertz, sim.creepage, sim.creep_law)
    data = _core.contact_history(
        sim.params.to_array(),
        np.ascontiguousarray(sim.speed, dtype=np.float64),
        np.ascontiguousarray(sim.y.T),
        spec,
        float(sim.flange_width),
    )
    return ContactHistory(**data)
