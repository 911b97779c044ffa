"""Baseline for the stability-map benchmark: "the obvious vectorised NumPy way".

A critical-speed map computed the way one would write it with NumPy alone, independently
of the Rust core (only :class:`bogie_rs.BogieParams` is imported, for parameter values):

1. For every grid point build ``M``, ``C0``, ``C1`` and ``K`` of eqs 7-10 (the formulas of
   ``bogie_rs/reference/linear.py``, vectorised over points), so that the damping is
   ``C(V) = C0 + C1 / V``.
2. Build the 8 x 8 state matrices ``A(V) = [[0, I], [-M^-1 K, -M^-1 C(V)]]`` of eq 15 for
   all points and all speeds of the uniform grid ``V_k = v_max k / n_speeds``,
   ``k = 1 .. n_speeds``, as a stack of shape ``(n_points, n_speeds, 8, 8)`` (in chunks of
   points, so that memory stays bounded), and call :func:`numpy.linalg.eigvals` on it.
3. For each point take the first grid speed where ``max Re(lambda) > 0``.
4. Refine all points at once by bisection on ``[V_{k-1}, V_k]``: each bisection step is
   one batched ``eigvals`` call over all points still being refined, until the bracket is
   narrower than ``1e-12`` relative.

Resolution limit: the grid only sees the sign of ``max Re(lambda)`` at its speeds, so an
unstable window narrower than a grid step (``v_max / n_speeds``) can be missed, and the
baseline then reports a later crossing (or ``inf``). A point unstable already at the first
grid speed is reported as ``0.0`` even if it has a crossing below ``v_max / n_speeds``. The
exact method of ``bogie_rs`` (first Hopf crossing from the Hopf pencil) has neither limit.

    python benches/baseline_maps.py          # the default 200 x 200 (k_x, k_y) map
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from bogie_rs import BogieParams

__all__ = ["DEFAULT_N_SPEEDS", "baseline_map", "critical_speeds_baseline"]

FloatArray = NDArray[np.float64]

DEFAULT_N_SPEEDS = 20
"""Speed-grid size (grid step 15 m/s for ``v_max = 300`` m/s).

