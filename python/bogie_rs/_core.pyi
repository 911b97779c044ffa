"""Type stubs for the compiled Rust core ``bogie_rs._core``.

Parameters cross the boundary as a float64 array of shape (25,) in the order of
:func:`param_table` (``BogieParams.to_array()``); a contact as the tuple
``(contact, hertz, creepage, creep law, k_a, k_s)`` of ``_checks.contact_spec``. Use the
public Python API instead of calling these directly: it validates arguments and gives
clearer errors.
"""

from typing import Any

import numpy as np
import numpy.typing as npt

from bogie_rs.results.simulation import Simulation

__all__ = [
    "MAX_SAMPLES",
    "ConvergenceError",
    "InternalError",
    "NonFiniteError",
    "NumericalError",
    "__version__",
    "_force_panic",
    "bifurcation_diagram",
    "check_params",
    "contact_history",
    "contact_patch",
    "critical_speed",
    "critical_speeds",
    "eigenvalues",
    "flange_force",
    "grid_critical_speeds",
    "hertz_mn",
    "hunting_ramp",
    "hunting_sweep",
    "kalker_coefficients",
    "linearised_creep",
    "mode_shape",
    "nonlinear_sensitivities",
    "nonlinear_stability_map",
    "param_table",
    "periodic_orbit",
    "saturated_creep",
    "sensitivities",
    "simd_kernels",
    "simulate",
    "stability_analysis",
    "state_matrix",
    "system_matrices",
]

__version__: str
MAX_SAMPLES: int
"""Largest number of samples one simulation may return."""

class NumericalError(RuntimeError):
    """A computation could not be completed."""

class ConvergenceError(NumericalError):
    """An iterative algorithm reached its iteration cap."""

class NonFiniteError(NumericalError):
    """A NaN or infinite number appeared (e.g. a response that blew up)."""

    partial: Simulation | None
    """The response up to its last good sample (``bogie_rs.simulate``), else None."""
    time: float | None
    """The time of that sample, s, else None."""

class InternalError(RuntimeError):
    """A Rust panic, caught before it could abort the interpreter."""

def param_table() -> list[tuple[str, str, str, str, float, bool, float, bool]]:
    """(name, unit, description, allowed values in words, lower, lower inclusive, upper,
    upper inclusive) of every parameter, canonical order; the bounds in the SI unit."""

def check_params(params: npt.NDArray[np.float64]) -> None:
    """Raises ValueError naming the first invalid parameter."""

def system_matrices(
    params: npt.NDArray[np.float64], contact: tuple[str, str, str, str, float, float]
) -> tuple[
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
]:
    """(M, C0, C1, K) of eqs 7-10, each (4, 4)."""

def state_matrix(
    params: npt.NDArray[np.float64], v: float, contact: tuple[str, str, str, str, float, float]
) -> npt.NDArray[np.float64]:
    """A(V) of eq 15, (8, 8); V in m/s."""

def eigenvalues(
    params: npt.NDArray[np.float64],
    speeds: npt.NDArray[np.float64],
    contact: tuple[str, str, str, str, float, float],
) -> npt.NDArray[np.complex128]:
    """(n, 8) eigenvalues, sorted by real then imaginary part (descending)."""

def stability_analysis(
    params: npt.NDArray[np.float64], v_max: float, contact: tuple[str, str, str, str, float, float]
) -> tuple[list[tuple[float, float, float, bool]], list[tuple[float, float]], int | None]:
    """([(speed, Re, Im, destabilising)], [(V_start, V_end)], index of the critical Hopf
    point or None) on (0, v_max]."""

def critical_speed(
    params: npt.NDArray[np.float64], v_max: float, contact: tuple[str, str, str, str, float, float]
) -> float:
    """First crossing on (0, v_max], m/s (0.0 or inf at the ends)."""

def critical_speeds(
    sets: npt.NDArray[np.float64],
    v_max: float,
    contact: tuple[str, str, str, str, float, float],
    threads: int | None = None,
) -> npt.NDArray[np.float64]:
    """Critical speeds of the rows of an (n, 25) parameter array, on `threads` threads."""

def grid_critical_speeds(
    base: npt.NDArray[np.float64],
    axis_indices: list[int],
    axis_values: list[npt.NDArray[np.float64]],
    start: int,
    stop: int,
    v_max: float,
    contact: tuple[str, str, str, str, float, float],
    threads: int | None = None,
) -> npt.NDArray[np.float64]:
    """Critical speeds at flat indices start..stop of a row-major parameter grid, on
    `threads` threads (None: all cores)."""

