"""``bogie-rs paper``: every figure of Sen (2021) for one parameter set, and the report.

:func:`write_paper_report` runs the steps (the figures, :mod:`.drawing`), then writes
``report.md`` (:mod:`.sections`) and a self-contained ``report.html`` (:mod:`.markdown`).
"""

from __future__ import annotations

import base64
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ..params import BogieParams
from . import drawing
from .clearance import comparison_passes
from .drawing import IMAGE_FORMATS
from .figures import MAPS, map_spec
from .hunting import draw_hunting
from .markdown import markdown_to_html
from .sections import Computed, report_markdown

__all__ = ["write_paper_report"]


class _Progress:
    """A progress bar over the steps: tqdm if installed, else one line per step on
    stderr; nothing when not ``enabled``."""

    def __init__(self, total: int, enabled: bool) -> None:
        self.enabled, self.total, self.n = enabled, total, 0
        self.bar: Any = None
        if enabled:
            try:
                from tqdm.auto import tqdm

                self.bar = tqdm(total=total, desc="paper", unit="step")
            except ImportError:
                self.bar = None

    def step(self, label: str, seconds: float) -> None:
        self.n += 1
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.set_postfix_str(label)
            self.bar.update(1)
            if self.n >= self.total:
                self.bar.close()
        else:
            width = 30
            done = round(width * self.n / self.total)
            bar = "#" * done + "-" * (width - done)
            print(f"[{bar}] {self.n:2d}/{self.total} {label} ({seconds:.1f} s)", file=sys.stderr)


def _formats(formats: Sequence[str]) -> list[str]:
    """The image formats, normalised (``".PNG"`` -> ``"png"``), or a ValueError."""
    fmts = [f.strip().lower().lstrip(".") for f in formats if f.strip()]
    if not fmts:
        raise ValueError("formats must name at least one image format, e.g. png,svg")
    unknown = [f for f in fmts if f not in IMAGE_FORMATS]
    if unknown:
        raise ValueError(
            f"--format {','.join(unknown)!r} is invalid: "
            f"image formats are {', '.join(IMAGE_FORMATS)}"
        )
    return fmts


def write_paper_report(
    out_dir: str | Path,
    params: BogieParams | None = None,
    *,
    quick: bool = False,
    formats: Sequence[str] = ("png", "svg"),
    progress: bool = True,
    source: str = "the built-in default set",
) -> Path:
    """Regenerate figures 2-10 of Sen (2021), the bifurcation diagram beyond it (figure
    11), and write ``report.md`` and ``report.html``.

    Parameters
    ----------
    out_dir : path
        Output directory (created if missing).
    params : BogieParams, optional
        The parameter set (default: the built-in set).
    quick : bool
        Coarse grids and speed sweeps (for tests): same files, less resolution.
    formats : sequence of str
        Image formats written for every figure (``savefig`` formats, e.g. png, svg).
    progress : bool
        A progress bar (tqdm if installed, else one line per step on stderr).
    source : str
        Where the parameter set came from, for the report.

    Returns
    -------
    pathlib.Path
        The path of ``report.md``.
    """
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "svg", "pdf"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = BogieParams() if params is None else params
    if not isinstance(p, BogieParams):
        raise TypeError(f"params must be a BogieParams, got {type(p).__name__}")
    fmts = _formats(formats)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n_grid = 7 if quick else 81
    t_start = time.perf_counter()
    timings: list[tuple[str, float]] = []
    results: dict[str, Any] = {"maps": {}}

    def fig02() -> None:
        results["cmp55"] = drawing.draw_figure2(p, out, fmts)

    def fig03() -> None:
        results["cmp65"], results["long65"] = drawing.draw_figure3(p, out, fmts)

    def fig04() -> None:
        drawing.draw_figure4(p, out, fmts, 21 if quick else 101, 41 if quick else 600)

    def map_step(fig: int) -> Callable[[], None]:
        def run() -> None:
            results["maps"][fig] = drawing.draw_map(p, map_spec(fig), n_grid, out, fmts)

        return run

    steps: list[tuple[str, Callable[[], None]]] = [
        ("fig02: time responses at 55 m/s", fig02),
        ("fig03: time responses at 65 m/s", fig03),
        ("fig04: eigenvalues over speed", fig04),
    ]
    steps += [(f"fig{s.fig:02d}: map {s.x_name} x {s.y_name}", map_step(s.fig)) for s in MAPS]

    def fig11() -> None:
        results["hunting"] = draw_hunting(p, out, fmts, quick)

    steps.append(("fig11: bifurcation diagram (beyond the paper)", fig11))
    bar = _Progress(len(steps) + 1, progress)
    for label, fn in steps:
        t0 = time.perf_counter()
        fn()
        dt = time.perf_counter() - t0
        timings.append((label, dt))
        bar.step(label, dt)
    plt.close("all")

    t0 = time.perf_counter()
    passes = [*comparison_passes(results["cmp55"]), *comparison_passes(results["cmp65"])]
    computed = Computed(
        results["cmp55"],
        results["cmp65"],
        results["long65"],
        results["maps"],
        passes,
        results["hunting"],
    )
    md = report_markdown(p, source, quick, n_grid, fmts, computed, timings, t_start)
    md_path = out / "report.md"
    md_path.write_text(md, encoding="utf-8")

    def embed(src: str) -> str:
        path = out / src
        if src.endswith(".png") and path.is_file():
            return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode()
        return src

    page = markdown_to_html(md, "bogie_rs: reproduction of Sen (2021)", embed)
    (out / "report.html").write_text(page, encoding="utf-8")
    bar.step("report.md, report.html", time.perf_counter() - t0)
    return md_path
