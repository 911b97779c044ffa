"""Hertz contact ellipse and Kalker's linear creep coefficients, in plain NumPy / math.

Reference ("oracle") implementation of section 4 of

    O.T. Sen, "Assessment of a simplified wheel/rail contact model and Kalker's
    linear theory from the perspective of hunting instability", Railway
    Engineering no. 14, pp. 87-98, 2021, doi:10.47072/demiryolu.860789

(eqs 11-14), read as docs/model.md, "Kalker's linear theory on a Hertz ellipse (section 4)",
describes where the paper is wrong or silent:

* eq 14 carries a factor 2 on the cross term (the standard Hertz formula);
* the spin creep coefficient is ``f23 = G (a b)^(3/2) C23`` (the paper's
  ``a b G C23`` is not dimensionally consistent);
* ``a`` is the semi-axis in the rolling direction, ``b`` the lateral one, and
  Hertz's ``m`` belongs to the direction of the smaller relative curvature;
* wheel and rail are of one material: ``G = E / (2 (1 + nu))`` and
  ``K1 + K2 = 2 (1 - nu^2) / (pi E)``.

Hertz's coefficients ``m, n`` (the paper's ``alpha, beta``) are offered exactly
(complete elliptic integrals, :func:`hertz_mn_exact`, the default) and as the
Shabana-Berzeri-Sany curve fit that the paper uses (eq 13,
:func:`hertz_mn_shabana`).  Kalker's coefficients are interpolated in his table
by the scheme of :func:`kalker_coefficients`.

The data files (``hertz_mn_table.csv``, ``kalker_coefficients.csv``,
``shabana_fit_constants.csv``) are read from the package directory
``bogie_rs/data/`` next to this subpackage; their comment headers give the
sources.  Nothing outside :mod:`bogie_rs.reference` is used.
"""

from __future__ import annotations

import bisect
import csv
import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "KalkerTable",
    "contact_patch",
    "elliptic_KE",
    "hertz_mn",
    "hertz_mn_exact",
    "hertz_mn_shabana",
    "hertz_theta",
    "kalker_coefficients",
    "kalker_table",
    "shabana_constants",
]

FloatArray = NDArray[np.float64]
HertzMethod = Literal["exact", "shabana"]

#: Directory of the package data files (``python/bogie_rs/data`` in the source tree).
DATA_DIR: Path = Path(__file__).resolve().parent.parent / "data"

_EPS = 2.220446049250313e-16  # float64 machine epsilon


def _read_csv_rows(name: str) -> list[dict[str, str]]:
    """Rows of a data CSV file as dicts, skipping the ``#`` comment header."""
    with (DATA_DIR / name).open(newline="", encoding="utf-8") as fh:
        lines = [line for line in fh if line.strip() and not line.lstrip().startswith("#")]
    return list(csv.DictReader(lines))


# ---------------------------------------------------------------------------
# Complete elliptic integrals (arithmetic-geometric mean)
# ---------------------------------------------------------------------------


def _agm_from_complement(kp: float, c1: float) -> tuple[float, float]:
    """AGM of ``(1, k')`` and the tail sum of the ``c_n`` sequence.

    Parameters
    ----------
    kp : float
        Complementary modulus ``k' = sqrt(1 - e^2)``, ``0 < k' <= 1``.
    c1 : float
        ``c_1 = (1 - k') / 2``, passed in so that the caller can form it without
        cancellation (e.g. as ``-expm1(ln k') / 2``).

    Returns
    -------
    agm : float
        ``AGM(1, k')``, so that ``K = pi / (2 agm)``.
    tail : float
        ``sum_{n >= 1} 2^(n - 1) c_n^2``, so that
        ``E / K = 1 - e^2 / 2 - tail``.

    Notes
    -----
    ``a_0 = 1, b_0 = k'``; ``a_{n+1} = (a_n + b_n) / 2``, ``b_{n+1} = sqrt(a_n b_n)``,
    ``c_{n+1} = (a_n - b_n) / 2 = c_n^2 / (4 a_{n+1})`` (the second form has no
    cancellation).  Abramowitz & Stegun 17.6.
    """
    a, b = 1.0, kp
    c = c1
    a_next = 0.5 * (a + b)
    b = math.sqrt(a * b)
    a = a_next
    weight = 1.0  # 2^(n - 1) for n = 1
    tail = weight * c * c
    for _ in range(64):  # quadratic convergence: 5-7 steps in practice
        if c <= _EPS * 0.25 * a:
            break
        a_next = 0.5 * (a + b)
        c = c * c / (4.0 * a_next)
        b = math.sqrt(a * b)
        a = a_next
        weight *= 2.0
        tail += weight * c * c
    return a, tail