Chosen on the default 200 x 200 (k_x, k_y) map over ``geomspace(1e5, 1e7)`` N/m, where the
exact critical speeds lie in [40.16, 300] m/s or are ``inf`` (1587 points), and each point
has a single crossing. Agreement with the exact method (1e-9 relative; ``inf`` exactly),
measured: n_speeds = 4: 67.1 %, 6: 91.0 % (the misses are points with V_cr below the first
grid speed, reported as 0.0), 8, 10, 15, 20, 50, 100, 200: 100.000 %. The baseline's cost
is about ``n_speeds + 37`` eigen-solves per point (grid + bisection from a 15 m/s bracket
to 1e-12), so the grids from 8 to 20 that pass cost the same within timing noise; 20 keeps
the first grid speed well below the lowest V_cr of the map. A finer grid (e.g. 300, 1 m/s)
sees narrower windows on other maps but costs proportionally more."""

XTOL = 1e-12
"""Relative tolerance of the bisection."""

MAX_MATRICES_PER_CALL = 1 << 16
"""Most 8 x 8 matrices per ``eigvals`` call: 32 MiB of float64 input, 8 MiB of output."""


def _system_matrices(q: dict[str, FloatArray]) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The speed-independent blocks of eq 15 for every point.

    Parameters
    ----------
    q : dict of str to ndarray, shape (n_points,)
        Parameter values per point, named by the paper's symbols (SI units).

    Returns
    -------
    MK : ndarray, shape (n_points, 4, 4)
        ``M^-1 K`` [1/s^2, m/(rad s^2); rad/(m s^2), 1/s^2].
    MC0 : ndarray, shape (n_points, 4, 4)
        ``M^-1 C0``, the axlebox and shear dampers [1/s ...].
    MC1 : ndarray, shape (n_points, 4, 4)
        ``M^-1 C1``, the creep damping times ``V`` [m/s^2 ...]; ``M^-1 C(V) = MC0 + MC1 / V``.
    """
    n = q["k_x"].shape[0]
    ell, s_a, s = q["l"], q["s_a"], q["s"]
    fy = q["mu_y"] * q["Q"]  # lateral creep coefficient [N]
    fx = q["mu_x"] * q["Q"]  # longitudinal creep coefficient [N]
    f_cone = fx * s * q["delta0"] / q["r0"]  # conicity term mu_x Q s delta0 / r0 [N]
    zero = np.zeros(n)

    # Stiffness, eqs 7-10 (rows) in the coordinates y_f, y_r, psi_f, psi_r (columns).
    k_s = q["k_s"]
    a = 2 * q["k_y"] + k_s
    b = k_s * ell / 2
    g = k_s * ell**2 / 4 + 2 * q["k_x"] * s_a**2 + q["K_b"]
    h = k_s * ell**2 / 4 - q["K_b"]
    K = np.stack(
        [
            np.stack([a, -k_s, -(b + 2 * fy), -b], axis=-1),
            np.stack([-k_s, a, b, b - 2 * fy], axis=-1),
            np.stack([-(b - f_cone), b, g + f_cone * ell / 2, h], axis=-1),
            np.stack([-b, b + f_cone, h, g - f_cone * ell / 2], axis=-1),
        ],
        axis=-2,
    )

    # Damping C(V) = C0 + C1 / V.
    c_s = q["c_s"]
    a = 2 * q["c_y"] + c_s
    b = c_s * ell / 2
    g = c_s * ell**2 / 4 + 2 * q["c_x"] * s_a**2
    h = c_s * ell**2 / 4
    C0 = np.stack(
        [
            np.stack([a, -c_s, -b, -b], axis=-1),
            np.stack([-c_s, a, b, b], axis=-1),
            np.stack([-b, b, g, h], axis=-1),
            np.stack([-b, b, h, g], axis=-1),
        ],
        axis=-2,
    )
    yaw = fx * s**2 / 2
    C1 = np.stack(
        [
            np.stack([2 * fy, zero, fy * ell, zero], axis=-1),
            np.stack([zero, 2 * fy, zero, -fy * ell], axis=-1),
            np.stack([zero, zero, yaw, zero], axis=-1),
            np.stack([zero, zero, zero, yaw], axis=-1),
        ],
        axis=-2,
    )

    # M = diag(m_f, m_r, I_f, I_r): M^-1 X scales the rows of X.
    m_inv = 1.0 / np.stack([q["m_f"], q["m_r"], q["I_f"], q["I_r"]], axis=-1)[:, :, None]
    return m_inv * K, m_inv * C0, m_inv * C1


