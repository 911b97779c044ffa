"""``bogie-rs nonlinear`` on a stand-in for :func:`bogie_rs.nonlinear_critical_speed` that
records its arguments and returns a result built from the hand-made diagram of
tests/synthetic_diagram.py: the options reach the call, the report shows the result, the
JSON is strict, the plot is written, and bad options are refused before the run."""

from __future__ import annotations

import json
import math
import sys
import types
from pathlib import Path
from typing import Any

import pytest
from synthetic_diagram import LINEAR_SPEED, SPECIAL, diagram_dict

import bogie_rs as br
from bogie_rs.cli import main

FOLD = next(s for s in SPECIAL if s[0] == "fold" and s[2] == 10)
"""The lower fold of the S-shaped branch: V_nl of the stand-in's result."""
FREQUENCY = 3.7 + 1.0 / 3.0
"""The hunting frequency at V_nl of the stand-in's result, Hz."""


class StandIn:
    """Records each call and answers with a result of the hand-made diagram."""

    def __init__(self, found: bool = True) -> None:
        self.calls: list[tuple[tuple[Any, ...], dict[str, Any]]] = []
        self.found = found

    def __call__(self, *args: Any, **kwargs: Any) -> br.NonlinearCriticalSpeed:
        self.calls.append((args, kwargs))
        law = {k: kwargs[k] for k in ("contact", "hertz", "creepage", "creep_law", "flange_width")}
        method = kwargs["method"]
        diagram = None
        if method == "continuation":
            diagram = br.BifurcationDiagram.from_core(diagram_dict(), params=args[0], **law)
        return br.NonlinearCriticalSpeed(
            speed=FOLD[1] if self.found else math.nan,
            linear_speed=LINEAR_SPEED,
            hopf_type="subcritical",
            amplitude=FOLD[3] if self.found else math.nan,
            frequency=FREQUENCY if self.found else math.nan,
            method=method,
            diagram=diagram,
            details={} if diagram else {"rates_m_s2": [-0.5, -0.25]},
            params=args[0],
            **law,
        )


@pytest.fixture
def stand_in(monkeypatch: pytest.MonkeyPatch) -> StandIn:
    fake = StandIn()
    module = types.ModuleType("bogie_rs.periodic")
    module.nonlinear_critical_speed = fake  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "bogie_rs.periodic", module)
    return fake


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    try:
        code = main(["nonlinear", *argv])
    except SystemExit as exc:  # argparse's own refusals
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def kmh_text(v: float) -> str:
    return f"{v:.4f} m/s = {v * 3.6:.2f} km/h"


def test_the_options_reach_the_call(stand_in: StandIn, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "--v-min", "40.5", "--v-max", "80.25", "--set", "k_x=2e6")
    assert code == 0, err
    ((args, kwargs),) = stand_in.calls
    assert args == (br.BogieParams(k_x=2e6),)
    assert kwargs == {
        "method": "continuation",
        "v_range": (40.5, 80.25),
        "flange_width": 0.0,
        "contact": "kalker",
        "hertz": "exact",
        "creepage": "paper",
        "creep_law": br.CreepLaw("she"),
    }
    argv = ["--v-min", "41", "--v-max", "79", "--method", "sweep", "--contact", "simplified"]
    argv += ["--creep-law", "polach", "--k-a", "0.6", "--k-s", "0.3", "--creepage", "classical"]
    code, _, err = run(capsys, *argv, "--flange-width", "2e-4")
    assert code == 0, err
    kwargs = stand_in.calls[-1][1]
    assert kwargs["method"] == "sweep" and kwargs["v_range"] == (41.0, 79.0)
    assert kwargs["contact"] == "simplified" and kwargs["creepage"] == "classical"
    assert kwargs["creep_law"] == br.CreepLaw("polach", k_a=0.6, k_s=0.3)
    assert kwargs["flange_width"] == 2e-4
    code, _, _ = run(capsys, "--v-min", "41", "--v-max", "79", "--hertz", "shabana")
    assert code == 0 and stand_in.calls[-1][1]["hertz"] == "shabana"