def elliptic_KE(e: float) -> tuple[float, float]:
    """Complete elliptic integrals of the first and second kind, by the AGM method.

    Parameters
    ----------
    e : float
        Modulus ``k = e`` (the eccentricity of the Hertz ellipse), ``0 <= e < 1``.

    Returns
    -------
    K : float
        ``K(e) = int_0^(pi/2) dphi / sqrt(1 - e^2 sin^2 phi)`` [-].
    E : float
        ``E(e) = int_0^(pi/2) sqrt(1 - e^2 sin^2 phi) dphi`` [-].

    Notes
    -----
    ``K = pi / (2 AGM(1, k'))`` with ``k' = sqrt(1 - e^2)`` and
    ``E = K (1 - sum_{n >= 0} 2^(n - 1) c_n^2)``, ``c_0 = e``
    (Abramowitz & Stegun 17.6.3-4).  Relative accuracy about 1e-15.
    """
    e = float(e)
    if not (0.0 <= e < 1.0):
        raise ValueError(f"modulus e must satisfy 0 <= e < 1, got {e}")
    kp = math.sqrt((1.0 - e) * (1.0 + e))
    c1 = 0.5 * e * e / (1.0 + kp)  # (1 - k') / 2 without cancellation
    agm, tail = _agm_from_complement(kp, c1)
    K = 0.5 * math.pi / agm
    E = K * (1.0 - 0.5 * e * e - tail)
    return K, E


# ---------------------------------------------------------------------------
# Hertz coefficients m, n (the paper's alpha, beta; eqs 11 and 13)
# ---------------------------------------------------------------------------


def hertz_theta(A_plus_B: float, B_minus_A: float) -> float:
    """Hertz's auxiliary angle ``theta = acos((B - A) / (A + B))``.

    Parameters
    ----------
    A_plus_B : float
        Sum of the relative curvatures, ``K3`` of eq 12 [1/m], > 0.
    B_minus_A : float
        Their difference, ``K4`` of the (corrected) eq 14 [1/m],
        ``0 <= B - A <= A + B``.

    Returns
    -------
    float
        ``theta`` [rad] in ``[0, pi/2]``; ``pi/2`` is a circular contact.
    """
    if not A_plus_B > 0.0:
        raise ValueError(f"A + B must be > 0, got {A_plus_B}")
    ratio = min(max(B_minus_A / A_plus_B, 0.0), 1.0)  # clip rounding only
    return math.acos(ratio)


def _check_theta(theta: float) -> float:
    """Return ``theta`` as float, raising ``ValueError`` unless ``0 < theta <= pi/2``."""
    theta = float(theta)
    # Allow pi/2 computed in floating point (acos(0.0) == pi/2 exactly).
    if not (0.0 < theta <= 0.5 * math.pi * (1.0 + 4.0 * _EPS)):
        raise ValueError(f"theta must satisfy 0 < theta <= pi/2 [rad], got {theta}")
    return min(theta, 0.5 * math.pi)


