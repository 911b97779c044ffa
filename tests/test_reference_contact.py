"""Tests of the pure-NumPy Hertz/Kalker contact reference and the nonlinear (Kalker) model.

Checks :mod:`bogie_rs.reference.contact` against closed forms and published values
(elliptic integrals), against the data files (Hertz m, n table; Shabana fit; Kalker
table nodes) and :mod:`bogie_rs.reference.nonlinear` against the linear reference
model (:mod:`bogie_rs.reference.linear`).  The compiled core is never used.
"""

from __future__ import annotations

import csv
import math
import sys
import types
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from rounding import EPS, MATRIX_OPS, gamma, hertz_rtol, state_matrix_scale

from bogie_rs.reference import linear
from bogie_rs.reference.contact import (
    DATA_DIR,
    contact_patch,
    elliptic_KE,
    hertz_mn_exact,
    hertz_mn_shabana,
    hertz_theta,
    kalker_coefficients,
    kalker_table,
)
from bogie_rs.reference.nonlinear import (
    creep_coefficients,
    linearised_creep,
    mu_from_contact,
    rhs_kalker,
    simulate_kalker_rk4,
    state_matrix_kalker,
    wheel_radii,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def read_data_csv(name: str) -> list[dict[str, str]]:
    """Rows of a package data CSV (comment lines starting with '#' skipped)."""
    path = Path(DATA_DIR) / name
    with path.open(newline="", encoding="utf-8") as fh:
        lines = [line for line in fh if line.strip() and not line.startswith("#")]
    return list(csv.DictReader(lines))


def default_params(**overrides: float) -> types.SimpleNamespace:
    """The default set of data/default_bogie.toml (all numeric entries), with overrides."""
    with (Path(DATA_DIR) / "default_bogie.toml").open("rb") as fh:
        data = tomllib.load(fh)
    values = {k: float(v) for k, v in data.items() if isinstance(v, int | float)}
    values.update(overrides)
    return types.SimpleNamespace(**values)


HERTZ_ROWS = read_data_csv("hertz_mn_table.csv")
KALKER_ROWS = read_data_csv("kalker_coefficients.csv")
NU_COLUMNS = {0.0: "nu0", 0.25: "nu025", 0.5: "nu05"}


# ---------------------------------------------------------------------------
# Complete elliptic integrals
# ---------------------------------------------------------------------------


def test_elliptic_at_zero_is_half_pi() -> None:
    K, E = elliptic_KE(0.0)
    assert K == math.pi / 2
    assert E == math.pi / 2


@pytest.mark.parametrize(
    ("m", "K_ref", "E_ref"),
    [
        # Parameter m = e^2; Abramowitz & Stegun table 17.1 / DLMF 19.
        (0.25, 1.6857503548125961, 1.4674622093394272),
        (0.5, 1.8540746773013719, 1.3506438810476755),  # lemniscatic case
        (0.9, 2.5780921133481731, 1.1047747327040733),
    ],
)
def test_elliptic_published_values(m: float, K_ref: float, E_ref: float) -> None:
    K, E = elliptic_KE(math.sqrt(m))
    # Published to 17 digits (1e-16 relative); the AGM (each step a contraction: its
    # rounding does not accumulate), the tail sum and the division: 8 EPS.
    assert K == pytest.approx(K_ref, rel=8 * EPS + 1e-16)
    assert E == pytest.approx(E_ref, rel=8 * EPS + 1e-16)


def test_elliptic_closed_form_singular_value() -> None:
    """K(sin 15 deg) = 3^(1/4) Gamma(1/3)^3 / (2^(7/3) pi) (singular value k_3)."""
    k = (math.sqrt(3.0) - 1.0) / (2.0 * math.sqrt(2.0))
    ref = 3.0**0.25 * math.gamma(1.0 / 3.0) ** 3 / (2.0 ** (7.0 / 3.0) * math.pi)
    # The closed form's ten roundings (libm's Gamma and powers within an ulp), the AGM's 8
    assert elliptic_KE(k)[0] == pytest.approx(ref, rel=gamma(10) + 8 * EPS)


def test_elliptic_small_modulus_series() -> None:
    e = 1e-3
    K, E = elliptic_KE(e)
    K_series = math.pi / 2 * (1 + e**2 / 4 + 9 * e**4 / 64)
    E_series = math.pi / 2 * (1 - e**2 / 4 - 3 * e**4 / 64)
    # the AGM's 8 EPS, the series' six roundings, and its truncation (next term < e^6)
    assert K == pytest.approx(K_series, rel=8 * EPS + gamma(6) + e**6)
    assert E == pytest.approx(E_series, rel=8 * EPS + gamma(6) + e**6)


@pytest.mark.parametrize("e", [*np.linspace(0.01, 0.99, 12).tolist(), 0.999, 0.999999])
def test_legendre_relation(e: float) -> None:
    """E K' + E' K - K K' = pi / 2 with primes at the complementary modulus."""
    K, E = elliptic_KE(e)
    Kp, Ep = elliptic_KE(math.sqrt((1 - e) * (1 + e)))
    # four integrals within 8 EPS each, three products and two sums (gamma(4)), of the
    # terms' size
    terms = E * Kp + Ep * K + K * Kp
    assert E * Kp + Ep * K - K * Kp == pytest.approx(math.pi / 2, abs=(gamma(4) + 16 * EPS) * terms)


@pytest.mark.parametrize("e", [-0.1, 1.0, 1.5, math.nan])
def test_elliptic_rejects_modulus_outside_range(e: float) -> None:
    with pytest.raises(ValueError):
        elliptic_KE(e)


# ---------------------------------------------------------------------------
# Hertz coefficients m, n
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("row", HERTZ_ROWS, ids=lambda r: f"{r['theta_deg']}deg")
def test_hertz_exact_matches_table(row: dict[str, str]) -> None:
    m, n = hertz_mn_exact(math.radians(float(row["theta_deg"])))
    assert m == pytest.approx(float(row["m_exact"]), rel=5e-5)
    assert n == pytest.approx(float(row["n_exact"]), rel=5e-5)
    # Eccentricity from n / m = k' (m^3 / n^3 = 1 / k'^3).
    e = math.sqrt(max(1.0 - (n / m) ** 2, 0.0))
    assert e == pytest.approx(float(row["eccentricity_e"]), abs=2e-6)


@pytest.mark.parametrize("row", HERTZ_ROWS, ids=lambda r: f"{r['theta_deg']}deg")
def test_hertz_shabana_matches_table(row: dict[str, str]) -> None:
    m, n = hertz_mn_shabana(math.radians(float(row["theta_deg"])))
    assert m == pytest.approx(float(row["m_shabana_fit"]), rel=5e-5)
    assert n == pytest.approx(float(row["n_shabana_fit"]), rel=5e-5)


@pytest.mark.parametrize("theta_deg", [0.01, 0.7, 5.0, 25.0, 45.0, 63.0, 78.46, 89.0, 89.999])
def test_hertz_exact_satisfies_defining_relation(theta_deg: float) -> None:
    """cos(theta) = [(2 - e^2) E - 2 (1 - e^2) K] / (e^2 E) at the e implied by m, n,
    and m^3 = 2 E / (pi (1 - e^2)), n^3 = 2 E sqrt(1 - e^2) / pi."""
    theta = math.radians(theta_deg)
    m, n = hertz_mn_exact(theta)
    kp = n / m
    e = math.sqrt((1 - kp) * (1 + kp))
    K, E = elliptic_KE(e)

    def cos_of(e2: float) -> float:
        k, ee = elliptic_KE(math.sqrt(e2))
        return ((2 - e2) * ee - 2 * (1 - e2) * k) / (e2 * ee)

    cos_theta = cos_of(e**2)
    # The formula cancels badly near the circle (cos theta ~ 3 e^2 / 8): its rounding is
    # (gamma(6) + 16 EPS) of its terms over e^2 E. And e carries m's and n's errors
    # (hertz_rtol, relative to k' = n / m), which move e^2 by 2 k'^2 that and cos theta
    # by d cos / d(e^2) times it.
    terms = ((2 - e**2) * E + 2 * (1 - e**2) * K) / (e**2 * E)
    h = 1e-6 * min(e**2, 1 - e**2)
    slope = abs(cos_of(e**2 + h) - cos_of(e**2 - h)) / (2 * h)
    bound = (gamma(6) + 16 * EPS) * terms + slope * 2 * kp**2 * hertz_rtol(theta)
    assert cos_theta == pytest.approx(math.cos(theta), abs=bound)
    # m^3, n^3 carry three times m's, n's error, and k' = n / m (twice) through E and k'
    rel = 6 * hertz_rtol(theta) + gamma(6) + 8 * EPS
    assert m**3 == pytest.approx(2 * E / (math.pi * kp**2), rel=rel)
    assert n**3 == pytest.approx(2 * E * kp / math.pi, rel=rel)


def test_hertz_circle_and_continuity() -> None:
    assert hertz_mn_exact(math.pi / 2) == (1.0, 1.0)
    m, n = hertz_mn_exact(math.pi / 2 - 1e-9)
    assert m == pytest.approx(1.0, abs=1e-8)
    assert n == pytest.approx(1.0, abs=1e-8)
    # m decreasing, n increasing in theta.
    thetas = np.linspace(0.01, math.pi / 2, 200)
    mn = np.array([hertz_mn_exact(float(t)) for t in thetas])
    assert np.all(np.diff(mn[:, 0]) < 0)
    assert np.all(np.diff(mn[:, 1]) > 0)


@pytest.mark.parametrize("theta", [0.0, -0.1, 1.6, math.nan])
def test_hertz_rejects_theta_outside_range(theta: float) -> None:
    with pytest.raises(ValueError):
        hertz_mn_exact(theta)
    with pytest.raises(ValueError):
        hertz_mn_shabana(theta)


def test_hertz_theta() -> None:
    assert hertz_theta(2.0, 0.0) == math.pi / 2
    assert hertz_theta(2.0, 1.0) == pytest.approx(math.pi / 3, rel=gamma(2))  # acos, pi/3
    assert hertz_theta(2.0, 2.0) == 0.0


# ---------------------------------------------------------------------------
# Kalker coefficients
# ---------------------------------------------------------------------------


def node_ratio(row: dict[str, str]) -> float:
    ratio = float(row["ratio"])
    return ratio if row["branch"] == "a/b" else 1.0 / ratio


def test_kalker_table_nodes() -> None:
    table = kalker_table()
    assert table.a_over_b.shape == (19,)
    assert np.all(np.diff(table.a_over_b) > 0)
    # 1 / 10 of a "b/a = 10" row: one rounding
    first, last = table.a_over_b[0], table.a_over_b[-1]
    assert first == pytest.approx(0.1, rel=gamma(1)) and last == pytest.approx(10.0, rel=gamma(1))
    np.testing.assert_allclose(table.x, np.log(table.a_over_b), rtol=0, atol=0)
    for name in ("C11", "C22", "C23", "C33"):
        assert getattr(table, name).shape == (19, 3)


@pytest.mark.parametrize(
    "row", KALKER_ROWS, ids=lambda r: f"{r['branch'].replace('/', '')}-{r['ratio']}"
)
@pytest.mark.parametrize("nu", sorted(NU_COLUMNS))
def test_kalker_exact_at_nodes(row: dict[str, str], nu: float) -> None:
    values = kalker_coefficients(node_ratio(row), nu)
    suffix = NU_COLUMNS[nu]
    for value, name in zip(values, ("C11", "C22", "C23"), strict=True):
        # the node's value; ln(a/b) of a b/a row is within an ulp of the node's abscissa,
        # which moves the spline by |x C' / C| < 1 ulp
        assert value == pytest.approx(float(row[f"{name}_{suffix}"]), rel=gamma(4)), name


def test_kalker_nu_is_quadratic_lagrange_at_nodes() -> None:
    """At a table node and nu = 0.3: the quadratic through the three nu columns."""
    row = next(r for r in KALKER_ROWS if r["branch"] == "b/a" and r["ratio"] == "0.4")
    nu = 0.3
    w = [
        (nu - 0.25) * (nu - 0.5) / ((0 - 0.25) * (0 - 0.5)),
        (nu - 0.0) * (nu - 0.5) / ((0.25 - 0) * (0.25 - 0.5)),
        (nu - 0.0) * (nu - 0.25) / ((0.5 - 0) * (0.5 - 0.25)),
    ]
    got = kalker_coefficients(2.5, nu)
    for value, name in zip(got, ("C11", "C22", "C23"), strict=True):
        cols = [float(row[f"{name}_{s}"]) for s in ("nu0", "nu025", "nu05")]
        # the weights' few roundings and the three-term sum, here and in the reference
        terms = sum(abs(wi * ci) for wi, ci in zip(w, cols, strict=True))
        expected = sum(wi * ci for wi, ci in zip(w, cols, strict=True))
        assert value == pytest.approx(expected, rel=0, abs=2 * gamma(8) * terms)


def difference_quotients(
    f: Callable[[float], tuple[float, ...]], lo: float, hi: float, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """max |f(x+h) - f(x)| / h and max |second difference| / h^2 over n samples in [lo, hi]."""
    xs = np.linspace(lo, hi, n)
    h = xs[1] - xs[0]
    values = np.array([f(float(x)) for x in xs])
    d1 = np.abs(np.diff(values, axis=0)).max(axis=0) / h
    d2 = np.abs(np.diff(values, n=2, axis=0)).max(axis=0) / h**2
    return d1, d2


def assert_smooth(f: Callable[[float], tuple[float, ...]], lo: float, hi: float) -> None:
    """No jumps and no kinks: under refinement by 4, max |first difference| / h and
    max |second difference| / h^2 converge (to max |f'| and max |f''|).  A jump J
    would make the first grow like J / h, a kink in f' the second like [f'] / h."""
    c1, c2 = difference_quotients(f, lo, hi, 1001)
    f1, f2 = difference_quotients(f, lo, hi, 4001)
    np.testing.assert_allclose(f1, c1, rtol=2e-2)
    np.testing.assert_allclose(f2, c2, rtol=5e-2)


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.5])
def test_kalker_smooth_in_a_over_b(nu: float) -> None:
    """The natural cubic spline in x = ln(a/b) is C2 between and across the nodes."""
    assert_smooth(lambda x: kalker_coefficients(math.exp(x), nu), math.log(0.1), math.log(10))


