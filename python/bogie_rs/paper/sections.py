"""The text of the paper report (``report.md``), one function per section.

Each section function returns its markdown lines; :func:`report_markdown` joins them.
Every number in the text is computed here or passed in from the figures; nothing is
tuned to match the paper.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..compare import COORDINATES, ModelComparison
from ..linear_stability import critical_mode, critical_speed
from ..model import eigenvalues, modal_properties
from ..simulate import DEFAULT_X0
from .clearance import ClearancePass, clearance_note
from .figures import KMH_PER_MS, MAPS, PAPER_STATEMENTS, PAPER_VCR
from .hunting import Hunting, hunting_section
from .trends import (
    DIRECTION_HOLDS,
    DIRECTION_PARTLY,
    DOMINANT_HOLDS,
    SENSITIVITY_HOLDS,
    SENSITIVITY_PARTLY,
    combine,
    measure_trends,
    percent,
)

if TYPE_CHECKING:
    from ..maps import StabilityMap
    from ..params import BogieParams

__all__ = ["Computed", "report_markdown"]


@dataclass(frozen=True)
class Computed:
    """What the figures computed, for the report's tables."""

    cmp55: ModelComparison
    """Figure 2: Kalker against linear at 55 m/s."""
    cmp65: ModelComparison
    """Figure 3: Kalker against linear at 65 m/s."""
    long65: str
    """The nonlinear response at 65 m/s run to 10 s, in words."""
    maps: Mapping[int, StabilityMap]
    """The maps of figures 5-10, by figure number."""
    clearance: Sequence[ClearancePass] = field(default_factory=tuple)
    """The responses of figures 2-3 that pass the flange clearance without a flange
    (:func:`.clearance.comparison_passes`); empty if none does."""
    hunting: Hunting | None = None
    """The section beyond the paper (:mod:`.hunting`), if computed."""


def _fmt(x: float, spec: str) -> str:
    """``x`` formatted with ``spec``, or ``inf`` / ``nan`` when not finite."""
    return format(x, spec) if math.isfinite(x) else ("inf" if x > 0 else str(x))


def _least_stable(lam: np.ndarray) -> complex:
    """The eigenvalue with the largest real part among those with Im >= 0."""
    cand = lam[lam.imag >= 0.0]
    return complex(cand[int(np.argmax(cand.real))])


def _comparison_table(c: ModelComparison) -> list[str]:
    """RMS and peak differences of the two responses per coordinate, SI units."""
    rows = [
        "| coordinate | RMS difference | peak difference | peak of Kalker response "
        "| peak diff / peak |",
        "|---|---|---|---|---|",
    ]
    unit = {"y_f": "m", "y_r": "m", "psi_f": "rad", "psi_r": "rad"}
    for k in COORDINATES:
        rel = c.peak[k] / c.peak_kalker[k] if c.peak_kalker[k] else math.nan
        rows.append(
            f"| {k} | {c.rms[k]:.3e} {unit[k]} | {c.peak[k]:.3e} {unit[k]} | "
            f"{c.peak_kalker[k]:.3e} {unit[k]} | {100 * rel:.1f} % |"
        )
    return rows


def _header(p: BogieParams, source: str, quick: bool) -> list[str]:
    """Title, citation, how to regenerate, the parameter set."""
    return [
        "# bogie_rs: the figures of Sen (2021), regenerated",
        "",
        "O.T. Sen, \"Assessment of a simplified wheel/rail contact model and Kalker's linear "
        'theory from the perspective of hunting instability", Railway Engineering 14 (2021) '
        "87-98, doi:10.47072/demiryolu.860789. Every number and figure below was computed by "
        "bogie_rs for the parameter set shown; nothing was tuned to match the paper."
        + (" **Quick run: coarse grids, for tests only.**" if quick else ""),
        "",
        "## How to regenerate",
        "",
        "```",
        "bogie-rs paper --out DIR [--params FILE] [--set NAME=VALUE ...] [--format png,svg]",
        "```",
        "",
        f"## Parameter set ({source})",
        "",
        "```toml",
        *p.to_toml().rstrip().splitlines(),
        "```",
        "",
    ]


