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

import bogie_rs as br
from bogie_rs import BogieParams
from bogie_rs import reference as ref

RANDOM_SETS: list[BogieParams] = random_param_sets(seed=101, n=200)
SPEEDS: tuple[float, ...] = (0.5, 5.0, 30.0, 59.22, 100.0, 300.0)

MATRIX_RTOL = 1e-12
EIGEN_RTOL = 1e-9  # of the spectral radius


def assert_matrix_equal_to_reference(actual: np.ndarray, expected: np.ndarray) -> None:
    assert actual.shape == expected.shape and actual.dtype == np.float64
    scale = float(np.abs(expected).max())
    np.testing.assert_allclose(actual, expected, rtol=MATRIX_RTOL, atol=1e-15 * scale)


# ---------------------------------------------------------------------------------------
# Matrices
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("index", range(len(RANDOM_SETS)))
def test_system_matrices_equal_reference(index: int) -> None:
    p = RANDOM_SETS[index]
    m = br.system_matrices(p)
    C0, C1 = ref.damping_matrices(p)
    assert_matrix_equal_to_reference(m.M, ref.mass_matrix(p))
    assert_matrix_equal_to_reference(m.C0, C0)
    assert_matrix_equal_to_reference(m.C1, C1)
    assert_matrix_equal_to_reference(m.K, ref.stiffness_matrix(p))
    for V in SPEEDS:
        assert_matrix_equal_to_reference(m.damping(V), ref.damping_matrix(p, V))
        assert_matrix_equal_to_reference(br.state_matrix(p, V), ref.state_matrix(p, V))


def test_system_matrices_of_default_set(default_params: BogieParams) -> None:
    m = br.system_matrices(default_params)
    assert isinstance(m, br.SystemMatrices)
    np.testing.assert_array_equal(m.M, np.diag([1500.0, 1500.0, 900.0, 900.0]))
    # eq 7, lateral creep damping 2 mu_y Q / V and stiffness 2 k_y + k_s
    assert m.C1[0, 0] == pytest.approx(2 * 152.3 * 60e3, rel=1e-15)
    assert m.K[0, 0] == pytest.approx(2 * 5e5 + 5e5, rel=1e-15)
    # eq 9, longitudinal creep damping mu_x Q s^2 / 2
    assert m.C1[2, 2] == pytest.approx(168.9 * 60e3 * 1.5**2 / 2, rel=1e-15)
    # K is not symmetric (creep terms), so a transposition would be caught
    assert not np.allclose(m.K, m.K.T)


def test_state_matrix_structure(default_params: BogieParams) -> None:
    A = br.state_matrix(default_params, 42.0)
    assert A.shape == (8, 8) and A.dtype == np.float64
    np.testing.assert_array_equal(A[:4, :4], np.zeros((4, 4)))
    np.testing.assert_array_equal(A[:4, 4:], np.eye(4))
    m = br.system_matrices(default_params)
    Minv = np.linalg.inv(m.M)
    np.testing.assert_allclose(A[4:, :4], -Minv @ m.K, rtol=1e-13)
    np.testing.assert_allclose(A[4:, 4:], -Minv @ m.damping(42.0), rtol=1e-13)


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
        expected = ref.eigenvalues(p, V)
        assert eigenvalue_disagreement(row, expected) < EIGEN_RTOL, (V, row, expected)
        assert sort_key(row) == sorted(sort_key(row))
        # the spectral abscissa is what the stability analysis relies on
        radius = float(np.abs(expected).max())
        assert abs(row[0].real - expected[0].real) < EIGEN_RTOL * radius


def test_worst_eigenvalue_disagreement_is_tiny() -> None:
    """Over all random sets and speeds the agreement is far better than the test tolerance:
    both sides are backward stable, so the differences are a few ulps of the radius."""
    worst = 0.0
    for p in RANDOM_SETS[:50]:
        lam = br.eigenvalues(p, np.array(SPEEDS))
        for row, V in zip(lam, SPEEDS, strict=True):
            worst = max(worst, eigenvalue_disagreement(row, ref.eigenvalues(p, V)))
    assert worst < 1e-12, worst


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
    assert eigenvalue_disagreement(br.eigenvalues(p, V), ref.eigenvalues(p, V)) < EIGEN_RTOL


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
    np.testing.assert_allclose(lam, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_eigenvalues_come_in_conjugate_pairs() -> None:
    for p in RANDOM_SETS[:40]:
        lam = br.eigenvalues(p, 37.0)
        np.testing.assert_allclose(
            np.sort_complex(lam), np.sort_complex(lam.conj()), atol=1e-13 * np.abs(lam).max()
        )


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
            assert eigenvalue_disagreement(br.eigenvalues(p, V), np.linalg.eigvals(A)) < 1e-12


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
    np.testing.assert_allclose(freq, omega_d / (2 * math.pi), rtol=1e-14)
    np.testing.assert_allclose(ratio, zeta, rtol=1e-12, atol=1e-15)


def test_modal_properties_special_cases() -> None:
    lam = np.array([-4.0, 3.0, 0.0, 2.5j, -2.5j])
    freq, ratio = br.modal_properties(lam)
    np.testing.assert_allclose(freq, [0.0, 0.0, 0.0, 2.5 / (2 * math.pi), 2.5 / (2 * math.pi)])
    assert ratio[0] == 1.0 and ratio[1] == -1.0 and math.isnan(ratio[2])
    assert ratio[3] == 0.0 and ratio[4] == 0.0
    freq2, ratio2 = br.modal_properties(np.full((2, 3), -1.0 + 1.0j))
    assert freq2.shape == (2, 3) and ratio2.shape == (2, 3)
    np.testing.assert_allclose(ratio2, 1 / math.sqrt(2), rtol=1e-15)
    freq3, _ = br.modal_properties([1j * 2 * math.pi])
    assert freq3[0] == pytest.approx(1.0, rel=1e-15)


def test_modal_properties_of_the_default_hunting_mode(default_params: BogieParams) -> None:
    lam = br.eigenvalues(default_params, 55.0)
    freq, ratio = br.modal_properties(lam)
    assert ratio[0] > 0.0 and ratio[0] == pytest.approx(-lam[0].real / abs(lam[0]), rel=1e-15)
    assert freq[0] == pytest.approx(abs(lam[0].imag) / (2 * math.pi), rel=1e-15)
    lam65 = br.eigenvalues(default_params, 65.0)
    assert br.modal_properties(lam65)[1][0] < 0.0  # growing above V_cr
