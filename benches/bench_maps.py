"""Stability-map benchmark: bogie_rs.stability_map against the vectorised NumPy baseline.

    python benches/bench_maps.py                          # sizes 50, 200, 1000 (~1.5 min)
    python benches/bench_maps.py --sizes 50,200           # ~45 s
    python benches/bench_maps.py --skip-baseline-above 50 # estimate the baseline at n = 200

For the default parameter set and the map of the critical speed over (k_x, k_y) on
``geomspace(1e5, 1e7, n) x geomspace(1e5, 1e7, n)`` N/m (``v_max = 300`` m/s) it prints,
per size: the Rust time, the baseline time (one run; above ``--skip-baseline-above`` an
*estimate*, scaled per point from a 50 x 50 sub-map of the same grid), their ratio, the cost
per grid point, and the fraction of points where both agree (1e-9 relative; ``inf`` and
``0.0`` exactly).

Where the baseline runs in full (n <= ``--skip-baseline-above``), the two are timed
*interleaved*: the baseline map in ``--blocks`` blocks of rows (each point's baseline result
does not depend on the others in its block, so the blocks put together are the full map),
and one Rust map before the first block and after each block. So both are timed over the
same stretch of time: the Rust figure is the median of those runs (their range is printed
too), the ratio is the baseline's total over that median. This matters on a shared host,
whose speed drifts by tens of percent over minutes: a Rust map takes a fraction of a second,
and three runs in a row land in whatever phase the host is in, while the baseline's tens of
seconds average over the phases. Sizes above 200 run the
Rust map once, first, in a child process, so that its peak RSS (``getrusage`` maxrss) is
the map's own. Then the cost of one 8 x 8 eigen-solve, in Rust (parallel) and NumPy, next
to a rough flop count.

The baseline (``benches/baseline_maps.py``) is single-threaded NumPy; the Rust map uses
every core (rayon). "wall x threads" puts both on a per-core footing if every thread had
a core to itself; "CPU" (process CPU time, all threads) is the cost actually paid, and
CPU/wall shows how many cores were really busy (fewer than the threads when other
processes share the machine). Machines are noisy: compare ratios within one run, not
absolute times across runs.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

import bogie_rs as br

sys.path.insert(0, str(Path(__file__).resolve().parent))
import baseline_maps as bm  # the sibling module, found through sys.path

FloatArray = NDArray[np.float64]
T = TypeVar("T")

K_MIN, K_MAX = 1e5, 1e7
"""Range of both map axes, k_x and k_y [N/m]."""
V_MAX = 300.0
"""Upper end of the speed range [m/s]."""
SUB_MAP = 50
"""Side of the sub-map the baseline runs on when the full map is skipped."""
EIG_SPEEDS = 100_000
"""Number of 8 x 8 eigen-solves timed per implementation."""
FLOPS_PER_SOLVE = 10 * 8**3
"""Rough flop count of one 8 x 8 real nonsymmetric eigen-solve: Hessenberg reduction
~(10/3) n^3 plus a few double-shift QR sweeps per eigenvalue, ~10 n^3 in all (5120)."""


def axis(n: int) -> FloatArray:
    """The map axis: ``n`` stiffnesses geometrically spaced over [1e5, 1e7] N/m."""
    return np.geomspace(K_MIN, K_MAX, n)


def n_threads() -> int:
    """Threads the Rust core uses: ``RAYON_NUM_THREADS`` if set, else the usable cores."""
    env = os.environ.get("RAYON_NUM_THREADS", "")
    if env.isdigit() and int(env) > 0:
        return int(env)
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def cpu_model() -> str:
    """The CPU model name from /proc/cpuinfo (or the platform's processor string)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def maxrss_mib() -> float:
    """Peak resident set size of this process so far [MiB] (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def rust_map(n: int) -> FloatArray:
    """The n x n (k_x, k_y) map from ``bogie_rs.stability_map``, V_cr in m/s."""
    a = axis(n)
    return br.stability_map(br.BogieParams(), "k_x", a, "k_y", a, v_max=V_MAX, progress=False).vcr


def baseline(x: FloatArray, y: FloatArray, n_speeds: int) -> FloatArray:
    """The (k_x, k_y) map over ``x`` x ``y`` from the NumPy baseline, V_cr in m/s."""
    return bm.baseline_map(br.BogieParams(), "k_x", x, "k_y", y, v_max=V_MAX, n_speeds=n_speeds)


def timed(fn: Callable[[], T], repeats: int) -> tuple[float, float, T]:
    """Runs ``fn`` ``repeats`` times.

    Returns
    -------
    wall, cpu : float
        Median wall time and median CPU time of this process (all threads) per call [s];
        ``cpu / wall`` is the number of cores the call kept busy.
    result
        What the last call returned.
    """
    walls, cpus = [], []
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return statistics.median(walls), statistics.median(cpus), out


def rust_map_in_child(n: int) -> tuple[float, float, FloatArray, float, float]:
    """One Rust map run in a fresh interpreter, so that its peak RSS is its own.

    Returns
    -------
    wall, cpu : float
        Wall time and CPU time (all threads) of the map [s].
    vcr : ndarray, shape (n, n)
        The map [m/s].
    rss_before, rss_peak : float
        The child's peak RSS after imports and after the map [MiB].
    """
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "vcr.npy"
        cmd = [sys.executable, __file__, "--rust-map-child", str(n), str(out)]
        res = subprocess.run(cmd, check=True, capture_output=True, text=True)
        info = json.loads(res.stdout.strip().splitlines()[-1])
        vcr = np.load(out)
    return info["wall"], info["cpu"], vcr, info["rss_before"], info["rss_peak"]


def child_main(n: int, out: str) -> None:
    """Body of the child process of :func:`rust_map_in_child`: prints a JSON line."""
    rss_before = maxrss_mib()
    wall, cpu, vcr = timed(lambda: rust_map(n), repeats=1)
    info = {"wall": wall, "cpu": cpu, "rss_before": rss_before, "rss_peak": maxrss_mib()}
    np.save(out, vcr)
    print(json.dumps(info))


def agreement(a: FloatArray, b: FloatArray, rtol: float = 1e-9) -> float:
    """Fraction of points where two maps agree: relative ``rtol`` where ``a`` is finite and
    positive, exactly where it is ``inf`` or ``0.0``."""
    regular = np.isfinite(a) & (a > 0.0)
    with np.errstate(invalid="ignore"):
        close = np.abs(b - a) <= rtol * np.abs(a)
    return float(np.mean(np.where(regular, close, a == b)))


def sub_indices(n: int, m: int = SUB_MAP) -> NDArray[np.intp]:
    """``m`` indices spread evenly over ``0 .. n - 1``."""
    return np.unique(np.round(np.linspace(0, n - 1, m)).astype(np.intp))


def interleaved(
    n: int, n_speeds: int, blocks: int
) -> tuple[list[float], list[float], FloatArray, float, FloatArray]:
    """The Rust map and the baseline timed over the same stretch of time.

    The baseline map runs in ``blocks`` blocks of rows of the grid; one Rust map runs
    before the first block and after each one.

    Returns
    -------
    rust_walls, rust_cpus : list of float
        Wall and CPU time (all threads) of each of the ``blocks + 1`` Rust maps [s].
    vcr : ndarray, shape (n, n)
        The Rust map (the last run) [m/s].
    t_base : float
        Wall time of the baseline, all blocks together [s].
    vb : ndarray, shape (n, n)
        The baseline map, its blocks put together [m/s].
    """
    a = axis(n)
    rust = [timed(lambda: rust_map(n), repeats=1)]
    t_base, parts = 0.0, []
    for rows in np.array_split(np.arange(n), min(blocks, n)):
        t, _, part = timed(functools.partial(baseline, a[rows], a, n_speeds), repeats=1)
        t_base += t
        parts.append(part)
        rust.append(timed(lambda: rust_map(n), repeats=1))
    walls, cpus, maps = zip(*rust, strict=True)
    return list(walls), list(cpus), maps[-1], t_base, np.vstack(parts)


def bench_map(
    n: int,
    skip_above: int,
    n_speeds: int,
    threads: int,
    blocks: int,
    child: tuple[float, float, FloatArray, float, float] | None = None,
) -> None:
    """Times one map size and prints its block of results.

    ``child`` is the result of :func:`rust_map_in_child` for sizes above 200 (run before
    anything else, see :func:`main`); where the baseline runs in full, the two are timed
    interleaved (:func:`interleaved`); otherwise the Rust map is timed here, median of 3.
    """
    points = n * n
    rss_note = ""
    a = axis(n)
    full_baseline = n <= skip_above
    if child is not None:
        t_rust, cpu_rust, vcr, rss_before, rss_peak = child
        runs = "1 run, child process"
        rss_note = (
            f"  peak RSS (maxrss)     {rss_peak:.1f} MiB for the Rust {n}x{n} map (child "
            f"process; {rss_before:.1f} MiB after imports; the output is "
            f"{vcr.nbytes / 2**20:.1f} MiB)"
        )
    elif full_baseline:
        walls, cpus, vcr, t_base, vb = interleaved(n, n_speeds, blocks)
        t_rust, cpu_rust = statistics.median(walls), statistics.median(cpus)
        runs = (
            f"median of {len(walls)} runs interleaved with the baseline's {len(walls) - 1} "
            f"blocks; range {min(walls):.3f}-{max(walls):.3f} s"
        )
        base_label = f"{t_base:10.2f} s (1 run, in {len(walls) - 1} blocks of rows)"
    else:
        t_rust, cpu_rust, vcr = timed(lambda: rust_map(n), repeats=3)
        runs = "median of 3"
    if full_baseline:
        if child is not None:  # the interleaved timing above did not run
            t_base, _, vb = timed(lambda: baseline(a, a, n_speeds), repeats=1)
            base_label = f"{t_base:10.2f} s (1 run)"
        agree = f"{100 * agreement(vcr, vb):.3f} % of {points} points"
    else:
        idx = sub_indices(n)
        t_sub, _, vb = timed(lambda: baseline(a[idx], a[idx], n_speeds), repeats=1)
        t_base = t_sub / idx.size**2 * points
        base_label = (
            f"{t_base:10.2f} s ESTIMATE (scaled per point from one {idx.size}x{idx.size} "
            f"sub-map run, {t_sub:.2f} s)"
        )
        agree = (
            f"{100 * agreement(vcr[np.ix_(idx, idx)], vb):.3f} % of the {idx.size**2} "
            "sub-map points"
        )
    estimate = "  (ESTIMATE)" if n > skip_above else ""
    print(f"\n{n} x {n} map ({points} points)")
    print(
        f"  Rust stability_map    {t_rust:10.3f} s ({runs}; CPU/wall = "
        f"{cpu_rust / t_rust:.2f} cores busy)"
    )
    print(f"  NumPy baseline        {base_label}")
    print(f"  ratio baseline/Rust   {t_base / t_rust:10.1f}{estimate}")
    print(
        f"  us per grid point     Rust {1e6 * t_rust * threads / points:8.1f} (wall x {threads} "
        f"threads), {1e6 * t_rust / points:8.1f} (wall), {1e6 * cpu_rust / points:8.1f} (CPU); "
        f"baseline {1e6 * t_base / points:8.1f} (wall, 1 thread){estimate}"
    )
    print(f"  agreement (1e-9 rel)  {agree}")
    if rss_note:
        print(rss_note)


def bench_eigen(threads: int) -> None:
    """Times 8 x 8 eigen-solves in Rust and NumPy and prints them per solve."""
    p = br.BogieParams()
    speeds = V_MAX * np.arange(1, EIG_SPEEDS + 1) / EIG_SPEEDS
    br.eigenvalues(p, speeds[:100])  # warm-up
    t_rust, cpu_rust, _ = timed(lambda: br.eigenvalues(p, speeds), repeats=3)

    q = {name: np.array([value]) for name, value in p.to_dict().items()}
    MK, MC0, MC1 = bm._system_matrices(q)
    A = np.zeros((EIG_SPEEDS, 8, 8))
    A[:, :4, 4:] = np.eye(4)
    A[:, 4:, :4] = -MK[0]
    A[:, 4:, 4:] = -(MC0[0] + MC1[0] / speeds[:, None, None])
    t_numpy, cpu_numpy, _ = timed(lambda: np.linalg.eigvals(A), repeats=3)

    print(
        f"\n8x8 eigen-solves: {EIG_SPEEDS} speeds, median of 3; rough flop count "
        f"~10 n^3 = {FLOPS_PER_SOLVE} flops per solve (Hessenberg ~(10/3) n^3 + QR sweeps)"
    )
    for name, t, cpu, th in [
        (f"bogie_rs.eigenvalues ({threads} threads)", t_rust, cpu_rust, threads),
        ("numpy.linalg.eigvals (1 thread)", t_numpy, cpu_numpy, 1),
    ]:
        per = t / EIG_SPEEDS
        print(
            f"  {name:<38} {1e6 * per:7.3f} us/solve wall, {1e6 * per * th:7.3f} x threads, "
            f"{1e6 * cpu / EIG_SPEEDS:7.3f} CPU; {FLOPS_PER_SOLVE / per / 1e9:5.2f} GFlop/s "
            f"wall, {FLOPS_PER_SOLVE * EIG_SPEEDS / cpu / 1e9:5.2f} per busy core"
        )
    print(
        f"  ratio numpy/Rust      {t_numpy / t_rust:10.1f} (wall), {cpu_numpy / cpu_rust:.1f} (CPU)"
    )


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="50,200,1000", help="map sides n, comma-separated")
    parser.add_argument(
        "--skip-baseline-above",
        type=int,
        default=200,
        metavar="N",
        help="estimate the baseline from a 50x50 sub-map for n > N (default 200)",
    )
    parser.add_argument(
        "--n-speeds",
        type=int,
        default=bm.DEFAULT_N_SPEEDS,
        help=f"baseline speed-grid size (default {bm.DEFAULT_N_SPEEDS})",
    )
    parser.add_argument(
        "--blocks",
        type=int,
        default=8,
        help="blocks of rows the full baseline runs in, a Rust map between each two (default 8)",
    )
    parser.add_argument("--rust-map-child", nargs=2, metavar=("N", "OUT"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.rust_map_child:
        child_main(int(args.rust_map_child[0]), args.rust_map_child[1])
        return
    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    threads = n_threads()

    print(
        f"bogie_rs {br.__version__}; {os.cpu_count()} cores ({threads} used by Rust), "
        f"{cpu_model()}; Python {platform.python_version()}, NumPy {np.__version__}; "
        f"RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', '(not set)')}"
    )
    print(
        f"map: V_cr over (k_x, k_y) in geomspace({K_MIN:g}, {K_MAX:g}, n)^2 N/m, default "
        f"parameters, v_max = {V_MAX:g} m/s; baseline: {args.n_speeds} grid speeds "
        f"(step {V_MAX / args.n_speeds:g} m/s) + batched bisection to {bm.XTOL:g} relative"
    )
    # The one-run sizes go first, each in a child process: a child's maxrss starts at its
    # parent's RSS at the fork (Linux keeps the high-water mark across exec), so the
    # children are spawned while this process is still small.
    children = {n: rust_map_in_child(n) for n in sizes if n > 200}
    rust_map(4)  # warm-up: thread pool, first-call costs
    for n in sizes:
        bench_map(n, args.skip_baseline_above, args.n_speeds, threads, args.blocks, children.get(n))
    bench_eigen(threads)
    print(f"\npeak RSS of this process (all of the above but child runs): {maxrss_mib():.1f} MiB")


if __name__ == "__main__":
    main()
