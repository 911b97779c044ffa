"""``bogie-rs paper``: every figure, report.md/report.html, and the trend measures."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from rounding import gamma

pytest.importorskip("matplotlib")

import bogie_rs as br
from bogie_rs import paper
from bogie_rs.cli import main
from bogie_rs.maps import StabilityMap

FIGURES = [f"fig{n:02d}" for n in range(2, 11)]


@pytest.fixture(scope="module")
def quick_run_warnings(
    tmp_path_factory: pytest.TempPathFactory,
) -> tuple[Path, list[warnings.WarningMessage]]:
    """``bogie-rs paper --quick`` and every warning it emitted (none filtered out)."""
    out = tmp_path_factory.mktemp("paper")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert main(["paper", "--out", str(out), "--quick"]) == 0
    return out, caught


@pytest.fixture(scope="module")
def quick_run(quick_run_warnings: tuple[Path, list[warnings.WarningMessage]]) -> Path:
    return quick_run_warnings[0]


def test_every_figure_in_both_formats(quick_run: Path) -> None:
    for stem in FIGURES:
        for fmt in ("png", "svg"):
            path = quick_run / f"{stem}.{fmt}"
            assert path.is_file(), path
            assert path.stat().st_size > 1000, path
    assert (quick_run / "fig02.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in (quick_run / "fig05.svg").read_bytes()[:2000]


def test_report_numbers(quick_run: Path) -> None:
    md = (quick_run / "report.md").read_text()
    page = (quick_run / "report.html").read_text()
    vcr = br.critical_speed(br.BogieParams())
    for text in (md, page):
        assert f"V_cr = {vcr:.4f} m/s ({vcr * 3.6:.2f} km/h)" in text
        assert "58.66" in text
        assert "bogie-rs paper --out DIR" in text
    mode = br.critical_mode(br.BogieParams())
    assert mode is not None
    assert f"{mode.frequency:.4f} Hz" in md
    assert f"{br.critical_speed(br.BogieParams(), contact='kalker'):.4f}" in md
    assert "not published" in md


def test_eigenvalue_table_has_eleven_speeds(quick_run: Path) -> None:
    md = (quick_run / "report.md").read_text()
    section = md.split("## Eigenvalues over 55-65 m/s", 1)[1].split("\n## ", 1)[0]
    rows = [r for r in section.splitlines() if re.match(r"\| \d+ \|", r)]
    assert [int(r.split("|")[1]) for r in rows] == list(range(55, 66))
    lam = br.eigenvalues(br.BogieParams(), 60.0)
    top = max((e for e in lam if e.imag >= 0), key=lambda e: e.real)
    assert f"| 60 | {top.real:+.5f} | {top.imag:.4f} |" in section


def test_comparison_tables(quick_run: Path) -> None:
    md = (quick_run / "report.md").read_text()
    c = br.compare_models(br.BogieParams(), 55.0, 10.0, 1e-3)
    assert f"| y_f | {c.rms['y_f']:.3e} m |" in md
    assert "DEFAULT_X0" in md
    assert "Figure 3 stops at 5 s" in md


def test_verdict_line_per_map_consistent_with_the_data(quick_run: Path) -> None:
    md = (quick_run / "report.md").read_text()
    html = (quick_run / "report.html").read_text()
    for spec in paper.MAPS:
        match = re.search(rf"\*\*Verdict for figure {spec.fig}: ([a-z ]+)\*\*", md)
        assert match, spec.fig
        assert match.group(1) in (paper.HOLDS, paper.PARTLY, paper.FAILS)
        assert f"<strong>Verdict for figure {spec.fig}: {match.group(1)}</strong>" in html
        # Recompute the map of the quick run and its verdict from the measures.
        x, y = spec.axes(7)
        m = br.stability_map(br.BogieParams(), spec.x_name, x, spec.y_name, y)
        checks = paper.measure_trends(spec.fig, m)
        assert match.group(1) == paper.combine([c.verdict for c in checks])
    assert 'src="data:image/png;base64,' in html
    assert "<table>" in html


def _map(vcr: np.ndarray, x: np.ndarray, y: np.ndarray) -> StabilityMap:
    p = br.BogieParams()
    return StabilityMap("k_s", x, "K_b", y, vcr, 300.0, "simplified", "exact", p)


def test_direction_measure_on_synthetic_maps() -> None:
    x = np.geomspace(1e5, 1e7, 9)
    y = np.geomspace(1e5, 1e7, 7)
    gx, gy = np.meshgrid(x, y, indexing="ij")
    rising = 50.0 + 10.0 * np.log(gx / 1e5) - 2.0 * np.log(gy / 1e5)
    dx, dy = paper.log_gradients(_map(rising, x, y))
    # differences of a function linear in the logarithms (no truncation): the map's
    # values carry a few roundings of their terms (|V| <= 100 here), over the log step
    step = min(np.log(x[1] / x[0]), np.log(y[1] / y[0]))
    noise = 2 * gamma(8) * 100.0 / step
    np.testing.assert_allclose(dx, 10.0, rtol=0, atol=noise)
    np.testing.assert_allclose(dy, -2.0, rtol=0, atol=noise)
    assert paper.direction_verdict(dx, 1)[0] == paper.HOLDS
    assert paper.direction_verdict(dx, -1)[0] == paper.FAILS
    assert paper.direction_verdict(dy, -1)[0] == paper.HOLDS
    # A hump along x: rising on the first 2/3 of the axis only -> partly.
    hump = 100.0 - (np.log(gx / 1e5) - 3.0) ** 2 + 0.0 * gy
    hx, _ = paper.log_gradients(_map(hump, x, y))
    assert paper.direction_verdict(hx, 1)[0] == paper.PARTLY
    verdict, ratio = paper.compare_sensitivity(dx, dy)
    assert verdict == paper.HOLDS and ratio == pytest.approx(5.0, rel=noise / 2.0 + noise / 10.0)
    assert paper.compare_sensitivity(dy, dx)[0] == paper.FAILS
    assert paper.compare_sensitivity(dx, dy, dominant=True)[0] == paper.HOLDS
    assert paper.compare_sensitivity(dx, 3.0 * dy, dominant=True)[0] == paper.PARTLY
    # Non-finite critical speeds are left out, not treated as slopes.
    holey = rising.copy()
    holey[4, 3] = np.inf
    hx2, _ = paper.log_gradients(_map(holey, x, y))
    assert np.isnan(hx2[4, 3]) and np.isfinite(hx2[0, 0])


def test_figure_8_maximum_measures() -> None:
    x = np.geomspace(1e5, 1e7, 11)
    y = np.geomspace(1e5, 1e7, 11)
    gx, gy = np.meshgrid(np.log10(x), np.log10(y), indexing="ij")
    # A peak at high k_s, low K_b: the paper's picture.
    peak = 200.0 - 40.0 * ((gx - 6.6) ** 2 + (gy - 5.4) ** 2)
    checks = paper.measure_trends(8, _map(peak, x, y))
    assert checks[-1].verdict == paper.HOLDS
    assert checks[-2].verdict == paper.HOLDS  # interior maximum, falling beyond it
    # Monotone growth: the maximum is in a corner.
    mono = 50.0 + 10.0 * (gx + gy)
    checks = paper.measure_trends(8, _map(mono, x, y))
    assert checks[-1].verdict == paper.FAILS
    assert checks[-2].verdict == paper.FAILS
    assert checks[2].verdict == paper.HOLDS  # increasing both improves V_cr


def test_combine_and_markdown() -> None:
    assert paper.combine([paper.HOLDS, paper.HOLDS]) == paper.HOLDS
    assert paper.combine([paper.FAILS, paper.FAILS]) == paper.FAILS
    assert paper.combine([paper.HOLDS, paper.FAILS]) == paper.PARTLY
    page = paper.markdown_to_html(
        "# T\n\ntext `code` **b**\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n- x\n- y\n",
        "title",
    )
    assert "<h1>T</h1>" in page
    assert "<code>code</code>" in page and "<strong>b</strong>" in page
    assert "<tr><td>1</td><td>2</td></tr>" in page
    assert "<ul><li>x</li><li>y</li></ul>" in page


def test_bad_format_is_an_input_error(tmp_path: Path) -> None:
    assert main(["paper", "--out", str(tmp_path), "--quick", "--format", ","]) == 2


def test_each_claim_of_a_map_figure_is_checked_once(quick_run: Path) -> None:
    """The figures' claims are data: every claim of every map gets one row of the report's
    table, under its own figure, in the order of the data."""
    md = (quick_run / "report.md").read_text()
    assert [s.fig for s in paper.MAPS] == list(range(5, 11))
    for spec in paper.MAPS:
        assert paper.map_spec(spec.fig) is spec
        section = md.split(f"### Figure {spec.fig}:", 1)[1].split("\n### ", 1)[0]
        rows = [r for r in section.splitlines() if r.startswith('| "')]
        assert len(rows) == len(spec.claims) >= 2, spec.fig
        for row, claim in zip(rows, spec.claims, strict=True):
            assert row.startswith(f"| {claim} | ")
        assert f"The paper: {spec.statement} Model:" in section
    with pytest.raises(ValueError, match="figure 4 is not a stability map"):
        paper.map_spec(4)


def _simulate_warning(p: br.BogieParams, V: float, t_end: float, contact: str) -> str | None:
    """The FlangeClearanceWarning of ``simulate`` for figures 2-3's run, if it emits one."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", br.FlangeClearanceWarning)
        br.simulate(p, V, t_end, 1e-3, contact=contact)
    found = [str(w.message) for w in caught if issubclass(w.category, br.FlangeClearanceWarning)]
    assert len(found) <= 1
    return found[0] if found else None