def _log_curvature_ratio(u: float) -> tuple[float, float, float, float]:
    """``ln(A / B)`` of the Hertz ellipse with complementary modulus ``k' = exp(u)``.

    Parameters
    ----------
    u : float
        ``ln k'`` < 0.

    Returns
    -------
    h : float
        ``ln(A / B)`` where ``A / B = k'^2 (K - E) / (E - k'^2 K)`` [-].
    e2 : float
        ``e^2 = 1 - k'^2``.
    tail : float
        The AGM tail sum (see :func:`_agm_from_complement`).
    agm : float
        ``AGM(1, k')``, so that ``K = pi / (2 agm)``.

    Notes
    -----
    Hertz: ``B / A = (E / k'^2 - K) / (K - E)``, equivalent to the relation
    ``cos(theta) = [(2 - e^2) E - 2 (1 - e^2) K] / (e^2 E)`` used in the data
    file, since ``tan^2(theta / 2) = (1 - cos theta) / (1 + cos theta) = A / B``.
    With ``E = K (1 - e^2 / 2 - tail)``: ``K - E = K (e^2 / 2 + tail)`` and
    ``E - k'^2 K = K (e^2 / 2 - tail)``, so
    ``ln(A / B) = 2 u + log1p(2 tail / (e^2 / 2 - tail))``: no cancellation near
    the circle (``e -> 0``, where ``ln(A / B) ~ 3 u / 2``) nor near ``e -> 1``.
    """
    kp = math.exp(u)
    e2 = -math.expm1(2.0 * u)  # 1 - k'^2
    c1 = -0.5 * math.expm1(u)  # (1 - k') / 2
    agm, tail = _agm_from_complement(kp, c1)
    h = 2.0 * u + math.log1p(2.0 * tail / (0.5 * e2 - tail))
    return h, e2, tail, agm


def _solve_log_kp(target: float) -> float:
    """Solve ``ln(A / B)(u) = target`` for ``u = ln k'`` (target < 0).

    ``h(u) = ln(A / B)`` is increasing with ``1.5 <= h(u) / u < 2`` for ``u < 0``
    (``h ~ 1.5 u`` at the circle, ``h ~ 2 u + ln(ln(4 / k') - 1)`` for ``k' -> 0``),
    so the root lies in ``[target / 1.4, target / 2]`` (a margin for rounding;
    the bracket is widened should it ever fail).  Safeguarded secant
    (regula falsi with the Illinois modification) on that bracket, to machine
    precision.
    """
    lo, hi = target / 1.4, target / 2.0
    f_lo = _log_curvature_ratio(lo)[0] - target
    f_hi = _log_curvature_ratio(hi)[0] - target
    # Widen the bracket should the bounds above ever not hold.
    while f_lo > 0.0:
        lo *= 2.0
        f_lo = _log_curvature_ratio(lo)[0] - target
    while f_hi < 0.0:
        hi *= 0.5
        f_hi = _log_curvature_ratio(hi)[0] - target
    if f_lo == 0.0:
        return lo
    if f_hi == 0.0:
        return hi
    side = 0
    u = hi
    for _ in range(200):
        u = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not (lo < u < hi):
            u = 0.5 * (lo + hi)
        f = _log_curvature_ratio(u)[0] - target
        if f == 0.0:
            return u
        if f < 0.0:
            lo, f_lo = u, f
            if side == -1:
                f_hi *= 0.5  # Illinois: keep the stale end from stalling
            side = -1
        else:
            hi, f_hi = u, f
            if side == 1:
                f_lo *= 0.5
            side = 1
        if hi - lo <= 4.0 * _EPS * abs(u):
            break
    return u


def hertz_mn_exact(theta: float) -> tuple[float, float]:
    """Exact Hertz coefficients ``m, n`` from complete elliptic integrals.

    Parameters
    ----------
    theta : float
        ``theta = acos((B - A) / (A + B))`` [rad], ``0 < theta <= pi/2``
        (``A <= B`` the relative curvatures; ``pi/2`` is the circle).

    Returns
    -------
    m : float
        Semi-axis factor along the direction of the smaller relative curvature ``A``
        (the larger semi-axis) [-].
    n : float
        Semi-axis factor along the other direction [-].

    Notes
    -----
    The eccentricity ``e`` solves
    ``cos(theta) = [(2 - e^2) E(e) - 2 (1 - e^2) K(e)] / (e^2 E(e))``; it is found
    in the variable ``ln k'``, ``k' = sqrt(1 - e^2)`` (see
    :func:`_log_curvature_ratio`).  Then ``m^3 = 2 E(e) / (pi (1 - e^2))`` and
    ``n^3 = 2 E(e) sqrt(1 - e^2) / pi``; the semi-axes are ``m c`` and ``n c``
    with ``c`` of eq 11.
    """
    theta = _check_theta(theta)
    if theta == 0.5 * math.pi:
        return 1.0, 1.0  # circle, e = 0
    half = 0.5 * theta
    target = 2.0 * math.log(math.tan(half))  # ln(A / B) = ln tan^2(theta / 2) < 0
    u = _solve_log_kp(target)
    kp = math.exp(u)
    _, e2, tail, agm = _log_curvature_ratio(u)
    K = 0.5 * math.pi / agm
    E = K * (1.0 - 0.5 * e2 - tail)
    m = (2.0 * E / (math.pi * kp * kp)) ** (1.0 / 3.0)
    n = (2.0 * E * kp / math.pi) ** (1.0 / 3.0)
    return m, n


