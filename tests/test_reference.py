"""Tests of the pure-NumPy reference model (bogie_rs.reference) on its own.

These tests check the oracle against the paper itself (eqs 1-6 against eqs 7-10),
against closed forms (matrix exponential) and against the known properties of the
default parameter set; they never use the compiled core.
"""

from __future__ import annotations

import math
import sys
import types
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from param_sets import WINDOW_SET
from rounding import EPS, boundary_rtol, eigen_conditions, expm_rtol, gamma

from bogie_rs.reference import (
    creepages,
    critical_speed,
    damping_matrices,
    eigenvalues,
    expm,
    mass_matrix,
    max_real_part,
    residual,
    simulate_analytic,
    simulate_rk4,
    speed_grid,
    stability_intervals,
    state_matrix,
    stiffness_matrix,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SYMBOLS = "m_f m_r I_f I_r k_x k_y c_x c_y k_s c_s K_b s s_a l r0 delta0 Q mu_x mu_y".split()
_PACKAGE_TOML = Path(__file__).resolve().parents[1] / "python/bogie_rs/data/default_bogie.toml"


def default_values() -> dict[str, float]:
    """The paper's symbols from the default TOML file, as floats."""
    with _PACKAGE_TOML.open("rb") as fh:
        data = tomllib.load(fh)
    return {name: float(data[name]) for name in SYMBOLS}


def make_params(**overrides: float) -> types.SimpleNamespace:
    """Default parameters with some values replaced."""
    values = default_values()
    values.update(overrides)
    return types.SimpleNamespace(**values)


def random_params(rng: np.random.Generator, spread: float = 1.0) -> types.SimpleNamespace:
    """Default parameters each scaled by an independent factor exp(U(-spread, spread))."""
    values = {k: v * math.exp(rng.uniform(-spread, spread)) for k, v in default_values().items()}
    return types.SimpleNamespace(**values)


def central_jacobian(f: Callable[[np.ndarray], np.ndarray], x: np.ndarray) -> np.ndarray:
    """Central-difference Jacobian of f at x (columns = coordinates of x)."""
    columns = []
    for j in range(len(x)):
        h = 1e-3 * (1.0 + abs(x[j]))
        e = np.zeros_like(x)
        e[j] = h
        columns.append((f(x + e) - f(x - e)) / (2.0 * h))
    return np.column_stack(columns)


#: Roundings in one component of residual(): about a dozen terms, each a product of up
#: to four factors, the creep forces a chain of a few more.
RESIDUAL_OPS = 24
#: Step of central_jacobian, relative to 1 + |x_j|.
STEP = 1e-3


def residual_scale(
    p: types.SimpleNamespace, V: float, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> np.ndarray:
    """Per equation, the sum of the magnitudes of residual()'s terms,
    ``|M| |qdd| + (|C0| + |C1| / V) |qd| + |K| |q|``: its rounding error is at most
    ``gamma(RESIDUAL_OPS)`` times this."""
    C0, C1 = damping_matrices(p)
    return (
        np.abs(mass_matrix(p)) @ np.abs(qdd)
        + (np.abs(C0) + np.abs(C1) / V) @ np.abs(qd)
        + np.abs(stiffness_matrix(p)) @ np.abs(q)
    )


def jacobian_noise(scale: np.ndarray, x: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Rounding bound on central_jacobian() of the (linear) residual, entry by entry: the
    two evaluations' errors, ``gamma(RESIDUAL_OPS) * scale_i`` each (``scale`` taken at
    the perturbed points), over ``2 h``; and the difference, the division and the step
    ``(x + h) - (x - h)`` (not exactly ``2 h``: off by up to ``U (|x_j| + h)``), relative to
    the entry. No truncation error: the residual is linear."""
    h = STEP * (1.0 + np.abs(x))
    step = 2 * EPS * (np.abs(x) + h) / h + gamma(3)
    return gamma(RESIDUAL_OPS) * scale[:, None] / h[None, :] + step[None, :] * np.abs(expected)


def assert_matrix_close(actual: np.ndarray, expected: np.ndarray, noise: np.ndarray) -> None:
    """Entry-wise comparison within a rounding bound ``noise`` (same shape)."""
    assert actual.shape == expected.shape == noise.shape
    bad = np.abs(actual - expected) > noise
    assert not bad.any(), (np.argwhere(bad), actual[bad], expected[bad], noise[bad])


# ---------------------------------------------------------------------------
# Eqs 7-10 against eqs 1-6
# ---------------------------------------------------------------------------


def jacobians(p: types.SimpleNamespace, V: float, rng: np.random.Generator):
    """Numerical Jacobians of residual() w.r.t. qdd, qd and q at a random point, and the
    terms' scale of residual() over the perturbed points (for :func:`jacobian_noise`)."""
    q = rng.normal(scale=1e-3, size=4)
    qd = rng.normal(scale=1e-2, size=4)
    qdd = rng.normal(scale=1e-1, size=4)
    J_qdd = central_jacobian(lambda x: residual(p, V, q, qd, x), qdd)
    J_qd = central_jacobian(lambda x: residual(p, V, q, x, qdd), qd)
    J_q = central_jacobian(lambda x: residual(p, V, x, qd, qdd), q)
    wider = [np.abs(x) + STEP * (1.0 + np.abs(x)) for x in (q, qd, qdd)]
    scale = residual_scale(p, V, *wider)
    return J_qdd, J_qd, J_q, (scale, q, qd, qdd)


PARAMETER_CASES = ["default"] + [f"random-{seed}" for seed in range(6)]


def params_for_case(case: str) -> types.SimpleNamespace:
    if case == "default":
        return make_params()
    return random_params(np.random.default_rng(int(case.split("-")[1])), spread=1.2)


@pytest.mark.parametrize("case", PARAMETER_CASES)
@pytest.mark.parametrize("V", [0.3, 7.0, 59.22, 250.0])
def test_matrices_equal_jacobians_of_residual(case: str, V: float) -> None:
    p = params_for_case(case)
    rng = np.random.default_rng(1000 + int(V * 100))
    J_qdd, J_qd, J_q, (scale, q, qd, qdd) = jacobians(p, V, rng)
    C0, C1 = damping_matrices(p)
    for J, x, M in ((J_qdd, qdd, mass_matrix(p)), (J_qd, qd, C0 + C1 / V), (J_q, q, None)):
        expected = stiffness_matrix(p) if M is None else M
        assert_matrix_close(J, expected, jacobian_noise(scale, x, expected))


def test_damping_split_from_two_speeds() -> None:
    """C0 and C1 individually, from the Jacobians at two speeds."""
    p = random_params(np.random.default_rng(7))
    v1, v2 = 3.0, 90.0
    _, J1, _, (s1, _, x1, _) = jacobians(p, v1, np.random.default_rng(1))
    _, J2, _, (s2, _, x2, _) = jacobians(p, v2, np.random.default_rng(2))
    C1_est = (J1 - J2) / (1.0 / v1 - 1.0 / v2)
    C0_est = J1 - C1_est / v1
    C0, C1 = damping_matrices(p)
    # The two Jacobians' rounding bounds carried through the two linear combinations
    # (plus their own few roundings, relative to the terms).
    n1, n2 = jacobian_noise(s1, x1, C0 + C1 / v1), jacobian_noise(s2, x2, C0 + C1 / v2)
    noise_c1 = (n1 + n2) / abs(1.0 / v1 - 1.0 / v2) + gamma(4) * (np.abs(J1) + np.abs(J2)) / abs(
        1.0 / v1 - 1.0 / v2
    )
    assert_matrix_close(C1_est, C1, noise_c1)
    noise_c0 = n1 + noise_c1 / v1 + gamma(2) * (np.abs(J1) + np.abs(C1_est) / v1)
    assert_matrix_close(C0_est, C0, noise_c0)


def test_residual_is_linear_and_zero_at_rest() -> None:
    p = make_params()
    zero = np.zeros(4)
    np.testing.assert_array_equal(residual(p, 30.0, zero, zero, zero), np.zeros(4))
    rng = np.random.default_rng(3)
    x = [rng.normal(size=4) * 1e-3 for _ in range(3)]
    y = [rng.normal(size=4) * 1e-3 for _ in range(3)]
    lhs = residual(p, 30.0, *(2.0 * a - 3.0 * b for a, b in zip(x, y, strict=True)))
    rhs = 2.0 * residual(p, 30.0, *x) - 3.0 * residual(p, 30.0, *y)
    # Each of the three evaluations rounds within gamma(RESIDUAL_OPS) of its terms' scale;
    # the combinations 2 a - 3 b add a few roundings of the same scale.
    scale = residual_scale(
        p, 30.0, *(2.0 * np.abs(a) + 3.0 * np.abs(b) for a, b in zip(x, y, strict=True))
    )
    assert np.all(np.abs(lhs - rhs) <= 3 * gamma(RESIDUAL_OPS + 3) * scale)


@pytest.mark.parametrize("name", ["K", "C0", "C1"])
def test_jacobian_comparison_detects_a_single_sign_error(name: str) -> None:
    """The comparison above can fail: flipping any nonzero entry is caught."""
    p = random_params(np.random.default_rng(11))
    V = 40.0
    _, J_qd, J_q, (scale, q, qd, _) = jacobians(p, V, np.random.default_rng(12))
    C0, C1 = damping_matrices(p)
    K = stiffness_matrix(p)
    matrices = {"K": K, "C0": C0, "C1": C1}
    assert np.count_nonzero(matrices[name]) > 0
    for i, j in zip(*np.nonzero(matrices[name]), strict=True):
        wrong = {k: m.copy() for k, m in matrices.items()}
        wrong[name][i, j] *= -1.0
        with pytest.raises(AssertionError):
            if name == "K":
                assert_matrix_close(J_q, wrong["K"], jacobian_noise(scale, q, wrong["K"]))
            else:
                expected = wrong["C0"] + wrong["C1"] / V
                assert_matrix_close(J_qd, expected, jacobian_noise(scale, qd, expected))


def test_creepage_symmetries() -> None:
    """Eqs 5a-5d: wheels on opposite sides have opposite longitudinal creepage."""
    p = make_params()
    rng = np.random.default_rng(5)
    xi = creepages(p, 42.0, rng.normal(size=4), rng.normal(size=4))
    assert set(xi) == {"xi_x", "xi_y", "xi_s"}
    for arr in xi.values():
        assert arr.shape == (4,)
    # The same terms with the opposite sign, summed in another order: equal within the
    # rounding of a few operations (gamma(8)) of the terms' sizes (eq 5a: 1 + S psi / ...).
    np.testing.assert_allclose(xi["xi_x"][3], -xi["xi_x"][0], rtol=gamma(8))
    np.testing.assert_allclose(xi["xi_x"][2], -xi["xi_x"][1], rtol=gamma(8))
    assert xi["xi_y"][0] == xi["xi_y"][3] and xi["xi_y"][1] == xi["xi_y"][2]
    assert xi["xi_s"][0] == xi["xi_s"][3] and xi["xi_s"][1] == xi["xi_s"][2]


def test_invalid_speed_is_rejected() -> None:
    p = make_params()
    zero = np.zeros(4)
    for V in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError):
            residual(p, V, zero, zero, zero)
    with pytest.raises(ValueError):
        state_matrix(p, 0.0)


# ---------------------------------------------------------------------------
# Eq 15
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("V", [1.0, 59.22, 200.0])
def test_state_matrix_solves_equations_of_motion(V: float) -> None:
    p = random_params(np.random.default_rng(21))
    A = state_matrix(p, V)
    assert A.shape == (8, 8)
    eta = np.random.default_rng(22).normal(size=8)
    eta_dot = A @ eta
    np.testing.assert_array_equal(eta_dot[:4], eta[4:])
    r = residual(p, V, eta[:4], eta[4:], eta_dot[4:])
    # Zero up to the residual's own rounding and the error of eta_dot = A eta carried
    # through M: A's entries (M^-1 K, M^-1 C by a 4 x 4 solve) and the 8-term products
    # round within gamma(16) of |A| |eta|.
    scale = residual_scale(p, V, eta[:4], eta[4:], eta_dot[4:])
    carried = np.abs(mass_matrix(p)) @ (np.abs(A) @ np.abs(eta))[4:]
    assert np.all(np.abs(r) <= gamma(RESIDUAL_OPS) * scale + gamma(16) * carried)


def test_eigenvalues_sorted_and_complete() -> None:
    p = make_params()
    lam = eigenvalues(p, 59.22)
    assert lam.shape == (8,) and np.iscomplexobj(lam)
    keys = [(-z.real, -z.imag) for z in lam]
    assert keys == sorted(keys)
    # The same LAPACK call on the same matrix, only sorted: the same values. LAPACK returns
    # the eigenvalues of a real matrix in exact conjugate pairs.
    direct = np.linalg.eigvals(state_matrix(p, 59.22))
    np.testing.assert_array_equal(np.sort_complex(lam), np.sort_complex(direct))
    np.testing.assert_array_equal(np.sort_complex(lam), np.sort_complex(lam.conj()))
    assert max_real_part(p, 59.22) == lam[0].real


# ---------------------------------------------------------------------------
# Matrix exponential and time integration
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("w", [0.0, 1e-3, 1.0, 7.5, 100.0, 1e4])
def test_expm_rotation_generator(w: float) -> None:
    G = np.array([[0.0, -w], [w, 0.0]])
    expected = np.array([[math.cos(w), -math.sin(w)], [math.sin(w), math.cos(w)]])
    # |exp(G)| = 1; cos and sin of the libm are within an ulp.
    np.testing.assert_allclose(expm(G), expected, rtol=0, atol=expm_rtol(G) + EPS)


@pytest.mark.parametrize("seed", range(4))
def test_expm_diagonalisable(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = 6
    W = np.eye(n) + 0.3 * rng.normal(size=(n, n))
    d = rng.uniform(-20.0, 3.0, size=n)
    A = W @ np.diag(d) @ np.linalg.inv(W)
    expected = W @ np.diag(np.exp(d)) @ np.linalg.inv(W)
    # expm's bound, plus the expected value's: the inverse of W is off by up to
    # n kappa_1(W) EPS (relative), and so is the product W diag(e^d) W^-1.
    noise = expm_rtol(A) + 2 * n * np.linalg.cond(W, 1) * EPS
    np.testing.assert_allclose(expm(A), expected, rtol=0, atol=noise * np.abs(expected).max())


def test_expm_nilpotent_scalar_complex_and_inverse() -> None:
    N = np.triu(np.arange(1.0, 17.0).reshape(4, 4), k=1)
    # The series has integer entries over 2 and 6, rounded within gamma(4) of the terms.
    series = np.eye(4) + N + N @ N / 2 + N @ N @ N / 6
    tol = (expm_rtol(N) + gamma(4)) * np.abs(series).max()
    np.testing.assert_allclose(expm(N), series, rtol=0, atol=tol)
    for z in (np.array([[-3.2]]), np.array([[2.0j]])):
        exact = np.exp(z)  # within an ulp (libm)
        np.testing.assert_allclose(expm(z), exact, rtol=expm_rtol(z) + EPS)
    np.testing.assert_array_equal(expm(np.zeros((3, 3))), np.eye(3))
    A = state_matrix(make_params(), 55.0) * 0.01
    F, G = expm(A), expm(-A)
    # F G - I: the product rounds within gamma(n) |F| |G|, and each factor's own error
    # (expm_rtol of it, relative) enters times the other factor: in the 1-norm,
    # ||F G - I|| <= (gamma(n) + 2 expm_rtol(A)) || |F| |G| ||. (The 1e-12 this replaces
    # held on some processors only: OpenBLAS's kernels round |F| |G| ~ 1e5 differently.)
    product = np.linalg.norm(np.abs(F) @ np.abs(G), 1)
    bound = (gamma(len(A)) + 2 * expm_rtol(A)) * product
    assert np.linalg.norm(F @ G - np.eye(8), 1) <= bound
    with pytest.raises(ValueError):
        expm(np.zeros((2, 3)))


def test_expm_of_state_matrix_against_eigendecomposition() -> None:
    A = state_matrix(make_params(), 65.0)
    lam, W = np.linalg.eig(A)
    for t in (0.01, 0.3, 2.0):
        expected = (W @ np.diag(np.exp(lam * t)) @ np.linalg.inv(W)).real
        # expm's bound, plus the eigendecomposition's: LAPACK's eigenpairs are exact for
        # A + E, ||E|| <= n^2 EPS ||B|| in the balanced B (tests/rounding.py), which moves
        # each e^(lambda t) by t kappa ||E|| relative; the products with W and W^-1 round
        # within n kappa_1(W) EPS.
        _, kappa, norm_b = eigen_conditions(A)
        exponent = 8**2 * EPS * norm_b * float(kappa.max()) * t
        noise = expm_rtol(A * t) + 2 * 8 * np.linalg.cond(W, 1) * EPS + exponent
        np.testing.assert_allclose(expm(A * t), expected, atol=noise * np.abs(expected).max())


X0 = np.array([1e-3, -5e-4, 2e-3, 0.0, 0.0, 0.01, 0.0, -0.02])


def test_rk4_time_grid() -> None:
    p = make_params()
    assert 0.3 / 0.1 < 3.0  # floating point: N must still be 3, not 2
    t, y = simulate_rk4(p, 55.0, 0.3, 0.1, X0)
    np.testing.assert_array_equal(t, np.arange(4) * 0.1)  # t_k = k dt, one rounding each
    assert y.shape == (4, 8)
    np.testing.assert_array_equal(y[0], X0)
    t, y = simulate_rk4(p, 55.0, 0.25, 0.1, X0)
    assert len(t) == 3 and y.shape == (3, 8)


def test_analytic_solution_at_zero_and_shape() -> None:
    p = make_params()
    y = simulate_analytic(p, 55.0, [0.0, 0.1, 0.2], X0)
    assert y.shape == (3, 8)
    np.testing.assert_array_equal(y[0], X0)  # expm(0) = I exactly (no squaring, c0 / c0)
    # semigroup property: eta(0.2) = expm(0.1 A) eta(0.1), within the two sides' expm
    # bounds (one of 0.2 A, two of 0.1 A) and the products' gamma(n), of the terms' size
    A = state_matrix(p, 55.0)
    E = expm(0.1 * A)
    terms = np.abs(expm(0.2 * A)) @ np.abs(X0) + np.abs(E) @ (np.abs(E) @ np.abs(X0))
    rel = expm_rtol(0.2 * A) + 2 * expm_rtol(0.1 * A) + 2 * gamma(8)
    np.testing.assert_allclose(y[2], E @ y[1], rtol=0, atol=rel * terms.max())


@pytest.mark.parametrize("V", [55.0, 65.0])
def test_rk4_converges_to_analytic_at_fourth_order(V: float) -> None:
    p = make_params()
    errors = []
    for dt in (2e-3, 1e-3, 5e-4):
        t, y = simulate_rk4(p, V, 0.4, dt, X0)
        exact = simulate_analytic(p, V, t[-1:], X0)[0]
        errors.append(np.abs(y[-1] - exact).max() / np.abs(exact).max())
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert errors[-1] < 1e-6
    for ratio in ratios:
        assert 14.0 < ratio < 18.0, (errors, ratios)


# ---------------------------------------------------------------------------
# Critical speed and stability intervals
# ---------------------------------------------------------------------------


def probe(p: types.SimpleNamespace, V: float, offset: float) -> float:
    """A relative offset from a boundary V at which its side is decided: the given one, or
    four times the boundary's rounding bound (tests/rounding.py) where that is larger."""
    return max(offset, 4.0 * boundary_rtol(lambda v: state_matrix(p, v), V))


def test_default_critical_speed_and_hunting_frequency() -> None:
    p = make_params()
    v_cr = critical_speed(p)
    assert abs(v_cr - 59.22) < 0.05
    d = probe(p, v_cr, 1e-10)
    assert max_real_part(p, v_cr * (1 - d)) < 0.0 < max_real_part(p, v_cr * (1 + d))
    assert max_real_part(p, 0.99 * v_cr) < 0.0 < max_real_part(p, 1.01 * v_cr)
    hunting = eigenvalues(p, v_cr)[0]
    assert abs(hunting.imag / (2 * math.pi) - 5.84) < 0.05
    assert stability_intervals(p) == [(v_cr, 300.0)]


def test_stable_up_to_v_max_gives_inf() -> None:
    p = make_params()
    assert critical_speed(p, v_max=50.0) == math.inf
    assert stability_intervals(p, v_max=50.0) == []


def test_speed_grid() -> None:
    grid = speed_grid(300.0, 2000)
    assert grid.shape == (2000,)
    # lo + (v_max - lo) k / (n - 1) against v_max k / n: five roundings on each side
    np.testing.assert_allclose(grid, 300.0 * np.arange(1, 2001) / 2000, rtol=gamma(10))
    assert grid[-1] == 300.0
    custom = speed_grid(10.0, 5, v_min=2.0)
    np.testing.assert_allclose(custom, [2.0, 4.0, 6.0, 8.0, 10.0], rtol=gamma(5))
    with pytest.raises(ValueError):
        speed_grid(10.0, 5, v_min=20.0)


def assert_consistent(p: types.SimpleNamespace, intervals, v_max: float, n_grid: int) -> None:
    """Intervals agree with max_real_part: unstable inside, stable outside."""
    for (a, b), nxt in zip(intervals, [*intervals[1:], None], strict=True):
        assert a < b
        assert max_real_part(p, 0.5 * (a + b)) > 0.0
        if a > 0.0:
            d = probe(p, a, 1e-9)
            assert max_real_part(p, a * (1 - d)) < 0.0 < max_real_part(p, a * (1 + d))
        if b < v_max:
            d = probe(p, b, 1e-9)
            assert max_real_part(p, b * (1 - d)) > 0.0 > max_real_part(p, b * (1 + d))
            gap_end = nxt[0] if nxt else v_max
            assert max_real_part(p, 0.5 * (b + gap_end)) < 0.0
    for v in speed_grid(v_max, n_grid):
        inside = any(a < v < b for a, b in intervals) or (intervals and v == intervals[-1][1])
        assert (max_real_part(p, float(v)) > 0.0) == bool(inside)


def test_stability_window_and_restabilisation() -> None:
    p = types.SimpleNamespace(**WINDOW_SET)
    intervals = stability_intervals(p, v_max=300.0, n_grid=400)
    assert len(intervals) == 2
    (a1, b1), (a2, b2) = intervals
    assert 80.0 < a1 < 90.0 < 100.0 < b1 < 110.0 < 140.0 < a2 < 170.0
    assert b2 == 300.0
    assert_consistent(p, intervals, 300.0, 400)

    def bound(v: float) -> float:  # a boundary's rounding bound (tests/rounding.py)
        return boundary_rtol(lambda u: state_matrix(p, u), v)

    assert critical_speed(p) == pytest.approx(a1, rel=bound(a1))
    # the boundaries do not depend on the grid, only on the bisection (whose brackets
    # differ: within each boundary's bound)
    fine = stability_intervals(p, v_max=300.0, n_grid=2000)
    for x, y in zip(np.ravel(fine), np.ravel(intervals), strict=True):
        assert x == y or abs(x - y) <= bound(y) * y
    # truncating v_max: window alone, or second interval ending at v_max
    window = stability_intervals(p, v_max=120.0, n_grid=300)
    assert len(window) == 1
    for x, y in zip(window[0], (a1, b1), strict=True):
        assert abs(x - y) <= bound(y) * y
    short = stability_intervals(p, v_max=200.0, n_grid=300)
    assert len(short) == 2 and short[1][1] == 200.0


def test_unstable_at_lowest_speed_starts_at_zero() -> None:
    values = default_values()
    p = make_params(k_y=100.0 * values["k_y"])  # det K < 0: divergence at every speed
    assert np.linalg.det(stiffness_matrix(p)) < 0.0
    intervals = stability_intervals(p, v_max=100.0, n_grid=200)
    assert intervals == [(0.0, 100.0)]
    assert critical_speed(p, v_max=100.0, n_grid=200) == 0.0
    assert max_real_part(p, 100.0 / 200) > 0.0
