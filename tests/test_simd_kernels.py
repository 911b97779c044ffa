"""The AVX2 kernels and the portable loops of the Rust core give bitwise the same results.

The core runs its lockstep QR iteration, LU solves, equilibration and balancing in AVX2
kernels where the processor has AVX2, unless the environment variable
``BOGIE_RS_PORTABLE`` forces the portable loops (read once per process). The kernels use
no fused multiply-add and round every operation in the portable loops' order, so the
results must not depend on the switch. Two child processes compute the same results, one
with the variable unset and one with ``BOGIE_RS_PORTABLE=1``; both must equal each other
and this process's results bit for bit, and each child must report the kernels it was
meant to run (:func:`bogie_rs._core.simd_kernels`).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bogie_rs import _core

#: The variable and the spellings documented in docs/model.md.
VARIABLE = "BOGIE_RS_PORTABLE"
FORCING = ("1", "true", "YES", " on ", "ture")
NOT_FORCING = ("0", "", "false", "No", "OFF")

#: The computation both processes run (it must not read the environment itself): a map
#: (lockstep, four points at a time), a few hundred random sets through critical_speeds
#: (lockstep) with both contact laws, single-set analyses (the 8 x 8 and pencil solves one
#: at a time) and eigenvalues over speed. Saved to the .npz file named by argv[1].
WORK = r"""
import sys
import numpy as np
import bogie_rs as br
from bogie_rs import _core

rng = np.random.default_rng(20240611)
base = br.BogieParams()
names = [n for n in br.BogieParams.names() if n not in ("E", "nu", "rail_head_radius")]
sets = [
    base.replace(**{n: getattr(base, n) * float(np.exp(rng.uniform(-1.4, 1.4))) for n in names})
    for _ in range(400)
]
m = br.stability_map(base, "k_x", np.geomspace(1e5, 1e7, 24), "k_y", np.geomspace(1e5, 1e7, 24),
                     progress=False)
simplified = br.critical_speeds(sets, progress=False)
kalker = br.critical_speeds(sets[:100], contact="kalker", progress=False)
single = np.array([br.critical_speed(p) for p in sets[:60]])
bounds = np.array([b for p in sets[:60] for ab in br.stability_intervals(p) for b in ab])
lam = np.concatenate([br.eigenvalues(p, np.linspace(0.5, 300.0, 40)) for p in sets[:20]])
np.savez(sys.argv[1], kernels=_core.simd_kernels(), map=m.vcr, simplified=simplified,
         kalker=kalker, single=single, bounds=bounds, lam=lam)
"""

RESULTS = ("map", "simplified", "kalker", "single", "bounds", "lam")


def cpu_has_avx2() -> bool:
    """Whether this processor has AVX2: the kernel's flags on Linux (independent of any
    setting that narrows NumPy's own dispatch), else NumPy's run-time detection."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            flags = next((ln for ln in fh if ln.startswith("flags")), "")
        if flags:
            return "avx2" in flags.split()
    except OSError:  # not Linux
        pass
    try:
        from numpy._core._multiarray_umath import __cpu_features__
    except ImportError:  # pragma: no cover - other NumPy layouts
        return False
    return bool(__cpu_features__.get("AVX2", False))


def child_env(value: str | None) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != VARIABLE}
    if value is not None:
        env[VARIABLE] = value
    return env


def run_work(tmp_path: Path, value: str | None) -> dict[str, np.ndarray]:
    out = tmp_path / f"results-{value!r}.npz".replace(" ", "_")
    res = subprocess.run(
        [sys.executable, "-c", WORK, str(out)],
        env=child_env(value),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    with np.load(out) as data:
        return {k: data[k] for k in data.files}


def kernels_under(value: str | None) -> str:
    res = subprocess.run(
        [sys.executable, "-c", "from bogie_rs import _core; print(_core.simd_kernels())"],
        env=child_env(value),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    return res.stdout.strip()


def in_process(tmp_path: Path) -> dict[str, np.ndarray]:
    """The same computation in this process (whatever its environment says)."""
    out = tmp_path / "here.npz"
    argv = sys.argv
    try:
        sys.argv = ["-c", str(out)]
        exec(compile(WORK, "<work>", "exec"), {"__name__": "work"})
    finally:
        sys.argv = argv
    with np.load(out) as data:
        return {k: data[k] for k in data.files}


def assert_bitwise_equal(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    for key in RESULTS:
        x, y = a[key], b[key]
        assert x.dtype == y.dtype and x.shape == y.shape, key
        # Bit patterns, not values: equal NaN payloads and signed zeros count, -0.0 != 0.0.
        same = x.view(np.uint64) == y.view(np.uint64)
        assert same.all(), f"{key}: {np.count_nonzero(~same)} of {x.size} entries differ"


def test_results_do_not_depend_on_the_kernels(tmp_path: Path) -> None:
    portable = run_work(tmp_path, "1")
    default = run_work(tmp_path, None)
    assert str(portable["kernels"]) == "portable"
    if cpu_has_avx2():
        assert str(default["kernels"]) == "avx2"
    else:
        assert str(default["kernels"]) == "portable"
    # The results are not trivial: finite and infinite speeds, both ends of the map.
    assert np.isfinite(default["simplified"]).sum() > 100
    assert np.isinf(default["simplified"]).sum() > 10
    assert np.ptp(default["map"][np.isfinite(default["map"])]) > 10.0
    assert_bitwise_equal(portable, default)
    assert_bitwise_equal(in_process(tmp_path), default)


def test_this_process_reports_its_kernels() -> None:
    forced = os.environ.get(VARIABLE)
    off = forced is None or forced.strip().lower() in ("", "0", "false", "no", "off")
    if not off or not cpu_has_avx2():
        assert _core.simd_kernels() == "portable"
    else:
        assert _core.simd_kernels() == "avx2"


@pytest.mark.parametrize("value", FORCING)
def test_values_that_force_the_portable_loops(value: str) -> None:
    assert kernels_under(value) == "portable"


@pytest.mark.parametrize("value", NOT_FORCING)
def test_values_that_leave_the_kernels_on(value: str) -> None:
    if not cpu_has_avx2():
        pytest.skip("this processor has no AVX2: the portable loops run anyway")
    assert kernels_under(value) == "avx2"