def _critical_speed(p: BogieParams, img: str) -> list[str]:
    """V_cr of both contact laws against the paper's, with figure 4 and the mode shape."""
    vcr = critical_speed(p)
    vk = critical_speed(p, contact="kalker")
    mode = critical_mode(p)
    f_hunt = mode.frequency if mode is not None else math.nan
    mode_k = critical_mode(p, contact="kalker")
    fk = mode_k.frequency if mode_k is not None else math.nan
    L: list[str] = []
    a = L.append
    a("## Critical speed")
    a("")
    a("| model | V_cr (m/s) | V_cr (km/h) | hunting frequency (Hz) |")
    a("|---|---|---|---|")
    a(
        f"| simplified contact (eq 6), this set | {_fmt(vcr, '.4f')} | "
        f"{_fmt(vcr * KMH_PER_MS, '.2f')} | {_fmt(f_hunt, '.4f')} |"
    )
    a(
        f"| Kalker, linearised at the centred position | {_fmt(vk, '.4f')} | "
        f"{_fmt(vk * KMH_PER_MS, '.2f')} | {_fmt(fk, '.4f')} |"
    )
    a(f"| the paper (figure 4) | {PAPER_VCR:.2f} | {PAPER_VCR * KMH_PER_MS:.2f} | not given |")
    a("")
    diff = vcr - PAPER_VCR
    a(
        f"Critical speed V_cr = {_fmt(vcr, '.4f')} m/s ({_fmt(vcr * KMH_PER_MS, '.2f')} km/h), "
        f"hunting frequency {_fmt(f_hunt, '.4f')} Hz; the paper: {PAPER_VCR:.2f} m/s "
        f"(difference {diff:+.2f} m/s). **Why they differ:** the paper does not publish its "
        "parameter table, so its 58.66 m/s cannot be reproduced; bogie_rs's default set is "
        "a plausible set of its own (see the TOML above), and it is not adjusted to hit the "
        "paper's number. The Kalker-linearised model of the same set differs from the "
        f"simplified one by {vk - vcr:+.2f} m/s."
        + (f" Critical mode: {mode.describe()}." if mode is not None else "")
    )
    a("")
    a(f"![Figure 4]({'fig04.' + img})")
    a("")
    a(
        "Figure 4 shows Re(lambda) over 55-65 m/s as in the paper. The extended version over "
        "1-300 m/s (with frequency and damping ratio) shows that the paper's remark \"Re(lambda) "
        'for all eigenvalues ... increase as V increases" does not hold for this model at low '
        "speeds (see docs/model.md)."
    )
    a("")
    a(f"![Figure 4, 1-300 m/s]({'fig04_wide.' + img})")
    a("")
    a(f"![Critical mode shape]({'fig04_mode.' + img})")
    a("")
    return L


def _eigenvalue_table(p: BogieParams) -> list[str]:
    """The least stable mode at 55, 56, ..., 65 m/s."""
    L: list[str] = []
    a = L.append
    a("## Eigenvalues over 55-65 m/s")
    a("")
    a("Least stable mode (largest real part, Im >= 0) at each speed, simplified contact:")
    a("")
    a("| V (m/s) | Re (1/s) | Im (1/s) | f (Hz) | zeta (-) | stable |")
    a("|---|---|---|---|---|---|")
    speeds = np.linspace(55.0, 65.0, 11)
    lam = eigenvalues(p, speeds)
    for k, v in enumerate(speeds):
        e = _least_stable(lam[k])
        f, z = modal_properties(np.array([e]))
        a(
            f"| {v:.0f} | {e.real:+.5f} | {e.imag:.4f} | {float(f[0]):.4f} | "
            f"{float(z[0]):+.5f} | {'yes' if e.real < 0 else 'no'} |"
        )
    a("")
    return L