@functools.lru_cache(maxsize=1)
def shabana_constants() -> dict[str, float]:
    """Constants of the Shabana-Berzeri-Sany curve fits (eq 13).

    Returns
    -------
    dict of str to float
        ``A_m, B_m, C_m, D_m, A_n, B_n, C_n, D_n`` from
        ``data/shabana_fit_constants.csv`` [-].
    """
    return {
        row["constant"]: float(row["value"]) for row in _read_csv_rows("shabana_fit_constants.csv")
    }


def hertz_mn_shabana(theta: float) -> tuple[float, float]:
    """Hertz coefficients ``m, n`` from the curve fits of eq 13 (Shabana et al. 2001).

    Parameters
    ----------
    theta : float
        ``theta = acos((B - A) / (A + B))`` [rad], ``0 < theta <= pi/2``.

    Returns
    -------
    m, n : float
        ``alpha(theta)`` (eq 13a) and ``beta(theta)`` (eq 13b) [-]; ``m`` belongs
        to the direction of the smaller relative curvature.  Off the exact values
        by up to 7.8 % (m) and 5.8 % (n).

    Notes
    -----
    ``m = A_m tan(theta - pi/2) + B_m / theta^C_m + D_m`` (13a),
    ``n = 1 / (A_n tan(theta - pi/2) + 1) + B_n theta^C_n + D_n sin(theta)`` (13b).
    """
    theta = _check_theta(theta)
    c = shabana_constants()
    t = math.tan(theta - 0.5 * math.pi)
    m = c["A_m"] * t + c["B_m"] / theta ** c["C_m"] + c["D_m"]  # eq 13a
    n = 1.0 / (c["A_n"] * t + 1.0) + c["B_n"] * theta ** c["C_n"] + c["D_n"] * math.sin(theta)
    return m, n  # eq 13b for n


def hertz_mn(theta: float, hertz: HertzMethod = "exact") -> tuple[float, float]:
    """Hertz coefficients by the named method.

    Parameters
    ----------
    theta : float
        Hertz angle [rad], ``0 < theta <= pi/2``.
    hertz : {"exact", "shabana"}, default "exact"
        :func:`hertz_mn_exact` or :func:`hertz_mn_shabana`.

    Returns
    -------
    m, n : float
        Hertz coefficients [-].
    """
    if hertz == "exact":
        return hertz_mn_exact(theta)
    if hertz == "shabana":
        return hertz_mn_shabana(theta)
    raise ValueError(f"hertz must be 'exact' or 'shabana', got {hertz!r}")


# ---------------------------------------------------------------------------
# Kalker's creep coefficients C11, C22, C23
# ---------------------------------------------------------------------------

_KALKER_NAMES = ("C11", "C22", "C23", "C33")
_KALKER_NU = (0.0, 0.25, 0.5)
_NU_SUFFIX = ("nu0", "nu025", "nu05")


@dataclass(frozen=True)
class KalkerTable:
    """Kalker's table of linear creep coefficients, as interpolation nodes.

    Attributes
    ----------
    a_over_b : ndarray, shape (19,)
        Semi-axis ratio of the nodes, increasing from 0.1 to 10 [-]
        (``a`` rolling, ``b`` lateral); the ``b/a`` branch gives ``1 / ratio``.
    x : ndarray, shape (19,)
        ``ln(a / b)`` of the nodes.
    nu : ndarray, shape (3,)
        Poisson's ratios of the columns, ``0, 0.25, 0.5``.
    C11, C22, C23, C33 : ndarray, shape (19, 3)
        Coefficient at node ``k`` (row) and ``nu`` column (column) [-].
    """

    a_over_b: FloatArray
    x: FloatArray
    nu: FloatArray
    C11: FloatArray
    C22: FloatArray
    C23: FloatArray
    C33: FloatArray