@pytest.mark.parametrize("a_over_b", [0.33, 1.0, 1.7, 6.0])
def test_kalker_smooth_in_nu(a_over_b: float) -> None:
    assert_smooth(lambda nu: kalker_coefficients(a_over_b, nu), 0.0, 0.5)


def test_kalker_clamped_outside_table() -> None:
    low = kalker_coefficients(0.1, 0.3)
    high = kalker_coefficients(10.0, 0.3)
    for ratio in (1e-6, 0.01, 0.0999):
        assert kalker_coefficients(ratio, 0.3) == low
    for ratio in (10.0001, 20.0, 1e6):
        assert kalker_coefficients(ratio, 0.3) == high


@pytest.mark.parametrize(("a_over_b", "nu"), [(1.0, -0.01), (1.0, 0.51), (0.0, 0.3), (-1.0, 0.3)])
def test_kalker_rejects_invalid_arguments(a_over_b: float, nu: float) -> None:
    with pytest.raises(ValueError):
        kalker_coefficients(a_over_b, nu)


# ---------------------------------------------------------------------------
# One contact patch (eqs 11-14)
# ---------------------------------------------------------------------------


def test_contact_patch_default_geometry() -> None:
    p = default_params()
    c = contact_patch(p.Q, p.r0, p.rail_head_radius, E=p.E, nu=p.nu)
    # Cone on a straight rail: K3 = (1/r0 + 1/r'_r) / 2, K4 = |1/r0 - 1/r'_r| / 2.
    # The same formulas here and in the reference, each within its roundings (gamma(k)) on
    # either side; K4 is a difference, (1/0.3 + 1/0.45) / (1/0.3 - 1/0.45) = 5 times
    # the relative error of its terms, and theta = acos(K4 / K3) passes the ratio's
    # error on times x / (sqrt(1 - x^2) acos x) = 0.15 at x = 0.2.
    assert c["K3"] == pytest.approx(0.5 * (1 / 0.45 + 1 / 0.30), rel=2 * gamma(4))
    assert c["K4"] == pytest.approx(0.5 * (1 / 0.30 - 1 / 0.45), rel=5 * 2 * gamma(4))
    assert c["theta"] == pytest.approx(math.acos(0.2), rel=16 * gamma(4))
    k12 = 2 * (1 - p.nu**2) / (math.pi * p.E)
    c_ref = (3 * math.pi * p.Q * k12 / (4 * c["K3"])) ** (1 / 3)
    assert c["c"] == pytest.approx(c_ref, rel=2 * gamma(10))
    # Rolling curvature 1/0.45 < 1/0.30: m belongs to the rolling direction (a > b).
    assert c["a"] == pytest.approx(c["m"] * c_ref, rel=2 * gamma(11))
    assert c["b"] == pytest.approx(c["n"] * c_ref, rel=2 * gamma(11))
    assert c["a"] > c["b"]
    assert c["G"] == pytest.approx(p.E / (2 * (1 + p.nu)), rel=2 * gamma(3))
    C = kalker_coefficients(c["a"] / c["b"], p.nu)
    ab = c["a"] * c["b"]
    assert c["f11"] == pytest.approx(c["G"] * ab * C[0], rel=2 * gamma(4))
    assert c["f22"] == pytest.approx(c["G"] * ab * C[1], rel=2 * gamma(4))
    assert c["f23"] == pytest.approx(c["G"] * ab**1.5 * C[2], rel=2 * gamma(6))