def _time_responses(computed: Computed, img: str) -> list[str]:
    """Figures 2 and 3 with the differences of the two models."""
    L: list[str] = []
    a = L.append
    a("## Figures 2 and 3: simplified linear model against the nonlinear Kalker model")
    a("")
    a(
        "RK4 with dt = 1e-3 s for both models (the paper's integrator). **The paper does not "
        "give its initial conditions**: both start from bogie_rs.DEFAULT_X0 = "
        f"[{', '.join(f'{x:g}' for x in DEFAULT_X0)}] (front wheelset 1 mm aside, at rest)."
    )
    a("")
    for c, v_, span, fig in ((computed.cmp55, 55, 10, 2), (computed.cmp65, 65, 5, 3)):
        a(f"### Figure {fig}: V = {v_} m/s, {span} s")
        a("")
        a(f"![Figure {fig}](fig{fig:02d}.{img})")
        a("")
        L.extend(_comparison_table(c))
        a("")
    a(
        "Figure 3 stops at 5 s, not longer: at 65 m/s the response grows by about e^11 in 10 s, "
        "to lateral displacements of metres, far outside the model's range (no flange contact, "
        "no creep saturation, small-angle kinematics). Measured here: "
        + computed.long65
        + ". As in the paper, the two "
        "models agree closely in the stable case and the simplified model under-predicts the "
        "growth when unstable; in this model the difference comes mainly from the spin creep "
        "term f23 (absent from eq 6), not from the state dependence of the Kalker coefficients "
        "that the paper blames (docs/model.md quantifies this)."
    )
    a("")
    note = clearance_note(computed.clearance)
    if note is not None:
        a(note)
        a("")
    return L


def _map_method(n_grid: int) -> list[str]:
    """How the maps were computed and how the trend verdicts are reached; the ranges."""
    L: list[str] = []
    a = L.append
    a("## Figures 5-10: stability maps")
    a("")
    a(
        f"The paper does not give the ranges of its maps. Each map below is a {n_grid} x "
        f"{n_grid} grid of exact critical speeds (simplified contact, searched up to 300 m/s; "
        "points stable up to 300 m/s are hatched), the red star marks the default set. "
        "Trend measures use finite differences dV_cr/d ln p (m/s per e-fold of the "
        "parameter) over the grid: a direction claim **holds** when at least "
        f"{percent(DIRECTION_HOLDS)} of the points have the stated sign (**partly** from "
        f'{percent(DIRECTION_PARTLY)}); "more sensitive to a than b" compares mean '
        "abs(dV_cr/d ln a) with mean abs(dV_cr/d ln b) "
        f"(holds from a ratio of {SENSITIVITY_HOLDS}, "
        f'partly above {SENSITIVITY_PARTLY}; "only a matters" needs {DOMINANT_HOLDS}). '
        "A figure's verdict is holds if every claim holds, does not hold if none does, else "
        "partly."
    )
    a("")
    a("| figure | parameters | ranges | grid | why |")
    a("|---|---|---|---|---|")
    for s in MAPS:
        kind = "log" if s.log else "linear"
        a(
            f"| {s.fig} | {s.x_name}, {s.y_name} | {s.x_name} {s.x_range[0]:g}..{s.x_range[1]:g}, "
            f"{s.y_name} {s.y_range[0]:g}..{s.y_range[1]:g} | {n_grid} x {n_grid}, {kind} | "
            f"{s.why} |"
        )
    a("")
    return L


