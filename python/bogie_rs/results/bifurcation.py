"""The results of nonlinear hunting over speed: the branches of periodic orbits
(:class:`BifurcationDiagram`, with its :class:`SpecialPoint`), and the nonlinear critical
speed (:class:`NonlinearCriticalSpeed`); one orbit is a :class:`PeriodicOrbit` (module
:mod:`.orbit`, also importable from here).

Hunting is a periodic orbit of the nonlinear model (eqs 1-4 with a creep law and the
flange) at a constant speed V, stable if every nontrivial Floquet multiplier has
``|mu| < 1``. The nonlinear critical speed V_nl is the lowest speed at which a stable
hunting motion exists beside the stable straight running.

Plain data: nothing here computes. :func:`bogie_rs.bifurcation_diagram` and
:func:`bogie_rs.nonlinear_critical_speed` fill these objects, the diagram from the core's
dictionary (:meth:`BifurcationDiagram.from_core`); :mod:`.diagram_files` writes and reads
the diagram's ``.npz``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _checks, _display, _files
from ..creep_law import CreepLaw
from ..params import BogieParams
from . import diagram_files
from .orbit import (
    AMPLITUDE_NAMES,
    AMPLITUDE_UNITS,
    MULTIPLIERS,
    STATE_SIZE,
    PeriodicOrbit,
    checked_law,
    law_dict,
    law_rows,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "AMPLITUDE_NAMES",
    "AMPLITUDE_UNITS",
    "HOPF_TYPES",
    "METHODS",
    "SPECIAL_KINDS",
    "BifurcationDiagram",
    "NonlinearCriticalSpeed",
    "PeriodicOrbit",
    "SpecialPoint",
]

SPECIAL_KINDS: tuple[str, ...] = (
    "hopf",
    "fold",
    "period_doubling",
    "torus",
    "symmetry_breaking",
    "flange_contact",
)
"""The kinds of :class:`SpecialPoint` on a branch: where it leaves the straight running
(Hopf point), turns back in speed (fold, a real multiplier through +1), a multiplier
passes -1 (period doubling), a complex pair leaves the unit circle (torus), the orbit
loses its left-right symmetry, or the wheelset first reaches the flange."""

HOPF_TYPES: tuple[str, ...] = ("subcritical", "supercritical", "")
"""The Hopf type of a branch ("" for a branch started from a simulation)."""

METHODS: tuple[str, ...] = ("continuation", "ramp", "sweep")
"""The ways :func:`bogie_rs.nonlinear_critical_speed` finds the nonlinear critical speed."""


# -- a diagram ------------------------------------------------------------------------------


@dataclass(frozen=True, repr=False)
class SpecialPoint(_display.Displayed):
    """A point of a branch where the orbits change their nature (see :data:`SPECIAL_KINDS`)."""

    kind: str
    """One of :data:`SPECIAL_KINDS`."""
    speed: float
    """Its speed, m/s."""
    row: int
    """The index of the diagram point nearest to it."""
    amplitude: float
    """Peak ``|y_f|`` there, m."""
    branch: int
    """The branch it is on (:attr:`BifurcationDiagram.branch`)."""

    def to_dict(self) -> dict[str, Any]:
        """Plain data: ``kind``, ``speed_m_s``, ``row``, ``amplitude_y_f_m``, ``branch``."""
        return {
            "kind": self.kind,
            "speed_m_s": float(self.speed),
            "row": int(self.row),
            "amplitude_y_f_m": float(self.amplitude),
            "branch": int(self.branch),
        }

    def _summary(self) -> _display.Summary:
        d = _display
        rows = [
            d.Row("kind", self.kind),
            *d.speed_rows("speed", self.speed, key="V"),
            d.Row("peak |y_f|", d.num(self.amplitude), "m", key="y_f"),
            d.Row("row", str(self.row)),
            d.Row("branch", str(self.branch)),
        ]
        return d.Summary("SpecialPoint", rows)


@dataclass(frozen=True, repr=False)
class BifurcationDiagram(_display.Displayed):
    """Hunting over speed: the branches of periodic orbits followed by continuation, with
    their stability and special points.

    Row ``i`` of every array is one orbit (:meth:`orbit` gives it as a
    :class:`PeriodicOrbit`); the rows of a branch are in the order it was followed, so a
    branch that turns back in speed (a fold) has speeds that fall, then rise again.
    Made by :func:`bogie_rs.bifurcation_diagram`; :meth:`plot` draws it, :meth:`save` and
    :meth:`load` write and read it as ``.npz``.
    """

    speed: np.ndarray
    """Speeds, m/s, shape (n,)."""
    period: np.ndarray
    """Periods, s, shape (n,)."""
    state0: np.ndarray
    """The state at t = 0 of each orbit, shape (n, 8) (``state0[:, 4] = 0``)."""
    amplitude: np.ndarray
    """Peak ``|.|`` of y_f, y_r (m), psi_f, psi_r (rad) over each orbit, shape (n, 4)."""
    multipliers: np.ndarray
    """The 7 nontrivial Floquet multipliers of each orbit, complex, shape (n, 7), by
    decreasing modulus."""
    trivial: np.ndarray
    """The trivial multiplier of each orbit, complex, shape (n,)."""
    stable: np.ndarray
    """Stability of each orbit, bool, shape (n,)."""
    branch: np.ndarray
    """The branch each point is on, int64, shape (n,): 0, 1, ... in the order the branches
    were followed."""
    steps: np.ndarray
    """RK4 steps per period of each orbit (n,): the length of the mesh adapted to it."""
    special_points: tuple[SpecialPoint, ...]
    """The special points found, in the order the core found them."""
    hopf_speeds: np.ndarray
    """The Hopf points of the linearised model in :attr:`v_range`, m/s, shape (k,)."""
    linear_speed: float
    """The linear critical speed V_cr, m/s (NaN if the linearised model is stable over
    the range)."""
    hopf_types: tuple[str, ...]
    """The Hopf type of each branch (:data:`HOPF_TYPES`)."""
    v_range: tuple[float, float]
    """The speed range of the continuation, m/s."""
    params: BogieParams = field(default_factory=BogieParams)
    """The bogie."""
    contact: str = "kalker"
    """``"simplified"`` or ``"kalker"``."""
    hertz: str = "exact"
    """Hertz coefficients of the Kalker contact."""
    creepage: str = "paper"
    """The reading of the creepages of eq 5."""
    creep_law: CreepLaw = field(default_factory=lambda: CreepLaw("she"))
    """The creep-force law of each wheel."""
    flange_width: float = 0.0
    """Smoothing width of the flange law, m."""
    iterations: np.ndarray | None = None
    """Newton iterations of each orbit, shape (n,), where the core recorded them."""
    residual: np.ndarray | None = None
    """Shooting residual of each orbit, shape (n,), where the core recorded it."""
    nonlinear: tuple[float, float, float] | None = None
    """The nonlinear critical speed read from the branches, ``(speed, amplitude,
    frequency)`` (m/s, peak ``|y_f|`` in m, Hz): the lowest speed of a stable orbit, a fold
    next to a stable point giving its interpolated speed; None if no orbit is stable."""

    def __len__(self) -> int:
        return int(np.shape(self.speed)[0])

    @property
    def hopf_type(self) -> str:
        """The Hopf type of the first branch (``"subcritical"``, ``"supercritical"``, or
        ``""`` for a branch started from a simulation or no branch at all)."""
        return self.hopf_types[0] if self.hopf_types else ""

    @property
    def frequency(self) -> np.ndarray:
        """Hunting frequencies ``1 / period``, Hz, shape (n,)."""
        return 1.0 / np.asarray(self.period, dtype=np.float64)

    @property
    def max_multiplier(self) -> np.ndarray:
        """The largest modulus of a nontrivial multiplier of each orbit, shape (n,)."""
        mu = np.abs(np.asarray(self.multipliers, dtype=np.complex128))
        return mu.max(axis=1) if mu.size else np.full(len(self), math.nan)

    @property
    def branches(self) -> int:
        """The number of branches."""
        b = np.asarray(self.branch)
        return int(b.max()) + 1 if b.size else 0

    @classmethod
    def from_core(
        cls,
        d: Mapping[str, Any],
        *,
        params: BogieParams,
        contact: str,
        hertz: str,
        creepage: str,
        creep_law: str | CreepLaw,
        flange_width: float,
    ) -> BifurcationDiagram:
        """The diagram of the core's dictionary (``_core.bifurcation_diagram``).

        Parameters
        ----------
        d : mapping
            n points: ``speed`` (n,) m/s, ``period`` (n,) s, ``state0`` (n, 8),
            ``amplitude`` (n, 4), ``multipliers`` (n, 7) complex, ``trivial`` (n,)
            complex, ``stable`` (n,) bool, ``branch`` (n,) int, ``steps`` (n,) int (or one
            count for every point), ``special``
            (``(kind, speed, row, amplitude, branch)`` tuples), ``hopf_speeds`` (m/s),
            ``linear_speed`` (m/s), ``hopf_type`` (one per branch), ``v_range`` (m/s);
            optionally ``iterations`` and ``residual`` (n,).
        params, contact, hertz, creepage, creep_law, flange_width
            What the diagram was computed with (flange width in m).

        Returns
        -------
        BifurcationDiagram

        Raises
        ------
        ValueError
            Arrays whose shapes do not agree, an unknown special kind or Hopf type, or a
            special point whose row is not one of the diagram's.
        """
        contact, hertz, creepage, law = checked_law(contact, hertz, creepage, creep_law)
        special = tuple(
            SpecialPoint(str(k), float(v), int(r), float(a), int(b))
            for k, v, r, a, b in d["special"]
        )
        v_range = tuple(float(v) for v in d["v_range"])
        optional = {
            key: np.asarray(d[key], dtype=dtype)
            for key, dtype in (("iterations", np.int64), ("residual", np.float64))
            if key in d
        }
        found = d.get("nonlinear_speed")
        nonlinear = None if found is None else (float(found[0]), float(found[2]), float(found[3]))
        diagram = cls(
            nonlinear=nonlinear,
            speed=np.asarray(d["speed"], dtype=np.float64),
            period=np.asarray(d["period"], dtype=np.float64),
            state0=np.asarray(d["state0"], dtype=np.float64),
            amplitude=np.asarray(d["amplitude"], dtype=np.float64),
            multipliers=np.asarray(d["multipliers"], dtype=np.complex128),
            trivial=np.asarray(d["trivial"], dtype=np.complex128),
            stable=np.asarray(d["stable"], dtype=np.bool_),
            branch=np.asarray(d["branch"], dtype=np.int64),
            steps=np.broadcast_to(
                np.asarray(d["steps"], dtype=np.int64), np.shape(d["speed"])
            ).copy(),
            special_points=special,
            hopf_speeds=np.asarray(d["hopf_speeds"], dtype=np.float64),
            linear_speed=float(d["linear_speed"]),
            hopf_types=tuple(str(h) for h in d["hopf_type"]),
            v_range=(v_range[0], v_range[1]),
            params=params,
            contact=contact,
            hertz=hertz,
            creepage=creepage,
            creep_law=law,
            flange_width=float(flange_width),
            **optional,
        )
        problem = diagram._inconsistency()
        if problem:
            raise ValueError(f"inconsistent bifurcation diagram: {problem}")
        return diagram

    def _inconsistency(self) -> str:
        """What does not fit together in the fields ("" if everything does)."""
        n = len(self)
        shapes = {
            "period": (n,),
            "state0": (n, STATE_SIZE),
            "amplitude": (n, len(AMPLITUDE_NAMES)),
            "multipliers": (n, MULTIPLIERS),
            "trivial": (n,),
            "stable": (n,),
            "branch": (n,),
            "steps": (n,),
        }
        if self.iterations is not None:
            shapes["iterations"] = (n,)
        if self.residual is not None:
            shapes["residual"] = (n,)
        for key, expected in shapes.items():
            got = np.shape(getattr(self, key))
            if got != expected:
                return f"{key} has shape {got}, expected {expected} for {n} points"
        if np.ndim(self.hopf_speeds) != 1:
            return f"hopf_speeds has shape {np.shape(self.hopf_speeds)}, expected (k,)"
        if n and np.asarray(self.branch).min() < 0:
            return "a branch index is negative"
        if len(self.hopf_types) < self.branches:
            return f"{len(self.hopf_types)} Hopf types for {self.branches} branches"
        unknown = [h for h in self.hopf_types if h not in HOPF_TYPES]
        if unknown:
            return f"unknown Hopf type {unknown[0]!r}: expected one of {HOPF_TYPES}"
        if n and np.asarray(self.steps).min() < 1:
            return f"steps has {int(np.asarray(self.steps).min())}, expected >= 1 per orbit"
        for sp in self.special_points:
            if sp.kind not in SPECIAL_KINDS:
                return f"unknown special point {sp.kind!r}: expected one of {SPECIAL_KINDS}"
            if not 0 <= sp.row < n:
                return f"the {sp.kind} point at row {sp.row} is not one of the {n} rows"
        if self.flange_width < 0.0:
            return f"flange_width = {self.flange_width!r}, expected >= 0 (m)"
        return ""

    def orbit(self, i: int) -> PeriodicOrbit:
        """The orbit of row ``i`` (negative ``i`` counts from the end, as for a list).

        Parameters
        ----------
        i : int
            The row.

        Returns
        -------
        PeriodicOrbit
            With the diagram's parameters and contact law; its :attr:`~PeriodicOrbit.iterations`
            and :attr:`~PeriodicOrbit.residual` are 0 and NaN unless the diagram holds them.

        Raises
        ------
        IndexError
            ``i`` outside ``-n .. n - 1``.
        TypeError
            ``i`` not an integer.
        """
        if isinstance(i, bool) or not isinstance(i, int | np.integer):
            raise TypeError(f"orbit(i): i must be an integer row, got {type(i).__name__}")
        n = len(self)
        k = int(i)
        if not -n <= k < n:
            rows = f"rows 0 .. {n - 1}" if n else "no rows"
            raise IndexError(f"orbit({k}): row {k} is out of range: the diagram has {rows}")
        k %= n
        amp = np.asarray(self.amplitude[k], dtype=np.float64)
        return PeriodicOrbit(
            speed=float(self.speed[k]),
            period=float(self.period[k]),
            state0=np.array(self.state0[k], dtype=np.float64),
            amplitude=dict(zip(AMPLITUDE_NAMES, amp.tolist(), strict=True)),
            multipliers=np.array(self.multipliers[k], dtype=np.complex128),
            trivial_multiplier=complex(self.trivial[k]),
            stable=bool(self.stable[k]),
            steps=int(self.steps[k]),
            iterations=0 if self.iterations is None else int(self.iterations[k]),
            residual=math.nan if self.residual is None else float(self.residual[k]),
            params=self.params,
            contact=self.contact,
            hertz=self.hertz,
            creepage=self.creepage,
            creep_law=self.creep_law,
            flange_width=self.flange_width,
        )

    def columns(self) -> dict[str, np.ndarray]:
        """The columns of :meth:`to_pandas` as 1-D arrays of n points: ``speed`` (m/s),
        ``period`` (s), ``frequency`` (Hz), ``y_f``, ``y_r`` (m), ``psi_f``, ``psi_r``
        (rad) (the amplitudes), ``stable``, ``branch`` and ``max_multiplier``."""
        amp = np.asarray(self.amplitude, dtype=np.float64).reshape(len(self), len(AMPLITUDE_NAMES))
        out = {
            "speed": np.asarray(self.speed, dtype=np.float64),
            "period": np.asarray(self.period, dtype=np.float64),
            "frequency": self.frequency,
        }
        out.update({name: amp[:, k] for k, name in enumerate(AMPLITUDE_NAMES)})
        out["stable"] = np.asarray(self.stable, dtype=np.bool_)
        out["branch"] = np.asarray(self.branch, dtype=np.int64)
        out["max_multiplier"] = self.max_multiplier
        return out

    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame``, one row a point (index: the row, as :meth:`orbit` takes
        it), with the columns of :meth:`columns` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_pandas() needs pandas: pip install pandas") from None
        return pd.DataFrame(self.columns(), index=pd.RangeIndex(len(self), name="row"))

    def to_dict(self) -> dict[str, Any]:
        """Plain data: ``points``, ``branches``, per point (lists of n) ``speed_m_s``,
        ``period_s``, ``frequency_hz``, ``amplitude`` (``y_f_m``, ``y_r_m``,
        ``psi_f_rad``, ``psi_r_rad``), ``stable``, ``branch``, ``max_multiplier``; then
        ``steps``, ``special_points`` (:meth:`SpecialPoint.to_dict`), ``hopf_speeds_m_s``,
        ``linear_speed_m_s``, ``hopf_type`` and ``hopf_types``, ``v_range_m_s``, the
        contact law and ``params``. The states and multipliers themselves: the attributes,
        or :meth:`save`."""
        amp = np.asarray(self.amplitude, dtype=np.float64).reshape(len(self), len(AMPLITUDE_NAMES))
        return {
            "points": len(self),
            "branches": self.branches,
            "speed_m_s": np.asarray(self.speed, dtype=np.float64).tolist(),
            "period_s": np.asarray(self.period, dtype=np.float64).tolist(),
            "frequency_hz": self.frequency.tolist(),
            "amplitude": {
                f"{n}_{u}": amp[:, k].tolist()
                for k, (n, u) in enumerate(zip(AMPLITUDE_NAMES, AMPLITUDE_UNITS, strict=True))
            },
            "stable": [bool(s) for s in self.stable],
            "branch": [int(b) for b in self.branch],
            "max_multiplier": self.max_multiplier.tolist(),
            "steps": [int(n) for n in self.steps],
            "special_points": [sp.to_dict() for sp in self.special_points],
            "hopf_speeds_m_s": np.asarray(self.hopf_speeds, dtype=np.float64).tolist(),
            "linear_speed_m_s": float(self.linear_speed),
            "hopf_type": self.hopf_type,
            "hopf_types": list(self.hopf_types),
            "v_range_m_s": [float(v) for v in self.v_range],
            **law_dict(self.contact, self.hertz, self.creepage, self.creep_law, self.flange_width),
            "params": self.params.to_dict(),
        }

    def plot(self, ax: Axes | None = None, amplitude: str = "y_f") -> Axes:
        """Amplitude against speed: stable orbits solid, unstable dashed, the special
        points marked, the linear V_cr dotted.

        Needs matplotlib (the ``plot`` extra); the arguments and the returned Axes are
        those of :func:`bogie_rs.plotting.plot_bifurcation_diagram`.
        """
        from ..plotting import plot_bifurcation_diagram

        return plot_bifurcation_diagram(self, ax=ax, amplitude=amplitude)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the diagram to an ``.npz`` file that :meth:`load` reads back exactly.

        Parameters
        ----------
        path : str or path-like
            Ends in ``.npz``. The file holds the arrays ``speed`` (m/s), ``period`` (s),
            ``state0``, ``amplitude``, ``multipliers``, ``trivial`` (complex), ``stable``,
            ``branch``, ``hopf_speeds`` (m/s), ``iterations`` and ``residual`` (where
            recorded), the special points as ``special_kind``, ``special_speed`` (m/s),
            ``special_row``, ``special_amplitude`` (m), ``special_branch``, and
            ``steps``, ``linear_speed`` (m/s), ``hopf_types``, ``v_range`` (m/s),
            ``contact``, ``hertz``, ``creepage``, ``creep_law``, ``k_a``, ``k_s``,
            ``flange_width`` (m), ``params`` (values in the order of ``param_names``),
            ``format``, ``format_version``.

        Raises
        ------
        ValueError
            Another suffix (nothing is written).
        """
        path = Path(path)
        if path.suffix != ".npz":
            raise ValueError(f"unknown bifurcation diagram file type {path.suffix!r}: use .npz")
        np.savez(path, **diagram_files.npz_contents(self))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> BifurcationDiagram:
        """Read a diagram written by :meth:`save`.

        Parameters
        ----------
        path : str or path-like
            An ``.npz`` file; the arrays come back bitwise, with the special points, the
            contact law and the parameter set.

        Returns
        -------
        BifurcationDiagram
            On which :meth:`plot`, :meth:`orbit` and :meth:`to_pandas` work as on the
            original.

        Raises
        ------
        ValueError
            A missing file (a ``FileNotFoundError`` too), another suffix, or a file that
            is not a bogie_rs bifurcation diagram (another kind of file or result,
            missing or inconsistent fields); the message names the path.
        """
        p = _files.existing_file(path, diagram_files.WHAT, (".npz",))
        fields = diagram_files.read_fields(p)
        fields["special_points"] = tuple(SpecialPoint(*sp) for sp in fields["special_points"])
        diagram = cls(**fields)
        problem = diagram._inconsistency()
        if problem:
            raise ValueError(f"{p}: not {diagram_files.WHAT}: {problem}")
        return diagram

    def _summary(self) -> _display.Summary:
        d = _display
        n = len(self)
        stable = np.asarray(self.stable, dtype=np.bool_)
        speed = np.asarray(self.speed, dtype=np.float64)
        amp = np.asarray(self.amplitude, dtype=np.float64).reshape(n, len(AMPLITUDE_NAMES))
        table = d.Table(
            "special points",
            ("kind", "speed (m/s)", "peak |y_f| (m)", "branch", "row"),
            [
                (sp.kind, d.num(sp.speed), d.num(sp.amplitude), str(sp.branch), str(sp.row))
                for sp in self.special_points
            ],
        )
        kinds = [sp.kind for sp in self.special_points]
        found = ", ".join(f"{kinds.count(k)} {k}" for k in SPECIAL_KINDS if k in kinds)
        rows = [
            d.Row("points", str(n)),
            d.Row("branches", str(self.branches)),
            d.Row("speed", d.array_span(speed) if n else "no points", "m/s", key="V"),
            d.Row("stable", d.count(int(stable.sum()), n), brief=False),
            d.Row("peak |y_f|", d.array_span(amp[:, 0]) if n else "no points", "m", key="y_f"),
            d.Row("Hopf type", self.hopf_type or "none", key="hopf"),
            *d.speed_rows("linear V_cr", self.linear_speed, key="V_cr"),
            d.Row("special points", found or "none", key="special"),
            d.Row("v_range", d.span(*self.v_range), "m/s", brief=False),
            d.Row(
                "RK4 steps per period",
                f"{int(np.min(self.steps))}-{int(np.max(self.steps))}" if len(self) else "-",
                brief=False,
            ),
            *law_rows(
                self.contact,
                self.hertz,
                self.creepage,
                self.creep_law,
                self.flange_width,
                self.params,
            ),
        ]
        return d.Summary("BifurcationDiagram", rows, (table,))


