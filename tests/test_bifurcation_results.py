"""The results of nonlinear hunting built from dictionaries in the core's layout (a
hand-made S-shaped branch and a second one, tests/synthetic_diagram.py): fields, files,
pandas, the plot, the refusals and the display."""

from __future__ import annotations

import json
import math
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from rounding import EPS
from synthetic_diagram import LINEAR_SPEED, SPECIAL, diagram_dict, orbit_dict

import bogie_rs as br
from bogie_rs.cli.output import jsonable

LAW: dict[str, Any] = {
    "contact": "kalker",
    "hertz": "exact",
    "creepage": "paper",
    "creep_law": "she",
    "flange_width": 1e-4,
}
NAMES = ("y_f", "y_r", "psi_f", "psi_r")
PARAMS = br.BogieParams(flange_stiffness=1.46e7, k_y=1.0 / 3.0 * 1e6)


def make_diagram(with_newton: bool = False, **law: Any) -> br.BifurcationDiagram:
    return br.BifurcationDiagram.from_core(
        diagram_dict(with_newton), params=PARAMS, **{**LAW, **law}
    )


@pytest.fixture(scope="module")
def diagram() -> br.BifurcationDiagram:
    return make_diagram()


def bits(a: Any) -> np.ndarray:
    """The bits of a float or complex array (complex as pairs of float64)."""
    arr = np.ascontiguousarray(a)
    if arr.dtype.kind == "c":
        arr = arr.astype(np.complex128).view(np.float64)
    return arr.astype(np.float64).view(np.uint64)


# -- fields ---------------------------------------------------------------------------------


def test_diagram_holds_the_core_dictionary(diagram: br.BifurcationDiagram) -> None:
    d = diagram_dict()
    n = d["speed"].size
    assert len(diagram) == n and diagram.branches == 2
    assert np.array_equal(bits(diagram.speed), bits(d["speed"]))
    assert np.array_equal(bits(diagram.multipliers), bits(d["multipliers"]))
    assert diagram.stable.dtype == np.bool_ and np.array_equal(diagram.stable, d["stable"])
    assert diagram.hopf_type == d["hopf_type"][0] and diagram.hopf_types == tuple(d["hopf_type"])
    assert diagram.creep_law == br.CreepLaw("she") and diagram.params == PARAMS
    assert [
        (s.kind, s.speed, s.row, s.amplitude, s.branch) for s in diagram.special_points
    ] == SPECIAL
    assert all(isinstance(s, br.SpecialPoint) for s in diagram.special_points)
    # 1 / period, then times period: two roundings of u = EPS / 2 each
    assert np.all(np.abs(diagram.frequency * d["period"] - 1.0) <= EPS)
    # |z| = hypot(re, im), rounded once: two implementations differ by at most 1 ulp
    expected = np.array([max(abs(z) for z in row) for row in d["multipliers"]])
    assert np.all(np.abs(diagram.max_multiplier - expected) <= EPS * expected)
    assert diagram.iterations is None and diagram.residual is None


def test_orbit_of_a_row(diagram: br.BifurcationDiagram) -> None:
    d = diagram_dict()
    for i in (0, 7, 12, len(diagram) - 1):
        o = diagram.orbit(i)
        assert isinstance(o, br.PeriodicOrbit)
        assert o.speed == d["speed"][i] and o.period == d["period"][i]
        assert np.array_equal(bits(o.state0), bits(d["state0"][i]))
        assert o.amplitude == dict(zip(NAMES, d["amplitude"][i], strict=True))
        assert np.array_equal(bits(o.multipliers), bits(d["multipliers"][i]))
        assert o.trivial_multiplier == d["trivial"][i] and o.stable == d["stable"][i]
        assert o.steps == d["steps"] and o.params == PARAMS and o.flange_width == 1e-4
        assert o.iterations == 0 and math.isnan(o.residual)  # not kept by this diagram
    last = diagram.orbit(-1)
    assert last.speed == d["speed"][-1]
    newton = make_diagram(with_newton=True)
    dn = diagram_dict(with_newton=True)
    assert newton.orbit(3).iterations == dn["iterations"][3]
    assert newton.orbit(3).residual == dn["residual"][3]


@pytest.mark.parametrize("i", [20, 21, -21, 10**6])
def test_orbit_out_of_range_names_the_row(diagram: br.BifurcationDiagram, i: int) -> None:
    with pytest.raises(IndexError, match=rf"orbit\({i}\)") as info:
        diagram.orbit(i)
    assert str(len(diagram) - 1) in str(info.value)  # the last row


