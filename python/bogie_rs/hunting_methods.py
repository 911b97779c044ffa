"""The nonlinear critical speed by brute force: a sweep of constant-speed runs, and ramps.

``V_nl`` is the lowest speed at which a stable hunting motion (a periodic orbit of the
nonlinear model, eqs 1-4 with a creep law and the flange) exists beside the stable
straight running. A time response sees attractors only, so both methods start on the
hunting motion (the front wheelset displaced by the flange clearance, settled at a speed
above the linear critical speed ``V_cr``) and lower the speed until the motion stops
hunting. Both integrate with the classical RK4 method at a fixed step ``dt`` in the Rust
core (:mod:`bogie_rs._core`, ``hunting_sweep`` and ``hunting_ramp``).

The hunting criterion of a constant-speed run of ``settle + measure`` s: the peak
``|y_f|`` over the last ``measure`` s is at least 1e-3 m and at least 0.99 times the peak
over the ``measure`` s before (not decaying).

- :func:`sweep_critical_speed`: constant-speed runs from ``v_high`` down by ``step``, each
  from the last state of the one before, until one stops hunting; ``V_nl`` is the lowest
  speed still hunting (resolution ``step``). Then up again by ``step`` until a run hunts
  (the hysteresis loop; its first hunting speed is in the details).
- :func:`ramp_critical_speed`: decelerations from the settled hunting at ``v_start`` at
  ``rate``, ``rate / 2``, ...; the speed of a run is that of the last sample with
  ``|y_f| >= 1e-3`` m followed by 2 s below it. The halvings end when two successive
  speeds agree within ``tol``. A deceleration lags behind the branch, so the speeds rise
  towards ``V_nl`` as the rate halves.

These are the building blocks of ``nonlinear_critical_speed(method="ramp" | "sweep")``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _checks, _core
from .creep_law import CreepLaw
from .linear_stability import critical_speed
from .params import BogieParams

__all__ = ["ramp_critical_speed", "sweep_critical_speed"]

DEFAULT_RATE = -5.0 / 3.6
"""The first deceleration of the ramp method, m/s^2 (5 km/h per second)."""

_HIGH, _LOW = 1.05, 0.5
"""The default first and lowest speeds of both methods, times the linear V_cr."""


def _setup(
    params: object,
    contact: object,
    hertz: object,
    creepage: object,
    creep_law: str | CreepLaw,
    flange_width: object,
    dt: object,
) -> tuple[BogieParams, _checks.ContactSpec, float, float, float]:
    """The checked parameters, contact, flange width (m), step (s) and the linear V_cr."""
    p = _checks.params(params)
    spec = _checks.contact_spec(contact, hertz, creepage, creep_law)
    width = _checks.real("flange_width", flange_width, "m")
    if width < 0.0:
        raise ValueError(f"flange_width = {width!r} is invalid: it must be finite and >= 0 (m)")
    step = _checks.positive("dt", dt, "s")
    v_cr = critical_speed(p, contact=spec[0], hertz=spec[1], creepage=spec[2], creep_law=creep_law)
    return p, spec, width, step, v_cr


def _default_speed(name: str, value: object, v_cr: float, factor: float) -> float:
    """``value`` checked (finite, > 0, m/s), or ``factor`` times ``V_cr`` if it is None."""
    if value is not None:
        return _checks.positive(name, value, "m/s")
    if not (math.isfinite(v_cr) and v_cr > 0.0):
        raise ValueError(
            f"{name} = None is invalid here: the linearised model has no critical speed "
            f"(V_cr = {v_cr!r}) to place it by; give {name} in m/s"
        )
    return factor * v_cr


def _speeds(
    v_range: object,
    high_name: str,
    high: float | None,
    low_name: str,
    low: float | None,
    v_cr: float,
) -> tuple[float, float]:
    """The first and the lowest speed (m/s): ``v_range = (low, high)`` if given (then
    ``high`` and ``low`` must be None), else ``high`` and ``low``, each defaulting to a
    multiple of ``V_cr``; checked finite, > 0 and ``low < high``."""
    if v_range is not None:
        if high is not None or low is not None:
            raise ValueError(
                f"v_range = {v_range!r} is invalid with {high_name} or {low_name}: give the "
                "speeds one way"
            )
        if not (isinstance(v_range, tuple | list) and len(v_range) == 2):
            raise ValueError(
                f"v_range = {v_range!r} is invalid: it must be a pair (v_min, v_max) of speeds "
                "(m/s)"
            )
        first = _checks.positive("v_range[1]", v_range[1], "m/s")
        last = _checks.positive("v_range[0]", v_range[0], "m/s")
        _below("v_range[0]", last, "v_range[1]", first)
        return first, last
    first = _default_speed(high_name, high, v_cr, _HIGH)
    last = _default_speed(low_name, low, v_cr, _LOW)
    _below(low_name, last, high_name, first)
    return first, last


def _below(name: str, low: float, high_name: str, high: float) -> None:
    if not low < high:
        raise ValueError(f"{name} = {low!r} is invalid: it must be < {high_name} = {high!r} (m/s)")


_RUN_KEYS = {
    "speeds": "speeds_m_s",
    "amplitudes": "amplitudes_m",
    "previous": "previous_m",
    "hunting": "hunting",
    "frequencies": "frequencies_hz",
}
"""The arrays of a sweep's runs in a core dict and their keys (with the unit) in details."""


