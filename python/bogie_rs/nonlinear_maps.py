"""Nonlinear stability maps: the nonlinear critical speed over two parameters.

:func:`nonlinear_stability_map` is what ``stability_map(..., kind="nonlinear")`` runs: at
every grid point the linear critical speed V_cr (the linear map's, bitwise), then the
bifurcation diagram of hunting over ``(v_factors[0] V_cr, v_factors[1] V_cr)`` by
pseudo-arclength continuation from the Hopf point (:func:`bogie_rs.bifurcation_diagram`)
and from it the nonlinear critical speed V_nl, the lowest speed of a stable hunting
motion (:func:`bogie_rs.nonlinear_critical_speed`). The points run in Rust on worker
threads with the GIL released, each point alone, so the map is bitwise the same for any
thread count; Ctrl-C stops it while the workers compute. A point whose continuation fails
is marked ``"failed"`` (NaN V_nl) and the map goes on.

The result is :class:`~bogie_rs.NonlinearStabilityMap`
(in :mod:`bogie_rs.results.nonlinear_map`).
"""

from __future__ import annotations

import math
import numbers
from typing import Any, cast

import numpy as np

from . import _checks, _core
from .creep_law import CreepLaw
from .params import BogieParams
from .results.nonlinear_map import HOPF_TYPES, NonlinearStabilityMap

__all__ = ["MAP_CONTINUATION", "NO_BOUNDED_HUNTING", "nonlinear_stability_map"]

MAP_CONTINUATION: dict[str, Any] = {
    "steps": 32,
    "max_steps": 512,
    "local_tol": 1e-6,
    "segments": 1,
    "tol": 1e-7,
    "max_iterations": 30,
    "start_amplitude": 1e-6,
    "ds": 0.05,
    "ds_min": 1e-6,
    "ds_max": 4.0,
    "max_points": 400,
    "max_lateral": 0.05,
}
"""The continuation options of a nonlinear map: coarser orbits than those of
:func:`bogie_rs.bifurcation_diagram` (32 first steps a period instead of 256, at most 512
on the adapted mesh instead of 8192, local error 1e-6 instead of 1e-11, Newton tolerance
1e-7 instead of 1e-10; the continuation's own options are the diagram's), over ten times
faster. On the default bogie with Kalker's contact and SHE's law they moved V_nl by at
most 4.2e-4 m/s from the diagram's defaults at the ten points measured (k_y 5e4 to 1e6
N/m, friction 0.15 to 0.4, sub- and supercritical)."""

NO_BOUNDED_HUNTING = (
    "creep_law = 'linear' with flange_stiffness = 0 has no bounded hunting: with "
    "linear creep forces and no flange nothing limits the amplitude; use a "
    "saturating creep law ('she', 'polach') or set flange_stiffness > 0 (N/m)"
)
"""The refusal of a linear creep law without a flange (the text of
:func:`bogie_rs.periodic_orbit` and the other functions of :mod:`bogie_rs.periodic`)."""


def _option(name: str, value: object, default: object) -> int | float:
    """A continuation option: an integer where the default is one, else a real number
    (their ranges are checked in Rust, by name)."""
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise TypeError(f"{name} must be an integer, got {value!r}")
        return int(value)
    return _checks.real(name, value, "-")


def _factors(v_factors: object) -> tuple[float, float]:
    try:
        first, second = cast(Any, v_factors)
    except (TypeError, ValueError):
        raise ValueError(
            f"v_factors = {v_factors!r} is invalid: it must be a pair (lo, hi) with "
            "0 < lo < 1 < hi (factors of V_cr)"
        ) from None
    lo = _checks.real("v_factors[0]", first, "-")
    hi = _checks.real("v_factors[1]", second, "-")
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < 1.0 < hi):
        raise ValueError(
            f"v_factors = ({lo!r}, {hi!r}) is invalid: it must be 0 < lo < 1 < hi (factors of V_cr)"
        )
    return lo, hi


def nonlinear_stability_map(
    params: BogieParams,
    x: tuple[str, int, np.ndarray],
    y: tuple[str, int, np.ndarray],
    *,
    v_max: float,
    contact: str,
    hertz: str,
    creepage: str,
    creep_law: str | CreepLaw,
    flange_width: float,
    v_factors: tuple[float, float],
    threads: int | None,
    options: dict[str, Any],
) -> NonlinearStabilityMap:
    """The nonlinear map over the axes ``x`` and ``y`` (each ``(name, parameter index,
    values)``, checked by the caller), the continuation ``options`` overriding
    :data:`MAP_CONTINUATION`; see :func:`bogie_rs.stability_map` (``kind="nonlinear"``)
    for the rest."""
    p = _checks.params(params)
    spec = _checks.contact_spec(contact, hertz, creepage, creep_law)
    law = CreepLaw.of(creep_law)
    v_max = _checks.positive("v_max", v_max, "m/s")
    width = _checks.real("flange_width", flange_width, "m")
    if not width >= 0.0:
        raise ValueError(
            f"flange_width = {width!r} is invalid: it must be finite and >= 0 (m; 0 is the "
            "exact dead band)"
        )
    lo, hi = _factors(v_factors)
    unknown = sorted(set(options) - set(MAP_CONTINUATION))
    if unknown:
        raise TypeError(
            f"unknown continuation option {unknown[0]!r}; known: {', '.join(MAP_CONTINUATION)}"
        )
    o = {k: _option(k, options.get(k, d), d) for k, d in MAP_CONTINUATION.items()}
    if law.name == "linear":
        stiffness = [p.flange_stiffness]
        for name, _, values in (x, y):
            if name == "flange_stiffness":
                stiffness = list(values)
        if min(stiffness) == 0.0:
            raise ValueError(NO_BOUNDED_HUNTING)
    (x_name, xi, xv), (y_name, yi, yv) = x, y
    n = xv.size * yv.size
    vcr, vnl, code, amplitude = _core.nonlinear_stability_map(
        p.to_array(),
        [xi, yi],
        [xv, yv],
        0,
        n,
        spec,
        width,
        v_max,
        (lo, hi),
        (
            (
                int(o["steps"]),
                int(o["max_steps"]),
                float(o["local_tol"]),
                int(o["segments"]),
                float(o["tol"]),
                int(o["max_iterations"]),
            ),
            float(o["start_amplitude"]),
            float(o["ds"]),
            float(o["ds_min"]),
            float(o["ds_max"]),
            int(o["max_points"]),
            float(o["max_lateral"]),
        ),
        threads,
    )
    shape = (xv.size, yv.size)
    return NonlinearStabilityMap(
        x_name,
        xv,
        y_name,
        yv,
        vnl.reshape(shape),
        vcr.reshape(shape),
        np.asarray(HOPF_TYPES)[code].reshape(shape),
        amplitude.reshape(shape),
        v_max,
        (lo, hi),
        width,
        spec[0],
        spec[1],
        p,
        spec[2],
        law,
    )