def test_contact_patch_default_mu_matches_toml() -> None:
    """default_bogie.toml: mu_x = 168.9, mu_y = 152.3 are f11/Q, f22/Q of this contact.

    mu_x agrees to 0.03 %; mu_y comes out 152.08, 0.15 % below the file's 152.3 (a
    discrepancy in the TOML's value, reported; not forced here), hence 0.2 %.
    """
    p = default_params()
    mu_x, mu_y = mu_from_contact(p, "exact")
    assert mu_x == pytest.approx(p.mu_x, rel=1e-3)
    assert mu_y == pytest.approx(p.mu_y, rel=2e-3)
    # The values of this reading (regression pins).
    assert mu_x == pytest.approx(168.9579, rel=1e-6)
    assert mu_y == pytest.approx(152.0785, rel=1e-6)


def test_contact_patch_shabana_is_a_few_percent_stiffer() -> None:
    p = default_params()
    mu_x_e, mu_y_e = mu_from_contact(p, "exact")
    mu_x_s, mu_y_s = mu_from_contact(p, "shabana")
    assert 1.03 < mu_y_s / mu_y_e < 1.08  # "about 5 % more" (6.3 % with this reading)
    assert 1.02 < mu_x_s / mu_x_e < 1.08
    c = contact_patch(p.Q, p.r0, p.rail_head_radius, E=p.E, nu=p.nu, hertz="shabana")
    assert (c["m"], c["n"]) == hertz_mn_shabana(c["theta"])


