"""Hunting as a periodic motion: periodic orbits, bifurcation diagrams and the nonlinear
critical speed.

With a saturating creep law (``creep_law="she"`` or ``"polach"``) or the flange
(``flange_stiffness > 0``) hunting is a limit cycle of eqs 1-4 at constant speed. The
functions here compute such cycles directly, by shooting on the RK4 flow (the monodromy
matrix from the variational equations, Floquet multipliers, stability), and follow them
in the speed by pseudo-arclength continuation from each Hopf point of the linearised
model (docs/nonlinear.md):

- :func:`periodic_orbit`: one orbit at one speed, from a guess or from a simulation;
- :func:`bifurcation_diagram`: the branches of orbits over a speed range, with their
  folds, period doublings, torus bifurcations and flange contacts;
- :func:`nonlinear_critical_speed`: the lowest speed at which a stable hunting motion
  exists beside the stable straight running, with the linear critical speed and the type
  of the Hopf bifurcation.

The defaults are the model in which hunting is bounded: Kalker's coefficients, SHE's
creep law and the exact dead band of the flange (``flange_width=0``; the flange needs
``flange_stiffness > 0`` in the parameters, e.g. 1.46e7 N/m).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _checks, _core
from ._hunting_args import (
    continuation_options,
    model_args,
    orbit_options,
    speed_range,
)
from .creep_law import CreepLaw
from .errors import TRIVIAL_LIMIT, NonFiniteError, TrivialMultiplierWarning
from .linear_stability import critical_speed
from .params import BogieParams
from .results.bifurcation import BifurcationDiagram, NonlinearCriticalSpeed, PeriodicOrbit
from .simulate import simulate

__all__ = [
    "METHODS",
    "bifurcation_diagram",
    "nonlinear_critical_speed",
    "periodic_orbit",
]

METHODS = ("continuation", "ramp", "sweep")
"""The methods of :func:`nonlinear_critical_speed`."""

_SETTLE_TIME = 10.0  # s, simulated to reach a hunting motion when no guess is given
_SETTLE_DT = 1e-3  # s
_HUNTING_FLOOR = 1e-4  # m: a peak |y_f| below this over the last seconds is no hunting


def _settle_start(p: BogieParams) -> np.ndarray:
    """Where a simulation that looks for the hunting attractor starts: the front wheelset
    displaced by the flange clearance (5 mm without one), everything else at rest."""
    x0 = np.zeros(8)
    x0[0] = p.flange_clearance if p.flange_clearance > 0.0 else 5e-3
    return x0


def _hunting_state(
    p: BogieParams,
    V: float,
    x0: np.ndarray,
    t_end: float,
    spec: _checks.ContactSpec,
    law: CreepLaw,
    width: float,
) -> tuple[np.ndarray, float] | None:
    """The last state of a simulation from ``x0`` and the period of its motion over the
    last 40 % (from the upward zero crossings of ``y_f``), or None if it does not hunt."""
    try:
        sim = simulate(
            p,
            V,
            t_end,
            _SETTLE_DT,
            x0=x0,
            method="rk4",
            contact=spec[0],
            hertz=spec[1],
            creepage=spec[2],
            creep_law=law,
            flange_width=width,
        )
    except NonFiniteError:
        return None
    t, y = sim.t, sim.y[0]
    tail = t >= 0.6 * t[-1]
    if np.max(np.abs(y[tail])) < _HUNTING_FLOOR:
        return None
    yt, tt = y[tail], t[tail]
    up = np.flatnonzero((yt[:-1] < 0.0) & (yt[1:] >= 0.0))
    if up.size < 2:
        return None
    # Linear interpolation of each crossing.
    cross = tt[up] - yt[up] * (tt[up + 1] - tt[up]) / (yt[up + 1] - yt[up])
    return np.array(sim.y[:, -1]), float(np.mean(np.diff(cross)))


def periodic_orbit(
    params: BogieParams,
    V: float,
    guess: Any = None,
    period: float | None = None,
    *,
    contact: str = "kalker",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "she",
    flange_width: float = 0.0,
    steps: int = 256,
    max_steps: int = 8192,
    local_tol: float = 1e-11,
    segments: int = 1,
    tol: float = 1e-10,
    max_iterations: int = 30,
) -> PeriodicOrbit:
    """The periodic (hunting) orbit of the nonlinear model at the constant speed ``V``.

    Solved by shooting (``segments`` > 1: multiple shooting) on the RK4 flow with Newton's
    method, the derivatives from the variational equations; the phase condition puts the
    orbit's start where ``y_f' = 0``. The orbit is solved on a uniform mesh of ``steps``
    steps, then again on a mesh adapted to it (at most ``max_steps`` steps, each aiming at
    the local error ``local_tol``; docs/nonlinear.md, "Discretisation"), and on halved
    steps (up to twice) where its trivial multiplier misses 1 by more than
    ``2.5e4 local_tol``.

    Parameters
    ----------
    params : BogieParams
        The bogie. Hunting is bounded only with a saturating ``creep_law`` or a flange
        (``flange_stiffness > 0``).
    V : float
        Speed, m/s (> 0).
    guess : array_like of 8 floats, optional
        A state on or near the hunting motion ``[y_f, y_r, psi_f, psi_r, y_f', y_r',
        psi_f', psi_r']`` (m, rad, m/s, rad/s). Default: the state after a 10 s simulation
        at ``V`` from ``y_f = flange_clearance`` (the attractor a bogie running at ``V``
        settles on; an unstable orbit needs a guess near it).
    period : float, optional
        The period about, s (> 0). Default: measured on a simulation from ``guess``.
    contact, hertz, creepage, creep_law, flange_width
        The model, as in :func:`bogie_rs.simulate` (``flange_width``: the smoothing width
        of the flange law, m; 0 is the exact dead band, whose kinks the integrator
        locates).
    steps, max_steps, local_tol, segments, tol, max_iterations
        The first mesh's steps per period (>= 16), the most steps of the adapted mesh, its
        local error per step (relative to the orbit's size), the shooting segments, the
        Newton tolerance (relative step) and the cap on Newton iterations.

    Returns
    -------
    PeriodicOrbit
        Period, start state, peak amplitudes, Floquet multipliers (the trivial one
        separately), stability.

    Raises
    ------
    ValueError
        Invalid input; no hunting motion found at ``V`` by simulation (give ``guess`` and
        ``period``); a linear creep law without a flange (no bounded hunting).
    ConvergenceError
        Newton's method did not converge (the message gives the speed and why).
    NonFiniteError
        The orbit left the model's range.

    Warns
    -----
    TrivialMultiplierWarning
        The trivial multiplier still misses 1 by more than 1e-6: the multipliers are
        uncertain to about that (Polach's law).
    """
    p, spec, law, width = model_args(params, contact, hertz, creepage, creep_law, flange_width)
    v = _checks.positive("V", V, "m/s")
    opts = orbit_options(steps, max_steps, local_tol, segments, tol, max_iterations)
    if guess is None:
        x0 = _settle_start(p)
        found = _hunting_state(p, v, x0, _SETTLE_TIME, spec, law, width)
        if found is None:
            raise ValueError(
                f"no hunting motion at V = {v!r} m/s: a {_SETTLE_TIME:g} s simulation from "
                f"y_f = {x0[0]!r} m does not hunt (peak |y_f| < {_HUNTING_FLOOR} m over its "
                "last 4 s); give guess= and period= for an unstable orbit"
            )
        state, estimate = found
    else:
        state = np.asarray(guess, dtype=np.float64)
        if state.shape != (8,):
            raise ValueError(
                f"guess has shape {state.shape}: it must be 8 values [y_f, y_r, psi_f, "
                "psi_r, y_f', y_r', psi_f', psi_r'] (m, rad, m/s, rad/s)"
            )
        if not np.all(np.isfinite(state)):
            raise ValueError("guess has a non-finite value: it must be 8 finite values")
        estimate = None
        if period is None:
            found = _hunting_state(p, v, state, 3.0, spec, law, width)
            if found is None:
                raise ValueError(
                    f"period is needed: a 3 s simulation from guess at V = {v!r} m/s shows "
                    "no periodic motion to measure it on"
                )
            estimate = found[1]
    if period is not None:
        estimate = _checks.positive("period", period, "s")
    assert estimate is not None  # measured above when not given
    d = _core.periodic_orbit(
        p.to_array(), spec, width, v, np.ascontiguousarray(state), float(estimate), opts
    )
    orbit = PeriodicOrbit.from_core(
        d,
        params=p,
        contact=spec[0],
        hertz=spec[1],
        creepage=spec[2],
        creep_law=law,
        flange_width=width,
    )
    _warn_of_misses(np.array([orbit.trivial_multiplier]), np.array([orbit.speed]))
    return orbit


def _warn_of_misses(trivial: np.ndarray, speed: np.ndarray) -> None:
    """Warns (:class:`TrivialMultiplierWarning`) where trivial multipliers miss 1 by more
    than ``TRIVIAL_LIMIT``, naming the largest miss and its speed."""
    miss = np.abs(np.asarray(trivial) - 1.0)
    bad = miss > TRIVIAL_LIMIT
    if np.any(bad):
        k = int(np.argmax(miss))
        warnings.warn(
            f"{int(np.sum(bad))} of {miss.size} orbits have a trivial multiplier more than "
            f"{TRIVIAL_LIMIT:g} from 1 (the largest miss {miss[k]:.2e}, at V = {speed[k]:.4f} "
            "m/s): their Floquet multipliers are uncertain to about that",
            TrivialMultiplierWarning,
            stacklevel=3,
        )


def bifurcation_diagram(
    params: BogieParams,
    v_range: tuple[float, float] | None = None,
    *,
    contact: str = "kalker",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "she",
    flange_width: float = 0.0,
    steps: int = 256,
    max_steps: int = 8192,
    local_tol: float = 1e-11,
    segments: int = 2,
    tol: float = 1e-10,
    max_iterations: int = 30,
    start_amplitude: float = 1e-6,
    ds: float = 0.05,
    ds_min: float = 1e-6,
    ds_max: float = 4.0,
    max_points: int = 400,
    max_lateral: float = 0.05,
    start_speeds: Sequence[float] = (),
) -> BifurcationDiagram:
    """The bifurcation diagram of hunting over a speed range: the branch of periodic
    orbits from each Hopf point of the linearised model, by pseudo-arclength continuation
    in the speed (and through the stable orbit a simulation settles on at each of
    ``start_speeds``).

    Each branch starts from three small orbits at its Hopf point (amplitudes
    ``start_amplitude`` x 1, 2, 4; their speeds extrapolate to the Hopf point and decide
    the type, sub- or supercritical) and is followed with a step control that keeps to the
    branch through every fold (docs/nonlinear.md, "Continuation"). A branch ends when its
    speed leaves ``v_range``, its lateral displacement passes ``max_lateral``, it returns
    to the straight running, or after ``max_points`` points.

    Parameters
    ----------
    params : BogieParams
        The bogie.
    v_range : (float, float), optional
        The speeds ``(v_min, v_max)``, m/s. Default ``(0.5, 1.5)`` times the linear
        critical speed.
    contact, hertz, creepage, creep_law, flange_width
        The model (see :func:`periodic_orbit`).
    steps, max_steps, local_tol, segments, tol, max_iterations
        The discretisation and the Newton solver of each orbit (see
        :func:`periodic_orbit`). ``segments`` is 2 by default here: the two halves of
        each orbit are integrated side by side on two threads (the results do not depend
        on the number of threads).
    start_amplitude : float
        ``y_f(0)`` of the first orbit of a branch, m.
    ds, ds_min, ds_max : float
        The first, smallest and largest step in the weighted norm (1 per mm of
        displacement, per m/s of speed; docs/nonlinear.md).
    max_points : int
        Cap on the points of a branch.
    max_lateral : float
        A branch ends where a wheelset's peak lateral displacement passes this, m.
    start_speeds : sequence of float
        Speeds (m/s) at which a 10 s simulation from ``y_f = flange_clearance`` finds a
        stable hunting motion; the branch through it is followed down and up in speed
        besides the branches from the Hopf points (a branch not connected to one, or a
        check of one; its Hopf type is ``""``).

    Returns
    -------
    BifurcationDiagram

    Raises
    ------
    ValueError
        Invalid input, or a linear creep law without a flange (no bounded hunting).
    ConvergenceError
        The continuation failed: the message names the step, the speed and the reason.

    Warns
    -----
    TrivialMultiplierWarning
        Orbits whose trivial multiplier misses 1 by more than 1e-6 (Polach's law).
    """
    p, spec, law, width = model_args(params, contact, hertz, creepage, creep_law, flange_width)
    lo, hi = speed_range(p, v_range, spec, law)
    opts = orbit_options(steps, max_steps, local_tol, segments, tol, max_iterations)
    seeds = []
    for i, v in enumerate(start_speeds):
        speed = _checks.positive(f"start_speeds[{i}]", v, "m/s")
        if not lo <= speed <= hi:
            raise ValueError(
                f"start_speeds[{i}] = {speed!r} is invalid: it must lie in v_range = "
                f"({lo!r}, {hi!r}) m/s"
            )
        x0 = _settle_start(p)
        found = _hunting_state(p, speed, x0, _SETTLE_TIME, spec, law, width)
        if found is None:
            raise ValueError(
                f"start_speeds[{i}] = {speed!r} is invalid: a {_SETTLE_TIME:g} s simulation "
                f"from y_f = {x0[0]!r} m does not hunt there"
            )
        state, period = found
        seeds.append((speed, [float(v) for v in state], period))
    d = _core.bifurcation_diagram(
        p.to_array(),
        spec,
        width,
        lo,
        hi,
        (opts, *continuation_options(start_amplitude, ds, ds_min, ds_max, max_points, max_lateral)),
        seeds,
    )
    diagram = BifurcationDiagram.from_core(
        d,
        params=p,
        contact=spec[0],
        hertz=spec[1],
        creepage=spec[2],
        creep_law=law,
        flange_width=width,
    )
    _warn_of_misses(diagram.trivial, diagram.speed)
    return diagram


def nonlinear_critical_speed(
    params: BogieParams,
    *,
    method: str = "continuation",
    v_range: tuple[float, float] | None = None,
    contact: str = "kalker",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "she",
    flange_width: float = 0.0,
    **options: Any,
) -> NonlinearCriticalSpeed:
    """The nonlinear critical speed: the lowest speed at which a stable hunting motion
    exists beside the stable straight running.

    For a subcritical Hopf bifurcation it is the speed of the fold where the unstable
    cycles from the Hopf point turn into the stable ones, below the linear critical speed;
    for a supercritical one, the linear critical speed itself (unless the branch folds
    back further on).

    Parameters
    ----------
    params : BogieParams
        The bogie.
    method : {"continuation", "ramp", "sweep"}
        ``"continuation"``: from the bifurcation diagram (exact to the solver's tolerance;
        the result's ``diagram`` holds it). ``"ramp"``: decelerating from the hunting
        attractor, the rate halved until the speed where hunting stops converges.
        ``"sweep"``: constant-speed runs stepping down, each from the last state, until
        hunting stops, and back up (the hysteresis loop). docs/nonlinear.md states how far
        the three agree.
    v_range : (float, float), optional
        The speeds searched, m/s. Default: ``(0.5, 1.5)`` times the linear critical speed
        for the continuation; the ramp and the sweep start at 1.05 V_cr and go down to
        0.5 V_cr.
    contact, hertz, creepage, creep_law, flange_width
        The model (see :func:`periodic_orbit`).
    **options
        Passed to :func:`bifurcation_diagram` (continuation) or to the ramp and sweep
        (their options in docs/nonlinear.md).

    Returns
    -------
    NonlinearCriticalSpeed
        ``speed`` (NaN if no stable hunting motion exists in the range), ``linear_speed``,
        ``hopf_type``, ``amplitude`` and ``frequency`` at ``speed``, ``method``.
    """
    m = _checks.choice("method", method, METHODS)
    p, spec, law, width = model_args(params, contact, hertz, creepage, creep_law, flange_width)
    if m == "continuation":
        diagram = bifurcation_diagram(
            p,
            speed_range(p, v_range, spec, law),
            contact=spec[0],
            hertz=spec[1],
            creepage=spec[2],
            creep_law=law,
            flange_width=width,
            **options,
        )
        found = diagram.nonlinear
        speed, amplitude, frequency = found if found is not None else (np.nan,) * 3
        linear_speed, hopf_type, details = diagram.linear_speed, diagram.hopf_type, {}
    else:
        from .hunting_methods import ramp_critical_speed, sweep_critical_speed

        run = ramp_critical_speed if m == "ramp" else sweep_critical_speed
        # Without a range each method starts from its own first speed (1.05 V_cr).
        out = run(
            p,
            v_range=None if v_range is None else speed_range(p, v_range, spec, law),
            contact=spec[0],
            hertz=spec[1],
            creepage=spec[2],
            creep_law=law,
            flange_width=width,
            **options,
        )
        speed, amplitude, frequency = out["speed"], out["amplitude"], out["frequency"]
        linear_speed = critical_speed(
            p, contact=spec[0], hertz=spec[1], creepage=spec[2], creep_law=law
        )
        # A time response does not tell the direction of the branch at the Hopf point.
        diagram, hopf_type, details = None, "", dict(out.get("details", {}))
    return NonlinearCriticalSpeed(
        speed=float(speed),
        linear_speed=float(linear_speed),
        hopf_type=hopf_type,
        amplitude=float(amplitude),
        frequency=float(frequency),
        method=m,
        diagram=diagram,
        details=details,
        params=p,
        contact=spec[0],
        hertz=spec[1],
        creepage=spec[2],
        creep_law=law,
        flange_width=width,
    )