@pytest.mark.parametrize("i", [1.0, "1", True, None])
def test_orbit_refuses_what_is_not_a_row(diagram: br.BifurcationDiagram, i: Any) -> None:
    with pytest.raises(TypeError, match="integer"):
        diagram.orbit(i)


def test_periodic_orbit_from_core() -> None:
    d = orbit_dict()
    o = br.PeriodicOrbit.from_core(d, params=PARAMS, **LAW)
    assert o.speed == d["speed"] and o.period == d["period"] and o.frequency == 1.0 / d["period"]
    assert o.iterations == 5 and o.residual == d["residual"] and o.steps == 400
    largest = max(abs(z) for z in d["multipliers"])
    assert abs(o.max_multiplier - largest) <= EPS * largest  # |z| rounded once
    assert o.state0[4] == 0.0
    assert o.creep_law == br.CreepLaw("she") and o.contact == "kalker"
    data = o.to_dict()
    assert json.dumps(jsonable(data), allow_nan=False)
    assert data["speed_m_s"] == d["speed"] and data["amplitude"]["psi_f_rad"] == d["amplitude"][2]


def test_periodic_orbit_simulation_runs_one_period() -> None:
    d = orbit_dict()
    o = br.PeriodicOrbit.from_core(d, params=PARAMS, **LAW)
    sim = o.simulation()
    assert isinstance(sim, br.Simulation)
    assert sim.V == o.speed and sim.method == "rk4" and len(sim) == o.steps + 1
    assert np.array_equal(sim.y[:, 0], o.state0)
    # t[k] = k dt with dt = period / steps: the last sample is the period to rounding
    assert abs(sim.t[-1] - o.period) <= 4 * EPS * o.period
    assert (sim.contact, sim.hertz, sim.creepage) == ("kalker", "exact", "paper")
    assert sim.creep_law == br.CreepLaw("she") and sim.flange_width == 1e-4
    assert sim.params == PARAMS
    from_diagram = make_diagram().orbit(12).simulation()
    assert np.array_equal(from_diagram.y, sim.y)  # the same orbit, the same response


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"state0": np.zeros((20, 7))}, "state0"),
        ({"branch": np.zeros(19, dtype=np.int64)}, "branch"),
        ({"special": [("cusp", 50.0, 1, 0.0, 0)]}, "cusp"),
        ({"special": [("fold", 50.0, 20, 0.0, 0)]}, "row 20"),
        ({"hopf_type": ["subcritical"]}, "2 branches"),
        ({"hopf_type": ["sideways", ""]}, "sideways"),
    ],
)
def test_from_core_refuses_an_inconsistent_diagram(change: dict[str, Any], message: str) -> None:
    d = {**diagram_dict(), **change}
    with pytest.raises(ValueError, match=message):
        br.BifurcationDiagram.from_core(d, params=PARAMS, **LAW)


# -- files ----------------------------------------------------------------------------------


def assert_same_diagram(a: br.BifurcationDiagram, b: br.BifurcationDiagram) -> None:
    for key in ("speed", "period", "state0", "amplitude", "multipliers", "trivial", "hopf_speeds"):
        x, y = getattr(a, key), getattr(b, key)
        assert x.shape == y.shape and x.dtype == y.dtype, key
        assert np.array_equal(bits(x), bits(y)), key
    for key in ("stable", "branch"):
        assert np.array_equal(getattr(a, key), getattr(b, key)) and (
            getattr(a, key).dtype == getattr(b, key).dtype
        )
    for key in ("iterations", "residual"):
        x, y = getattr(a, key), getattr(b, key)
        assert (x is None) == (y is None), key
        if x is not None:
            assert np.array_equal(bits(x), bits(y)), key
    assert a.special_points == b.special_points
    assert bits(np.array(a.linear_speed)) == bits(np.array(b.linear_speed))  # NaN too
    assert a.v_range == b.v_range
    assert np.array_equal(a.steps, b.steps) and a.steps.dtype == b.steps.dtype
    assert (a.hopf_types, a.params) == (b.hopf_types, b.params)
    assert (a.contact, a.hertz, a.creepage, a.creep_law) == (
        b.contact,
        b.hertz,
        b.creepage,
        b.creep_law,
    )
    assert a.flange_width == b.flange_width