def contact_patch(
    q: float,
    wheel_radius: float,
    rail_head_radius: float,
    e: float,
    nu: float,
    yaw: float,
    hertz: str,
) -> dict[str, float]:
    """Hertz ellipse and Kalker coefficients of one wheel."""

def hertz_mn(theta: float, hertz: str) -> tuple[float, float]:
    """Hertz's (m, n) for theta in (0, pi/2] rad."""

def kalker_coefficients(a_over_b: float, nu: float) -> tuple[float, float, float]:
    """Kalker's (C11, C22, C23)."""

def linearised_creep(params: npt.NDArray[np.float64], hertz: str) -> tuple[float, float, float]:
    """(f11, f22, f23) at the centred position: N, N, N m."""

def saturated_creep(
    law: str,
    xi_x: float,
    xi_y: float,
    phi: float,
    f11: float,
    f22: float,
    f23: float,
    a: float,
    b: float,
    normal_load: float,
    friction: float,
    k_a: float,
    k_s: float,
) -> tuple[float, float]:
    """(Fx, Fy) of one wheel under "linear", "she" or "polach": N."""

def flange_force(
    y: npt.NDArray[np.float64], k0: float, delta: float, width: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """(F in N, dF/dy in N/m) of the flange law at the displacements y (m)."""

def contact_history(
    params: npt.NDArray[np.float64],
    speeds: npt.NDArray[np.float64],
    states: npt.NDArray[np.float64],
    contact: tuple[str, str, str, str, float, float],
    flange_width: float,
) -> dict[str, npt.NDArray[np.float64]]:
    """Per-wheel (n, 4) arrays radius, a, b, f11, f22, f23, U, S and the (n, 2) flange
    forces flange (N, front, rear) along a response; speeds (n,) m/s, states (n, 8);
    contact (contact, hertz, creepage, creep_law, k_a, k_s)."""

def hunting_sweep(
    params: npt.NDArray[np.float64],
    contact: tuple[str, str, str, str, float, float],
    flange_width: float,
    v_high: float,
    v_low: float,
    step: float,
    settle: float,
    measure: float,
    dt: float,
) -> dict[str, Any]:
    """V_nl by constant-speed RK4 runs (settle + measure s each) from v_high down by step
    (m/s) while hunting, not below v_low, then back up. Keys: speed (m/s, NaN if none),
    up_speed (m/s, NaN if none), (k,) arrays down_speeds (m/s), down_amplitudes (peak
    |y_f| over the last window, m), down_previous (the window before, m), down_hunting
    (bool), down_frequencies (Hz) and the same with up_, runs (int), reached_low (bool), left_range
    (m/s where the state left the model's range, NaN if not), message (str, "" if not),
    interrupted (bool), threshold (m), decay (-)."""

def hunting_ramp(
    params: npt.NDArray[np.float64],
    contact: tuple[str, str, str, str, float, float],
    flange_width: float,
    v_start: float,
    v_end: float,
    rate: float,
    tol: float,
    max_halvings: int,
    dt: float,
) -> dict[str, Any]:
    """V_nl by RK4 decelerations from the hunting settled at v_start (m/s) at rate (m/s^2,
    < 0), rate / 2, ... towards v_end until two speeds agree within tol (m/s). Keys: speed
    (m/s, NaN without a bounded hunting start), extrapolated (m/s, Aitken, NaN if
    undefined), converged (bool), (k,) arrays rates (m/s^2), speeds (m/s, NaN: hunted down
    to v_end), amplitude (peak |y_f| over the last window of hunting, m), frequency (Hz),
    steps (int64), runs (int), start_speed (m/s), start_amplitude (m), start_frequency (Hz),
    start_hunting (bool), left_range (m/s, NaN if none), message (str), interrupted (bool),
    threshold (m), window (s)."""

def mode_shape(
    params: npt.NDArray[np.float64],
    v: float,
    re: float,
    im: float,
    contact: tuple[str, str, str, str, float, float],
) -> npt.NDArray[np.complex128]:
    """(8,) eigenvector of A(V) for the eigenvalue re + i im, largest entry 1."""

def sensitivities(
    params: npt.NDArray[np.float64], v_max: float, contact: tuple[str, str, str, str, float, float]
) -> tuple[str, str, float, float, float, list[float], list[float]]:
    """(status, message, V_cr, Re lambda, Im lambda, dV_cr/dp (25,), df/dp (25,)).

    status is "" when defined, else "stable", "unstable_at_low_speed", "not_hopf",
    "simultaneous_crossing", "tangential" or "defective" (message says why)."""

def simulate(
    params: npt.NDArray[np.float64],
    speed_kind: str,
    speed_values: npt.NDArray[np.float64],
    x0: npt.NDArray[np.float64],
    dt: float,
    n_steps: int,
    method: str,
    contact: tuple[str, str, str, str, float, float],
    flange_width: float,
    rtol: float,
    atol: float,
    max_steps: int,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], tuple[int, int, int, int], int, str]:
    """((m, 8) states on t_k = k dt, (m,) speeds in m/s, (accepted, rejected, evaluations,
    events), status, message).

    speed_kind "constant" (values [V]), "ramp" ([v_start, v_end, rate]) or "samples" (the
    n_steps + 1 speeds). status 0: reached t_end, m = n_steps + 1; -1: left the model's
    range, m <= n_steps, message says why and when."""

