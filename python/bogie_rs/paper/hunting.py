"""The report's section beyond the paper: the default bogie's hunting as a limit cycle
(bifurcation diagram, linear and nonlinear critical speeds, the type of the Hopf point).

The paper's model has no flange; the section adds the flange of docs/nonlinear.md
(stiffness 1.46e7 N/m where the set has none) and SHE's creep law, with Kalker's contact.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..periodic import nonlinear_critical_speed
from .drawing import save
from .figures import KMH_PER_MS

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..params import BogieParams
    from ..results.bifurcation import NonlinearCriticalSpeed

__all__ = ["FLANGE_STIFFNESS", "Hunting", "draw_hunting", "hunting_section"]

FLANGE_STIFFNESS = 1.46e7
"""The flange stiffness (N/m) the section gives a set without a flange."""

#: The continuation of a quick report: a coarser mesh and tolerance (docs/nonlinear.md).
_QUICK: dict[str, Any] = {"steps": 128, "max_steps": 1024, "local_tol": 1e-9, "tol": 1e-8}


@dataclass(frozen=True)
class Hunting:
    """What the section reports."""

    result: NonlinearCriticalSpeed
    """The nonlinear critical speed with its diagram."""
    flange_added: bool
    """Whether the section gave the set its flange."""
    quick: bool
    """Whether the continuation was the coarse one."""


def draw_hunting(p: BogieParams, out: Path, formats: Sequence[str], quick: bool) -> Hunting:
    """The diagram of ``p`` (with the flange, Kalker's contact and SHE's law), drawn as
    ``fig11``."""
    added = p.flange_stiffness == 0.0
    q = p.replace(flange_stiffness=FLANGE_STIFFNESS) if added else p
    r = nonlinear_critical_speed(q, contact="kalker", creep_law="she", **(_QUICK if quick else {}))
    assert r.diagram is not None
    ax = r.diagram.plot()
    ax.set_title("Figure 11: hunting cycles (Kalker contact, SHE creep law, flange)", loc="left")
    figure = ax.get_figure(root=True)
    assert figure is not None
    save(figure, out, "fig11", formats)
    return Hunting(r, added, quick)


def hunting_section(h: Hunting, img: str) -> list[str]:
    """The section's markdown lines."""
    r = h.result
    d = r.diagram
    assert d is not None
    L: list[str] = []
    a = L.append
    a("## Beyond the paper: hunting as a limit cycle")
    a("")
    flange = (
        f"a flange of {FLANGE_STIFFNESS:.3g} N/m beyond the clearance "
        f"{r.params.flange_clearance * 1e3:.1f} mm (the set has none)"
        if h.flange_added
        else f"its flange ({r.params.flange_stiffness:.3g} N/m beyond "
        f"{r.params.flange_clearance * 1e3:.1f} mm)"
    )
    a(
        "With saturating creep forces and the flange, hunting above the critical speed is "
        "a bounded periodic motion. This section follows those motions from the Hopf point "
        "by continuation of periodic orbits (docs/nonlinear.md): Kalker's contact, the "
        f"Shen-Hedrick-Elkins creep law at friction {r.params.friction:g}, {flange}."
        + (" Quick run: coarse meshes." if h.quick else "")
    )
    a("")
    a("| | V (m/s) | V (km/h) |")
    a("|---|---|---|")
    a(f"| linear critical speed V_cr | {r.linear_speed:.4f} | {r.linear_speed * KMH_PER_MS:.2f} |")
    if r.found:
        a(f"| nonlinear critical speed V_nl | {r.speed:.4f} | {r.speed * KMH_PER_MS:.2f} |")
    else:
        a("| nonlinear critical speed V_nl | no stable hunting in the range | |")
    a("")
    kinds: dict[str, list[float]] = {}
    for s in d.special_points:
        kinds.setdefault(s.kind, []).append(s.speed)
    special = "; ".join(
        f"{k.replace('_', ' ')} at {', '.join(f'{v:.3f}' for v in vs)} m/s"
        for k, vs in kinds.items()
    )
    a(
        f"The Hopf bifurcation is **{r.hopf_type}**"
        + (
            ": the small cycles are stable and grow from V_cr, so V_nl = V_cr."
            if r.hopf_type == "supercritical"
            else f": the bogie can hunt {r.margin:.3f} m/s below V_cr if disturbed enough."
        )
        + f" The diagram has {len(d)} orbits from {d.v_range[0]:.1f} to {d.v_range[1]:.1f} m/s; "
        f"special points: {special}."
    )
    a("")
    a(f"![Bifurcation diagram]({'fig11.' + img})")
    a("")
    return L
