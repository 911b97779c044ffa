"""``stability_map(..., kind="nonlinear")``: the nonlinear critical speed over two
parameters, with the linear one beside it.

The map's continuation settings are coarser than the diagram's defaults
(``bogie_rs.nonlinear_maps.MAP_CONTINUATION``); its V_nl is held against the diagram's
defaults within :data:`COARSE_ERROR`, the accuracy its docstring states for the default
bogie with Kalker's contact and SHE's law.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from signals import interrupt

import bogie_rs as br

#: The documented distance of the map's V_nl (coarse settings) from the diagram's default
#: settings on the default bogie, m/s (a discretisation error, measured at 4.2e-4 m/s at
#: most at ten points over k_y 5e4..1e6 N/m and friction 0.15..0.4, stated with a margin).
COARSE_ERROR = 1e-3

KY = [1e5, 2e5, 5e5]
FRICTION = [0.2, 0.3]
MODEL = {"contact": "kalker", "creep_law": "she"}


@pytest.fixture(scope="module")
def nl_map() -> br.NonlinearStabilityMap:
    m = br.stability_map(
        br.BogieParams(), "k_y", KY, "friction", FRICTION, kind="nonlinear", threads=2, **MODEL
    )
    assert isinstance(m, br.NonlinearStabilityMap)
    return m


def test_the_linear_speeds_are_the_linear_maps_bitwise(nl_map: br.NonlinearStabilityMap) -> None:
    # The linear map computes them in lockstep groups, the nonlinear map one at a time.
    linear = br.stability_map(br.BogieParams(), "k_y", KY, "friction", FRICTION, **MODEL)
    assert isinstance(linear, br.StabilityMap)
    assert nl_map.vcr.shape == (3, 2)
    assert np.array_equal(nl_map.vcr.view(np.uint64), linear.vcr.view(np.uint64))


def test_soft_lateral_springs_are_subcritical_the_default_supercritical(
    nl_map: br.NonlinearStabilityMap,
) -> None:
    assert nl_map.hopf_type[0].tolist() == ["subcritical"] * 2
    assert nl_map.hopf_type[2].tolist() == ["supercritical"] * 2
    assert nl_map.failed == 0
    # k_y = 1e5 N/m: hunting starts 0.2-0.4 m/s below V_cr, at a fold of 5-15 mm.
    assert np.all((nl_map.margin[0] > 0.2) & (nl_map.margin[0] < 0.4))
    assert np.all((nl_map.amplitude[0] > 5e-3) & (nl_map.amplitude[0] < 15e-3))
    # k_y = 5e5 N/m: V_nl is the Hopf point, extrapolated from the small orbits.
    assert np.all(np.abs(nl_map.margin[2]) <= COARSE_ERROR)
    assert np.all(nl_map.amplitude[2] == 0.0)


@pytest.mark.parametrize("i", [0, 2], ids=["subcritical", "supercritical"])
def test_each_point_is_the_nonlinear_critical_speed_at_its_set(
    nl_map: br.NonlinearStabilityMap, i: int
) -> None:
    # Against the diagram's default settings (a finer discretisation, not the map's code
    # path), over the point's own speed range.
    p = br.BogieParams(k_y=KY[i], friction=FRICTION[1])
    vcr = nl_map.vcr[i, 1]
    lo, hi = nl_map.v_factors
    ref = br.nonlinear_critical_speed(p, v_range=(lo * vcr, hi * vcr), **MODEL)
    assert ref.hopf_type == nl_map.hopf_type[i, 1]
    assert abs(nl_map.vnl[i, 1] - ref.speed) <= COARSE_ERROR


def test_any_thread_count_gives_the_same_bits(nl_map: br.NonlinearStabilityMap) -> None:
    one = br.stability_map(
        br.BogieParams(), "k_y", KY, "friction", FRICTION, kind="nonlinear", threads=1, **MODEL
    )
    assert isinstance(one, br.NonlinearStabilityMap)
    for name in ("vnl", "vcr", "amplitude"):
        a, b = getattr(one, name), getattr(nl_map, name)
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), name
    assert np.array_equal(one.hopf_type, nl_map.hopf_type)


def test_a_failed_continuation_is_a_marked_point_not_a_failed_map() -> None:
    # One Newton iteration cannot solve the first orbit at the Hopf point.
    m = br.stability_map(
        br.BogieParams(),
        "k_y",
        [5e5],
        "friction",
        [0.3],
        kind="nonlinear",
        max_iterations=1,
        **MODEL,
    )
    assert isinstance(m, br.NonlinearStabilityMap)
    assert m.hopf_type.tolist() == [["failed"]] and m.failed == 1
    assert np.isnan(m.vnl[0, 0]) and np.isfinite(m.vcr[0, 0])


def test_no_hopf_point_below_v_max() -> None:
    m = br.stability_map(
        br.BogieParams(), "k_y", [5e5], "friction", [0.3], kind="nonlinear", v_max=10.0, **MODEL
    )
    assert isinstance(m, br.NonlinearStabilityMap)
    assert m.hopf_type.tolist() == [["none"]]
    assert np.isinf(m.vcr[0, 0]) and np.isnan(m.vnl[0, 0]) and m.failed == 0


def test_refusals() -> None:
    p = br.BogieParams()
    args = (p, "k_y", KY, "friction", FRICTION)
    # The defaults (linear creep law, no flange) bound no hunting: periodic's refusal.
    with pytest.raises(ValueError, match="no bounded hunting") as err:
        br.stability_map(*args, kind="nonlinear")
    with pytest.raises(ValueError) as same:
        br.nonlinear_critical_speed(p, creep_law="linear")
    assert str(err.value) == str(same.value)
    # ... also where an axis takes the flange away.
    flanged = br.BogieParams(flange_stiffness=1.46e7)
    with pytest.raises(ValueError, match="no bounded hunting"):
        br.stability_map(flanged, "k_y", KY, "flange_stiffness", [0.0, 1e7], kind="nonlinear")
    with pytest.raises(ValueError, match="kind"):
        br.stability_map(*args, kind="quadratic", **MODEL)
    for factors in [(1.0, 1.3), (0.7, 0.9), (0.0, 1.3), (0.7,)]:
        with pytest.raises(ValueError, match="v_factors"):
            br.stability_map(*args, kind="nonlinear", v_factors=factors, **MODEL)
    with pytest.raises(ValueError, match="steps"):
        br.stability_map(*args, kind="nonlinear", steps=33, segments=2, **MODEL)
    with pytest.raises(TypeError, match="unknown continuation option 'step'"):
        br.stability_map(*args, kind="nonlinear", step=32, **MODEL)
    with pytest.raises(TypeError, match="steps must be an integer"):
        br.stability_map(*args, kind="nonlinear", steps=32.0, **MODEL)
    with pytest.raises(ValueError, match="client"):
        br.stability_map(*args, kind="nonlinear", client=object(), **MODEL)
    # Nonlinear options with the linear map.
    for extra in ({"steps": 64}, {"flange_width": 1e-3}, {"v_factors": (0.5, 1.5)}):
        with pytest.raises(ValueError, match="kind='nonlinear' only"):
            br.stability_map(*args, **extra)


def test_save_load_and_display(nl_map: br.NonlinearStabilityMap, tmp_path: Path) -> None:
    path = tmp_path / "m.npz"
    nl_map.save(path)
    back = br.NonlinearStabilityMap.load(path)
    for name in ("x", "y", "vnl", "vcr", "amplitude"):
        a, b = getattr(back, name), getattr(nl_map, name)
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), name
    assert np.array_equal(back.hopf_type, nl_map.hopf_type)
    assert (back.x_name, back.y_name, back.v_factors) == ("k_y", "friction", nl_map.v_factors)
    assert back.params == nl_map.params and back.creep_law == nl_map.creep_law
    d = nl_map.to_dict()
    assert d["subcritical_points"] == 4 and d["failed_points"] == 0
    assert d["margin_m_s"][0][1] == nl_map.vcr[0, 1] - nl_map.vnl[0, 1]
    assert "NonlinearStabilityMap" in repr(nl_map) and "<table" in nl_map._repr_html_()
    # A linear map's file is another result.
    linear = br.stability_map(br.BogieParams(), "k_y", KY, "friction", FRICTION)
    assert isinstance(linear, br.StabilityMap)
    linear.save(tmp_path / "lin.npz")
    with pytest.raises(ValueError, match=r"use StabilityMap\.load"):
        br.NonlinearStabilityMap.load(tmp_path / "lin.npz")
    with pytest.raises(ValueError, match=r"\.npz"):
        nl_map.save(tmp_path / "m.csv")


def test_plot(nl_map: br.NonlinearStabilityMap) -> None:
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    ax = nl_map.plot()
    assert ax.get_xlabel() == "k_y (N/m)" and ax.get_xscale() == "linear"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["subcritical"]
    plt.close(ax.figure)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child needs POSIX signals")
def test_ctrl_c_stops_the_map_while_its_workers_compute(tmp_path: Path) -> None:
    call = """
    br.stability_map(br.BogieParams(), "k_y", np.geomspace(1e5, 5e5, 20), "friction",
                     np.linspace(0.15, 0.4, 20), kind="nonlinear", contact="kalker",
                     creep_law="she", threads=2)
    """
    line, elapsed = interrupt(call, tmp_path, setup="import numpy as np", after=2.0)
    assert line == "interrupted"
    assert elapsed < 1.0, f"took {elapsed:.2f} s to stop"


def test_the_cli_map_of_kind_nonlinear(
    nl_map: br.NonlinearStabilityMap, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from bogie_rs.cli import main

    out = tmp_path / "m.npz"
    argv = ["map", "--x", "k_y:1e5:2e5:2", "--y", "friction:0.2:0.3:2", "--kind", "nonlinear"]
    law = ["--contact", "kalker", "--creep-law", "she"]
    assert main([*argv, *law, "--json", "--out", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    # The first two rows of the library's map, NaN and inf as null.
    assert data["vnl_m_s"] == nl_map.vnl[:2].tolist()
    assert data["hopf_type"] == [["subcritical"] * 2] * 2 and data["failed_points"] == 0
    assert data["written_to"] == str(out)
    back = br.NonlinearStabilityMap.load(out)
    assert np.array_equal(back.vnl, nl_map.vnl[:2])
    # No bounded hunting with the defaults; a .csv is the linear map's only.
    assert main(argv) != 0
    assert "no bounded hunting" in capsys.readouterr().err
    assert main([*argv, *law, "--out", str(tmp_path / "m.csv")]) != 0
    assert ".npz" in capsys.readouterr().err