# -- the nonlinear critical speed -----------------------------------------------------------


@dataclass(frozen=True, repr=False, kw_only=True)
class NonlinearCriticalSpeed(_display.Displayed):
    """The nonlinear critical speed V_nl: the lowest speed at which a stable hunting motion
    exists beside the stable straight running.

    For a subcritical Hopf point it is the fold of the branch of orbits, below the linear
    critical speed V_cr; for a supercritical one it is V_cr itself. Made by
    :func:`bogie_rs.nonlinear_critical_speed` (every field a keyword).
    """

    speed: float
    """V_nl, m/s (NaN if no stable hunting was found in the range)."""
    linear_speed: float
    """The linear critical speed V_cr, m/s."""
    hopf_type: str
    """``"subcritical"``, ``"supercritical"`` or ``""`` (not known: no branch from a Hopf
    point)."""
    amplitude: float
    """Peak ``|y_f|`` of the stable hunting at V_nl, m."""
    frequency: float
    """Its frequency, Hz."""
    method: str
    """How V_nl was found: ``"continuation"``, ``"ramp"`` or ``"sweep"``."""
    params: BogieParams = field(default_factory=BogieParams)
    """The bogie."""
    diagram: BifurcationDiagram | None = None
    """The diagram of the continuation (``None`` for the other methods)."""
    details: Mapping[str, Any] = field(default_factory=dict)
    """What the method records: for ``"ramp"`` the rates and speeds of each run, for
    ``"sweep"`` the down and up speed lists with their amplitudes."""
    contact: str = "kalker"
    """``"simplified"`` or ``"kalker"``."""
    hertz: str = "exact"
    """Hertz coefficients of the Kalker contact."""
    creepage: str = "paper"
    """The reading of the creepages of eq 5."""
    creep_law: CreepLaw = field(default_factory=lambda: CreepLaw("she"))
    """The creep-force law of each wheel."""
    flange_width: float = 0.0
    """Smoothing width of the flange law, m."""

    def __post_init__(self) -> None:
        _checks.choice("method", self.method, METHODS)
        object.__setattr__(self, "creep_law", CreepLaw.of(self.creep_law))

    @property
    def margin(self) -> float:
        """``linear_speed - speed``, m/s: how far below V_cr stable hunting begins (0 for a
        supercritical Hopf point, NaN without V_nl)."""
        return float(self.linear_speed) - float(self.speed)

    @property
    def found(self) -> bool:
        """True if a stable hunting motion was found in the range (V_nl is finite)."""
        return math.isfinite(self.speed)

    def to_dict(self) -> dict[str, Any]:
        """Plain data, the layout of ``bogie-rs nonlinear --json``: ``nonlinear_speed_m_s``,
        ``linear_speed_m_s``, ``margin_m_s``, ``hopf_type``, ``amplitude_y_f_m``,
        ``frequency_hz``, ``method``, the contact law, ``details``, ``diagram``
        (:meth:`BifurcationDiagram.to_dict` without its ``params``, or ``None``) and
        ``params``. Non-finite numbers stay floats (NaN), for a JSON writer to map."""
        diagram = None
        if self.diagram is not None:
            diagram = self.diagram.to_dict()
            diagram.pop("params")
        return {
            "nonlinear_speed_m_s": float(self.speed),
            "linear_speed_m_s": float(self.linear_speed),
            "margin_m_s": self.margin,
            "hopf_type": self.hopf_type,
            "amplitude_y_f_m": float(self.amplitude),
            "frequency_hz": float(self.frequency),
            "method": self.method,
            **law_dict(self.contact, self.hertz, self.creepage, self.creep_law, self.flange_width),
            "details": dict(self.details),
            "diagram": diagram,
            "params": self.params.to_dict(),
        }

    def _summary(self) -> _display.Summary:
        d = _display
        rows = [
            *d.speed_rows("V_nl", self.speed),
            *d.speed_rows("V_cr", self.linear_speed),
            d.Row("margin V_cr - V_nl", d.num(self.margin), "m/s", key="margin"),
            d.Row("Hopf type", self.hopf_type or "unknown", key="hopf"),
            d.Row("peak |y_f| at V_nl", d.num(self.amplitude), "m", key="y_f"),
            d.Row("frequency at V_nl", d.num(self.frequency), "Hz", key="f"),
            d.Row("method", self.method),
            d.Row(
                "diagram",
                "none" if self.diagram is None else f"{len(self.diagram)} points",
                brief=False,
            ),
            d.Row("details", d.names(sorted(self.details)) or "none", brief=False),
            *law_rows(
                self.contact,
                self.hertz,
                self.creepage,
                self.creep_law,
                self.flange_width,
                self.params,
            ),
        ]
        return d.Summary("NonlinearCriticalSpeed", rows)