def nonlinear_sensitivities(
    params: npt.NDArray[np.float64],
    contact: tuple[str, str, str, str, float, float],
    flange_width: float,
    v_min: float,
    v_max: float,
    options: tuple[tuple[int, int, float, int, float, int], float, float, float, float, int, float],
) -> dict[str, Any]:
    """The derivatives of the nonlinear critical speed: a dict of at ("fold", "graze",
    "hopf" or "none"), speed (m/s), d_speed (m/s per SI unit, in the order of
    param_table(); NaN where not computed) and diagram (the dict of bifurcation_diagram)."""

def periodic_orbit(
    params: npt.NDArray[np.float64],
    contact: tuple[str, str, str, str, float, float],
    flange_width: float,
    v: float,
    guess: npt.NDArray[np.float64],
    period: float,
    options: tuple[int, int, float, int, float, int],
) -> dict[str, Any]:
    """The periodic orbit at speed v near the state guess with period about period (s): a
    dict of speed, period, state0 (8,), amplitude (4,) (peak |y_f|, |y_r|, |psi_f|,
    |psi_r|), multipliers (7,) complex (nontrivial, by decreasing modulus), trivial,
    stable, steps, mesh (the steps in fractions of the period), iterations, residual."""

def bifurcation_diagram(
    params: npt.NDArray[np.float64],
    contact: tuple[str, str, str, str, float, float],
    flange_width: float,
    v_min: float,
    v_max: float,
    options: tuple[tuple[int, int, float, int, float, int], float, float, float, float, int, float],
    seeds: list[tuple[float, list[float], float]],
) -> dict[str, Any]:
    """The bifurcation diagram over (v_min, v_max): per point speed, period, state0 (n, 8),
    amplitude (n, 4), multipliers (n, 7) complex, trivial (n,) complex, stable, branch,
    steps; special ((kind, speed, row, amplitude, branch) tuples), hopf_speeds,
    linear_speed, hopf_type and branch_end (one per branch), v_range and nonlinear_speed
    ((speed, row, amplitude, frequency) or None)."""

def nonlinear_stability_map(
    base: npt.NDArray[np.float64],
    axis_indices: list[int],
    axis_values: list[npt.NDArray[np.float64]],
    start: int,
    stop: int,
    contact: tuple[str, str, str, str, float, float],
    flange_width: float,
    v_max: float,
    v_factors: tuple[float, float],
    options: tuple[tuple[int, int, float, int, float, int], float, float, float, float, int, float],
    threads: int | None = None,
) -> tuple[
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.int8],
    npt.NDArray[np.float64],
]:
    """V_cr, V_nl (m/s), the kind code (0 supercritical, 1 subcritical, 2 no Hopf point, 3
    failed) and the peak |y_f| at V_nl (m) at flat indices start..stop of a row-major
    parameter grid, each point's speeds over (v_factors[0], v_factors[1]) V_cr, on
    `threads` worker threads (None: all cores)."""

def simd_kernels() -> str:
    """The Rust kernels in use: "avx2" or "portable" (no AVX2, or BOGIE_RS_PORTABLE set)."""

def _force_panic() -> None:
    """Panics in Rust on purpose (tests the panic barrier)."""