def test_contact_patch_orientation_and_yaw() -> None:
    # Wheel radius below the rail head radius: rolling curvature larger, so b = m c > a.
    c = contact_patch(60e3, 0.2, 0.3)
    assert c["b"] == pytest.approx(c["m"] * c["c"], rel=gamma(1))
    assert c["a"] < c["b"]
    # Yaw enters through cos(2 phi): even in phi, and it rounds the ellipse toward
    # the other orientation (theta decreases as the normal planes turn).
    c0 = contact_patch(60e3, 0.45, 0.3)
    cp = contact_patch(60e3, 0.45, 0.3, yaw=0.05)
    cm = contact_patch(60e3, 0.45, 0.3, yaw=-0.05)
    assert cp == cm
    assert cp["K3"] == c0["K3"]
    assert cp["K4"] > c0["K4"]
    a, b = 1 / 0.45, 1 / 0.3
    k4 = 0.5 * math.sqrt(a**2 + b**2 - 2 * a * b * math.cos(0.1))
    # the radicand cancels: its terms over its value times gamma(8) on either side, halved
    # by the root
    cancel = (a**2 + b**2 + 2 * a * b) / (4 * k4**2)
    assert cp["K4"] == pytest.approx(k4, rel=gamma(8) * cancel + 2 * gamma(3))


