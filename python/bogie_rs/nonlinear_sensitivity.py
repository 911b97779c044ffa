"""Sensitivities of the nonlinear critical speed to every parameter.

The nonlinear critical speed V_nl (:func:`bogie_rs.nonlinear_critical_speed`) lies at a
fold of the branch of hunting cycles, where the unstable cycles from a subcritical Hopf
point turn into the stable ones, or at the Hopf point itself (supercritical). Its
derivatives come from the equations that define it (docs/nonlinear.md, "Sensitivities of
the nonlinear critical speed"):

- a smooth fold: the shooting equations ``G(X, T, V, p) = 0`` are singular in ``(X, T)``
  there, and with ``w`` their left null vector ``dV/dp = -(w^T dG/dp) / (w^T dG/dV)``;
- the corner where a cycle grazes a flange: ``G = 0``, the phase condition and
  ``|y(t*)| = flange_clearance`` at the peak time ``t*`` form a square system whose
  bordered derivatives give ``dV/dp`` (taken on the contact-free side of the graze);
- the Hopf point: the exact linear sensitivities of V_cr (:func:`bogie_rs.sensitivities`).

``dG/dp`` (the flow's end state against a parameter) is taken by differences of the flow
with a relative step of 1e-6; the rest is exact.
"""

from __future__ import annotations

import math

import numpy as np

from . import _core
from ._hunting_args import continuation_options, model_args, orbit_options, speed_range
from .creep_law import CreepLaw
from .params import BogieParams
from .results.bifurcation import BifurcationDiagram
from .results.nonlinear_sensitivity import NonlinearSensitivities, NonlinearSensitivityRow
from .sensitivity import sensitivities

__all__ = ["NonlinearSensitivities", "NonlinearSensitivityRow", "nonlinear_sensitivities"]


def nonlinear_sensitivities(
    params: BogieParams,
    *,
    v_range: tuple[float, float] | None = None,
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
) -> NonlinearSensitivities:
    """The derivatives of the nonlinear critical speed with respect to every parameter.

    Parameters
    ----------
    params, v_range, contact, hertz, creepage, creep_law, flange_width
        As in :func:`bogie_rs.nonlinear_critical_speed`.
    steps, max_steps, local_tol, segments, tol, max_iterations, start_amplitude, ds, \
ds_min, ds_max, max_points, max_lateral
        The continuation's options (:func:`bogie_rs.bifurcation_diagram`).

    Returns
    -------
    NonlinearSensitivities
        ``d_speed`` (m/s per SI unit), ``elasticity``, ``ranked()``, ``at`` (``"fold"``,
        ``"graze"`` or ``"hopf"``), the speeds and the diagram.

    Raises
    ------
    ValueError
        Invalid input, no bounded hunting (linear creep law, no flange), or no stable
        hunting motion in the range (no V_nl to differentiate).
    """
    p, spec, law, width = model_args(params, contact, hertz, creepage, creep_law, flange_width)
    lo, hi = speed_range(p, v_range, spec, law)
    opts = orbit_options(steps, max_steps, local_tol, segments, tol, max_iterations)
    more = continuation_options(start_amplitude, ds, ds_min, ds_max, max_points, max_lateral)
    out = _core.nonlinear_sensitivities(p.to_array(), spec, width, lo, hi, (opts, *more))
    diagram = BifurcationDiagram.from_core(
        out["diagram"],
        params=p,
        contact=spec[0],
        hertz=spec[1],
        creepage=spec[2],
        creep_law=law,
        flange_width=width,
    )
    at = str(out["at"])
    if at == "none":
        raise ValueError(
            f"no stable hunting motion in v_range = ({lo!r}, {hi!r}) m/s: there is no "
            "nonlinear critical speed to differentiate"
        )
    names = p.names()
    if at == "hopf":
        # V_nl is V_cr: its exact linear sensitivities (the law's slope at zero creepage).
        linear = sensitivities(
            p, v_max=hi, contact=spec[0], hertz=spec[1], creepage=spec[2], creep_law=law
        )
        d_speed = {n: float(linear[n]) for n in names}
    else:
        d_speed = {n: float(v) for n, v in zip(names, np.asarray(out["d_speed"]), strict=True)}
    speed = float(out["speed"])
    assert math.isfinite(speed)
    return NonlinearSensitivities(
        speed=speed,
        linear_speed=diagram.linear_speed,
        at=at,
        d_speed=d_speed,
        params=p,
        contact=spec[0],
        hertz=spec[1],
        creepage=spec[2],
        creep_law=law,
        flange_width=width,
        diagram=diagram,
    )