def _max_real_part(
    MK: FloatArray, MC0: FloatArray, MC1: FloatArray, speeds: FloatArray
) -> FloatArray:
    """``max Re(lambda)`` of ``A(V)`` (eq 15) for every point and speed.

    Parameters
    ----------
    MK, MC0, MC1 : ndarray, shape (n_points, 4, 4)
        From :func:`_system_matrices`.
    speeds : ndarray, shape (n_points, n_speeds)
        Speeds per point [m/s], > 0.

    Returns
    -------
    ndarray, shape (n_points, n_speeds)
        Largest real part of the eigenvalues [1/s]; positive means unstable.
    """
    n_points, n_speeds = speeds.shape
    out = np.empty((n_points, n_speeds))
    chunk = max(1, MAX_MATRICES_PER_CALL // n_speeds)
    for start in range(0, n_points, chunk):
        sl = slice(start, min(n_points, start + chunk))
        v = speeds[sl, :, None, None]
        A = np.zeros((v.shape[0], n_speeds, 8, 8))
        A[..., :4, 4:] = np.eye(4)
        A[..., 4:, :4] = -MK[sl, None]
        A[..., 4:, 4:] = -(MC0[sl, None] + MC1[sl, None] / v)
        out[sl] = np.linalg.eigvals(A).real.max(axis=-1)
    return out


def critical_speeds_baseline(
    q: dict[str, FloatArray], v_max: float = 300.0, n_speeds: int = DEFAULT_N_SPEEDS
) -> FloatArray:
    """First stable-to-unstable crossing for many parameter sets: grid, then bisection.

    Parameters
    ----------
    q : dict of str to ndarray, shape (n_points,)
        Every parameter of :class:`bogie_rs.BogieParams`, one value per point (SI units).
    v_max : float
        Highest speed examined [m/s].
    n_speeds : int
        Number of grid speeds ``v_max k / n_speeds``, ``k = 1 .. n_speeds``.

    Returns
    -------
    ndarray, shape (n_points,)
        ``V_cr`` [m/s]; ``0.0`` if unstable at the first grid speed, ``inf`` if stable at
        every grid speed up to ``v_max``.
    """
    MK, MC0, MC1 = _system_matrices(q)
    n_points = MK.shape[0]
    grid = v_max * np.arange(1, n_speeds + 1) / n_speeds
    unstable = _max_real_part(MK, MC0, MC1, np.broadcast_to(grid, (n_points, n_speeds))) > 0.0

    first = np.argmax(unstable, axis=1)  # index of the first unstable grid speed (0 if none)
    crosses = unstable[np.arange(n_points), first]
    vcr = np.full(n_points, math.inf)
    vcr[crosses & (first == 0)] = 0.0

    # Batched bisection of [lo, hi] (lo stable, hi unstable) for the points that cross.
    idx = np.flatnonzero(crosses & (first > 0))
    lo, hi = grid[first[idx] - 1], grid[first[idx]]
    active = np.ones(idx.size, dtype=bool)
    while True:
        active &= hi - lo > XTOL * hi
        mid = 0.5 * (lo + hi)
        active &= (mid != lo) & (mid != hi)  # bracket at floating-point resolution
        act = np.flatnonzero(active)
        if act.size == 0:
            break
        pts = idx[act]
        up = _max_real_part(MK[pts], MC0[pts], MC1[pts], mid[act, None])[:, 0] > 0.0
        hi[act[up]] = mid[act[up]]
        lo[act[~up]] = mid[act[~up]]
    vcr[idx] = 0.5 * (lo + hi)
    return vcr


def baseline_map(
    params: BogieParams,
    x_name: str,
    x_values: FloatArray | list[float],
    y_name: str,
    y_values: FloatArray | list[float],
    v_max: float = 300.0,
    n_speeds: int = DEFAULT_N_SPEEDS,
) -> FloatArray:
    """Critical-speed map over two parameters, the vectorised NumPy way.

    Parameters
    ----------
    params : BogieParams
        The base parameter set (SI units).
    x_name, y_name : str
        Two different parameter names (the paper's symbols, e.g. ``"k_x"``).
    x_values, y_values : 1-D array_like
        Their values, SI units.
    v_max : float
        Highest speed examined [m/s].
    n_speeds : int
        Number of uniform grid speeds in ``(0, v_max]``; the grid step ``v_max / n_speeds``
        is the width of the narrowest unstable window that is certain to be seen.

    Returns
    -------
    ndarray, shape (len(x_values), len(y_values))
        ``V_cr`` [m/s] (``0.0`` if unstable at the first grid speed, ``inf`` if stable
        up to ``v_max``); entry ``[i, j]`` belongs to ``x_values[i], y_values[j]``.
    """
    names = BogieParams.names()
    for name in (x_name, y_name):
        if name not in names:
            raise ValueError(f"unknown parameter {name!r}")
    if x_name == y_name:
        raise ValueError(f"x_name and y_name must differ, got {x_name!r} twice")
    x = np.asarray(x_values, dtype=np.float64)
    y = np.asarray(y_values, dtype=np.float64)
    xx, yy = np.meshgrid(x, y, indexing="ij")
    n_points = xx.size
    q = {name: np.full(n_points, value) for name, value in params.to_dict().items()}
    q[x_name] = xx.ravel()
    q[y_name] = yy.ravel()
    return critical_speeds_baseline(q, v_max, n_speeds).reshape(x.size, y.size)


if __name__ == "__main__":
    n = 200
    axis = np.geomspace(1e5, 1e7, n)
    t0 = time.perf_counter()
    vcr = baseline_map(BogieParams(), "k_x", axis, "k_y", axis)
    elapsed = time.perf_counter() - t0
    finite = vcr[np.isfinite(vcr) & (vcr > 0)]
    print(f"{n} x {n} map, n_speeds = {DEFAULT_N_SPEEDS}: {elapsed:.2f} s")
    print(
        f"V_cr in [{finite.min():.3f}, {finite.max():.3f}] m/s; "
        f"{np.isinf(vcr).sum()} stable to 300 m/s, {(vcr == 0).sum()} unstable at once"
    )