def test_contact_patch_rejects_invalid_arguments() -> None:
    with pytest.raises(ValueError):
        contact_patch(-1.0, 0.45, 0.3)
    with pytest.raises(ValueError):
        contact_patch(60e3, 0.0, 0.3)
    with pytest.raises(ValueError):
        contact_patch(60e3, 0.45, 0.3, hertz="table")  # type: ignore[arg-type]


# ---------------------------------------------------------------------------
# Nonlinear (Kalker) model
# ---------------------------------------------------------------------------


def test_wheel_radii() -> None:
    p = default_params()
    q = np.array([2e-3, -1e-3, 4e-4, -3e-4])
    front = p.delta0 * (q[0] + p.l * q[2] / 2)
    rear = p.delta0 * (q[1] - p.l * q[3] / 2)
    expected = [p.r0 - front, p.r0 - rear, p.r0 + rear, p.r0 + front]
    # r0 -+ delta0 (y + l psi / 2): five roundings on either side, |front| << r0
    np.testing.assert_allclose(wheel_radii(p, q), expected, rtol=2 * gamma(5))


def test_creep_coefficients_per_wheel() -> None:
    p = default_params()
    f0 = creep_coefficients(p, np.zeros(4))
    centred = linearised_creep(p)
    for f, fc in zip(f0, centred, strict=True):
        np.testing.assert_array_equal(f, np.full(4, fc))
    q = np.array([3e-3, -2e-3, 1e-3, 2e-3])
    f11, f22, f23 = creep_coefficients(p, q, "shabana")
    radii = wheel_radii(p, q)
    for i, yaw in enumerate([q[2], q[3], q[3], q[2]]):
        c = contact_patch(p.Q, radii[i], p.rail_head_radius, p.E, p.nu, "shabana", yaw)
        assert (f11[i], f22[i], f23[i]) == (c["f11"], c["f22"], c["f23"])
    assert len(set(f11.tolist())) == 4  # state dependent


