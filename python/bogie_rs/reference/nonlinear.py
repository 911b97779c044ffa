"""Nonlinear two-axle bogie with Kalker's linear creep theory (section 4 of Sen 2021).

Reference ("oracle") implementation, in plain NumPy, of the "nonlinear model" of

    O.T. Sen, "Assessment of a simplified wheel/rail contact model and Kalker's
    linear theory from the perspective of hunting instability", Railway
    Engineering no. 14, pp. 87-98, 2021, doi:10.47072/demiryolu.860789

read as docs/model.md, "State dependence", describes: eqs 1-4 with the creep forces

    U_i = f11,i xi_x,i ,    S_i = f22,i xi_y,i + f23,i xi_s,i

(creepages of eq 5, ``xi_s,i = psi_dot / V``), where the creep coefficients
``f11 = G a b C11``, ``f22 = G a b C22``, ``f23 = G (a b)^1.5 C23`` of every wheel
are evaluated from the Hertz ellipse (eqs 11-14) at that wheel's current rolling
radius and its wheelset's yaw angle, see :mod:`bogie_rs.reference.contact`.
This state dependence is the model's only nonlinearity.

Conventions are those of :mod:`bogie_rs.reference.linear`: ``q = [y_f, y_r,
psi_f, psi_r]``, state ``[q, q_dot]`` (eq 15), wheels 1, 4 front and 2, 3 rear,
arrays indexed by wheel use index ``i - 1``.  Parameters ``p`` are any object with
float attributes named by the paper's symbols plus ``E``, ``nu`` and
``rail_head_radius`` (the attributes ``mu_x``, ``mu_y`` are not used here).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from bogie_rs.reference.contact import HertzMethod, contact_patch
from bogie_rs.reference.linear import BogieParameters, creepages, residual

__all__ = [
    "KalkerBogieParameters",
    "creep_coefficients",
    "linearised_creep",
    "mu_from_contact",
    "rhs_kalker",
    "simulate_kalker_rk4",
    "state_matrix_kalker",
    "wheel_radii",
]

FloatArray = NDArray[np.float64]
CreepCoefficients = tuple[FloatArray, FloatArray, FloatArray]


class KalkerBogieParameters(BogieParameters, Protocol):
    """Parameters of the nonlinear model: those of the linear one plus the contact.

    Attributes
    ----------
    E : float
        Young's modulus of wheel and rail [Pa].
    nu : float
        Poisson's ratio of wheel and rail [-], ``0 <= nu <= 0.5``.
    rail_head_radius : float
        Transverse radius of the rail head ``r'_r`` [m].

    Notes
    -----
    See :class:`bogie_rs.reference.linear.BogieParameters` for the others;
    ``mu_x`` and ``mu_y`` are ignored by this module.
    """

    E: float
    nu: float
    rail_head_radius: float


class _WithoutCreep:
    """View of a parameter object with ``mu_x = mu_y = 0`` (suspension forces only)."""

    mu_x = 0.0
    mu_y = 0.0

    def __init__(self, p: Any) -> None:
        self._p = p

    def __getattr__(self, name: str) -> Any:
        return getattr(self._p, name)


def _as_vector(x: ArrayLike, n: int, name: str) -> FloatArray:
    """Return ``x`` as a float array of shape ``(n,)`` or raise ``ValueError``."""
    arr = np.asarray(x, dtype=float)
    if arr.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {arr.shape}")
    return arr


# ---------------------------------------------------------------------------
# State-dependent contact: rolling radii and creep coefficients per wheel
# ---------------------------------------------------------------------------


def wheel_radii(p: KalkerBogieParameters, q: ArrayLike) -> FloatArray:
    """Rolling radii of the four wheels of the coned wheelsets (eq 5; docs/model.md).

    Parameters
    ----------
    p : KalkerBogieParameters
        Model parameters (SI units); uses ``r0``, ``delta0``, ``l``.
    q : array_like, shape (4,)
        ``[y_f, y_r, psi_f, psi_r]`` [m, m, rad, rad].

    Returns
    -------
    ndarray, shape (4,)
        ``r_1 = r0 - delta0 (y_f + l psi_f / 2)``,
        ``r_2 = r0 - delta0 (y_r - l psi_r / 2)``,
        ``r_3 = r0 + delta0 (y_r - l psi_r / 2)``,
        ``r_4 = r0 + delta0 (y_f + l psi_f / 2)`` [m] (the conicity terms of eq 5).
    """
    y_f, y_r, psi_f, psi_r = _as_vector(q, 4, "q")
    d0, r0, l = p.delta0, p.r0, p.l  # noqa: E741 (the paper's symbol)
    front = d0 * (y_f + l * psi_f / 2)
    rear = d0 * (y_r - l * psi_r / 2)
    return np.array([r0 - front, r0 - rear, r0 + rear, r0 + front])


def creep_coefficients(
    p: KalkerBogieParameters, q: ArrayLike, hertz: HertzMethod = "exact"
) -> CreepCoefficients:
    """Kalker creep coefficients of the four wheels at the configuration ``q``.

    Parameters
    ----------
    p : KalkerBogieParameters
        Model parameters (SI units); uses ``Q``, ``E``, ``nu``,
        ``rail_head_radius`` and those of :func:`wheel_radii`.
    q : array_like, shape (4,)
        ``[y_f, y_r, psi_f, psi_r]`` [m, m, rad, rad].
    hertz : {"exact", "shabana"}, default "exact"
        Hertz coefficients, see :func:`bogie_rs.reference.contact.contact_patch`.

    Returns
    -------
    f11, f22 : ndarray, shape (4,)
        ``G a_i b_i C11`` and ``G a_i b_i C22`` [N].
    f23 : ndarray, shape (4,)
        ``G (a_i b_i)^1.5 C23`` [N m].

    Notes
    -----
    Each wheel's contact (eqs 11-14) is evaluated at its rolling radius
    (:func:`wheel_radii`) with ``phi`` of eq 14 = its wheelset's yaw angle:
    ``psi_f`` for wheels 1, 4 and ``psi_r`` for wheels 2, 3.
    """
    qv = _as_vector(q, 4, "q")
    radii = wheel_radii(p, qv)
    psi_f, psi_r = float(qv[2]), float(qv[3])
    yaws = (psi_f, psi_r, psi_r, psi_f)
    f11, f22, f23 = np.empty(4), np.empty(4), np.empty(4)
    for i in range(4):
        c = contact_patch(
            p.Q, float(radii[i]), p.rail_head_radius, E=p.E, nu=p.nu, hertz=hertz, yaw=yaws[i]
        )
        f11[i], f22[i], f23[i] = c["f11"], c["f22"], c["f23"]
    return f11, f22, f23


def linearised_creep(
    p: KalkerBogieParameters, hertz: HertzMethod = "exact"
) -> tuple[float, float, float]:
    """Creep coefficients at the centred position (radius ``r0``, yaw 0), equal on all wheels.

    Parameters
    ----------
    p : KalkerBogieParameters
        Model parameters (SI units).
    hertz : {"exact", "shabana"}, default "exact"
        Hertz coefficients.

    Returns
    -------
    f11, f22 : float
        Longitudinal and lateral creep coefficients [N].
    f23 : float
        Lateral/spin creep coefficient [N m].
    """
    c = contact_patch(p.Q, p.r0, p.rail_head_radius, E=p.E, nu=p.nu, hertz=hertz, yaw=0.0)
    return c["f11"], c["f22"], c["f23"]


def mu_from_contact(p: KalkerBogieParameters, hertz: HertzMethod = "exact") -> tuple[float, float]:
    """The "adhesion coefficients" of eq 6 implied by Kalker's theory at the centred position.

    Parameters
    ----------
    p : KalkerBogieParameters
        Model parameters (SI units).
    hertz : {"exact", "shabana"}, default "exact"
        Hertz coefficients.

    Returns
    -------
    mu_x, mu_y : float
        ``f11 / Q`` and ``f22 / Q`` [-] (:func:`linearised_creep`).
    """
    f11, f22, _ = linearised_creep(p, hertz)
    return f11 / p.Q, f22 / p.Q


# ---------------------------------------------------------------------------
# Equations of motion (eqs 1-5 with Kalker's creep forces)
# ---------------------------------------------------------------------------


def _frozen(creep: Sequence[ArrayLike]) -> CreepCoefficients:
    """``(f11, f22, f23)`` given as scalars or length-4 arrays, as three (4,) arrays."""
    if len(creep) != 3:
        raise ValueError("creep must be a sequence (f11, f22, f23)")
    out = tuple(np.broadcast_to(np.asarray(f, dtype=float), (4,)).copy() for f in creep)
    return out[0], out[1], out[2]


def rhs_kalker(
    p: KalkerBogieParameters,
    V: float,
    state: ArrayLike,
    hertz: HertzMethod = "exact",
    creep: Sequence[ArrayLike] | None = None,
) -> FloatArray:
    """Time derivative of the state of the nonlinear (Kalker) model, eqs 1-5.

    Parameters
    ----------
    p : KalkerBogieParameters
        Model parameters (SI units).
    V : float
        Forward speed [m/s], > 0.
    state : array_like, shape (8,)
        ``[y_f, y_r, psi_f, psi_r, dy_f/dt, dy_r/dt, dpsi_f/dt, dpsi_r/dt]``
        [m, m, rad, rad, m/s, m/s, rad/s, rad/s] (eq 15 order).
    hertz : {"exact", "shabana"}, default "exact"
        Hertz coefficients of the contact (ignored if ``creep`` is given).
    creep : sequence (f11, f22, f23) or None, default None
        Frozen creep coefficients [N, N, N m], each a scalar (all wheels) or
        shape (4,) (per wheel).  ``None``: evaluated at the current
        configuration by :func:`creep_coefficients` (the nonlinear model).

    Returns
    -------
    ndarray, shape (8,)
        ``[q_dot, q_ddot]`` [m/s, m/s, rad/s, rad/s, m/s^2, m/s^2, rad/s^2, rad/s^2].

    Notes
    -----
    ``U_i = f11,i xi_x,i`` and ``S_i = f22,i xi_y,i + f23,i xi_s,i`` with the
    creepages of eq 5; eqs 1-4 are taken from
    :func:`bogie_rs.reference.linear.residual` with the creep terms of eq 6 set to
    zero (``mu_x = mu_y = 0``), the forces above added (``+ S_1 + S_4``,
    ``+ S_2 + S_3``, ``- S/2 (U_1 - U_4)``, ``- S/2 (U_2 - U_3)``) and the result
    solved for ``q_ddot`` (``M`` is diagonal).
    """
    x = _as_vector(state, 8, "state")
    q, qd = x[:4], x[4:]
    f11, f22, f23 = creep_coefficients(p, q, hertz) if creep is None else _frozen(creep)

    xi = creepages(p, V, q, qd)  # eq 5
    U = f11 * xi["xi_x"]  # longitudinal creep forces [N]
    S = f22 * xi["xi_y"] + f23 * xi["xi_s"]  # lateral creep forces [N]

    # Eqs 1-4 without creep forces and with q_ddot = 0: the suspension terms.
    lhs = residual(cast(BogieParameters, _WithoutCreep(p)), V, q, qd, np.zeros(4))
    lhs = lhs + np.array(
        [
            S[0] + S[3],  # eq 1: + S_1 + S_4
            S[1] + S[2],  # eq 2: + S_2 + S_3
            -p.s / 2 * (U[0] - U[3]),  # eq 3: - S/2 (U_1 - U_4)
            -p.s / 2 * (U[1] - U[2]),  # eq 4: - S/2 (U_2 - U_3)
        ]
    )
    masses = np.array([p.m_f, p.m_r, p.I_f, p.I_r], dtype=float)
    qdd = -lhs / masses  # M q_ddot + lhs = 0
    return np.concatenate([qd, qdd])


def simulate_kalker_rk4(
    p: KalkerBogieParameters,
    V: float,
    t_end: float,
    dt: float,
    x0: ArrayLike,
    hertz: HertzMethod = "exact",
) -> tuple[FloatArray, FloatArray]:
    """Fixed-step classical Runge-Kutta (RK4) integration of the nonlinear model.

    The paper solves the nonlinear equations "through a 4th order Runge-Kutta
    technique" (section 5); this is the classical one with a fixed step.

    Parameters
    ----------
    p : KalkerBogieParameters
        Model parameters (SI units).
    V : float
        Forward speed [m/s], > 0.
    t_end : float
        Final time [s], >= 0.
    dt : float
        Step size [s], > 0.
    x0 : array_like, shape (8,)
        Initial state (eq 15 order) [m, m, rad, rad, m/s, m/s, rad/s, rad/s].
    hertz : {"exact", "shabana"}, default "exact"
        Hertz coefficients of the contact.

    Returns
    -------
    t : ndarray, shape (N + 1,)
        ``t_k = k dt``, ``k = 0 .. N``, ``N = floor(t_end / dt + 1e-9)`` [s].
    y : ndarray, shape (N + 1, 8)
        State at ``t_k`` (units as ``x0``).

    Raises
    ------
    FloatingPointError
        If the state becomes non-finite (blow-up).
    ValueError
        On invalid arguments, or if a wheel's rolling radius stops being positive.
    """
    if not (dt > 0.0 and math.isfinite(dt)):
        raise ValueError(f"dt must be finite and > 0, got {dt}")
    if not (t_end >= 0.0 and math.isfinite(t_end)):
        raise ValueError(f"t_end must be finite and >= 0, got {t_end}")
    n_steps = math.floor(t_end / dt + 1e-9)
    t: FloatArray = np.arange(n_steps + 1, dtype=np.float64) * dt
    y = np.empty((n_steps + 1, 8))
    y[0] = _as_vector(x0, 8, "x0")
    if not np.all(np.isfinite(y[0])):
        raise ValueError("x0 must be finite")

    def f(eta: FloatArray) -> FloatArray:
        return rhs_kalker(p, V, eta, hertz)

    for k in range(n_steps):
        eta = y[k]
        k1 = f(eta)
        k2 = f(eta + 0.5 * dt * k1)
        k3 = f(eta + 0.5 * dt * k2)
        k4 = f(eta + dt * k3)
        y[k + 1] = eta + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not np.all(np.isfinite(y[k + 1])):
            raise FloatingPointError(f"non-finite state at t = {t[k + 1]:.6g} s (step {k + 1})")
    return t, y


def state_matrix_kalker(
    p: KalkerBogieParameters, V: float, hertz: HertzMethod = "exact"
) -> FloatArray:
    """State matrix of the Kalker model linearised about the centred position.

    Parameters
    ----------
    p : KalkerBogieParameters
        Model parameters (SI units).
    V : float
        Forward speed [m/s], > 0.
    hertz : {"exact", "shabana"}, default "exact"
        Hertz coefficients of the contact.

    Returns
    -------
    ndarray, shape (8, 8)
        ``A`` with ``d(eta)/dt ~ A eta`` near ``eta = 0`` [1/s, 1/s^2].

    Notes
    -----
    Equal to eqs 7-10 / 15 with ``mu_x Q -> f11``, ``mu_y Q -> f22``
    (:func:`linearised_creep`) plus the spin terms: ``S_1 + S_4`` gains
    ``2 f23 psi_f_dot / V`` and ``S_2 + S_3`` gains ``2 f23 psi_r_dot / V``.
    It is computed here, independently of that formula, as the central-difference
    Jacobian of :func:`rhs_kalker` at ``eta = 0`` with the creep coefficients
    frozen at their centred values; the right-hand side is then linear in
    ``eta``, so the differences are exact up to rounding.  (At ``eta = 0`` all
    creepages vanish, so the state dependence of the ``f_ij`` does not enter
    the linearisation.)
    """
    frozen = linearised_creep(p, hertz)
    A = np.empty((8, 8))
    h = 1e-3  # any step: the frozen right-hand side is linear
    for j in range(8):
        e = np.zeros(8)
        e[j] = h
        A[:, j] = (rhs_kalker(p, V, e, creep=frozen) - rhs_kalker(p, V, -e, creep=frozen)) / (2 * h)
    return A