@pytest.mark.parametrize(
    ("with_newton", "law"),
    [
        (False, {}),
        (
            True,
            {
                "hertz": "shabana",
                "creepage": "classical",
                "creep_law": br.CreepLaw("polach", k_a=0.7, k_s=1.0 / 3.0),
                "flange_width": 1.0 / 3.0 * 1e-4,
            },
        ),
    ],
    ids=["default-law", "polach-newton"],
)
def test_save_load_round_trip_is_bitwise(
    tmp_path: Path, with_newton: bool, law: dict[str, Any]
) -> None:
    original = make_diagram(with_newton, **law)
    path = tmp_path / "d.npz"
    original.save(path)
    loaded = br.BifurcationDiagram.load(path)
    assert_same_diagram(loaded, original)
    assert loaded.orbit(5).to_dict() == original.orbit(5).to_dict()


def test_save_load_of_a_diagram_without_special_points(tmp_path: Path) -> None:
    d = {**diagram_dict(), "special": [], "hopf_speeds": np.array([]), "linear_speed": math.nan}
    original = br.BifurcationDiagram.from_core(d, params=PARAMS, **LAW)
    original.save(tmp_path / "d.npz")
    loaded = br.BifurcationDiagram.load(tmp_path / "d.npz")
    assert loaded.special_points == () and loaded.hopf_speeds.shape == (0,)
    assert math.isnan(loaded.linear_speed)


def test_save_refuses_another_suffix(diagram: br.BifurcationDiagram, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"\.npz"):
        diagram.save(tmp_path / "d.csv")
    assert not (tmp_path / "d.csv").exists()


def test_load_refuses_a_wrong_file_naming_its_path(
    diagram: br.BifurcationDiagram, tmp_path: Path
) -> None:
    text = tmp_path / "notes.npz"
    text.write_text("not a diagram\n")
    sim = tmp_path / "sim.npz"
    br.simulate(br.BogieParams(), 50.0, 0.01, 1e-3).save(sim)
    partial = tmp_path / "partial.npz"
    diagram.save(partial)
    with np.load(partial) as data:
        kept = {k: data[k] for k in data.files if k != "multipliers"}
    np.savez(partial, **kept)
    tampered = tmp_path / "tampered.npz"
    diagram.save(tampered)
    with np.load(tampered) as data:
        fields = {k: data[k] for k in data.files}
    fields["special_row"] = np.array([0, 4, 10, 12, 99], dtype=np.int64)
    np.savez(tampered, **fields)
    for path, why in (
        (tmp_path / "d.csv", "unknown file type"),
        (tmp_path / "missing.npz", "no such file"),
        (text, "not an .npz"),
        (sim, "Simulation.load"),
        (partial, "'multipliers'"),
        (tampered, "row 99"),
    ):
        with pytest.raises(ValueError, match=why) as info:
            br.BifurcationDiagram.load(path)
        assert str(path) in str(info.value)
    with pytest.raises(FileNotFoundError):
        br.BifurcationDiagram.load(tmp_path / "missing.npz")


# -- pandas and plain data ------------------------------------------------------------------


def test_to_pandas_columns_and_values(diagram: br.BifurcationDiagram) -> None:
    pytest.importorskip("pandas")
    d = diagram_dict()
    df = diagram.to_pandas()
    assert list(df.columns) == [
        "speed",
        "period",
        "frequency",
        "y_f",
        "y_r",
        "psi_f",
        "psi_r",
        "stable",
        "branch",
        "max_multiplier",
    ]
    assert list(df.index) == list(range(len(diagram)))
    assert np.array_equal(df["speed"].to_numpy(), d["speed"])
    assert np.array_equal(df["period"].to_numpy(), d["period"])
    assert np.all(np.abs(df["frequency"].to_numpy() * d["period"] - 1.0) <= EPS)
    for k, name in enumerate(("y_f", "y_r", "psi_f", "psi_r")):
        assert np.array_equal(df[name].to_numpy(), d["amplitude"][:, k]), name
    assert df["stable"].dtype == bool and list(df["stable"]) == list(d["stable"])
    assert list(df["branch"]) == list(d["branch"])
    mu = np.abs(d["multipliers"]).max(axis=1)
    assert np.array_equal(df["max_multiplier"].to_numpy(), mu)
    assert (df["max_multiplier"] < 1.0).to_numpy().tolist() == list(d["stable"])


def test_to_dict_is_plain_json(diagram: br.BifurcationDiagram) -> None:
    d = diagram_dict()
    data = diagram.to_dict()
    text = json.dumps(jsonable(data), allow_nan=False)
    assert json.loads(text)["speed_m_s"] == d["speed"].tolist()
    assert data["points"] == len(diagram) and data["branches"] == 2
    assert [s["kind"] for s in data["special_points"]] == [s[0] for s in SPECIAL]
    assert data["amplitude"]["y_r_m"] == d["amplitude"][:, 1].tolist()
    assert list(data)[-1] == "params"