def test_the_default_range_is_around_the_linear_critical_speed(
    stand_in: StandIn, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(capsys, "--creep-law", "polach", "--k-a", "0.5", "--k-s", "0.5")
    assert code == 0, err
    law = {"contact": "kalker", "hertz": "exact", "creepage": "paper"}
    vcr = br.critical_speed(br.BogieParams(), **law, creep_law=br.CreepLaw("polach", 0.5, 0.5))
    assert stand_in.calls[-1][1]["v_range"] == (0.5 * vcr, 1.5 * vcr)
    code, _, err = run(capsys, "--v-max", "70")  # one end given, the other from V_cr
    assert code == 0, err
    vcr = br.critical_speed(br.BogieParams(), **law, creep_law="she")
    assert stand_in.calls[-1][1]["v_range"] == (0.5 * vcr, 70.0)


def test_text_report_shows_the_result(
    stand_in: StandIn, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, "--v-min", "40", "--v-max", "90")
    assert code == 0
    assert kmh_text(FOLD[1]) in out and kmh_text(LINEAR_SPEED) in out
    margin = LINEAR_SPEED - FOLD[1]
    assert f"{margin:.4f} m/s = {margin * 3.6:.2f} km/h" in out
    assert f"{FOLD[3] * 1e3:.3f} mm" in out and f"{FREQUENCY:.4f} Hz" in out
    assert "subcritical" in out
    assert str(len(diagram_dict()["speed"])) in out  # the diagram's size


def test_json_is_strict_with_both_speeds(
    stand_in: StandIn, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, "--v-min", "40", "--v-max", "90", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["nonlinear_speed_m_s"] == FOLD[1]
    assert data["nonlinear_speed_km_h"] == FOLD[1] * 3.6
    assert data["linear_speed_m_s"] == LINEAR_SPEED
    assert data["margin_m_s"] == LINEAR_SPEED - FOLD[1]
    assert data["amplitude_y_f_m"] == FOLD[3] and data["frequency_hz"] == FREQUENCY
    assert data["v_min_m_s"] == 40.0 and data["v_max_m_s"] == 90.0 and data["plot"] is None
    assert data["diagram"]["speed_m_s"] == diagram_dict()["speed"].tolist()
    assert list(data)[-1] == "params" and data["params"] == br.BogieParams().to_dict()


def test_no_stable_hunting_in_the_range(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    module = types.ModuleType("bogie_rs.periodic")
    module.nonlinear_critical_speed = StandIn(found=False)  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "bogie_rs.periodic", module)
    code, out, _ = run(capsys, "--v-min", "40", "--v-max", "90", "--method", "ramp", "--json")
    assert code == 0
    data = json.loads(out)  # strict: NaN would not parse as null
    assert data["nonlinear_speed_m_s"] is None and data["margin_m_s"] is None
    assert data["diagram"] is None and data["details"] == {"rates_m_s2": [-0.5, -0.25]}
    code, out, _ = run(capsys, "--v-min", "40", "--v-max", "90", "--method", "ramp")
    assert code == 0 and kmh_text(LINEAR_SPEED) in out and "m/s = nan" not in out


def test_plot_writes_the_diagram(
    stand_in: StandIn, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    pytest.importorskip("matplotlib")
    path = tmp_path / "diagram.png"
    code, out, err = run(capsys, "--v-min", "40", "--v-max", "90", "--plot", str(path))
    assert code == 0, err
    assert path.read_bytes().startswith(b"\x89PNG") and str(path) in out


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["--v-min", "80", "--v-max", "40"], "--v-min 80 --v-max 40"),
        (["--v-min", "-1", "--v-max", "40"], "--v-min"),
        (["--v-min", "1", "--v-max", "inf"], "--v-max"),
        (["--v-min", "40", "--v-max", "90", "--method", "ramp", "--plot", "d.png"], "--plot"),
        (["--v-min", "40", "--v-max", "90", "--plot", "d.nosuchformat"], "--plot"),
        (
            ["--v-min", "40", "--v-max", "90", "--contact", "simplified", "--hertz", "exact"],
            "--hertz",
        ),
        (["--v-min", "40", "--v-max", "90", "--k-a", "0.5"], "--k-a"),
        (["--v-min", "40", "--v-max", "90", "--method", "shooting"], "--method"),
        (["--set", "V=50"], "--v-min V --v-max V"),
    ],
)
def test_bad_options_are_refused_before_the_run(
    stand_in: StandIn,
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    argv: list[str],
    named: str,
) -> None:
    if "--plot" in argv:
        pytest.importorskip("matplotlib")
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert named in err
    assert stand_in.calls == [] and list(tmp_path.iterdir()) == []


def test_a_range_without_v_cr_must_be_given(
    stand_in: StandIn, capsys: pytest.CaptureFixture[str]
) -> None:
    # a bogie stable up to the search limit has no V_cr to centre the default range on
    stiff = ["--contact", "simplified", "--set", "k_x=1e9", "--set", "k_y=1e9"]
    if math.isfinite(br.critical_speed(br.BogieParams(k_x=1e9, k_y=1e9))):
        pytest.skip("this set has a finite V_cr")
    code, out, err = run(capsys, *stiff)
    assert code == 2 and out == "" and "--v-min V --v-max V" in err
    assert stand_in.calls == []