def linear_params_from_contact(p: types.SimpleNamespace) -> types.SimpleNamespace:
    """The default set with mu_x Q = f11 and mu_y Q = f22 of the centred contact."""
    mu_x, mu_y = mu_from_contact(p)
    return default_params(mu_x=mu_x, mu_y=mu_y)


@pytest.mark.parametrize("V", [20.0, 59.0, 120.0])
def test_rhs_without_spin_equals_linear_state_matrix(V: float) -> None:
    p = default_params()
    f11, f22, _ = linearised_creep(p)
    A = linear.state_matrix(linear_params_from_contact(p), V)
    rng = np.random.default_rng(int(V))
    # Both within gamma(MATRIX_OPS + 8) of the terms |A| |x| (entries, then 8-term
    # products); mu = f / Q adds two roundings on the matrix side.
    terms = state_matrix_scale(p, V, f11=f11, f22=f22)
    for _ in range(3):
        x = rng.normal(size=8) * np.array([1e-3] * 4 + [1e-2] * 4)
        got = rhs_kalker(p, V, x, creep=(f11, f22, 0.0))
        noise = 2 * gamma(MATRIX_OPS + 10) * (terms @ np.abs(x))
        noise[:4] = 0.0  # the velocities themselves
        assert np.all(np.abs(got - A @ x) <= noise)


def kalker_formula_matrix(p: types.SimpleNamespace, V: float) -> np.ndarray:
    """Eqs 7-10 with mu Q -> f11, f22 plus the spin terms 2 f23 psi_dot / V in eqs 7, 8."""
    A = linear.state_matrix(linear_params_from_contact(p), V)
    f23 = linearised_creep(p)[2]
    A[4, 6] -= 2 * f23 / (V * p.m_f)  # eq 7: S_1 + S_4 gains 2 f23 psi_f_dot / V
    A[5, 7] -= 2 * f23 / (V * p.m_r)  # eq 8: S_2 + S_3 gains 2 f23 psi_r_dot / V
    return A


@pytest.mark.parametrize("V", [10.0, 59.0, 200.0])
def test_state_matrix_kalker_equals_formula(V: float) -> None:
    p = default_params()
    A = state_matrix_kalker(p, V)
    expected = kalker_formula_matrix(p, V)
    # central differences of a linear right-hand side (exact up to rounding) against the
    # formula: within gamma(MATRIX_OPS + 5) of the terms on either side
    f11, f22, f23 = linearised_creep(p)
    noise = 2 * gamma(MATRIX_OPS + 5) * state_matrix_scale(p, V, f11=f11, f22=f22, f23=f23)
    assert np.all(np.abs(A - expected) <= noise)
    # The spin terms are there and matter.
    assert abs(A[4, 6] - linear.state_matrix(linear_params_from_contact(p), V)[4, 6]) > 1e-3