def test_nonlinear_critical_speed_margin_and_plain_data(diagram: br.BifurcationDiagram) -> None:
    fold = SPECIAL[2]
    r = br.NonlinearCriticalSpeed(
        speed=fold[1],
        linear_speed=LINEAR_SPEED,
        hopf_type="subcritical",
        amplitude=fold[3],
        frequency=3.7,
        method="continuation",
        diagram=diagram,
        params=PARAMS,
        creep_law="she",
    )
    assert r.margin == LINEAR_SPEED - fold[1] and r.found
    assert r.creep_law == br.CreepLaw("she")
    data = jsonable(r.to_dict())
    text = json.dumps(data, allow_nan=False)
    back = json.loads(text)
    assert back["nonlinear_speed_m_s"] == fold[1]
    assert back["nonlinear_speed_km_h"] == fold[1] * 3.6
    assert back["margin_m_s"] == LINEAR_SPEED - fold[1]
    assert back["diagram"]["speed_m_s"] == diagram_dict()["speed"].tolist()
    assert "params" not in back["diagram"] and list(back)[-1] == "params"
    none = br.NonlinearCriticalSpeed(
        speed=math.nan,
        linear_speed=LINEAR_SPEED,
        hopf_type="",
        amplitude=math.nan,
        frequency=math.nan,
        method="sweep",
        details={"down_speeds_m_s": [70.0, 60.0], "down_amplitudes_m": [0.0, 0.0]},
    )
    assert not none.found and math.isnan(none.margin)
    back = json.loads(json.dumps(jsonable(none.to_dict()), allow_nan=False))
    assert back["nonlinear_speed_m_s"] is None and back["diagram"] is None
    assert back["details"]["down_speeds_m_s"] == [70.0, 60.0]
    with pytest.raises(ValueError, match="method"):
        br.NonlinearCriticalSpeed(
            speed=1.0, linear_speed=2.0, hopf_type="", amplitude=0.0, frequency=1.0, method="x"
        )


# -- the plot -------------------------------------------------------------------------------


def runs(flags: np.ndarray) -> list[np.ndarray]:
    """The index runs of equal flags."""
    out, start = [], 0
    for k in range(1, flags.size + 1):
        if k == flags.size or flags[k] != flags[start]:
            out.append(np.arange(start, k))
            start = k
    return out


@pytest.fixture
def ax() -> Any:
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots()
    yield axes
    plt.close(fig)


def test_plot_draws_stable_solid_and_unstable_dashed(
    diagram: br.BifurcationDiagram, ax: Any
) -> None:
    d = diagram_dict()
    assert diagram.plot(ax=ax) is ax
    solid = [ln for ln in ax.lines if ln.get_linestyle() == "-"]
    dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--"]
    expected_solid, expected_dashed = [], []
    for b in (0, 1):
        rows = np.flatnonzero(d["branch"] == b)
        for run in runs(d["stable"][rows]):
            if d["stable"][rows[run[0]]]:
                expected_solid.append(rows[run])
            else:  # joined to the stable neighbours on its branch
                lo, hi = max(run[0] - 1, 0), min(run[-1] + 2, rows.size)
                expected_dashed.append(rows[lo:hi])
    assert len(solid) == len(expected_solid) == 3
    assert len(dashed) == len(expected_dashed) == 2
    for lines, expected in ((solid, expected_solid), (dashed, expected_dashed)):
        for line, rows in zip(lines, expected, strict=True):
            assert np.array_equal(line.get_xdata(), d["speed"][rows])
            assert np.array_equal(line.get_ydata(), d["amplitude"][rows, 0] * 1e3)  # mm
    # each branch its own colour
    assert solid[0].get_color() == solid[1].get_color() != solid[2].get_color()


def test_plot_marks_the_special_points_and_v_cr(diagram: br.BifurcationDiagram, ax: Any) -> None:
    diagram.plot(ax=ax)
    markers = {ln.get_marker(): ln for ln in ax.lines if ln.get_linestyle() == "None"}
    for kind, marker in (("hopf", "o"), ("fold", "x"), ("period_doubling", "s")):
        points = [s for s in SPECIAL if s[0] == kind]
        line = markers[marker]
        assert list(line.get_xdata()) == [s[1] for s in points], kind
        assert np.array_equal(line.get_ydata(), np.array([s[3] for s in points]) * 1e3), kind
    assert "v" in markers and len(markers) == 4  # flange contact; no torus, no symmetry
    dotted = [ln for ln in ax.lines if ln.get_linestyle() == ":"]
    assert len(dotted) == 1 and list(dotted[0].get_xdata()) == [LINEAR_SPEED] * 2
    labels = ax.get_legend_handles_labels()[1]
    assert len(labels) == len(set(labels))  # one legend entry per kind of line