def _runs(d: dict[str, Any], prefix: str) -> dict[str, np.ndarray]:
    """The arrays of the runs under ``prefix`` in a core dict, keyed with their units."""
    return {prefix + key: np.asarray(d[prefix + core]) for core, key in _RUN_KEYS.items()}


def sweep_critical_speed(
    params: BogieParams,
    *,
    contact: str = "kalker",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "she",
    flange_width: float = 0.0,
    v_range: tuple[float, float] | None = None,
    v_high: float | None = None,
    v_low: float | None = None,
    step: float = 0.5,
    settle: float = 10.0,
    measure: float = 2.0,
    dt: float = 1e-3,
) -> dict[str, Any]:
    """The nonlinear critical speed by a sweep of constant-speed runs, down then up.

    Parameters
    ----------
    params : BogieParams
        The bogie (with the flange: ``flange_stiffness``, ``flange_clearance``).
    contact, hertz, creepage, creep_law
        The contact (as :func:`bogie_rs.simulate`).
    flange_width : float
        The smoothing width of the flange dead band, m (0 = the exact dead band).
    v_range : (float, float), optional
        ``(v_low, v_high)``, m/s, in place of ``v_low`` and ``v_high``.
    v_high : float, optional
        The first speed, m/s; default 1.05 times the linear critical speed.
    v_low : float, optional
        The lowest speed of the down-sweep, m/s (< ``v_high``); default 0.5 ``V_cr``.
    step : float
        The speed step, m/s (> 0): the resolution of ``V_nl``.
    settle, measure : float
        Each run lasts ``settle + measure`` s; the criterion compares the peak ``|y_f|``
        over the last ``measure`` s with that over the ``measure`` s before (s, > 0,
        ``settle >= measure``).
    dt : float
        The RK4 step, s.

    Returns
    -------
    dict
        ``speed``: V_nl, m/s, the lowest speed hunting on the way down (NaN if none:
        not hunting at ``v_high``, or the state left the model's range, i.e. no bounded
        hunting branch); ``linear_speed``: V_cr, m/s; ``amplitude``: peak ``|y_f|`` of the
        run at V_nl, m; ``frequency``: of ``y_f`` there from its zero crossings, Hz;
        ``details`` (keys ending in their unit): the arrays ``down_speeds_m_s``,
        ``down_amplitudes_m`` (peak ``|y_f|`` of the last window), ``down_previous_m``
        (of the window before), ``down_hunting`` (bool), ``down_frequencies_hz``, one
        entry a run, and the same with ``up_``; ``up_speed_m_s`` (the first speed hunting
        again on the way up, NaN if none), ``runs``, ``reached_low`` (still hunting at the
        lowest speed: ``speed`` is an upper bound), ``left_range_m_s`` (NaN if the state
        stayed in the model's range), ``message`` (why it left, "" if not),
        ``interrupted``, ``step_m_s``, ``settle_s``, ``measure_s``, ``dt_s``,
        ``threshold_m``, ``decay``.

    Raises
    ------
    ValueError
        An argument out of range, naming it.
    """
    p, spec, width, h, v_cr = _setup(params, contact, hertz, creepage, creep_law, flange_width, dt)
    high, low = _speeds(v_range, "v_high", v_high, "v_low", v_low, v_cr)
    dv = _checks.positive("step", step, "m/s")
    t_settle = _checks.positive("settle", settle, "s")
    t_measure = _checks.positive("measure", measure, "s")
    if t_settle < t_measure:
        raise ValueError(
            f"settle = {t_settle!r} is invalid: it must be >= measure = {t_measure!r} (s)"
        )
    d = _core.hunting_sweep(p.to_array(), spec, width, high, low, dv, t_settle, t_measure, h)
    down = _runs(d, "down_")
    speed = float(d["speed"])
    speeds = down["down_speeds_m_s"]
    at = np.flatnonzero(speeds == speed) if math.isfinite(speed) else np.array([], int)
    amplitude = float(down["down_amplitudes_m"][at[-1]]) if at.size else math.nan
    frequency = float(down["down_frequencies_hz"][at[-1]]) if at.size else math.nan
    details = {
        **down,
        **_runs(d, "up_"),
        "up_speed_m_s": float(d["up_speed"]),
        "runs": int(d["runs"]),
        "reached_low": bool(d["reached_low"]),
        "left_range_m_s": float(d["left_range"]),
        "message": str(d["message"]),
        "interrupted": bool(d["interrupted"]),
        "step_m_s": dv,
        "settle_s": t_settle,
        "measure_s": t_measure,
        "dt_s": h,
        "threshold_m": float(d["threshold"]),
        "decay": float(d["decay"]),
    }
    return {
        "speed": speed,
        "linear_speed": v_cr,
        "amplitude": amplitude,
        "frequency": frequency,
        "details": details,
    }