def test_state_matrix_kalker_is_jacobian_of_nonlinear_rhs() -> None:
    """At eta = 0 the creepages vanish, so the state dependence of f_ij drops out."""
    p = default_params()
    V = 60.0
    A = state_matrix_kalker(p, V)

    def jacobian(h: float) -> np.ndarray:
        J = np.empty((8, 8))
        for j in range(8):
            e = np.zeros(8)
            e[j] = h
            J[:, j] = (rhs_kalker(p, V, e) - rhs_kalker(p, V, -e)) / (2 * h)
        return J

    J, J2 = jacobian(1e-6), jacobian(2e-6)
    # Truncation (the creep coefficients depend on the state: O(h^2)), estimated from the
    # steps h and 2 h (Richardson: |J(2h) - J(h)| / 3, twice that for the estimate's own
    # error); rounding: the differences of the right-hand side over 2 h, within
    # gamma(MATRIX_OPS + 8) of the terms of each entry.
    f11, f22, f23 = linearised_creep(p)
    terms = state_matrix_scale(p, V, f11=f11, f22=f22, f23=f23)
    noise = 2 * np.abs(J2 - J) / 3 + 2 * gamma(MATRIX_OPS + 8) * terms
    assert np.all(np.abs(J - A) <= noise)


X0 = np.array([1e-3, 0, 0, 0, 0, 0, 0, 0], dtype=float)


@pytest.fixture(scope="module")
def run_55() -> tuple[np.ndarray, np.ndarray]:
    return simulate_kalker_rk4(default_params(), 55.0, 10.0, 1e-3, X0)


def test_rk4_decays_at_55(run_55: tuple[np.ndarray, np.ndarray]) -> None:
    t, y = run_55
    assert t.shape == (10001,) and y.shape == (10001, 8)
    assert t[-1] == pytest.approx(10.0, rel=gamma(2))  # k dt
    np.testing.assert_array_equal(y[0], X0)
    last_second = np.abs(y[t >= 9.0, :4]).max(axis=0)
    assert last_second[0] < 1e-2 * X0[0]
    assert np.all(last_second < 1e-5)


def test_rk4_at_55_follows_linearised_model(run_55: tuple[np.ndarray, np.ndarray]) -> None:
    """At 1 mm the nonlinearity is tiny: the response is that of expm(A_kalker t) x0."""
    t, y = run_55
    A = state_matrix_kalker(default_params(), 55.0)
    step = linear.expm(A * 0.1)
    scale = np.abs(y).max(axis=0)  # per state component
    eta = X0.copy()
    for k in range(0, len(t), 100):  # every 0.1 s
        # Observed: about 1e-7 of each component's range (second-order effects).
        assert np.all(np.abs(y[k] - eta) <= 1e-5 * scale), (t[k], y[k] - eta)
        eta = step @ eta


def test_rk4_grows_at_65() -> None:
    """Unstable above V_cr (about 59.05 m/s for the Kalker-linearised default set).

    The model has no saturation or flange, so the growth stays exponential (about
    1.13 / s): over 10 s the lateral excursion would exceed the wheel radius; 3 s
    already show a clear growth.
    """
    p = default_params()
    t, y = simulate_kalker_rk4(p, 65.0, 3.0, 1e-3, X0)
    last = np.abs(y[t >= 2.5, 0]).max()
    assert last > 5 * X0[0]
    growth = max(np.linalg.eigvals(state_matrix_kalker(p, 65.0)).real)
    assert 0.9 < growth < 1.4


def test_rk4_rejects_invalid_arguments() -> None:
    p = default_params()
    with pytest.raises(ValueError):
        simulate_kalker_rk4(p, 55.0, 1.0, 0.0, X0)
    with pytest.raises(ValueError):
        simulate_kalker_rk4(p, 55.0, 1.0, 1e-3, np.zeros(7))
    with pytest.raises(ValueError):
        simulate_kalker_rk4(p, 55.0, 1.0, 1e-3, np.full(8, np.nan))
    t, y = simulate_kalker_rk4(p, 55.0, 0.0105, 1e-3, X0)
    assert t.shape == (11,) and y.shape == (11, 8)