CLEARANCE_NOTE = "Neither model has a flange (flange_stiffness = 0)"


def test_report_says_where_the_responses_pass_the_flange_clearance(
    quick_run_warnings: tuple[Path, list[warnings.WarningMessage]],
) -> None:
    """``bogie-rs paper`` emits no FlangeClearanceWarning; the report says it once, with
    the time and wheelset that simulate's own warning names for each model at 65 m/s, and
    says nothing of figure 2 (55 m/s, below V_cr), whose responses stay within it."""
    out, caught = quick_run_warnings
    assert [w for w in caught if issubclass(w.category, br.FlangeClearanceWarning)] == []
    md = (out / "report.md").read_text()
    assert md.count(CLEARANCE_NOTE) == 1
    note = next(line for line in md.splitlines() if line.startswith(CLEARANCE_NOTE))
    p = br.BogieParams()
    assert "9.1 mm" in note
    for model, contact in (("linear", "simplified"), ("Kalker", "kalker")):
        assert _simulate_warning(p, 55.0, 10.0, contact) is None
        message = _simulate_warning(p, 65.0, 5.0, contact)
        assert message is not None
        found = re.match(r"the (front|rear) wheelset passes .*? at t = ([0-9.]+) s", message)
        assert found, message
        wheelset, t = found.group(1), float(found.group(2))
        assert f"the {model} response at 65 m/s at t = {t:.4g} s ({wheelset} wheelset" in note
    assert "55 m/s" not in note
    assert CLEARANCE_NOTE in (out / "report.html").read_text()