def _readonly(arr: FloatArray) -> FloatArray:
    arr.setflags(write=False)
    return arr


@functools.lru_cache(maxsize=1)
def kalker_table() -> KalkerTable:
    """Load ``data/kalker_coefficients.csv`` as 19 nodes in increasing ``a / b``.

    The ``a/b`` branch supplies ``a / b = ratio`` (0.1 ... 1), the ``b/a`` branch
    ``a / b = 1 / ratio`` (ratio 0.9 ... 0.1, i.e. 1.11 ... 10); the row
    ``a / b = 1``, present in both branches, is used once.

    Returns
    -------
    KalkerTable
        The nodes (read-only arrays).
    """
    nodes: dict[float, list[list[float]]] = {}
    for row in _read_csv_rows("kalker_coefficients.csv"):
        ratio = float(row["ratio"])
        if row["branch"] == "a/b":
            a_over_b = ratio
        elif row["branch"] == "b/a":
            if ratio == 1.0:
                continue  # duplicate of the a/b = 1 row
            a_over_b = 1.0 / ratio
        else:
            raise ValueError(f"unknown branch {row['branch']!r} in kalker_coefficients.csv")
        nodes[a_over_b] = [[float(row[f"{c}_{s}"]) for s in _NU_SUFFIX] for c in _KALKER_NAMES]
    keys = sorted(nodes)
    values = np.array([nodes[k] for k in keys])  # (19, 4 coefficients, 3 nu)
    if len(keys) != 19:
        raise ValueError(
            f"kalker_coefficients.csv: expected 19 distinct a/b nodes, got {len(keys)}"
        )
    ratios: FloatArray = np.array(keys, dtype=float)
    return KalkerTable(
        a_over_b=_readonly(ratios),
        x=_readonly(np.log(ratios)),
        nu=_readonly(np.array(_KALKER_NU)),
        C11=_readonly(values[:, 0, :].copy()),
        C22=_readonly(values[:, 1, :].copy()),
        C23=_readonly(values[:, 2, :].copy()),
        C33=_readonly(values[:, 3, :].copy()),
    )


def _natural_spline_second_derivatives(x: FloatArray, y: FloatArray) -> FloatArray:
    """Second derivatives ``M_k`` at the nodes of the natural cubic spline through (x, y).

    Solves the tridiagonal system
    ``h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1}
    = 6 [(y_{k+1} - y_k) / h_k - (y_k - y_{k-1}) / h_{k-1}]``, ``k = 1 .. N-2``,
    with ``M_0 = M_{N-1} = 0`` (Thomas algorithm; the matrix is diagonally dominant).
    """
    n = len(x)
    h = np.diff(x)
    M = np.zeros(n)
    if n < 3:
        return M
    diag = 2.0 * (h[:-1] + h[1:])
    rhs = 6.0 * (np.diff(y)[1:] / h[1:] - np.diff(y)[:-1] / h[:-1])
    sub = h[1:-1]  # off-diagonals (symmetric)
    # Forward elimination.
    d = diag.copy()
    r = rhs.copy()
    for i in range(1, n - 2):
        w = sub[i - 1] / d[i - 1]
        d[i] -= w * sub[i - 1]
        r[i] -= w * r[i - 1]
    # Back substitution.
    inner = np.zeros(n - 2)
    inner[-1] = r[-1] / d[-1]
    for i in range(n - 4, -1, -1):
        inner[i] = (r[i] - sub[i] * inner[i + 1]) / d[i]
    M[1:-1] = inner
    return M


@dataclass(frozen=True)
class _KalkerSplines:
    """Precomputed natural-spline data, as plain Python lists for fast scalar use."""

    x: list[float]
    y: dict[str, list[list[float]]]  # y[name][j][k]: nu column j, node k
    M: dict[str, list[list[float]]]  # second derivatives, same layout


@functools.lru_cache(maxsize=1)
def _kalker_splines() -> _KalkerSplines:
    table = kalker_table()
    x = table.x
    ys: dict[str, list[list[float]]] = {}
    Ms: dict[str, list[list[float]]] = {}
    for name in ("C11", "C22", "C23"):
        col = getattr(table, name)
        ys[name] = [col[:, j].tolist() for j in range(3)]
        Ms[name] = [_natural_spline_second_derivatives(x, col[:, j]).tolist() for j in range(3)]
    return _KalkerSplines(x=x.tolist(), y=ys, M=Ms)