def _map_figures(computed: Computed, img: str) -> list[str]:
    """Figures 5-10, each with its claims checked, and the summary of the verdicts."""
    L: list[str] = []
    a = L.append
    summary: list[tuple[int, str]] = []
    for s in MAPS:
        m = computed.maps[s.fig]
        checks = measure_trends(s.fig, m)
        verdict = combine([c.verdict for c in checks])
        summary.append((s.fig, verdict))
        fin = m.vcr[np.isfinite(m.vcr)]
        a(f"### Figure {s.fig}: {s.x_name} and {s.y_name}")
        a("")
        a(f"![Figure {s.fig}](fig{s.fig:02d}.{img})")
        a("")
        a(
            f"The paper: {PAPER_STATEMENTS[s.fig]} Model: V_cr from {fin.min():.1f} to "
            f"{fin.max():.1f} m/s over the grid"
            + (
                f", stable up to 300 m/s at {int(np.isinf(m.vcr).sum())} points"
                if np.isinf(m.vcr).any()
                else ""
            )
            + "."
        )
        a("")
        a("| the paper says | the model shows | verdict |")
        a("|---|---|---|")
        for c in checks:
            a(f"| {c.claim} | {c.measured} | {c.verdict} |")
        a("")
        a(f"**Verdict for figure {s.fig}: {verdict}**")
        a("")
    a("### Summary of the trend verdicts")
    a("")
    a("| figure | verdict |")
    a("|---|---|")
    for fig, verdict in summary:
        a(f"| {fig} | {verdict} |")
    a("")
    return L


def _errata() -> list[str]:
    """Where the paper is wrong, ambiguous or not reproduced."""
    L: list[str] = []
    a = L.append
    a("## Where the paper is wrong, ambiguous or not reproduced")
    a("")
    for item in (
        "The parameter table is not published, so V_cr = 58.66 m/s and the map values cannot "
        "be reproduced exactly; the map ranges and the initial conditions of figures 2-3 are "
        "not given either (chosen here, stated above).",
        "Eq 14 misses a factor 2 in the cross term; the spin term a b G C23 lacks a factor "
        "sqrt(a b) (Kalker's form is used).",
        "Section 5's text says 90 and 100 m/s where the figures and the eigen analysis say 55, "
        "65 and 58.66 m/s; the figures are taken as meant. Section numbers 4 and 5 repeat.",
        '"Re(lambda) for all eigenvalues ... increase as V increases" does not hold for this '
        "model (figure 4, extended).",
        "The paper attributes the simplified/Kalker difference to state-dependent Kalker "
        "coefficients; in this model it comes mostly from the spin creep term.",
        "Figure 8's statements compare K_b (N m/rad) with k_s (N/m) directly; the check above "
        "does the same with SI numbers.",
        "Details and measurements: docs/model.md in the bogie_rs repository.",
    ):
        a(f"- {item}")
    a("")
    return L


def _timing(timings: Sequence[tuple[str, float]], t_start: float) -> list[str]:
    """Time of each step and the total since ``t_start`` (``time.perf_counter``), s."""
    L: list[str] = []
    a = L.append
    a("## Timing")
    a("")
    a("| step | time (s) |")
    a("|---|---|")
    for label, dt in timings:
        a(f"| {label} | {dt:.2f} |")
    total = time.perf_counter() - t_start
    a(f"| total (figures and tables) | {total:.2f} |")
    a("")
    return L


def report_markdown(
    p: BogieParams,
    source: str,
    quick: bool,
    n_grid: int,
    formats: Sequence[str],
    computed: Computed,
    timings: Sequence[tuple[str, float]],
    t_start: float,
) -> str:
    """The text of ``report.md``.

    Parameters
    ----------
    p : BogieParams
        The parameter set of the report.
    source : str
        Where the parameter set came from.
    quick : bool
        Coarse grids (said in the text).
    n_grid : int
        Points per axis of the maps.
    formats : sequence of str
        Image formats written; the report shows the PNGs, else the first format.
    computed : Computed
        What the figures computed.
    timings : sequence of (str, float)
        Each step and its time, s.
    t_start : float
        ``time.perf_counter()`` at the start of the run, for the total time.

    Returns
    -------
    str
        Markdown, ending in a newline.
    """
    img = "png" if "png" in formats else formats[0]
    lines = [
        *_header(p, source, quick),
        *_critical_speed(p, img),
        *_eigenvalue_table(p),
        *_time_responses(computed, img),
        *_map_method(n_grid),
        *_map_figures(computed, img),
        *(hunting_section(computed.hunting, img) if computed.hunting is not None else []),
        *_errata(),
        *_timing(timings, t_start),
    ]
    return "\n".join(lines) + "\n"