def ramp_critical_speed(
    params: BogieParams,
    *,
    contact: str = "kalker",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "she",
    flange_width: float = 0.0,
    v_range: tuple[float, float] | None = None,
    v_start: float | None = None,
    v_end: float | None = None,
    rate: float = DEFAULT_RATE,
    tol: float = 0.1,
    max_halvings: int = 8,
    dt: float = 1e-3,
) -> dict[str, Any]:
    """The nonlinear critical speed by decelerations, the rate halved until they agree.

    Parameters
    ----------
    params : BogieParams
        The bogie (with the flange: ``flange_stiffness``, ``flange_clearance``).
    contact, hertz, creepage, creep_law
        The contact (as :func:`bogie_rs.simulate`).
    flange_width : float
        The smoothing width of the flange dead band, m (0 = the exact dead band).
    v_range : (float, float), optional
        ``(v_end, v_start)``, m/s, in place of ``v_end`` and ``v_start``.
    v_start : float, optional
        The speed of the hunting start (settled there for 12 s), m/s; default 1.05 times
        the linear critical speed.
    v_end : float, optional
        The speed the decelerations end at, m/s (< ``v_start``); default 0.5 ``V_cr``.
    rate : float
        The first deceleration, m/s^2 (< 0; default -5/3.6, 5 km/h per second).
    tol : float
        Two successive speeds within ``tol`` (m/s, > 0) end the halvings.
    max_halvings : int
        The most halvings of the rate (0 to 30).
    dt : float
        The RK4 step, s.

    Returns
    -------
    dict
        ``speed``: V_nl, m/s: Aitken's extrapolation to rate 0 of the speeds of the last
        three ramps (the ramps lag behind the branch, and their speeds converge from below
        by a near-constant ratio of differences), or the slowest ramp's where it is
        undefined (NaN without a bounded hunting start: not hunting at ``v_start``, or the
        state left the model's range); ``linear_speed``:
        V_cr, m/s; ``amplitude``: peak ``|y_f|`` over the last 2 s of hunting of that
        ramp, m; ``frequency``: of ``y_f`` there from its zero crossings, Hz; ``details``
        (keys ending in their unit): the arrays ``rates_m_s2``, ``speeds_m_s`` (NaN where
        the motion hunted down to ``v_end``), ``amplitudes_m``, ``frequencies_hz``,
        ``steps`` (RK4 steps), one entry a ramp; ``converged``, ``extrapolated_m_s``
        (Aitken's extrapolation of the last three speeds to rate 0, NaN if undefined),
        ``last_speed_m_s`` (the slowest ramp's), ``runs``, ``start_speed_m_s``,
        ``start_amplitude_m``, ``start_frequency_hz``,
        ``start_hunting`` (the settling run at ``v_start``), ``left_range_m_s`` (NaN if
        the state stayed in the model's range), ``message``, ``interrupted``, ``tol_m_s``,
        ``dt_s``, ``threshold_m``, ``window_s``.

    Raises
    ------
    ValueError
        An argument out of range, naming it.
    """
    p, spec, width, h, v_cr = _setup(params, contact, hertz, creepage, creep_law, flange_width, dt)
    start, end = _speeds(v_range, "v_start", v_start, "v_end", v_end, v_cr)
    a = _checks.real("rate", rate, "m/s^2")
    if a >= 0.0:
        raise ValueError(f"rate = {a!r} is invalid: it must be finite and < 0 (m/s^2)")
    eps = _checks.positive("tol", tol, "m/s")
    if isinstance(max_halvings, bool) or not isinstance(max_halvings, int | np.integer):
        raise TypeError(f"max_halvings must be an integer, got {max_halvings!r}")
    if not 0 <= int(max_halvings) <= 30:
        raise ValueError(f"max_halvings = {max_halvings!r} is invalid: it must be in 0..30")
    d = _core.hunting_ramp(p.to_array(), spec, width, start, end, a, eps, int(max_halvings), h)
    amplitudes, frequencies = np.asarray(d["amplitude"]), np.asarray(d["frequency"])
    found = math.isfinite(float(d["speed"])) and amplitudes.size > 0
    details = {
        "rates_m_s2": np.asarray(d["rates"]),
        "speeds_m_s": np.asarray(d["speeds"]),
        "amplitudes_m": amplitudes,
        "frequencies_hz": frequencies,
        "steps": np.asarray(d["steps"]),
        "converged": bool(d["converged"]),
        "extrapolated_m_s": float(d["extrapolated"]),
        "runs": int(d["runs"]),
        "start_speed_m_s": float(d["start_speed"]),
        "start_amplitude_m": float(d["start_amplitude"]),
        "start_frequency_hz": float(d["start_frequency"]),
        "start_hunting": bool(d["start_hunting"]),
        "left_range_m_s": float(d["left_range"]),
        "message": str(d["message"]),
        "interrupted": bool(d["interrupted"]),
        "tol_m_s": eps,
        "dt_s": h,
        "threshold_m": float(d["threshold"]),
        "window_s": float(d["window"]),
    }
    # The ramps' speeds rise towards V_nl as the rate halves, by a near-constant ratio of
    # differences: Aitken's extrapolation to rate 0 is the estimate where it exists.
    last = float(d["speed"])
    extrapolated = float(d["extrapolated"])
    details["last_speed_m_s"] = last
    return {
        "speed": extrapolated if math.isfinite(extrapolated) and math.isfinite(last) else last,
        "linear_speed": v_cr,
        "amplitude": float(amplitudes[-1]) if found else math.nan,
        "frequency": float(frequencies[-1]) if found else math.nan,
        "details": details,
    }