def kalker_coefficients(a_over_b: float, nu: float) -> tuple[float, float, float]:
    """Kalker's linear creep coefficients ``C11, C22, C23`` interpolated in his table.

    Parameters
    ----------
    a_over_b : float
        Semi-axis ratio ``a / b`` [-], > 0 (``a`` rolling direction, ``b`` lateral).
    nu : float
        Poisson's ratio [-], ``0 <= nu <= 0.5``.

    Returns
    -------
    C11, C22, C23 : float
        Longitudinal, lateral and lateral-spin coefficients [-]
        (``f11 = G a b C11``, ``f22 = G a b C22``, ``f23 = G (a b)^1.5 C23``).

    Notes
    -----
    Interpolation scheme (shared with the Rust core, which implements it
    independently):

    1. ``x = ln(a / b)``, clamped to ``[ln 0.1, ln 10]``: outside the table the
       end value is used.
    2. For each coefficient and each of the three ``nu`` columns of the table
       (0, 0.25, 0.5), the natural cubic spline in ``x`` (zero second derivative
       at both ends) through the 19 nodes of :func:`kalker_table`.
    3. In ``nu``, the quadratic Lagrange polynomial through ``nu = 0, 0.25, 0.5``.

    Exact at the table nodes.
    """
    a_over_b = float(a_over_b)
    nu = float(nu)
    if not (a_over_b > 0.0 and math.isfinite(a_over_b)):
        raise ValueError(f"a/b must be finite and > 0, got {a_over_b}")
    if not (0.0 <= nu <= 0.5):
        raise ValueError(f"nu must satisfy 0 <= nu <= 0.5, got {nu}")
    sp = _kalker_splines()
    xs = sp.x
    x = min(max(math.log(a_over_b), xs[0]), xs[-1])  # clamp to the table range
    k = min(max(bisect.bisect_right(xs, x) - 1, 0), len(xs) - 2)  # interval [x_k, x_k+1]
    x0, x1 = xs[k], xs[k + 1]
    h = x1 - x0
    t0, t1 = x1 - x, x - x0  # distances to the interval ends
    # Lagrange basis in nu through 0, 0.25, 0.5.
    w0 = (nu - 0.25) * (nu - 0.5) / ((0.0 - 0.25) * (0.0 - 0.5))
    w1 = (nu - 0.0) * (nu - 0.5) / ((0.25 - 0.0) * (0.25 - 0.5))
    w2 = (nu - 0.0) * (nu - 0.25) / ((0.5 - 0.0) * (0.5 - 0.25))
    out = []
    for name in ("C11", "C22", "C23"):
        vals = []
        for j in range(3):
            y, M = sp.y[name][j], sp.M[name][j]
            # Natural cubic spline on [x_k, x_k+1] in terms of the node values and
            # second derivatives M_k.
            s = (
                M[k] * t0**3 / (6.0 * h)
                + M[k + 1] * t1**3 / (6.0 * h)
                + (y[k] / h - M[k] * h / 6.0) * t0
                + (y[k + 1] / h - M[k + 1] * h / 6.0) * t1
            )
            vals.append(s)
        out.append(w0 * vals[0] + w1 * vals[1] + w2 * vals[2])
    return out[0], out[1], out[2]


# ---------------------------------------------------------------------------
# One wheel/rail contact: eqs 11-14 and Kalker's creep coefficients
# ---------------------------------------------------------------------------


