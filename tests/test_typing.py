"""The hand-written stub of the compiled core matches it, and the package type-checks."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytest.importorskip("mypy", reason="mypy is part of the [test] extra")


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", *args], capture_output=True, text=True, timeout=300
    )


def test_core_stub_matches_the_compiled_module() -> None:
    res = run("mypy.stubtest", "bogie_rs._core")
    assert res.returncode == 0, res.stdout + res.stderr


def test_package_type_checks() -> None:
    res = run("mypy", "-p", "bogie_rs", "--ignore-missing-imports")
    assert res.returncode == 0, res.stdout + res.stderr
