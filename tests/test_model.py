"""The linear model in Rust (matrices of eqs 7-10, A(V) of eq 15, eigenvalues) against the
independent NumPy reference."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from conftest import (
    VARIED_PARAMETERS,
    eigenvalue_disagreement,
    match_eigenvalues,
    random_param_sets,
    sort_key,
)
from hypothesis import given
from hypothesis import strategies as st
from rounding import (
    EPS,
    MATRIX_OPS,
    eigen_conditions,
    eigenvalue_bounds,
    gamma,
    state_matrix_scale,
    term_scales,
)

import bogie_rs as br
from bogie_rs import BogieParams
from bogie_rs import reference as ref

RANDOM_SETS: list[BogieParams] = random_param_sets(seed=101, n=200)
SPEEDS: tuple[float, ...] = (0.5, 5.0, 30.0, 59.22, 100.0, 300.0)


def assert_matrix_equal_to_reference(
    actual: np.ndarray, expected: np.ndarray, terms: np.ndarray
) -> None:
    """Equal within both implementations' rounding: each entry is the same sum of terms
    in another order, within gamma(MATRIX_OPS) of the magnitudes of its terms
    (tests/rounding.py, term_scales) on either side."""
    assert actual.shape == expected.shape and actual.dtype == np.float64
    noise = 2 * gamma(MATRIX_OPS) * terms
    bad = np.abs(actual - expected) > noise
    assert not bad.any(), (np.argwhere(bad), actual[bad], expected[bad], noise[bad])


def assert_eigenvalues_match(actual: np.ndarray, A: np.ndarray) -> None:
    """The core's eigenvalues equal NumPy's of ``A`` within two backward-stable solvers'
    first-order bound, eigenvalue by eigenvalue (``2 n^2 EPS ||B|| kappa_i``,
    tests/rounding.py), matched one to one."""
    expected, bound = eigenvalue_bounds(A)
    got = match_eigenvalues(actual, expected)
    bad = np.abs(got - expected) > bound
    assert not bad.any(), (got[bad], expected[bad], bound[bad])


# ---------------------------------------------------------------------------------------
# Matrices
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("index", range(len(RANDOM_SETS)))
def test_system_matrices_equal_reference(index: int) -> None:
    p = RANDOM_SETS[index]
    m = br.system_matrices(p)
    C0, C1 = ref.damping_matrices(p)
    t = term_scales(p)
    assert_matrix_equal_to_reference(m.M, ref.mass_matrix(p), t["M"])
    assert_matrix_equal_to_reference(m.C0, C0, t["C0"])
    assert_matrix_equal_to_reference(m.C1, C1, t["C1"])
    assert_matrix_equal_to_reference(m.K, ref.stiffness_matrix(p), t["K"])
    for V in SPEEDS:
        damping = t["C0"] + t["C1"] / V
        assert_matrix_equal_to_reference(m.damping(V), ref.damping_matrix(p, V), damping)
        A, R = br.state_matrix(p, V), ref.state_matrix(p, V)
        assert_matrix_equal_to_reference(A, R, state_matrix_scale(p, V))


def test_system_matrices_of_default_set(default_params: BogieParams) -> None:
    m = br.system_matrices(default_params)
    assert isinstance(m, br.SystemMatrices)
    np.testing.assert_array_equal(m.M, np.diag([1500.0, 1500.0, 900.0, 900.0]))
    # eq 7, lateral creep damping 2 mu_y Q / V and stiffness 2 k_y + k_s (products of up
    # to four factors: within gamma(4) on either side)
    assert m.C1[0, 0] == pytest.approx(2 * 152.3 * 60e3, rel=2 * gamma(4))
    assert m.K[0, 0] == pytest.approx(2 * 5e5 + 5e5, rel=2 * gamma(4))
    # eq 9, longitudinal creep damping mu_x Q s^2 / 2
    assert m.C1[2, 2] == pytest.approx(168.9 * 60e3 * 1.5**2 / 2, rel=2 * gamma(4))
    # K is not symmetric (creep terms), so a transposition would be caught
    assert not np.allclose(m.K, m.K.T)


def test_state_matrix_structure(default_params: BogieParams) -> None:
    A = br.state_matrix(default_params, 42.0)
    assert A.shape == (8, 8) and A.dtype == np.float64
    np.testing.assert_array_equal(A[:4, :4], np.zeros((4, 4)))
    np.testing.assert_array_equal(A[:4, 4:], np.eye(4))
    m = br.system_matrices(default_params)
    Minv = np.linalg.inv(m.M)
    # M is diagonal: each entry is 1/m (one rounding) times the entry (one more), here
    # and in the core; C(V) = C0 + C1 / V adds two roundings of its terms.
    np.testing.assert_allclose(A[4:, :4], -Minv @ m.K, rtol=2 * gamma(2))
    t = term_scales(default_params)
    noise = 2 * gamma(4) * (t["A_C0"] + t["A_C1"] / 42.0)
    assert np.all(np.abs(A[4:, 4:] + Minv @ m.damping(42.0)) <= noise)


def test_params_may_be_given_as_a_dict(default_params: BogieParams) -> None:
    changed = default_params.replace(k_y=1e6)
    np.testing.assert_array_equal(
        br.state_matrix({"k_y": 1e6}, 60.0), br.state_matrix(changed, 60.0)
    )
    np.testing.assert_array_equal(br.eigenvalues({"k_y": 1e6}, 60.0), br.eigenvalues(changed, 60.0))
    with pytest.raises(TypeError, match="BogieParams"):
        br.eigenvalues([1.0, 2.0], 60.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="'k_yy'"):
        br.eigenvalues({"k_yy": 1e6}, 60.0)


# ---------------------------------------------------------------------------------------
# Eigenvalues
# ---------------------------------------------------------------------------------------


def test_match_eigenvalues_helper_can_fail() -> None:
    a = np.array([1 + 1j, 1 - 1j, -2.0, -3.0])
    assert eigenvalue_disagreement(a[::-1], a) == 0.0
    b = a.copy()
    b[2] = -2.0 + 1e-6
    assert eigenvalue_disagreement(b, a) == pytest.approx(1e-6 / 3.0)
    np.testing.assert_array_equal(match_eigenvalues(a[[2, 0, 3, 1]], a), a)


@pytest.mark.parametrize("index", range(len(RANDOM_SETS)))
def test_eigenvalues_equal_reference(index: int) -> None:
    p = RANDOM_SETS[index]
    lam = br.eigenvalues(p, np.array(SPEEDS))
    assert lam.shape == (len(SPEEDS), 8) and lam.dtype == np.complex128
    for row, V in zip(lam, SPEEDS, strict=True):
        A = ref.state_matrix(p, V)
        assert_eigenvalues_match(row, A)
        assert sort_key(row) == sorted(sort_key(row))
        # the spectral abscissa is what the stability analysis relies on: the largest real
        # parts differ by at most the largest bound of the eigenvalues
        expected, bound = eigenvalue_bounds(A)
        assert abs(row[0].real - expected.real.max()) <= bound.max()


def test_worst_eigenvalue_disagreement_is_tiny() -> None:
    """Normwise: both sides are backward stable, so over all random sets and speeds the
    differences are a few ulps of the balanced matrix's norm times the worst condition
    number, relative to the spectral radius."""
    for p in RANDOM_SETS[:50]:
        lam = br.eigenvalues(p, np.array(SPEEDS))
        for row, V in zip(lam, SPEEDS, strict=True):
            A = ref.state_matrix(p, V)
            expected, kappa, norm_b = eigen_conditions(A)
            bound = 2 * 8**2 * EPS * norm_b * float(kappa.max()) / float(np.abs(expected).max())
            assert eigenvalue_disagreement(row, expected) <= bound, (p, V)


@given(
    factors=st.lists(
        st.floats(min_value=0.25, max_value=4.0),
        min_size=len(VARIED_PARAMETERS),
        max_size=len(VARIED_PARAMETERS),
    ),
    V=st.floats(min_value=0.1, max_value=500.0),
)
def test_eigenvalues_equal_reference_hypothesis(factors: list[float], V: float) -> None:
    base = BogieParams()
    p = base.replace(
        **{n: getattr(base, n) * f for n, f in zip(VARIED_PARAMETERS, factors, strict=True)}
    )
    assert_eigenvalues_match(br.eigenvalues(p, V), ref.state_matrix(p, V))


def test_eigenvalues_are_sorted_real_then_imaginary_descending(
    default_params: BogieParams,
) -> None:
    lam = br.eigenvalues(default_params, 60.0)
    keys = sort_key(lam)
    assert keys == sorted(keys)
    # of each complex pair, the one with the positive imaginary part comes first
    assert lam[0].imag > 0 and lam[1] == np.conj(lam[0])
    # the same order as the reference, entry by entry
    expected = ref.eigenvalues(default_params, 60.0)
    got, bound = eigenvalue_bounds(ref.state_matrix(default_params, 60.0))
    order = [int(np.argmin(np.abs(got - z))) for z in expected]
    assert np.all(np.abs(lam - expected) <= bound[order])


def test_eigenvalues_come_in_conjugate_pairs() -> None:
    # Exactly: a pair comes out of one real 2 x 2 block as a +- i b.
    for p in RANDOM_SETS[:40]:
        lam = br.eigenvalues(p, 37.0)
        np.testing.assert_array_equal(np.sort_complex(lam), np.sort_complex(lam.conj()))


def test_eigenvalues_of_the_default_set_at_60(default_params: BogieParams) -> None:
    """Just above V_cr = 59.22 m/s: one weakly unstable pair near 5.9 Hz."""
    lam = br.eigenvalues(default_params, 60.0)
    assert 0.0 < lam[0].real < 1.0
    assert lam[0].imag / (2 * math.pi) == pytest.approx(5.907, abs=0.01)
    assert np.all(lam[2:].real < 0)


def test_eigenvalues_agree_with_numpy_on_the_rust_state_matrix() -> None:
    for p in RANDOM_SETS[:40]:
        for V in (3.0, 80.0):
            A = br.state_matrix(p, V)
            assert_eigenvalues_match(br.eigenvalues(p, V), A)


def test_batch_equals_scalar_calls_bitwise() -> None:
    speeds = np.linspace(0.7, 310.0, 97)
    for p in RANDOM_SETS[:5]:
        batch = br.eigenvalues(p, speeds)
        serial = np.array([br.eigenvalues(p, float(V)) for V in speeds])
        np.testing.assert_array_equal(batch, serial)


# ---------------------------------------------------------------------------------------
# Shapes and bad speeds
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("V", "shape"),
    [
        (60.0, (8,)),
        (60, (8,)),
        (np.float32(60.0), (8,)),
        (np.int64(60), (8,)),
        (np.array(60.0), (8,)),
        ([60.0], (1, 8)),
        ([10.0, 20, 30.5], (3, 8)),
        (np.linspace(1.0, 300.0, 11), (11, 8)),
        (np.array([5, 6], dtype=np.int32), (2, 8)),
        ([], (0, 8)),
        (np.array([]), (0, 8)),
        (np.empty(0, dtype=np.float32), (0, 8)),
    ],
)
def test_eigenvalue_shapes(default_params: BogieParams, V: object, shape: tuple[int, ...]) -> None:
    lam = br.eigenvalues(default_params, V)  # type: ignore[arg-type]
    assert lam.shape == shape and lam.dtype == np.complex128
    if lam.size:
        first = float(np.atleast_1d(np.asarray(V, dtype=float))[0])
        np.testing.assert_array_equal(lam.reshape(-1, 8)[0], br.eigenvalues(default_params, first))


@pytest.mark.parametrize(
    ("V", "index", "pattern"),
    [
        (0.0, 0, r"0\.0"),
        (-1.0, 0, r"-1\.0"),
        (math.nan, 0, r"nan"),
        (math.inf, 0, r"inf"),
        (-math.inf, 0, r"-inf"),
        ([60.0, 0.0], 1, r"0\.0"),
        ([60.0, 70.0, -5.0, 80.0], 2, r"-5\.0"),
        (np.array([1.0, 2.0, math.nan]), 2, r"nan"),
        ([60.0, math.nan, -1.0], 1, r"nan"),
    ],
)
def test_bad_speeds_are_value_errors_naming_the_entry(
    default_params: BogieParams, V: object, index: int, pattern: str
) -> None:
    with pytest.raises(ValueError) as info:
        br.eigenvalues(default_params, V)  # type: ignore[arg-type]
    message = str(info.value)
    assert f"V[{index}]" in message, message
    assert re.search(pattern, message, flags=re.IGNORECASE), message


def test_bad_speed_count_is_reported(default_params: BogieParams) -> None:
    with pytest.raises(ValueError, match=r"V\[1\].*\(2 invalid values\)"):
        br.eigenvalues(default_params, [60.0, 0.0, -1.0])


@pytest.mark.parametrize("V", [np.ones((2, 3)), [[60.0]], np.ones((1, 1, 1))])
def test_multidimensional_speeds_are_value_errors(default_params: BogieParams, V: object) -> None:
    with pytest.raises(ValueError, match=r"1-D|shape"):
        br.eigenvalues(default_params, V)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "V", ["60", ["60", "70"], None, True, [True, False], np.array([1 + 2j]), [60.0, None]]
)
def test_non_numeric_speeds_are_type_errors(default_params: BogieParams, V: object) -> None:
    with pytest.raises(TypeError, match=r"\bV\b"):
        br.eigenvalues(default_params, V)  # type: ignore[arg-type]


@pytest.mark.parametrize("V", [0.0, -3.0, math.nan, math.inf])
def test_state_matrix_and_damping_reject_bad_speeds(default_params: BogieParams, V: float) -> None:
    with pytest.raises(ValueError, match=r"\bV\b"):
        br.state_matrix(default_params, V)
    with pytest.raises(ValueError, match=r"\bV\b"):
        br.system_matrices(default_params).damping(V)
    with pytest.raises(TypeError, match=r"\bV\b"):
        br.state_matrix(default_params, "60")  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------
# modal_properties
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [-0.3, -0.01, 0.0, 0.05, 0.5, 0.99])
@pytest.mark.parametrize("omega", [0.1, 2 * math.pi * 5.84, 1e3])
def test_modal_properties_of_a_damped_oscillator(zeta: float, omega: float) -> None:
    """lambda = -zeta omega +- i omega sqrt(1 - zeta^2): frequency omega_d / 2 pi, ratio zeta."""
    omega_d = omega * math.sqrt(1.0 - zeta**2)
    lam = np.array([complex(-zeta * omega, omega_d), complex(-zeta * omega, -omega_d)])
    freq, ratio = br.modal_properties(lam)
    # freq = |Im| / (2 pi): the same two roundings as here. ratio = -Re / |lambda|: Re and
    # Im carry one and three roundings, hypot and the division two more (zeta = 0: exact).
    np.testing.assert_allclose(freq, omega_d / (2 * math.pi), rtol=2 * gamma(2))
    np.testing.assert_allclose(ratio, zeta, rtol=gamma(8), atol=0.0)


def test_modal_properties_special_cases() -> None:
    lam = np.array([-4.0, 3.0, 0.0, 2.5j, -2.5j])
    freq, ratio = br.modal_properties(lam)
    f = 2.5 / (2 * math.pi)
    np.testing.assert_allclose(freq, [0.0, 0.0, 0.0, f, f], rtol=2 * gamma(2), atol=0.0)
    assert ratio[0] == 1.0 and ratio[1] == -1.0 and math.isnan(ratio[2])
    assert ratio[3] == 0.0 and ratio[4] == 0.0
    freq2, ratio2 = br.modal_properties(np.full((2, 3), -1.0 + 1.0j))
    assert freq2.shape == (2, 3) and ratio2.shape == (2, 3)
    np.testing.assert_allclose(ratio2, 1 / math.sqrt(2), rtol=2 * gamma(3))
    freq3, _ = br.modal_properties([1j * 2 * math.pi])
    assert freq3[0] == pytest.approx(1.0, rel=gamma(2))


def test_modal_properties_of_the_default_hunting_mode(default_params: BogieParams) -> None:
    lam = br.eigenvalues(default_params, 55.0)
    freq, ratio = br.modal_properties(lam)
    # The same formulas (two or three roundings) on either side.
    assert ratio[0] > 0.0 and ratio[0] == pytest.approx(-lam[0].real / abs(lam[0]), rel=gamma(6))
    assert freq[0] == pytest.approx(abs(lam[0].imag) / (2 * math.pi), rel=gamma(4))
    lam65 = br.eigenvalues(default_params, 65.0)
    assert br.modal_properties(lam65)[1][0] < 0.0  # growing above V_cr