def test_no_clearance_note_for_responses_within_the_clearance() -> None:
    """Responses that stay within the clearance (55 m/s, below V_cr), or that have a flange
    to hold them, give no note."""
    from bogie_rs.paper import clearance

    p = br.BogieParams()
    inside = br.compare_models(p, 55.0, 10.0, 1e-3)
    assert float(np.max(np.abs(inside.linear.y[:2]))) < p.flange_clearance
    assert clearance.comparison_passes(inside) == []
    assert clearance.clearance_note([]) is None
    flanged = p.replace(flange_stiffness=1.46e7)
    with_flange = br.compare_models(flanged, 65.0, 5.0, 1e-3)
    assert float(np.max(np.abs(with_flange.linear.y[:2]))) > p.flange_clearance
    assert clearance.comparison_passes(with_flange) == []


def test_the_section_beyond_the_paper_gives_both_critical_speeds(quick_run: Path) -> None:
    md = (quick_run / "report.md").read_text()
    assert "## Beyond the paper: hunting as a limit cycle" in md
    assert (quick_run / "fig11.png").stat().st_size > 1000
    # The quick report's coarse continuation against the library's default one: the Hopf
    # point is V_cr (to the coarse tolerance), and the type is the same.
    p = br.BogieParams(flange_stiffness=1.46e7)
    vcr = br.critical_speed(p, contact="kalker", creep_law="she")
    assert f"| linear critical speed V_cr | {vcr:.4f} |" in md
    assert f"| nonlinear critical speed V_nl | {vcr:.4f} |" in md
    assert "**supercritical**" in md
