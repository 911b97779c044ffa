"""Argument checks shared by the functions of nonlinear hunting (periodic orbits,
bifurcation diagrams, the nonlinear critical speed and its sensitivities)."""

from __future__ import annotations

from typing import Any, cast

import numpy as np

from . import _checks
from .creep_law import CreepLaw
from .linear_stability import critical_speed
from .params import BogieParams


def count(name: str, value: object, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    v = int(value)
    if not low <= v <= high:
        raise ValueError(f"{name} = {v!r} is invalid: it must be an integer in {low}..={high}")
    return v


def orbit_options(
    steps: object,
    max_steps: object,
    local_tol: object,
    segments: object,
    tol: object,
    max_iterations: object,
) -> tuple[int, int, float, int, float, int]:
    seg = count("segments", segments, 1, 64)
    n = count("steps", steps, 16, 1 << 20)
    if n % seg:
        raise ValueError(f"steps = {n!r} is invalid: it must be a multiple of segments = {seg}")
    n_max = count("max_steps", max_steps, n, 1 << 20)
    lt = _checks.positive("local_tol", local_tol, "-")
    t = _checks.positive("tol", tol, "-")
    it = count("max_iterations", max_iterations, 1, 1000)
    return (n, n_max, lt, seg, t, it)


def model_args(
    params: object,
    contact: object,
    hertz: object,
    creepage: object,
    creep_law: object,
    flange_width: object,
) -> tuple[BogieParams, _checks.ContactSpec, CreepLaw, float]:
    p = _checks.params(params)
    spec = _checks.contact_spec(contact, hertz, creepage, creep_law)
    law = CreepLaw.of(creep_law)
    width = _checks.real("flange_width", flange_width, "m")
    if width < 0.0:
        raise ValueError(
            f"flange_width = {width!r} is invalid: it must be finite and >= 0 (m; 0 is the "
            "exact dead band)"
        )
    if law.name == "linear" and p.flange_stiffness == 0.0:
        raise ValueError(
            "creep_law = 'linear' with flange_stiffness = 0 has no bounded hunting: with "
            "linear creep forces and no flange nothing limits the amplitude; use a "
            "saturating creep law ('she', 'polach') or set flange_stiffness > 0 (N/m)"
        )
    return p, spec, law, width


def speed_range(
    p: BogieParams, v_range: object, spec: _checks.ContactSpec, law: CreepLaw
) -> tuple[float, float]:
    if v_range is None:
        v_cr = critical_speed(p, contact=spec[0], hertz=spec[1], creepage=spec[2], creep_law=law)
        if not (np.isfinite(v_cr) and v_cr > 0.0):
            raise ValueError(
                f"v_range is needed: the linearised model has no critical speed to centre "
                f"the default range (0.5, 1.5) V_cr on (V_cr = {v_cr!r} m/s)"
            )
        return 0.5 * v_cr, 1.5 * v_cr
    try:
        first, second = cast(Any, v_range)
    except (TypeError, ValueError):
        raise ValueError(
            f"v_range = {v_range!r} is invalid: it must be a pair (v_min, v_max) of speeds, m/s"
        ) from None
    lo = _checks.positive("v_range[0]", first, "m/s")
    hi = _checks.positive("v_range[1]", second, "m/s")
    if not lo < hi:
        raise ValueError(
            f"v_range = ({lo!r}, {hi!r}) is invalid: it must be an interval v_min < v_max (m/s)"
        )
    return lo, hi


def continuation_options(
    start_amplitude: object,
    ds: object,
    ds_min: object,
    ds_max: object,
    max_points: object,
    max_lateral: object,
) -> tuple[float, float, float, float, int, float]:
    """The checked options of a continuation, in the order the core takes them."""
    return (
        _checks.positive("start_amplitude", start_amplitude, "m"),
        _checks.positive("ds", ds, "-"),
        _checks.positive("ds_min", ds_min, "-"),
        _checks.positive("ds_max", ds_max, "-"),
        count("max_points", max_points, 4, 100_000),
        _checks.positive("max_lateral", max_lateral, "m"),
    )
