"""Stability maps and batched critical speeds (the paper's figures 5-10, Monte Carlo).

Every point's critical speed is exact (the first Hopf crossing from the 16 x 16 Hopf
pencil, polished to rounding), computed in Rust in parallel with the GIL released, through
the batch engine :mod:`bogie_rs.batch`: in chunks (memory is the output alone, Ctrl-C
stops between chunks, a progress bar with ``tqdm`` for maps that take more than a
second), on ``threads`` threads. Results are bitwise identical for any number of threads
and any chunk size.

Beyond one process: pass ``client=`` a ``dask.distributed.Client`` (the optional ``dask``
extra; the workers need bogie_rs installed) or any ``concurrent.futures.Executor``
(``ProcessPoolExecutor``, ``ThreadPoolExecutor``), and the chunks run there, each on its
worker's share of the cores; the result is bitwise the same as the local one.

The results are :class:`~bogie_rs.StabilityMap` and :class:`~bogie_rs.CriticalSpeedGrid`
(in :mod:`bogie_rs.results.maps`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence, Sized
from typing import Any, Literal, overload

import numpy as np

from . import _checks, batch
from .creep_law import CreepLaw
from .linear_stability import DEFAULT_V_MAX
from .nonlinear_maps import nonlinear_stability_map
from .params import BogieParams
from .results.maps import CriticalSpeedGrid, StabilityMap
from .results.nonlinear_map import NonlinearStabilityMap

__all__ = [
    "KINDS",
    "CriticalSpeedGrid",
    "NonlinearStabilityMap",
    "StabilityMap",
    "critical_speed_grid",
    "critical_speeds",
    "stability_map",
]

KINDS = ("linear", "nonlinear")
"""The kinds of :func:`stability_map`."""


def _axis(name: str, values: object, what: str) -> tuple[int, np.ndarray]:
    names = BogieParams.names()
    if not isinstance(name, str) or name not in names:
        raise ValueError(f"unknown parameter name {name!r} for {what}; known: {', '.join(names)}")
    raw = np.asarray(values)
    if raw.dtype.kind not in "fiu" or raw.dtype == np.bool_:
        raise TypeError(
            f"{what} for {name} must be real numbers ({BogieParams.info(name).unit}), "
            f"got {values!r}"
        )
    arr = np.array(raw, dtype=np.float64)  # a copy: the map must not alias the caller's array
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{what} for {name} must be a non-empty 1-D array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        i = int(np.flatnonzero(~np.isfinite(arr))[0])
        raise ValueError(f"{what}[{i}] = {arr[i]!r} for {name} is not finite")
    return names.index(name), np.ascontiguousarray(arr)


def critical_speed_grid(
    params: BogieParams,
    axes: Mapping[str, Sequence[float] | np.ndarray],
    *,
    v_max: float = DEFAULT_V_MAX,
    contact: str = "simplified",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "linear",
    progress: bool | None = None,
    client: object | None = None,
    threads: int | None = None,
) -> CriticalSpeedGrid:
    """Critical speeds over an N-dimensional grid of parameters.

    Parameters
    ----------
    params : BogieParams
        The base set; the grid varies the parameters named in ``axes``.
    axes : mapping of str to 1-D array_like
        Parameter name -> values (SI units), in axis order.
    v_max : float
        Upper end of the speed range, m/s.
    contact, hertz, creepage, creep_law
        The contact, as in :func:`bogie_rs.critical_speed`: the creep coefficients, the
        Hertz coefficients, the reading of the creepages (``"paper"`` or
        ``"classical"``) and the creep-force law (its slope at zero creepage).
    progress : bool or None
        ``True``/``False`` force the progress bar on/off; ``None`` shows it when the grid
        will take more than a second (and ``tqdm`` is installed).
    client : dask.distributed.Client or concurrent.futures.Executor, optional
        Run the chunks there instead of here; bitwise the same result. A dask client
        (the ``dask`` extra) ships them to its workers, which need bogie_rs installed; a
        ``ProcessPoolExecutor`` or ``ThreadPoolExecutor`` runs them in its processes or
        threads. Each task uses its worker's share of the cores (the host's cores over
        the tasks its workers run at once; for an executor, the cores over
        ``max_workers``), the progress bar advances as tasks complete, and Ctrl-C cancels
        the tasks not yet done.
    threads : int or None
        Rust threads for each chunk, >= 1; ``None``: all cores (on a cluster: the
        worker's share). The result does not depend on it.

    Returns
    -------
    CriticalSpeedGrid
        ``vcr``: float64 of shape ``tuple(len(v) for v in axes.values())``, V_cr in m/s,
        ``inf`` where stable up to ``v_max``, ``0.0`` where unstable at arbitrarily low
        speed; ``axes``, ``v_max``, ``contact``, ``hertz``, ``params``, ``creepage``,
        ``creep_law``.
        ``np.asarray(grid)`` is ``grid.vcr``.

    Examples
    --------
    >>> import numpy as np, bogie_rs as br
    >>> grid = br.critical_speed_grid(br.BogieParams(), {"k_x": [1e5, 1e6], "Q": [5e4]})
    >>> grid.vcr.shape, grid.names
    ((2, 1), ('k_x', 'Q'))
    """
    p = _checks.params(params)
    spec = _checks.contact_spec(contact, hertz, creepage, creep_law)
    v_max = _checks.positive("v_max", v_max, "m/s")
    threads = batch.check_threads(threads)
    batch.check_client(client)
    if not axes:
        raise ValueError("axes must name at least one parameter")
    indices, values = [], []
    for name, vals in axes.items():
        i, arr = _axis(name, vals, "values")
        indices.append(i)
        values.append(arr)
    shape = tuple(len(v) for v in values)
    total = math.prod(shape)
    # The result array, 8 bytes a point (chunks add only their own few thousand points).
    _checks.check_memory("the grid", total, 8, "use fewer values or split the grid")
    base = p.to_array()

    def task(start: int, stop: int) -> batch.Task:
        return batch.grid_chunk, (base, indices, values, start, stop, v_max, spec)

    vcr = batch.run(
        total, task, progress=progress, client=client, threads=threads, label="stability map"
    ).reshape(shape)
    axes_of = dict(zip(axes, values, strict=True))
    return CriticalSpeedGrid(
        vcr, axes_of, v_max, spec[0], spec[1], p, spec[2], CreepLaw.of(creep_law)
    )


def critical_speeds(
    sets: Iterable[BogieParams],
    *,
    v_max: float = DEFAULT_V_MAX,
    contact: str = "simplified",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "linear",
    progress: bool | None = None,
    client: object | None = None,
    threads: int | None = None,
) -> np.ndarray:
    """Critical speeds of many parameter sets (Monte Carlo, optimisers), in parallel.

    Parameters
    ----------
    sets : iterable of BogieParams
        The parameter sets (or mappings of parameter values).
    v_max : float
        Upper end of the speed range, m/s.
    contact, hertz, creepage, creep_law
        The contact, as in :func:`bogie_rs.critical_speed`: the creep coefficients, the
        Hertz coefficients, the reading of the creepages (``"paper"`` or
        ``"classical"``) and the creep-force law (its slope at zero creepage).
    progress : bool or None
        Progress bar on/off/automatic (see :func:`critical_speed_grid`).
    client : dask.distributed.Client or concurrent.futures.Executor, optional
        Run the chunks there (see :func:`critical_speed_grid`).
    threads : int or None
        Rust threads for each chunk (see :func:`critical_speed_grid`).

    Returns
    -------
    numpy.ndarray
        float64 of shape ``(len(sets),)``: the sets' V_cr in m/s, in input order (``inf``
        / ``0.0`` at the ends, as :func:`bogie_rs.critical_speed`).
    """
    if isinstance(sets, Sized):
        # The (n, N) table of the N parameter values and the result: N + 1 float64 a set.
        per_set = (len(BogieParams.names()) + 1) * 8
        _checks.check_memory("the list of sets", len(sets), per_set, "split the list")
    rows = [_checks.params(s).to_array() for s in sets]
    spec = _checks.contact_spec(contact, hertz, creepage, creep_law)
    v_max = _checks.positive("v_max", v_max, "m/s")
    threads = batch.check_threads(threads)
    batch.check_client(client)
    if not rows:
        return np.empty(0)
    table = np.ascontiguousarray(np.stack(rows))

    def task(start: int, stop: int) -> batch.Task:
        return batch.sets_chunk, (table[start:stop], v_max, spec)

    return batch.run(
        len(rows), task, progress=progress, client=client, threads=threads, label="critical speeds"
    )


@overload
def stability_map(
    params: BogieParams,
    x_name: str,
    x_values: Sequence[float] | np.ndarray,
    y_name: str,
    y_values: Sequence[float] | np.ndarray,
    *,
    v_max: float = DEFAULT_V_MAX,
    contact: str = "simplified",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "linear",
    progress: bool | None = None,
    client: object | None = None,
    threads: int | None = None,
    kind: Literal["linear"] = "linear",
    flange_width: float = 0.0,
    v_factors: tuple[float, float] = (0.7, 1.3),
    **options: Any,
) -> StabilityMap: ...


@overload
def stability_map(
    params: BogieParams,
    x_name: str,
    x_values: Sequence[float] | np.ndarray,
    y_name: str,
    y_values: Sequence[float] | np.ndarray,
    *,
    v_max: float = DEFAULT_V_MAX,
    contact: str = "simplified",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "linear",
    progress: bool | None = None,
    client: object | None = None,
    threads: int | None = None,
    kind: Literal["nonlinear"],
    flange_width: float = 0.0,
    v_factors: tuple[float, float] = (0.7, 1.3),
    **options: Any,
) -> NonlinearStabilityMap: ...


def stability_map(
    params: BogieParams,
    x_name: str,
    x_values: Sequence[float] | np.ndarray,
    y_name: str,
    y_values: Sequence[float] | np.ndarray,
    *,
    v_max: float = DEFAULT_V_MAX,
    contact: str = "simplified",
    hertz: str = "exact",
    creepage: str = "paper",
    creep_law: str | CreepLaw = "linear",
    progress: bool | None = None,
    client: object | None = None,
    threads: int | None = None,
    kind: str = "linear",
    flange_width: float = 0.0,
    v_factors: tuple[float, float] = (0.7, 1.3),
    **options: Any,
) -> StabilityMap | NonlinearStabilityMap:
    """The critical speed over a grid of two parameters of ``params``: the linear one, or
    the nonlinear one beside it.

    Parameters
    ----------
    params : BogieParams
        The base set.
    x_name, y_name : str
        Two different parameter names (any of :meth:`BogieParams.names`).
    x_values, y_values : 1-D array_like
        Their values, SI units.
    v_max : float
        Upper end of the speed range, m/s.
    contact, hertz, creepage, creep_law
        The contact, as in :func:`bogie_rs.critical_speed`: the creep coefficients, the
        Hertz coefficients, the reading of the creepages (``"paper"`` or
        ``"classical"``) and the creep-force law (its slope at zero creepage).
    progress : bool or None
        Progress bar on/off/automatic (see :func:`critical_speed_grid`).
    client : dask.distributed.Client or concurrent.futures.Executor, optional
        Run the chunks there (see :func:`critical_speed_grid`).
    threads : int or None
        Rust threads for each chunk, >= 1; ``None``: all cores (see
        :func:`critical_speed_grid`). The result does not depend on it.
    kind : {"linear", "nonlinear"}
        ``"linear"``: the linear critical speed V_cr (the Hopf pencil, exact).
        ``"nonlinear"``: at every point also the nonlinear critical speed V_nl, the
        lowest speed of a stable hunting motion, from the bifurcation diagram over
        ``v_factors`` times that point's V_cr (:func:`bogie_rs.nonlinear_critical_speed`
        with ``method="continuation"``), and the type of the Hopf bifurcation. Hunting is
        bounded only with a saturating creep law or the flange: pass
        ``contact="kalker", creep_law="she"`` (or ``"polach"``) and/or
        ``flange_stiffness > 0`` in ``params``; the defaults (a linear creep law, no
        flange) are refused. The points run on ``threads`` worker threads, each alone
        (bitwise the same map for any thread count), Ctrl-C stops the map; ``progress``
        and ``client`` are for ``kind="linear"`` only.
    flange_width : float
        ``kind="nonlinear"``: the smoothing width of the flange law, m (0: the exact dead
        band; see :func:`bogie_rs.periodic_orbit`).
    v_factors : (float, float)
        ``kind="nonlinear"``: each point's speed range is ``(lo V_cr, hi V_cr)``,
        ``0 < lo < 1 < hi``. A stable orbit below ``lo V_cr`` is not seen (V_nl NaN
        there if none is found above it), nor a branch that folds back above ``hi V_cr``.
    **options
        ``kind="nonlinear"``: the continuation options of
        :func:`bogie_rs.bifurcation_diagram` (``steps``, ``max_steps``, ``local_tol``,
        ``segments``, ``tol``, ``max_iterations``, ``start_amplitude``, ``ds``,
        ``ds_min``, ``ds_max``, ``max_points``, ``max_lateral``). The map's defaults,
        :data:`bogie_rs.nonlinear_maps.MAP_CONTINUATION`, are coarser orbits than the
        diagram's (``steps=32, max_steps=512, local_tol=1e-6, tol=1e-7``), over ten times
        faster; on the default bogie with Kalker's contact and SHE's law (k_y from 5e4 to
        1e6 N/m, friction 0.15 to 0.4) they moved V_nl by at most 4.2e-4 m/s from the
        diagram's defaults. Pass those defaults for the full accuracy.

    Returns
    -------
    StabilityMap or NonlinearStabilityMap
        ``kind="linear"``: a :class:`~bogie_rs.StabilityMap` with ``vcr`` of shape
        ``(len(x_values), len(y_values))``. ``kind="nonlinear"``: a
        :class:`~bogie_rs.NonlinearStabilityMap` with ``vnl``, ``vcr``, ``hopf_type``
        (``"supercritical"``, ``"subcritical"``, ``"none"`` where V_cr is infinite or 0,
        ``"failed"`` where the continuation failed: NaN V_nl, counted by ``failed``),
        ``amplitude`` and ``margin`` (``vcr - vnl``), each of that shape.

    Raises
    ------
    ValueError
        Invalid input; ``kind="nonlinear"`` with a linear creep law and no flange (no
        bounded hunting); nonlinear options with ``kind="linear"``.

    Examples
    --------
    >>> import numpy as np, bogie_rs as br
    >>> m = br.stability_map(br.BogieParams(), "k_x", np.geomspace(1e5, 1e7, 5),
    ...                      "k_y", np.geomspace(1e5, 1e7, 4))
    >>> m.vcr.shape
    (5, 4)
    """
    kind = _checks.choice("kind", kind, KINDS)
    if x_name == y_name:
        raise ValueError(f"x_name and y_name must differ, got {x_name!r} twice")
    xi, x = _axis(x_name, x_values, "x_values")
    yi, y = _axis(y_name, y_values, "y_values")
    p = _checks.params(params)
    if kind == "nonlinear":
        for name, value in (("progress", progress), ("client", client)):
            if value:
                raise ValueError(f"{name}= is for kind='linear' only, got {value!r}")
        return nonlinear_stability_map(
            p,
            (x_name, xi, x),
            (y_name, yi, y),
            v_max=v_max,
            contact=contact,
            hertz=hertz,
            creepage=creepage,
            creep_law=creep_law,
            flange_width=flange_width,
            v_factors=v_factors,
            threads=batch.check_threads(threads),
            options=options,
        )
    given = sorted(options) + [
        name
        for name, value, default in (
            ("flange_width", flange_width, 0.0),
            ("v_factors", v_factors, (0.7, 1.3)),
        )
        if value != default
    ]
    if given:
        raise ValueError(f"{given[0]}= is for kind='nonlinear' only")
    grid = critical_speed_grid(
        p,
        {x_name: x, y_name: y},
        v_max=v_max,
        contact=contact,
        hertz=hertz,
        creepage=creepage,
        creep_law=creep_law,
        progress=progress,
        client=client,
        threads=threads,
    )
    return StabilityMap(
        x_name,
        x,
        y_name,
        y,
        grid.vcr,
        grid.v_max,
        grid.contact,
        grid.hertz,
        grid.params,
        grid.creepage,
        grid.creep_law,
    )