def test_plot_of_a_yaw_amplitude(diagram: br.BifurcationDiagram, ax: Any) -> None:
    d = diagram_dict()
    diagram.plot(ax=ax, amplitude="psi_f")
    first = next(ln for ln in ax.lines if ln.get_linestyle() == "-")
    assert np.array_equal(first.get_ydata(), d["amplitude"][:5, 2] * 1e3)  # mrad
    folds = next(ln for ln in ax.lines if ln.get_marker() == "x")
    rows = [s[2] for s in SPECIAL if s[0] == "fold"]
    assert np.array_equal(folds.get_ydata(), d["amplitude"][rows, 2] * 1e3)
    assert "mrad" in ax.get_ylabel()


def test_plot_refusals(diagram: br.BifurcationDiagram, ax: Any) -> None:
    with pytest.raises(ValueError, match="'dy_f'"):
        diagram.plot(ax=ax, amplitude="dy_f")
    with pytest.raises(TypeError, match="BifurcationDiagram"):
        br.plot_bifurcation_diagram(make_diagram().orbit(0), ax=ax)  # type: ignore[arg-type]


def test_plot_without_a_linear_critical_speed(ax: Any) -> None:
    d = {**diagram_dict(), "linear_speed": math.nan, "special": []}
    br.BifurcationDiagram.from_core(d, params=PARAMS, **LAW).plot(ax=ax)
    assert not [ln for ln in ax.lines if ln.get_linestyle() in (":", "None")]


# -- display --------------------------------------------------------------------------------


class Tags(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.stack: list[str] = []
        self.text: list[str] = []
        self.errors: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.stack.append(tag)

    def handle_endtag(self, tag: str) -> None:
        if not self.stack or self.stack.pop() != tag:
            self.errors.append(tag)

    def handle_data(self, data: str) -> None:
        if data.strip():
            self.text.append(data.strip())


def g6(x: float) -> str:
    return f"{x + 0.0:.6g}"


def displayed(diagram: br.BifurcationDiagram) -> list[Any]:
    return [
        diagram,
        diagram.orbit(3),
        diagram.special_points[1],
        br.NonlinearCriticalSpeed(
            speed=45.8,
            linear_speed=LINEAR_SPEED,
            hopf_type="subcritical",
            amplitude=6.8e-3,
            frequency=3.7,
            method="continuation",
            diagram=diagram,
        ),
    ]


def test_repr_is_one_short_line_and_html_is_well_formed(diagram: br.BifurcationDiagram) -> None:
    for obj in displayed(diagram):
        text = repr(obj)
        name = type(obj).__name__
        assert text.startswith(name + "(") and text.endswith(")"), text
        assert "\n" not in text and len(text) < 400 and "array(" not in text
        parser = Tags()
        parser.feed(obj._repr_html_())
        parser.close()
        assert not parser.errors and parser.stack == []
        assert parser.text[0] == name


def test_diagram_summary_numbers(diagram: br.BifurcationDiagram) -> None:
    d = diagram_dict()
    text = repr(diagram)
    assert f"[{g6(d['speed'].min())}, {g6(d['speed'].max())}]" in text
    assert f"[{g6(d['amplitude'][:, 0].min())}, {g6(d['amplitude'][:, 0].max())}]" in text
    cells = Tags()
    cells.feed(diagram._repr_html_())
    for s in SPECIAL:
        assert g6(s[1]) in cells.text  # the table of special points
    orbit = diagram.orbit(3)
    assert g6(d["speed"][3]) in repr(orbit) and g6(1.0 / d["period"][3]) in repr(orbit)


def test_a_diagram_without_orbits(tmp_path: Path) -> None:
    d = diagram_dict()
    empty = {k: v[:0] for k, v in d.items() if isinstance(v, np.ndarray) and k != "hopf_speeds"}
    core = {**d, **empty, "special": [], "hopf_type": [], "linear_speed": math.nan}
    g = br.BifurcationDiagram.from_core(core, params=PARAMS, **LAW)
    assert len(g) == 0 and g.branches == 0 and g.hopf_type == "" and g.max_multiplier.size == 0
    g.save(tmp_path / "e.npz")
    loaded = br.BifurcationDiagram.load(tmp_path / "e.npz")
    assert_same_diagram(loaded, g)
    with pytest.raises(IndexError, match=r"orbit\(0\)"):
        loaded.orbit(0)
