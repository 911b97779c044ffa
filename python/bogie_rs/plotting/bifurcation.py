"""The bifurcation diagram of nonlinear hunting: amplitude against speed, stable orbits
solid, unstable ones dashed, the special points marked."""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING

import numpy as np

from ..labels import display_unit, symbol
from ._common import pyplot, require

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..results.bifurcation import BifurcationDiagram

__all__ = ["SPECIAL_MARKERS", "plot_bifurcation_diagram"]

AMPLITUDES = ("y_f", "y_r", "psi_f", "psi_r")
"""The coordinates whose amplitude a diagram holds, in the order of its columns."""

SPECIAL_MARKERS: dict[str, tuple[str, str]] = {
    "hopf": ("o", "Hopf point"),
    "fold": ("x", "fold"),
    "period_doubling": ("s", "period doubling"),
    "torus": ("D", "torus bifurcation"),
    "symmetry_breaking": ("^", "symmetry breaking"),
    "flange_contact": ("v", "flange contact"),
}
"""Marker and legend entry of each kind of special point."""

_DIAGRAM_FIELDS = ("speed", "amplitude", "stable", "branch", "special_points", "linear_speed")
"""What the plot reads of a :class:`bogie_rs.BifurcationDiagram`."""


def _runs(stable: np.ndarray) -> list[tuple[int, int]]:
    """``(start, stop)`` of each run of equal stability flags (``stop`` exclusive)."""
    if stable.size == 0:
        return []
    cuts = np.flatnonzero(stable[1:] != stable[:-1]) + 1
    edges = [0, *cuts.tolist(), int(stable.size)]
    return list(itertools.pairwise(edges))


def plot_bifurcation_diagram(
    diagram: BifurcationDiagram,
    *,
    ax: Axes | None = None,
    amplitude: str = "y_f",
    legend: bool = True,
) -> Axes:
    """Hunting amplitude against speed: each branch of periodic orbits, stable orbits solid
    and unstable ones dashed, its special points marked, and the linear critical speed.

    Parameters
    ----------
    diagram : BifurcationDiagram
        The branches (:func:`bogie_rs.bifurcation_diagram`).
    ax : matplotlib Axes, optional
        Where to draw. Default: a new figure.
    amplitude : {"y_f", "y_r", "psi_f", "psi_r"}
        The coordinate whose peak ``|.|`` over the orbit is drawn: displacements in mm,
        yaw angles in mrad.
    legend : bool
        Draw the legend (stability, special points, V_cr).

    Returns
    -------
    matplotlib Axes
        The Axes drawn on. Each branch is drawn in its own colour as one line per run of
        orbits of equal stability, in the order the branch was followed: a stable run
        holds its own points (linestyle ``"-"``); an unstable run (``"--"``) holds its
        points and, to join the pieces, the neighbouring point of each stable run beside
        it. Then one line of markers per kind of special point (no line; ``o`` Hopf
        points, ``x`` folds, others as :data:`SPECIAL_MARKERS`) at its speed and
        amplitude (for ``y_f`` the special point's own, for the other coordinates that of
        its nearest row), and a dotted vertical line at the linear V_cr when it is finite.
        ``xdata`` are speeds in m/s, ``ydata`` amplitudes in mm or mrad.

    Examples
    --------
    >>> import bogie_rs as br                                        # doctest: +SKIP
    >>> d = br.bifurcation_diagram(br.BogieParams(flange_stiffness=1.46e7))  # doctest: +SKIP
    >>> ax = d.plot()                                                # doctest: +SKIP
    >>> ax.figure.savefig("hunting.png")                             # doctest: +SKIP
    """
    require(diagram, "diagram", "BifurcationDiagram", _DIAGRAM_FIELDS)
    if not isinstance(amplitude, str) or amplitude not in AMPLITUDES:
        raise ValueError(f"unknown amplitude {amplitude!r}; known: {', '.join(AMPLITUDES)}")
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.0), layout="constrained")
    column = AMPLITUDES.index(amplitude)
    factor, shown = display_unit(amplitude)
    speed = np.asarray(diagram.speed, dtype=np.float64)
    amp = np.asarray(diagram.amplitude, dtype=np.float64).reshape(speed.size, len(AMPLITUDES))
    values = amp[:, column] * factor
    stable = np.asarray(diagram.stable, dtype=np.bool_)
    branch = np.asarray(diagram.branch, dtype=np.int64)
    branches = int(branch.max()) + 1 if branch.size else 0
    for b in range(branches):
        rows = np.flatnonzero(branch == b)
        labelled: set[bool] = set()
        for start, stop in _runs(stable[rows]):
            is_stable = bool(stable[rows[start]])
            lo, hi = start, stop
            if not is_stable:  # join the dashed piece to the solid ones beside it
                lo, hi = max(start - 1, 0), min(stop + 1, rows.size)
            pick = rows[lo:hi]
            what = "stable" if is_stable else "unstable"
            label = f"{what} hunting" if branches == 1 else f"branch {b}: {what}"
            ax.plot(
                speed[pick],
                values[pick],
                linestyle="-" if is_stable else "--",
                color=f"C{b % 10}",
                linewidth=1.6 if is_stable else 1.2,
                label="_nolegend_" if is_stable in labelled else label,
            )
            labelled.add(is_stable)
    for kind, (marker, name) in SPECIAL_MARKERS.items():
        points = [sp for sp in diagram.special_points if sp.kind == kind]
        if not points:
            continue
        xs = [sp.speed for sp in points]
        if amplitude == "y_f":
            ys = [sp.amplitude * factor for sp in points]
        else:
            ys = [values[sp.row] for sp in points]
        ax.plot(
            xs,
            ys,
            linestyle="None",
            marker=marker,
            color="black",
            markerfacecolor="none" if marker != "x" else "black",
            markersize=7,
            label=name,
            zorder=3,
        )
    vcr = float(diagram.linear_speed)
    if math.isfinite(vcr):
        ax.axvline(vcr, linestyle=":", color="0.35", label=f"linear $V_{{cr}}$ = {vcr:.2f} m/s")
    ax.set_xlabel("V (m/s)")
    ax.set_ylabel(f"peak |{symbol(amplitude)}| ({shown})")
    ax.set_title(f"Hunting: peak |{symbol(amplitude)}| vs. $V$", loc="left")
    ax.grid(True, alpha=0.3)
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize="small")
    return ax