def contact_patch(
    Q: float,
    wheel_radius: float,
    rail_head_radius: float,
    E: float = 2.1e11,
    nu: float = 0.3,
    hertz: HertzMethod = "exact",
    yaw: float = 0.0,
) -> dict[str, float]:
    """Hertz contact ellipse and Kalker creep coefficients of one wheel on the rail.

    Geometry (docs/model.md, "Contact geometry"): the wheel is a pure cone, rolling radius
    ``wheel_radius`` and transverse curvature 0; the rail is straight (rolling
    curvature 0) with transverse head radius ``rail_head_radius``.

    Parameters
    ----------
    Q : float
        Normal load on the wheel [N], > 0.
    wheel_radius : float
        Rolling radius of the wheel at the contact point, ``r_i`` [m], > 0.
    rail_head_radius : float
        Transverse radius of the rail head, ``r'_r`` [m], > 0.
    E : float, default 2.1e11
        Young's modulus of wheel and rail [Pa].
    nu : float, default 0.3
        Poisson's ratio of wheel and rail [-], ``0 <= nu <= 0.5``.
    hertz : {"exact", "shabana"}, default "exact"
        Hertz coefficients from elliptic integrals (:func:`hertz_mn_exact`) or the
        paper's curve fit (eq 13, :func:`hertz_mn_shabana`).
    yaw : float, default 0.0
        Angle ``phi`` between the normal planes of the principal curvatures of
        wheel and rail (eq 14): the wheelset's yaw angle [rad].

    Returns
    -------
    dict of str to float
        ``"a"``, ``"b"``: semi-axes in the rolling and lateral direction [m];
        ``"c"``: ``cbrt(3 pi Q (K1 + K2) / (4 K3))`` of eq 11 [m];
        ``"K3"``, ``"K4"``: eqs 12 and 14 (corrected) [1/m];
        ``"theta"``: ``acos(K4 / K3)`` [rad];
        ``"m"``, ``"n"``: Hertz coefficients [-];
        ``"C11"``, ``"C22"``, ``"C23"``: Kalker coefficients at ``a / b`` and
        ``nu`` [-]; ``"G"``: shear modulus ``E / (2 (1 + nu))`` [Pa];
        ``"f11"``, ``"f22"``: creep coefficients ``G a b C11``, ``G a b C22`` [N];
        ``"f23"``: spin coefficient ``G (a b)^1.5 C23`` [N m].
    """
    Q, r_w, r_rail = float(Q), float(wheel_radius), float(rail_head_radius)
    E, nu, yaw = float(E), float(nu), float(yaw)
    for name, value in (("Q", Q), ("wheel_radius", r_w), ("rail_head_radius", r_rail), ("E", E)):
        if not (value > 0.0 and math.isfinite(value)):
            raise ValueError(f"{name} must be finite and > 0, got {value}")
    if not (0.0 <= nu <= 0.5):
        raise ValueError(f"nu must satisfy 0 <= nu <= 0.5, got {nu}")
    if not math.isfinite(yaw):
        raise ValueError(f"yaw must be finite, got {yaw}")

    # Principal curvatures [1/m]: wheel rolling 1/r_i, wheel transverse 1/r'_i = 0,
    # rail rolling 1/r_r = 0, rail transverse 1/r'_r.
    rho_w, rho_w_t = 1.0 / r_w, 0.0
    rho_r, rho_r_t = 0.0, 1.0 / r_rail

    K3 = 0.5 * (rho_w + rho_w_t + rho_r + rho_r_t)  # eq 12
    d_w = rho_w - rho_w_t
    d_r = rho_r - rho_r_t
    # Eq 14 with the factor 2 on the cross term (docs/model.md, "Contact geometry").
    K4 = 0.5 * math.sqrt(max(d_w**2 + d_r**2 + 2.0 * d_w * d_r * math.cos(2.0 * yaw), 0.0))
    theta = hertz_theta(K3, K4)
    m, n = hertz_mn(theta, hertz)

    k1_plus_k2 = 2.0 * (1.0 - nu**2) / (math.pi * E)  # eq 11, one material
    c = (3.0 * math.pi * Q * k1_plus_k2 / (4.0 * K3)) ** (1.0 / 3.0)  # eq 11
    # m belongs to the direction of the smaller relative curvature.
    if rho_w <= rho_r_t:  # rolling curvature is the smaller one
        a, b = m * c, n * c
    else:
        a, b = n * c, m * c

    G = E / (2.0 * (1.0 + nu))
    C11, C22, C23 = kalker_coefficients(a / b, nu)
    ab = a * b
    return {
        "a": a,
        "b": b,
        "c": c,
        "K3": K3,
        "K4": K4,
        "theta": theta,
        "m": m,
        "n": n,
        "C11": C11,
        "C22": C22,
        "C23": C23,
        "G": G,
        "f11": G * ab * C11,
        "f22": G * ab * C22,
        "f23": G * ab**1.5 * C23,
    }
