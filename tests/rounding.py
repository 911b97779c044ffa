"""Rounding bounds for the floating-point comparisons of the test suite.

Every tolerance of the suite follows from a rounding bound: the machine epsilon times the
norms involved, times a stated constant for the operation count or times a condition
number. None comes from what one processor printed: OpenBLAS and NumPy pick their kernels
(FMA or not, 128, 256 or 512-bit) by processor, so results that pass through NumPy's
linear algebra differ in the last bits from one x86-64 processor to the next; only bounds
hold on all of them.

Conventions: ``EPS = 2**-52`` (NumPy's ``finfo(float).eps``, twice the unit roundoff
``U = 2**-53``); ``gamma(k) = k U / (1 - k U)`` bounds the relative error of a sum or
dot product of ``k`` terms, or of ``k`` chained operations (Higham, Accuracy and Stability
of Numerical Algorithms, 2nd ed., section 3.1).

Eigenvalues: the Hessenberg reduction and QR iteration (LAPACK's ``dgeev`` in NumPy, the
Rust core's own) on the balanced matrix ``B = D^-1 A D`` are backward stable: they return
the exact eigenvalues of ``B + E`` with ``||E||_2 <= n^2 EPS ||B||_2`` (Wilkinson's
``p(n) = n^2`` for the reduction and the sweeps, which also covers the two state
matrices' own rounding, ``EPS |B|`` entry by entry). To first order a simple eigenvalue
then moves by at most ``kappa ||E||_2``, with ``kappa = ||x|| ||y|| / |y^H x|`` its
condition number (``x``, ``y`` its right and left eigenvectors in ``B``). Two such solvers
differ by at most twice that (:func:`eigenvalue_bounds`). On the 1200 (set, speed) pairs
of tests/test_model.py the largest difference is 0.2 of this bound (a check that the
bound is not vacuous, not where it comes from).

Stability boundaries: a boundary ``V`` is where the spectral abscissa ``alpha(V)`` crosses
zero. An error ``delta`` in ``alpha`` moves the computed crossing by
``delta / |alpha'(V)|``, so the two solvers' boundaries differ by at most their
eigenvalue bound over ``|Re dlambda/dV|`` (:func:`boundary_rtol`), plus the reference's
bisection tolerance.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg import matrix_balance

#: Machine epsilon of float64, 2**-52.
EPS = float(np.finfo(np.float64).eps)
#: Unit roundoff, 2**-53.
U = EPS / 2.0

#: Relative bisection tolerance of ``bogie_rs.reference.stability_intervals`` and
#: ``critical_speed`` (their ``xtol``): the bracket is narrower than this relative to
#: its speed, and its midpoint is returned.
REFERENCE_XTOL = 1e-13


def gamma(k: int) -> float:
    """Higham's ``gamma_k = k U / (1 - k U)``: the relative error bound of ``k`` chained
    roundings (a sum or dot product of ``k`` terms, a product of ``k`` factors)."""
    assert k * U < 1.0
    return k * U / (1.0 - k * U)


def eigen_conditions(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """The eigenvalues of ``A``, their condition numbers in the balanced matrix
    ``B = D^-1 A D`` (powers of two, as LAPACK's and the core's balancing), and
    ``||B||_2``. ``kappa`` is ``inf`` where the eigenvector matrix is singular (a
    defective eigenvalue)."""
    A = np.asarray(A, dtype=np.float64)
    B, _ = matrix_balance(A, permute=False, separate=True)
    lam, W = np.linalg.eig(B)
    try:
        Y = np.linalg.inv(W)  # rows: the left eigenvectors, scaled so that Y W = I
    except np.linalg.LinAlgError:
        return lam, np.full(len(lam), np.inf), float(np.linalg.norm(B, 2))
    kappa = np.linalg.norm(W, axis=0) * np.linalg.norm(Y, axis=1)
    return lam, kappa, float(np.linalg.norm(B, 2))


def eigenvalue_bounds(A: np.ndarray, solvers: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """The eigenvalues of ``A`` (NumPy) and, for each, the first-order bound on the
    difference between ``solvers`` backward-stable QR solvers' values of it:
    ``solvers * n^2 * EPS * ||B||_2 * kappa`` (module docstring). Sorted as NumPy returns
    them."""
    lam, kappa, norm_b = eigen_conditions(A)
    return lam, solvers * len(lam) ** 2 * EPS * norm_b * kappa


def crossing(state_matrix: Callable[[float], np.ndarray], V: float) -> tuple[complex, float, float]:
    """At a stability boundary ``V``: the crossing eigenvalue (the one nearest the
    imaginary axis), the bound on its real part from two solvers (as
    :func:`eigenvalue_bounds`), and ``|Re dlambda/dV|`` (first-order perturbation with
    ``dA/dV`` from a central difference: ``A(V)`` is ``A0 + A1 / V`` in both contact
    laws, so the difference's truncation error is ``O(h^2)``, far below what a tolerance
    needs)."""
    A = np.asarray(state_matrix(V), dtype=np.float64)
    B, (d, _) = matrix_balance(A, permute=False, separate=True)
    h = 1e-6 * V
    dA = (np.asarray(state_matrix(V + h)) - np.asarray(state_matrix(V - h))) / (2.0 * h)
    dB = dA * d[None, :] / d[:, None]
    lam, W = np.linalg.eig(B)
    Y = np.linalg.inv(W)
    i = int(np.argmin(np.abs(lam.real)))
    kappa = float(np.linalg.norm(W[:, i]) * np.linalg.norm(Y[i, :]))
    bound = 2 * len(lam) ** 2 * EPS * float(np.linalg.norm(B, 2)) * kappa
    slope = abs(complex(Y[i, :] @ dB @ W[:, i]).real)
    return complex(lam[i]), bound, slope


def boundary_rtol(state_matrix: Callable[[float], np.ndarray], V: float) -> float:
    """Relative tolerance on a stability boundary at ``V`` m/s found by the core and by
    the reference's bisection: the two solvers' bound on the crossing eigenvalue's real
    part over ``V |Re dlambda/dV|``, plus the bisection's tolerance. ``inf`` for a
    tangential crossing (``Re dlambda/dV = 0``: the boundary is not determined)."""
    _, bound, slope = crossing(state_matrix, V)
    if slope == 0.0:
        return float("inf")
    return bound / (V * slope) + REFERENCE_XTOL


#: Roundings in one entry of the matrices of eqs 7-10 and of A(V) = M^-1 (...): the
#: longest entry, ``k_s l^2 / 4 + 2 k_x s_a^2 + K_b + f11 s l delta0 / (2 r0)``, takes 14
#: operations, the division by the mass one more (the creep coefficients ``mu Q`` one).
MATRIX_OPS = 16


def term_scales(
    p: object, f11: float | None = None, f22: float | None = None, f23: float = 0.0
) -> dict[str, np.ndarray]:
    """The sum of the magnitudes of the terms of every entry of M, C0, C1 and K
    (eqs 7-10, the core's and the reference's layout; creep coefficients ``mu Q`` unless
    given), and of the state matrix's lower blocks ``M^-1 K``, ``M^-1 C0``, ``M^-1 C1``
    (keys "M", "C0", "C1", "K", "A_K", "A_C0", "A_C1"). An entry computed in another order
    differs by at most ``gamma(MATRIX_OPS)`` times this: cancellation within an entry
    (``k_s l / 2 - 2 f22``, ``k_s l^2 / 4 - K_b``) makes the entry itself no scale."""
    g = {n: abs(float(getattr(p, n))) for n in ("m_f", "m_r", "I_f", "I_r", "k_x", "k_y")}
    g.update({n: abs(float(getattr(p, n))) for n in ("c_x", "c_y", "k_s", "c_s", "K_b")})
    g.update({n: abs(float(getattr(p, n))) for n in ("s", "s_a", "l", "r0", "delta0")})
    fx = abs(f11) if f11 is not None else abs(float(p.mu_x) * float(p.Q))  # type: ignore[attr-defined]
    fy = abs(f22) if f22 is not None else abs(float(p.mu_y) * float(p.Q))  # type: ignore[attr-defined]
    fs = abs(f23)
    l, s, s_a = g["l"], g["s"], g["s_a"]  # noqa: E741 (the paper's symbol)
    cone = fx * s * g["delta0"] / g["r0"]
    a_c, b_c = 2 * g["c_y"] + g["c_s"], g["c_s"] * l / 2
    h_c = g["c_s"] * l**2 / 4
    y_c = h_c + 2 * g["c_x"] * s_a**2
    a_k, b_k = 2 * g["k_y"] + g["k_s"], g["k_s"] * l / 2
    h_k = g["k_s"] * l**2 / 4 + g["K_b"]
    y_k = h_k + 2 * g["k_x"] * s_a**2
    M = np.diag([g["m_f"], g["m_r"], g["I_f"], g["I_r"]])
    C0 = np.array(
        [[a_c, g["c_s"], b_c, b_c], [g["c_s"], a_c, b_c, b_c], [b_c, b_c, y_c, h_c],
         [b_c, b_c, h_c, y_c]]
    )  # fmt: skip
    C1 = np.array(
        [[2 * fy, 0, fy * l + 2 * fs, 0], [0, 2 * fy, 0, fy * l + 2 * fs],
         [0, 0, fx * s**2 / 2, 0], [0, 0, 0, fx * s**2 / 2]]
    )  # fmt: skip
    K = np.array(
        [[a_k, g["k_s"], b_k + 2 * fy, b_k], [g["k_s"], a_k, b_k, b_k + 2 * fy],
         [b_k + cone, b_k, y_k + cone * l / 2, h_k], [b_k, b_k + cone, h_k, y_k + cone * l / 2]]
    )  # fmt: skip
    inv_m = 1.0 / np.diag(M)[:, None]
    return {"M": M, "C0": C0, "C1": C1, "K": K, "A_K": inv_m * K, "A_C0": inv_m * C0,
            "A_C1": inv_m * C1}  # fmt: skip


def state_matrix_scale(p: object, V: float, **creep: float) -> np.ndarray:
    """:func:`term_scales` of the whole 8 x 8 state matrix ``A(V)`` of eq 15 (the upper
    blocks are exact: 0 and I)."""
    t = term_scales(p, **creep)
    out = np.zeros((8, 8))
    out[4:, :4] = t["A_K"]
    out[4:, 4:] = t["A_C0"] + t["A_C1"] / V
    return out


def hertz_rtol(theta: float, hertz: str = "exact") -> float:
    """Rounding bound on the difference of two computations of Hertz's m and n at the
    angle ``theta`` (rad), relative.

    ``hertz="shabana"``: both sides evaluate eq 13 in the same order (the same rounded
    ``theta - pi/2``), each term within gamma(8); relative to m or n that is
    ``gamma(8)`` times the terms' magnitudes over the value (the terms cancel in part at
    small angles).

    ``hertz="exact"``: ``(8 L + 16) EPS`` with
    ``L = |ln tan(theta / 2)|``. Each side solves for the eccentricity in a logarithmic
    variable (the reference in ``ln k'`` to ``4 EPS |ln k'|``, ``|ln k'| <= 4 L / 3``; the
    core in ``ln(1 - e^2)`` to a few ulps), which enters ``m^3``, ``n^3`` with weight up to
    2 (so ``ln m``, ``ln n`` with 2/3): ``4 L EPS``; and evaluates the elliptic integrals
    (AGM or Carlson's duplication: contractions, which do not accumulate rounding) and the
    cube roots within ``8 EPS``. Against mpmath at 40 digits both sides are within 6.3 EPS
    from 1e-9 rad to pi/2 (a check that the bound is not vacuous)."""
    if hertz == "shabana":
        from bogie_rs.reference.contact import hertz_mn_shabana, shabana_constants

        c = shabana_constants()
        t = abs(np.tan(theta - 0.5 * np.pi))
        m, n = hertz_mn_shabana(theta)
        terms_m = abs(c["A_m"]) * t + abs(c["B_m"]) / theta ** c["C_m"] + abs(c["D_m"])
        first = 1.0 / abs(c["A_n"] * -t + 1.0)  # 1 / (A_n tan + 1): error (1 + |A_n tan|) first^2
        terms_n = first**2 * (1.0 + abs(c["A_n"]) * t) + abs(c["B_n"]) * theta ** c["C_n"]
        terms_n += abs(c["D_n"])
        return 2.0 * gamma(8) * max(terms_m / abs(m), terms_n / abs(n))
    return (8.0 * abs(np.log(np.tan(0.5 * theta))) + 16.0) * EPS


def contact_rtol(theta: float, hertz: str = "exact") -> float:
    """Rounding bound on two computations of a contact patch's semi-axes, Hertz
    coefficients, Kalker coefficients and creep coefficients f11, f22, f23 (relative), at
    the patch's angle ``theta``: the reference takes ``theta = acos(K4 / K3)``, which
    turns the ratio's rounding into ``U / (theta sin theta)`` relative (the core's
    ``2 atan(sqrt(A / B))`` is well conditioned), ``|d ln m / d ln theta| <= 1``; the
    Hertz bound on top; the Kalker coefficients move with ``a / b`` by less than its error
    (``|d ln C / d ln(a/b)| < 1``) plus their spline's rounding (a tridiagonal solve over
    the table's nodes and a cubic: ``gamma(40)`` each side); ``f = G a b C`` sums three of
    these."""
    geometry = hertz_rtol(theta, hertz) + EPS / (theta * np.sin(theta)) + gamma(16)
    return 3.0 * geometry + 2.0 * gamma(40)


def squarings(A: np.ndarray) -> int:
    """The number s of squarings of a [13/13] Pade scaling-and-squaring exponential of A
    (``||A 2^-s||_1 <= theta_13 = 5.37``: the reference's expm and nalgebra's, Higham
    2005)."""
    from bogie_rs.reference.linear import _THETA_13

    norm = float(np.linalg.norm(A, 1))
    return max(0, int(np.ceil(np.log2(norm / _THETA_13)))) if norm > 0.0 else 0


def expm_rtol(A: np.ndarray) -> float:
    """Rounding bound on a scaling-and-squaring exp(A), relative to the norm of the
    result. The [13/13] Pade approximant ``R_0`` of ``A 2^-s`` (13 matrix powers summed and
    one n x n solve) rounds within ``d_0 = (13 + n) EPS`` of its size. Squaring
    ``R_k + E_k`` gives ``R_k^2 + R_k E_k + E_k R_k + gamma(n) |R_k|^2``, so relative to
    ``R_{k+1} = R_k^2``: ``d_{k+1} = (2 d_k + gamma(n)) ||R_k||^2 / ||R_{k+1}||`` (1-norm;
    the ratio is 1 for a normal A and larger for a non-normal one, whose intermediate
    powers are larger than their squares). The ``R_k`` are taken as the reference's
    exponentials of ``A 2^(k-s)``."""
    from bogie_rs.reference.linear import expm

    n, s = len(A), squarings(A)
    d = (13 + n) * EPS
    norm = float(np.linalg.norm(expm(A / 2.0**s), 1))
    for k in range(s):
        nxt = float(np.linalg.norm(expm(A / 2.0 ** (s - k - 1)), 1))
        d = (2 * d + gamma(n)) * norm**2 / nxt
        norm = nxt
    return d


def propagated_expm_rtol(A: np.ndarray, dt: float, steps: int, x0: np.ndarray) -> float:
    """Rounding bound on ``x_k = E^k x0``, ``E = expm(A dt)`` (the core's analytic
    solution), against ``expm(A k dt) x0`` (the reference's), relative to the response's
    largest entry (infinity norms). Each product ``E x_j`` adds a local error of
    ``(expm_rtol(A dt) ||E|| + gamma(n) || |E| ||) ||x_j||``, which the later products
    carry along by ``||E^(k-1-j)||``; the reference's ``expm(A t_k)`` is within
    ``expm_rtol(A t_k) ||expm(A t_k)||``, at most its value at the end times the largest
    ``||E^k||`` (the bound grows with t)."""
    from bogie_rs.reference.linear import expm

    E = expm(A * dt)
    powers = np.empty(steps + 1)
    states = np.empty(steps + 1)
    P, x = np.eye(len(A)), np.asarray(x0, dtype=np.float64)
    for k in range(steps + 1):
        powers[k] = np.linalg.norm(P, np.inf)
        states[k] = np.abs(x).max()
        P, x = E @ P, E @ x
    local = expm_rtol(A * dt) * np.linalg.norm(E, np.inf) + gamma(len(A)) * np.linalg.norm(
        np.abs(E), np.inf
    )
    carried = np.convolve(powers[:steps], local * states[:steps])[:steps]
    core = float(carried.max()) if steps else 0.0
    reference = expm_rtol(A * dt * steps) * float(powers.max()) * float(states[0])
    return (core + reference) / float(states.max())


#: Roundings of one RK4 step relative to the state: four stages, each a right-hand side
#: (a MATRIX_OPS entry times an 8-term row) at a state offset by a stage, and the update's
#: six-term sum.
RK4_OPS = 4 * (MATRIX_OPS + 8 + 2) + 6


def rk4_bound(steps: int) -> float:
    """Rounding bound on two RK4 runs of the same equations, relative to the amplitude:
    gamma(RK4_OPS) per step, carried along by the response (which the amplitude
    normalisation follows), over ``steps`` steps."""
    return steps * gamma(RK4_OPS)


def frequency_rtol(state_matrix: Callable[[float], np.ndarray], V: float) -> float:
    """Relative rounding bound on the frequency (Im lambda) of the crossing eigenvalue at
    a stability boundary V, computed at the boundary as found: the two solvers' bound on
    the eigenvalue, plus its speed derivative times the boundary's own bound
    (:func:`boundary_rtol`)."""
    lam, bound, _ = crossing(state_matrix, V)
    nu = boundary_rtol(state_matrix, V) * V
    h = 1e-6 * V
    moved = []
    for u in (V - h, V + h):
        z = np.linalg.eigvals(np.asarray(state_matrix(u), dtype=np.float64))
        moved.append(z[np.argmin(np.abs(z - lam))])
    d_imag = abs((moved[1] - moved[0]).imag) / (2 * h)
    return (bound + d_imag * nu) / abs(lam.imag)
