"""Exceptions raised across the Rust/Python boundary, and thread safety of the core."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest
from conftest import random_param_sets, run_in_threads

import bogie_rs as br
import bogie_rs.errors
from bogie_rs import BogieParams


def test_panic_becomes_internal_error() -> None:
    with pytest.raises(br.InternalError) as info:
        br._core._force_panic()
    assert isinstance(info.value, RuntimeError)
    assert not isinstance(info.value, br.NumericalError)
    assert "internal error" in str(info.value).lower()
    # the core still works afterwards
    assert br.critical_speed(BogieParams()) == pytest.approx(59.22, abs=0.01)


def test_interpreter_survives_a_panic() -> None:
    code = textwrap.dedent(
        """
        import bogie_rs
        for _ in range(3):
            try:
                bogie_rs._core._force_panic()
            except bogie_rs.InternalError as exc:
                assert isinstance(exc, RuntimeError)
            else:
                raise SystemExit("no exception")
        print("alive", round(bogie_rs.critical_speed(bogie_rs.BogieParams()), 2))
        """
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=False
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "alive 59.22"


def test_exception_hierarchy() -> None:
    assert issubclass(br.NumericalError, RuntimeError)
    assert issubclass(br.ConvergenceError, br.NumericalError)
    assert issubclass(br.NonFiniteError, br.NumericalError)
    assert issubclass(br.InternalError, RuntimeError)
    assert not issubclass(br.InternalError, br.NumericalError)
    for cls in (br.NumericalError, br.ConvergenceError, br.NonFiniteError, br.InternalError):
        assert not issubclass(cls, (ValueError, TypeError)), cls
    assert not issubclass(br.ConvergenceError, br.NonFiniteError)
    assert not issubclass(br.NonFiniteError, br.ConvergenceError)


def test_errors_module_re_exports_the_core_classes() -> None:
    assert bogie_rs.errors.NumericalError is br.NumericalError is br._core.NumericalError
    assert bogie_rs.errors.ConvergenceError is br._core.ConvergenceError
    assert bogie_rs.errors.NonFiniteError is br._core.NonFiniteError
    assert bogie_rs.errors.InternalError is br._core.InternalError
    assert set(bogie_rs.errors.__all__) == {
        "TRIVIAL_LIMIT",
        "ConvergenceError",
        "FlangeClearanceWarning",
        "InternalError",
        "NonFiniteError",
        "NumericalError",
        "TrivialMultiplierWarning",
    }
    assert issubclass(br.TrivialMultiplierWarning, UserWarning)
    assert bogie_rs.errors.TrivialMultiplierWarning is br.TrivialMultiplierWarning


def test_non_finite_error_is_catchable_as_runtime_error() -> None:
    p = BogieParams()
    p = p.replace(k_y=100.0 * p.k_y)
    with pytest.raises(RuntimeError) as info:
        br.simulate(p, 60.0, 1e4, 1.0, method="analytic")
    assert type(info.value) is br.NonFiniteError


def test_invalid_input_is_not_a_numerical_error() -> None:
    with pytest.raises(ValueError) as info:
        br.eigenvalues(BogieParams(), 0.0)
    assert not isinstance(info.value, RuntimeError)


def test_eigenvalues_from_four_threads_equal_serial_calls() -> None:
    sets = random_param_sets(seed=404, n=4)
    speeds = np.linspace(0.5, 300.0, 4000)
    serial = [br.eigenvalues(p, speeds) for p in sets]
    scalar_serial = [[br.eigenvalues(p, float(V)) for V in speeds[::400]] for p in sets]
    results: list[list[np.ndarray]] = [[] for _ in sets]

    def work(i: int) -> None:
        for _ in range(5):
            results[i].append(br.eigenvalues(sets[i], speeds))
            results[i].append(np.array([br.eigenvalues(sets[i], float(V)) for V in speeds[::400]]))

    run_in_threads(work, len(sets))
    for i in range(len(sets)):
        assert len(results[i]) == 10
        for k in range(0, 10, 2):
            np.testing.assert_array_equal(results[i][k], serial[i])
            np.testing.assert_array_equal(results[i][k + 1], np.array(scalar_serial[i]))


def test_critical_speed_from_four_threads_equals_serial_calls() -> None:
    sets = random_param_sets(seed=405, n=8)
    serial = [br.stability_intervals(p) for p in sets]
    results: dict[int, list[tuple[float, float]]] = {}

    def work(k: int) -> None:
        for i in range(k, 8, 4):
            results[i] = br.stability_intervals(sets[i])

    run_in_threads(work, 4)
    assert [results[i] for i in range(8)] == serial
