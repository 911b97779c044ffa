"""The refusal table of docs/errors.md, row by row.

Each row of ``REFUSED`` is one input that a public function or CLI command refuses: the
callable, its arguments, the exception type and a regex the message must contain (the
parameter, the offending value and the allowed range wherever the library gives them).
Rows whose message or exception type falls short of that are marked ``xfail(strict=True)``
with the reason, so a fix shows up as an XPASS. ``ACCEPTED`` lists physically meaningless
but computable inputs that must be accepted. A third test keeps the function headings of
docs/errors.md and the names used here in step.
"""

from __future__ import annotations

import codecs
import contextlib
import io
import math
import re
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pytest

import bogie_rs as br
from bogie_rs import cli, paper
from bogie_rs._files import MissingFileError  # a FileNotFoundError and a ValueError

DOC = Path(__file__).resolve().parent.parent / "docs" / "errors.md"
TMP = "<tmp>"
"""Placeholder in CLI arguments, replaced by the test's ``tmp_path``."""


class CliExit(Exception):
    """``bogie-rs`` exited non-zero; the message is ``exit N: <stderr>``."""


def bogie_rs_cli(*argv: str) -> int:
    """Run ``bogie-rs ARGV`` in-process; raise :class:`CliExit` on a non-zero status."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code: Any = cli.main(list(argv))
        except SystemExit as exc:  # argparse errors
            code = exc.code
    if code != 0:
        raise CliExit(f"exit {code}: {err.getvalue().strip()}")
    return 0


P = br.BogieParams()
SIM = br.simulate(P, 10.0, 0.05, 0.01)
MAP = br.stability_map(P, "k_x", [1e6, 2e6], "k_y", [1e6, 2e6])
MATRICES = br.system_matrices(P)


def _bad_toml(tmp: Path, text: str) -> str:
    path = tmp / "bad.toml"
    path.write_text(text, encoding="utf-8", errors="surrogateescape")  # \udcff: byte 0xff
    return str(path)


class Row(NamedTuple):
    name: str
    """The docs/errors.md heading: ``bogie_rs.critical_speed``, ``bogie-rs map``."""
    input: str
    """What is wrong with the input, in words (also the test id)."""
    func: Callable[..., object]
    args: tuple[Any, ...]
    kwargs: dict[str, Any]
    exc: type[BaseException]
    match: str
    """Regex searched in ``str(exception)``."""


def row(
    name: str,
    what: str,
    func: Callable[..., object],
    args: tuple[Any, ...],
    kwargs: dict[str, Any] | None,
    exc: type[BaseException],
    match: str,
    xfail: str | None = None,
    marks: Sequence[Any] = (),
) -> Any:
    r = Row(name, what, func, args, kwargs or {}, exc, match)
    marks = [*marks, *([pytest.mark.xfail(strict=True, reason=xfail)] if xfail else [])]
    return pytest.param(r, id=f"{name}: {what}", marks=marks)


CS = "bogie-rs critical-speed"
#: No axlebox stiffness, bending, conicity: A has a triple zero eigenvalue (a Jordan chain)
#: at every speed, so the Hopf pencils are singular at every shift (found by hypothesis).
JORDAN_ZEROS = ("k_x", "k_y", "c_x", "c_s", "K_b", "s_a", "delta0")
JORDAN_SET = br.BogieParams(**dict.fromkeys(JORDAN_ZEROS, 0.0))
EI = "bogie-rs eigen"
MP = "bogie-rs map"
PA = "bogie-rs params"
PP = "bogie-rs paper"
SE = "bogie-rs sensitivities"
SM = "bogie-rs simulate"
SENS = "bogie_rs.sensitivities"
VMAX = r"v_max = {} is invalid: it must be finite(?: and > 0)? \(m/s\)"
CONTACT = r"contact = 'x' is invalid: it must be one of 'simplified', 'kalker'"
HERTZ = r"hertz = 'x' is invalid: it must be one of 'exact', 'shabana'"
PARAMS_TYPE = r"params must be a BogieParams \(or a dict of parameters\), got {}"
KX_RANGE = r"parameter k_x = -1\.0 is invalid: it must be finite and >= 0 \(N/m"
CREEPAGE = r"creepage = 'x' is invalid: it must be one of 'paper', 'classical'"
CREEP_LAW = r"creep_law = 'x' is invalid: it must be one of 'linear', 'she', 'polach'"
CREEP_LAW_TYPE = r"creep_law must be one of 'linear', 'she', 'polach' or a CreepLaw, got float"
UNKNOWN = r"unknown parameter name\(s\) 'kx' \(did you mean 'k_x'\?\).*known parameters: m_f"


def _stability_rows(name: str, func: Callable[..., object]) -> list[Any]:
    n = f"bogie_rs.{name}"
    return [
        row(n, "params not a BogieParams", func, (1,), None, TypeError, PARAMS_TYPE.format("int")),
        row(n, "params dict out of range", func, ({"k_x": -1.0},), None, ValueError, KX_RANGE),
        row(n, "v_max = 0", func, (P,), {"v_max": 0.0}, ValueError, VMAX.format(r"0\.0")),
        row(n, "v_max < 0", func, (P,), {"v_max": -1.0}, ValueError, VMAX.format(r"-1\.0")),
        row(n, "v_max = nan", func, (P,), {"v_max": math.nan}, ValueError, VMAX.format("nan")),
        row(n, "v_max = inf", func, (P,), {"v_max": math.inf}, ValueError, VMAX.format("inf")),
        row(n, "v_max a string", func, (P,), {"v_max": "300"}, TypeError,
            r"v_max must be a real number \(m/s\), got '300'"),
        row(n, "v_max positional", func, (P, 300.0), None, TypeError,
            rf"{name}\(\) takes 1 positional argument but 2 were given"),
        row(n, "unknown contact", func, (P,), {"contact": "x"}, ValueError, CONTACT),
        row(n, "unknown hertz", func, (P,), {"hertz": "x"}, ValueError, HERTZ),
    ]  # fmt: skip


# -- result files for StabilityMap.load and Simulation.load -----------------------------------

Make = Callable[[Path], object]
"""Writes the file to load at the path it is given."""


def _load_file(load: Callable[[Path], object], tmp: str, name: str, make: Make | None) -> object:
    """Write ``tmp/name`` with ``make`` (``None``: no file), then ``load`` it."""
    path = Path(tmp) / name
    if make is not None:
        make(path)
    return load(path)


def _text(text: str) -> Make:
    return lambda path: path.write_text(text, encoding="utf-8")


def _npz(**arrays: Any) -> Make:
    return lambda path: np.savez(path, **arrays)


def _npy(path: Path) -> None:
    """A single array (``numpy.save``) under a ``.npz`` name."""
    with open(path, "wb") as f:
        np.save(f, MAP.vcr)


def _truncated(obj: Any) -> Make:
    def make(path: Path) -> None:
        obj.save(path)
        data = path.read_bytes()
        path.write_bytes(data[: len(data) // 2])

    return make


def _npz_of(obj: Any, **changes: Any) -> Make:
    """``obj.save(path)`` (a ``.npz``), then the arrays in ``changes`` replaced (``None``:
    removed)."""

    def make(path: Path) -> None:
        obj.save(path)
        with np.load(path) as data:
            arrays = {k: data[k] for k in data.files}
        for key, value in changes.items():
            if value is None:
                del arrays[key]
            else:
                arrays[key] = np.asarray(value)
        np.savez(path, **arrays)

    return make


def _csv_of(obj: Any, edit: Callable[[list[str]], list[str]]) -> Make:
    """``obj.save(path)`` (a ``.csv``), then its lines edited."""

    def make(path: Path) -> None:
        obj.save(path)
        lines = path.read_text(encoding="utf-8").splitlines()
        path.write_text("\n".join(edit(lines)) + "\n", encoding="utf-8")

    return make


def _footer(old: str, new: str) -> Callable[[list[str]], list[str]]:
    """The metadata (last) line with ``old`` replaced by ``new``."""

    def edit(lines: list[str]) -> list[str]:
        assert old in lines[-1], (old, lines[-1])
        return [*lines[:-1], lines[-1].replace(old, new, 1)]

    return edit


def _line(i: int, new: str) -> Callable[[list[str]], list[str]]:
    """Line ``i`` replaced by ``new``."""
    return lambda lines: [*lines[:i], new, *lines[i + 1 :]]


def _extra_column(lines: list[str]) -> list[str]:
    return [lines[0], *(line + ",0" for line in lines[1:-1]), lines[-1]]


def _params_with(name: str, value: float) -> np.ndarray:
    values = P.to_array()
    values[list(br.BogieParams.names()).index(name)] = value
    return values


OLD_FORMAT = {"format": None, "format_version": None, "param_names": None}
"""The keys an ``.npz`` of earlier versions lacks."""


def _load_rows(
    kind: str, stem: str, what: str, suffixes: str, own: Any, other: Any, other_kind: str
) -> list[Any]:
    """The refusals that ``StabilityMap.load`` and ``Simulation.load`` share (the checks of
    ``bogie_rs._files``): ``own`` is a result of the kind, ``other`` one of the other kind."""
    n = f"bogie_rs.{kind}.load"
    load = getattr(br, kind).load
    npz, csv = f"{stem}.npz", f"{stem}.csv"
    not_it = rf"{stem}\.npz: not {what}: "
    not_it_csv = rf"{stem}\.csv: not {what}: "
    newer = r"written by a newer bogie_rs \(format 2\); this version reads format 1 and older"
    n_params = len(br.BogieParams.names())

    def r(what_: str, name: str, make: Make | None, exc: type[BaseException], match: str) -> Any:
        return row(n, what_, _load_file, (load, TMP, name, make), None, exc, match)

    return [
        r("missing file", "missing.npz", None, MissingFileError,
          rf"missing\.npz: no such file \(expected {what}, {suffixes}\)"),
        r("unknown suffix", f"{stem}.txt", None, ValueError,
          rf"{stem}\.txt: unknown file type '\.txt' for {what}: expected {suffixes} \(as "
          r"written by save\)"),
        r("a directory", "d.npz", Path.mkdir, ValueError,
          rf"d\.npz: not a regular file \(expected {what}, {suffixes}\)"),
        r("not an .npz file", npz, _text("x,y\n1,2\n"), ValueError,
          not_it + r"not an \.npz file \(no zip archive\)"),
        r("a single array (.npy data)", npz, _npy, ValueError,
          not_it + r"it holds a single array \(\.npy data\), not named arrays"),
        r("truncated .npz", npz, _truncated(own), ValueError,
          not_it + r"cannot read it as \.npz \("),
        r("a pickled object (never unpickled)", npz, _npz(x=np.array([None], dtype=object)),
          ValueError, not_it + r"cannot read it as \.npz \(Object arrays cannot be loaded when "
          r"allow_pickle=False\)"),
        r("not a bogie_rs result (.npz)", npz, _npz(speeds=np.linspace(10.0, 50.0, 5)),
          ValueError, not_it + r"missing '.*' \(it holds speeds\)$"),
        r(f"a {other_kind} (.npz)", npz, other.save, ValueError,
          not_it + rf"it holds a bogie_rs\.{other_kind}: use {other_kind}\.load"),
        r(f"a {other_kind} of an earlier version (.npz)", npz, _npz_of(other, **OLD_FORMAT),
          ValueError, not_it + rf"missing .*; it looks like a .*: use {other_kind}\.load"),
        r("newer format version (.npz)", npz, _npz_of(own, format_version=2), ValueError,
          rf"{stem}\.npz: " + newer),
        r("parameter out of range (.npz)", npz, _npz_of(own, params=_params_with("k_x", -1.0)),
          ValueError, rf"{stem}\.npz: the stored parameter set is invalid: " + KX_RANGE),
        r("parameter values and names disagree (.npz)", npz,
          _npz_of(own, params=P.to_array()[:5]), ValueError,
          not_it + rf"5 parameter values for {n_params} names \({n_params} expected\)"),
        r("parameter names not strings (.npz)", npz, _npz_of(own, param_names=np.arange(3.0)),
          ValueError, not_it + r"'param_names' is not a list of names"),
        r("unknown contact (.npz)", npz, _npz_of(own, contact="x"), ValueError,
          rf"{stem}\.npz: invalid metadata: " + CONTACT),
        r("old .csv without the metadata line", csv, _csv_of(own, lambda lines: lines[:-1]),
          ValueError, rf"{stem}\.csv: no bogie_rs metadata line \(a last line '# bogie_rs "
          rf"{kind} format \.\.\.'\): not {what} written by this version of bogie_rs \(the "
          r"first line is '.*'\)\. A \.csv written by an earlier version lacks the metadata "
          r"needed to rebuild the object; read its columns with numpy\.loadtxt"),
        r("not a bogie_rs result (.csv)", csv, _text("a,b,c\n1,2,3\n"), ValueError,
          rf"{stem}\.csv: no bogie_rs metadata line .*\(the first line is 'a,b,c'\)"),
        r(f"a {other_kind} (.csv)", csv, other.save, ValueError,
          not_it_csv + rf"it holds a bogie_rs {other_kind}: use {other_kind}\.load"),
        r("newer format version (.csv)", csv, _csv_of(own, _footer("format 1;", "format 2;")),
          ValueError, rf"{stem}\.csv: " + newer),
        r("malformed metadata line (.csv)", csv,
          _csv_of(own, _footer("format 1;", "format one;")), ValueError,
          rf"{stem}\.csv: malformed bogie_rs metadata line '# bogie_rs {kind} format one;"),
        r("malformed metadata item (.csv)", csv,
          _csv_of(own, _footer("; contact=", "; contact:")), ValueError,
          rf"{stem}\.csv: malformed bogie_rs metadata item 'contact:simplified'"),
        r("malformed parameter (.csv)", csv, _csv_of(own, _footer(" k_x:", " k_x=")),
          ValueError, rf"{stem}\.csv: malformed parameter 'k_x=500000\.0' in the metadata"),
        r("rows not numbers (.csv)", csv,
          _csv_of(own, _line(1, ",".join(["a"] * (3 if kind == "StabilityMap" else 9)))),
          ValueError, not_it_csv + r"the rows are not numbers \("),
        r("unknown contact (.csv)", csv, _csv_of(own, _footer("contact=simplified", "contact=x")),
          ValueError, rf"{stem}\.csv: invalid metadata: " + CONTACT),
    ]  # fmt: skip


BP = "bogie_rs.BogieParams"
SENS_DEFAULT = br.sensitivities(P)
DOUBLE_CROSSING_M_F = 5840.377980156575
"""Front mass at which the 4.89 Hz and the 6.63 Hz modes cross together (70.968 m/s): found
by bisection in tests/test_sensitivity.py (_double_crossing_mass)."""
BIG_K_SET = P.replace(k_y=100 * P.k_y)  # det K < 0: divergent at every speed
LOAD = "bogie_rs.BogieParams.load"
SIMN = "bogie_rs.simulate"
PO = "bogie_rs.periodic_orbit"
BD = "bogie_rs.bifurcation_diagram"
NL = "bogie_rs.nonlinear_critical_speed"
FLANGED = br.BogieParams(flange_stiffness=1.46e7)
KC = "bogie_rs.kalker_coefficients"
FF = "bogie_rs.flange_force"
OVERFLOW = r"non-finite value in {}: the parameters overflow double precision"
GRID = "bogie_rs.critical_speed_grid"
#: 1e6 values: a 1e6 x 1e6 map would need 7.45e3 GiB for its result alone.
BIG_AXIS = np.linspace(1e5, 1e7, 10**6)
TOO_BIG = r"which would need {} GiB; the limit is [0-9.e+]+ GiB \(half the physical memory\)"
SMAP = "bogie_rs.stability_map"
PEIG = "bogie_rs.plot_eigenvalues"
PTH = "bogie_rs.plot_time_history"
PSM = "bogie_rs.plot_stability_map"
REPORT = "bogie_rs.paper.write_paper_report"
OPT = "bogie_rs.optimise"
OP = "bogie-rs optimise"
MC = "bogie_rs.monte_carlo"
MCQ = "bogie_rs.MonteCarloResult.quantiles"
MCP = "bogie_rs.MonteCarloResult.probability_below"
MC_KX = {"k_x": ("normal", 5e5, 5e4)}
MC_RESULT = br.monte_carlo(P, MC_KX, 20, seed=1)
SML = "bogie_rs.StabilityMap.load"
SIML = "bogie_rs.Simulation.load"
MAP_WHAT = "a bogie_rs stability map"
SIM_WHAT = "a bogie_rs simulation"

REFUSED: list[Any] = [
    # -- parameters ---------------------------------------------------------------------
    row(BP, "negative stiffness", br.BogieParams, (), {"k_x": -1.0}, ValueError, KX_RANGE),
    row(BP, "zero mass", br.BogieParams, (), {"m_f": 0.0}, ValueError,
        r"parameter m_f = 0\.0 is invalid: it must be finite and > 0 \(kg"),
    row(BP, "zero wheelbase", br.BogieParams, (), {"l": 0.0}, ValueError,
        r"parameter l = 0\.0 is invalid: it must be finite and > 0 \(m"),
    row(BP, "negative rolling radius", br.BogieParams, (), {"r0": -1.0}, ValueError,
        r"parameter r0 = -1\.0 is invalid: it must be finite and > 0 \(m"),
    row(BP, "negative conicity", br.BogieParams, (), {"delta0": -0.1}, ValueError,
        r"parameter delta0 = -0\.1 is invalid: it must be finite and >= 0"),
    row(BP, "negative adhesion", br.BogieParams, (), {"mu_x": -1.0}, ValueError,
        r"parameter mu_x = -1\.0 is invalid: it must be finite and >= 0"),
    row(BP, "zero friction", br.BogieParams, (), {"friction": 0.0}, ValueError,
        r"parameter friction = 0\.0 is invalid: it must be finite and > 0 \(-, Coulomb"),
    row(BP, "negative flange clearance", br.BogieParams, (), {"flange_clearance": -1e-3},
        ValueError,
        r"parameter flange_clearance = -0\.001 is invalid: it must be finite and >= 0 \(m,"),
    row(BP, "negative flange stiffness", br.BogieParams, (), {"flange_stiffness": -1.0},
        ValueError,
        r"parameter flange_stiffness = -1\.0 is invalid: it must be finite and >= 0 \(N/m,"),
    row(BP, "nu = 0.5", br.BogieParams, (), {"nu": 0.5}, ValueError,
        r"parameter nu = 0\.5 is invalid: it must be finite and in \[0, 0\.5\)"),
    row(BP, "nan", br.BogieParams, (), {"k_x": math.nan}, ValueError,
        r"parameter k_x = NaN is invalid: it must be finite and >= 0"),
    row(BP, "inf", br.BogieParams, (), {"k_x": math.inf}, ValueError,
        r"parameter k_x = inf is invalid: it must be finite and >= 0"),
    row(BP, "int too large for a float", br.BogieParams, (), {"k_x": 10**400}, ValueError,
        r"parameter k_x = 1000+ is invalid: it is too large for a float \(N/m, finite and >= 0\)"),
    row(BP, "a string", br.BogieParams, (), {"k_x": "1"}, TypeError,
        r"parameter k_x must be a real number \(N/m\), got '1' of type str"),
    row(BP, "a bool", br.BogieParams, (), {"k_x": True}, TypeError,
        r"parameter k_x must be a real number \(N/m\), got True of type bool"),
    row("bogie_rs.BogieParams.replace", "unknown name", P.replace, (), {"kx": 1.0}, ValueError,
        UNKNOWN),
    row("bogie_rs.BogieParams.replace", "out of range", P.replace, (), {"k_x": -1.0},
        ValueError, KX_RANGE),
    row("bogie_rs.BogieParams.from_dict", "unknown name", br.BogieParams.from_dict,
        ({"kx": 1.0},), None, ValueError, UNKNOWN),
    row("bogie_rs.BogieParams.info", "unknown name", br.BogieParams.info, ("kx",), None,
        ValueError, r"unknown parameter name\(s\) 'kx' \(did you mean 'k_x'\?\) in info\(\)"),
    row(LOAD, "missing file", br.BogieParams.load, (f"{TMP}/missing.toml",), None,
        FileNotFoundError, r"No such file or directory: '.*missing\.toml'"),
    row(LOAD, "TOML syntax error", _bad_toml, (TMP, "k_x = = 1\n"), None, ValueError,
        r"bad\.toml: not a valid TOML file: .*line 1"),
    row(LOAD, "value out of range", _bad_toml, (TMP, "k_x = -1.0\n"), None, ValueError,
        r"bad\.toml: line 1: " + KX_RANGE),
    row(LOAD, "value an array", _bad_toml, (TMP, "k_x = [1.0]\n"), None, TypeError,
        r"bad\.toml: line 1: key 'k_x' must be a number, not a table or array"),
    row(LOAD, "value a string", _bad_toml, (TMP, "k_x = 'a'\n"), None, TypeError,
        r"bad\.toml: line 1: parameter k_x must be a real number \(N/m\), got 'a'"),
    row(LOAD, "value a boolean", _bad_toml, (TMP, "m_f = 1.0\nk_x = true\n"), None, TypeError,
        r"bad\.toml: line 2: parameter k_x must be a real number \(N/m\), got True"),
    row(LOAD, "value a date", _bad_toml, (TMP, "k_x = 1979-05-27\n"), None, TypeError,
        r"bad\.toml: line 1: parameter k_x must be a real number \(N/m\), got datetime"),
    row(LOAD, "a table", _bad_toml, (TMP, "[k_x]\nvalue = 1.0\n"), None, TypeError,
        r"bad\.toml: line 1: key 'k_x' must be a number, not a table or array"),
    row(LOAD, "truncated file", _bad_toml, (TMP, "m_f = 1500.0\nk_x = 1.5e"), None, ValueError,
        r"bad\.toml: not a valid TOML file: .*line 2"),
    row(LOAD, "duplicate key", _bad_toml, (TMP, "k_x = 1.0\nk_x = 2.0\n"), None, ValueError,
        r"bad\.toml: not a valid TOML file: .*line 2"),
    row(LOAD, "not UTF-8", _bad_toml, (TMP, "k_x = 1.0 # \udcff\n"), None, ValueError,
        r"bad\.toml: not a valid TOML file \(not UTF-8\)"),
    row(LOAD, "Python code", _bad_toml, (TMP, "__import__('os').system('touch x')\n"), None,
        ValueError, r"bad\.toml: not a valid TOML file: .*line 1"),
    row(LOAD, "unknown name", _bad_toml, (TMP, "kx = 1.0\n"), None, ValueError,
        r"bad\.toml: line 1: " + UNKNOWN),
    row(LOAD, "a file over 1 MiB", _bad_toml,
        (TMP, "k_x = 1.0\n" + "#" * br.params.MAX_PARAMETER_FILE_BYTES), None, ValueError,
        r"bad\.toml: too large for a parameter file \(more than 1048576 bytes"),
    row(LOAD, "an endless file", br.BogieParams.load, ("/dev/zero",), None, ValueError,
        r"^/dev/zero: too large for a parameter file \(more than 1048576 bytes",
        marks=[pytest.mark.skipif(not Path("/dev/zero").exists(), reason="no /dev/zero")]),
    # -- linear model -------------------------------------------------------------------
    row("bogie_rs.system_matrices", "params not a BogieParams", br.system_matrices, ("p",),
        None, TypeError, PARAMS_TYPE.format("str")),
    row("bogie_rs.system_matrices", "entries overflow", br.system_matrices,
        (br.BogieParams(l=1e200),), None, br.NonFiniteError,
        OVERFLOW.format(r"the matrices M, C0, C1, K of eqs 7-10")),
    row("bogie_rs.system_matrices", "unknown contact", br.system_matrices, (P,),
        {"contact": "x"}, ValueError, CONTACT),
    row("bogie_rs.SystemMatrices.damping", "V = 0", MATRICES.damping, (0.0,), None, ValueError,
        r"V = 0\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row("bogie_rs.SystemMatrices.damping", "V = nan", MATRICES.damping, (math.nan,), None,
        ValueError, r"V = nan is invalid: it must be finite \(m/s\)"),
    row("bogie_rs.state_matrix", "V = 0", br.state_matrix, (P, 0.0), None, ValueError,
        r"V = 0\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row("bogie_rs.state_matrix", "V < 0", br.state_matrix, (P, -1.0), None, ValueError,
        r"V = -1\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row("bogie_rs.state_matrix", "V a string", br.state_matrix, (P, "a"), None, TypeError,
        r"V must be a real number \(m/s\), got 'a'"),
    row("bogie_rs.state_matrix", "entries overflow", br.state_matrix,
        (br.BogieParams(k_y=1e308), 10.0), None, br.NonFiniteError,
        OVERFLOW.format(r"the state matrices A0, A1 of eq 15")),
    row("bogie_rs.state_matrix", "A(V) overflows at V = 1e-310", br.state_matrix, (P, 1e-310),
        None, br.NonFiniteError, OVERFLOW.format(r"the state matrix A\(V\) of eq 15")),
    row("bogie_rs.state_matrix", "unknown hertz", br.state_matrix, (P, 10.0), {"hertz": "x"},
        ValueError, HERTZ),
    row("bogie_rs.eigenvalues", "V = 0", br.eigenvalues, (P, 0.0), None, ValueError,
        r"V\[0\] = 0\.0 is invalid: speeds must be finite and > 0 \(m/s\)"),
    row("bogie_rs.eigenvalues", "one speed < 0", br.eigenvalues, (P, [1.0, -2.0]), None,
        ValueError, r"V\[1\] = -2\.0 is invalid: speeds must be finite and > 0 \(m/s\)"),
    row("bogie_rs.eigenvalues", "2-D speeds", br.eigenvalues, (P, [[1.0]]), None, ValueError,
        r"V must be a scalar or a 1-D array of speeds, got shape \(1, 1\)"),
    row("bogie_rs.eigenvalues", "strings", br.eigenvalues, (P, ["a"]), None, TypeError,
        r"V must contain real numbers \(m/s\), got dtype <U1"),
    row("bogie_rs.eigenvalues", "complex speed", br.eigenvalues, (P, 1 + 1j), None, TypeError,
        r"V must contain real numbers \(m/s\), got dtype complex128"),
    row("bogie_rs.eigenvalues", "bool speed", br.eigenvalues, (P, True), None, TypeError,
        r"V must contain real numbers \(m/s\), got dtype bool"),
    row("bogie_rs.eigenvalues", "too large for memory", br.eigenvalues,
        (P, np.broadcast_to(1.0, (10**11,))), None, ValueError,
        r"the speed array has 100000000000 points, " + TOO_BIG.format(r"2\.38e\+04")),
    row("bogie_rs.eigenvalues", "unknown contact", br.eigenvalues, (P, 10.0), {"contact": "x"},
        ValueError, CONTACT),
    row("bogie_rs.modal_properties", "not numbers", br.modal_properties, ("x",), None,
        TypeError, r"lam.*'x'"),
    # -- stability ----------------------------------------------------------------------
    *_stability_rows("critical_speed", br.critical_speed),
    row("bogie_rs.critical_speed", "entries overflow", br.critical_speed,
        (br.BogieParams(k_y=1e308),), None, br.NonFiniteError,
        OVERFLOW.format(r"the state matrices A0, A1 of eq 15")),
    row("bogie_rs.critical_speed", "a zero eigenvalue triple at every speed",
        br.critical_speed, (JORDAN_SET,), None, br.ConvergenceError,
        r"Hopf pencil on \(0, 300\] m/s \(the pencil is singular at every shift tried"),
    *_stability_rows("stability", br.stability),
    *_stability_rows("hopf_points", br.hopf_points),
    *_stability_rows("stability_intervals", br.stability_intervals),
    *_stability_rows("critical_mode", br.critical_mode),
    row("bogie_rs.critical_speed", "unknown creepage", br.critical_speed, (P,),
        {"creepage": "x"}, ValueError, CREEPAGE),
    row("bogie_rs.critical_speed", "unknown creep law", br.critical_speed, (P,),
        {"creep_law": "x"}, ValueError, CREEP_LAW),
    row("bogie_rs.critical_speed", "creep law not a name", br.critical_speed, (P,),
        {"creep_law": 0.5}, TypeError, CREEP_LAW_TYPE),
    row("bogie_rs.CreepLaw", "reduction factors of she", br.CreepLaw, ("she",), {"k_a": 0.5},
        ValueError, r"k_a = 0\.5, k_s = 1\.0 are invalid with creep_law 'she': the reduction "
        r"factors belong to 'polach' only"),
    row("bogie_rs.CreepLaw", "k_s > k_a", br.CreepLaw, ("polach",), {"k_a": 0.2, "k_s": 0.3},
        ValueError, r"k_s = 0\.3 is invalid: it must be finite and in \(0, k_a\] \(Polach's "
        r"k_S <= k_A; k_a = 0\.2\)"),
    # -- sensitivities ------------------------------------------------------------------
    row(SENS, "params not a BogieParams", br.sensitivities, (1,), None, TypeError,
        PARAMS_TYPE.format("int")),
    row(SENS, "params dict out of range", br.sensitivities, ({"k_x": -1.0},), None, ValueError,
        KX_RANGE),
    row(SENS, "v_max = 0", br.sensitivities, (P,), {"v_max": 0.0}, ValueError,
        VMAX.format(r"0\.0")),
    row(SENS, "v_max = nan", br.sensitivities, (P,), {"v_max": math.nan}, ValueError,
        VMAX.format("nan")),
    row(SENS, "v_max positional", br.sensitivities, (P, 300.0), None, TypeError,
        r"takes 1 positional argument but 2 were given"),
    row(SENS, "unknown contact", br.sensitivities, (P,), {"contact": "x"}, ValueError, CONTACT),
    row(SENS, "unknown hertz", br.sensitivities, (P,), {"hertz": "x"}, ValueError, HERTZ),
    row(SENS, "stable up to v_max: V_cr = inf", br.sensitivities, (P,), {"v_max": 40.0},
        br.SensitivityError, r"stable on all of \(0, 40\] m/s \(V_cr = inf\)"),
    row(SENS, "delta0 = 0: V_cr = inf", br.sensitivities, (br.BogieParams(delta0=0.0),), None,
        br.SensitivityError, r"V_cr = inf"),
    row(SENS, "det K < 0: V_cr = 0", br.sensitivities, (BIG_K_SET,), None,
        br.SensitivityError, r"unstable at arbitrarily low speed \(V_cr = 0\)"),
    row(SENS, "two modes cross together at V_cr", br.sensitivities,
        (br.BogieParams(m_f=DOUBLE_CROSSING_M_F),), None, br.SensitivityError,
        r"two modes cross together at V_cr = 70\.9677\d* m/s \(4\.89\d* Hz and 6\.62\d* Hz\)"),
    row(SENS, "kalker with r0 = rail_head_radius (circular contact)", br.sensitivities,
        (br.BogieParams(r0=0.3),), {"contact": "kalker"}, ValueError,
        r"r0 = 0\.3 = rail_head_radius is invalid: it must be different from rail_head_radius"),
    row(SENS, "a zero eigenvalue triple at every speed", br.sensitivities,
        (JORDAN_SET,), None, br.ConvergenceError,
        r"regular shift of the Hopf pencil on \(0, 300\] m/s \(the pencil is singular at every"),
    row("bogie_rs.Sensitivities.__getitem__", "unknown name", SENS_DEFAULT.__getitem__,
        ("kx",), None, KeyError, r"'kx' is not a parameter name; the names are m_f, m_r"),
    row("bogie_rs.Sensitivities.table", "n = 0", SENS_DEFAULT.table, (0,), None, ValueError,
        r"n = 0 is invalid: it must be an integer >= 1 \(rows\)"),
    # -- time response ------------------------------------------------------------------
    row(SIMN, "V = 0", br.simulate, (P, 0.0, 1.0, 0.01), None, ValueError,
        r"V = 0\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row(SIMN, "t_end < 0", br.simulate, (P, 10.0, -1.0, 0.01), None, ValueError,
        r"t_end = -1\.0 is invalid: it must be >= 0 \(s\)"),
    row(SIMN, "t_end = nan", br.simulate, (P, 10.0, math.nan, 0.01), None, ValueError,
        r"t_end = nan is invalid: it must be finite \(s\)"),
    row(SIMN, "dt = 0", br.simulate, (P, 10.0, 1.0, 0.0), None, ValueError,
        r"dt = 0\.0 is invalid: it must be finite and > 0 \(s\)"),
    row(SIMN, "output too large for memory", br.simulate, (P, 10.0, 1e6, 1e-6), None, ValueError,
        r"t_end / dt = 1000000\.0 / 1e-06 gives 1000000001001 samples, .* GiB; the limit is"),
    row(SIMN, "unknown method", br.simulate, (P, 10.0, 1.0, 0.01), {"method": "euler"},
        ValueError, r"method = 'euler' is invalid: it must be one of 'rk4', 'dopri5', 'analytic'"),
    row(SIMN, "analytic with kalker", br.simulate, (P, 10.0, 1.0, 0.01),
        {"method": "analytic", "contact": "kalker"}, ValueError,
        r'method = "analytic" is invalid with contact = "kalker".*use "rk4" or "dopri5"'),
    row(SIMN, "unknown contact", br.simulate, (P, 10.0, 1.0, 0.01), {"contact": "x"},
        ValueError, CONTACT),
    row(SIMN, "rtol = 0", br.simulate, (P, 10.0, 1.0, 0.01), {"method": "dopri5", "rtol": 0.0},
        ValueError, r"rtol = 0\.0 is invalid: it must be finite and > 0"),
    row(SIMN, "atol < 0", br.simulate, (P, 10.0, 1.0, 0.01), {"atol": -1.0}, ValueError,
        r"atol = -1\.0 is invalid: it must be finite and > 0"),
    row(SIMN, "max_steps = 0", br.simulate, (P, 10.0, 1.0, 0.01), {"max_steps": 0}, ValueError,
        r"max_steps = 0 is invalid: it must be an integer >= 1"),
    row(SIMN, "max_steps not an int", br.simulate, (P, 10.0, 1.0, 0.01), {"max_steps": 1.5},
        ValueError, r"max_steps = 1\.5 is invalid: it must be an integer >= 1"),
    row(SIMN, "x0 wrong shape", br.simulate, (P, 10.0, 1.0, 0.01), {"x0": [0.0] * 4},
        ValueError, r"x0 must have shape \(8,\) .*got shape \(4,\)"),
    row(SIMN, "x0 not finite", br.simulate, (P, 10.0, 1.0, 0.01),
        {"x0": [math.nan] + [0.0] * 7}, ValueError,
        r"x0 = \[nan, 0\.0.*\] is invalid: all entries must be finite"),
    row(SIMN, "x0 complex", br.simulate, (P, 10.0, 1.0, 0.01), {"x0": np.zeros(8, complex)},
        TypeError, r"x0 must be real \(m, rad, m/s, rad/s\), got a complex array"),
    row(SIMN, "x0 strings", br.simulate, (P, 10.0, 1.0, 0.01), {"x0": ["a"] * 8}, TypeError,
        r"x0.*'a'"),
    row(SIMN, "dopri5 hits max_steps", br.simulate, (P, 10.0, 1.0, 0.01),
        {"method": "dopri5", "max_steps": 1}, br.ConvergenceError,
        r"max_steps.*1"),
    row(SIMN, "linear response blows up", br.simulate, (P, 200.0, 100.0, 0.01), None,
        br.NonFiniteError, r"non-finite value in the state at t = .* s .*the response blew up"),
    row(SIMN, "kalker: yaw beyond pi/4", br.simulate, (P, 10.0, 1.0, 0.001),
        {"contact": "kalker", "x0": [0.0, 0.0, 0.9, 0, 0, 0, 0, 0]}, br.NonFiniteError,
        r"wheelset yaw 0\.9 rad is beyond pi/4"),
    row(SIMN, "kalker: rolling radius <= 0", br.simulate, (P, 10.0, 1.0, 0.001),
        {"contact": "kalker", "x0": [10.0, 0, 0, 0, 0, 0, 0, 0]}, br.NonFiniteError,
        r"rolling radius of wheel 1 \(-1\.05 m\): the lateral displacement exceeds"),
    row(SIMN, "friction = 0", br.simulate, ({"friction": 0.0}, 10.0, 1.0, 0.01), None,
        ValueError, r"parameter friction = 0\.0 is invalid: it must be finite and > 0 \(-"),
    row(SIMN, "friction = nan", br.simulate, ({"friction": math.nan}, 10.0, 1.0, 0.01), None,
        ValueError, r"parameter friction = NaN is invalid: it must be finite and > 0"),
    row(SIMN, "flange_clearance < 0", br.simulate, ({"flange_clearance": -1e-3}, 10.0, 1.0, 0.01),
        None, ValueError,
        r"parameter flange_clearance = -0\.001 is invalid: it must be finite and >= 0 \(m"),
    row(SIMN, "flange_stiffness < 0", br.simulate, ({"flange_stiffness": -1.0}, 10.0, 1.0, 0.01),
        None, ValueError,
        r"parameter flange_stiffness = -1\.0 is invalid: it must be finite and >= 0 \(N/m"),
    row(SIMN, "unknown creep law", br.simulate, (P, 10.0, 1.0, 0.01), {"creep_law": "x"},
        ValueError, r"creep_law = 'x' is invalid: it must be one of 'linear', 'she', 'polach'"),
    row(SIMN, "unknown creepage", br.simulate, (P, 10.0, 1.0, 0.01), {"creepage": "x"},
        ValueError, r"creepage = 'x' is invalid: it must be one of 'paper', 'classical'"),
    row(SIMN, "ramp rate = 0", br.simulate, (P, (60.0, 50.0, 0.0), 1.0, 0.01), None, ValueError,
        r"rate = 0\.0 is invalid: the ramp V = \(v_start, v_end, rate\) needs a rate != 0"),
    row(SIMN, "ramp rate away from v_end", br.simulate, (P, (60.0, 50.0, 1.0), 1.0, 0.01), None,
        ValueError,
        r"rate = 1\.0 is invalid: from v_start = 60\.0 to v_end = 50\.0 m/s it must be < 0"),
    row(SIMN, "ramp v_end = 0", br.simulate, (P, (60.0, 0.0, -1.0), 1.0, 0.01), None, ValueError,
        r"v_end = 0\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row(SIMN, "ramp not 3 numbers", br.simulate, (P, (60.0, 50.0), 1.0, 0.01), None, ValueError,
        r"V = \(60\.0, 50\.0\) is invalid: a ramp is a tuple \(v_start, v_end, rate\)"),
    row(SIMN, "speed array of the wrong length", br.simulate, (P, [10.0] * 100, 1.0, 0.01), None,
        ValueError, r"V has 100 speeds, but the grid .* has n = 101 points"),
    row(SIMN, "speed array with a speed <= 0", br.simulate, (P, [10.0] * 100 + [0.0], 1.0, 0.01),
        None, ValueError, r"V\[100\] = 0\.0 is invalid: speeds must be finite and > 0 \(m/s\)"),
    # -- nonlinear hunting -----------------------------------------------------------------
    row(PO, "linear forces without a flange", br.periodic_orbit, (P, 70.0),
        {"creep_law": "linear"}, ValueError,
        r"creep_law = 'linear' with flange_stiffness = 0 has no bounded hunting"),
    row(PO, "guess of the wrong shape", br.periodic_orbit, (FLANGED, 65.0, [1e-3] * 7, 0.17),
        None, ValueError, r"guess has shape \(7,\): it must be 8 values"),
    row(PO, "period <= 0", br.periodic_orbit, (FLANGED, 65.0, [1e-3] * 8, -1.0), None,
        ValueError, r"period = -1\.0 is invalid: it must be finite and > 0 \(s\)"),
    row(PO, "steps not a multiple of segments", br.periodic_orbit, (FLANGED, 65.0),
        {"steps": 250, "segments": 4}, ValueError,
        r"steps = 250 is invalid: it must be a multiple of segments = 4"),
    row(PO, "no hunting at the speed", br.periodic_orbit, (FLANGED, 40.0), None, ValueError,
        r"no hunting motion at V = 40\.0 m/s"),
    row(BD, "empty speed range", br.bifurcation_diagram, (FLANGED, (60.0, 50.0)), None,
        ValueError, r"v_range = \(60\.0, 50\.0\) is invalid: it must be an interval"),
    row(BD, "speed range from 0", br.bifurcation_diagram, (FLANGED, (0.0, 50.0)), None,
        ValueError, r"v_range\[0\] = 0\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row(BD, "linear forces without a flange", br.bifurcation_diagram, (P, (40.0, 80.0)),
        {"creep_law": "linear"}, ValueError, r"has no bounded hunting"),
    row(NL, "unknown method", br.nonlinear_critical_speed, (FLANGED,), {"method": "guess"},
        ValueError, r"method = 'guess' is invalid: it must be one of 'continuation', "
        r"'ramp', 'sweep'"),
    row(SIMN, "flange_width < 0", br.simulate, (P, 10.0, 1.0, 0.01), {"flange_width": -1e-3},
        ValueError, r"flange_width = -0\.001 is invalid: it must be finite and >= 0 \(m"),
    row(SIMN, "analytic with a creep law", br.simulate, (P, 10.0, 1.0, 0.01),
        {"method": "analytic", "creep_law": "she"}, ValueError,
        r'method = "analytic" is invalid with creep_law = "she": .*use "rk4" or "dopri5"'),
    row(SIMN, "analytic with a flange", br.simulate,
        ({"flange_stiffness": 1.46e7}, 10.0, 1.0, 0.01), {"method": "analytic"}, ValueError,
        r'method = "analytic" is invalid with flange_stiffness = 14600000\.0 \(a flange\)'),
    row(SIMN, "analytic with a ramp", br.simulate, (P, (10.0, 20.0, 1.0), 1.0, 0.01),
        {"method": "analytic"}, ValueError,
        r'method = "analytic" is invalid with a speed that varies'),
    row("bogie_rs.Simulation.__getitem__", "unknown state", SIM.__getitem__, ("foo",), None,
        KeyError, r"unknown state 'foo'; known: y_f, y_r"),
    row("bogie_rs.Simulation.save", "unknown suffix", SIM.save, (f"{TMP}/x.txt",), None,
        ValueError, r"unknown file type '\.txt': use \.csv or \.npz"),
    *_load_rows("Simulation", "s", SIM_WHAT, r"\.csv or \.npz", SIM, MAP, "StabilityMap"),
    row(SIML, "V not a number (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, V="fast")), None, ValueError,
        rf"s\.npz: not {SIM_WHAT}: 'V' is not a number"),
    row(SIML, "y not 2-D (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, y=SIM.y.ravel())), None, ValueError,
        rf"s\.npz: not {SIM_WHAT}: 'y' must be a 2-D array of numbers, got shape \(48,\)"),
    row(SIML, "y not 8 states (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, y=SIM.y.T[:, :7])), None, ValueError,
        rf"s\.npz: not {SIM_WHAT}: y has shape \(6, 7\), expected \(6, 8\)"),
    row(SIML, "stats not 3 or 4 integers (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, stats=[1.0, 2.0])), None, ValueError,
        rf"s\.npz: not {SIM_WHAT}: 'stats' must be 3 or 4 integers"),
    row(SIML, "unknown creep law (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, creep_law="x")), None, ValueError,
        r"s\.npz: invalid metadata: creep_law = 'x' is invalid: it must be one of"),
    row(SIML, "status not 0 or -1 (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, status=np.int64(2))), None, ValueError,
        r"s\.npz: invalid metadata: status = 2 is invalid: it must be 0 or -1"),
    row(SIML, "speed of the wrong length (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, speed=np.full(5, 10.0))), None,
        ValueError, rf"s\.npz: not {SIM_WHAT}: speed has shape \(5,\), expected \(6,\)"),
    row(SIML, "a speed <= 0 (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, speed=np.zeros(6))), None, ValueError,
        r"s\.npz: invalid metadata: speed\[0\] = 0\.0 is invalid: speeds must be finite"),
    row(SIML, "V = 0 (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, V=0.0)), None, ValueError,
        r"s\.npz: invalid metadata: V = 0\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row(SIML, "unknown method (.npz)", _load_file,
        (br.Simulation.load, TMP, "s.npz", _npz_of(SIM, method="euler")), None, ValueError,
        r"s\.npz: invalid metadata: method = 'euler' is invalid: it must be one of 'rk4', "
        r"'dopri5', 'analytic'"),
    row(SIML, "metadata field missing (.csv)", _load_file,
        (br.Simulation.load, TMP, "s.csv", _csv_of(SIM, _footer("; method=rk4", ""))), None,
        ValueError, rf"s\.csv: not {SIM_WHAT}: the metadata line has no 'method'"),
    row(SIML, "V not a number (.csv)", _load_file,
        (br.Simulation.load, TMP, "s.csv", _csv_of(SIM, _footer("V_m_s=10.0", "V_m_s=fast"))),
        None, ValueError, r"s\.csv: V_m_s = 'fast' in the metadata is not a number"),
    row(SIML, "stats malformed (.csv)", _load_file,
        (br.Simulation.load, TMP, "s.csv", _csv_of(SIM, _footer("; params=",
                                                                 "; stats=1:2; params="))),
        None, ValueError, r"s\.csv: stats = '1:2' in the metadata: 3 or 4 counts expected"),
    row(SIML, "header not the state names (.csv)", _load_file,
        (br.Simulation.load, TMP, "s.csv", _csv_of(SIM, _line(0, "t,a,b,c,d,e,f,g,h"))), None,
        ValueError, rf"s\.csv: not {SIM_WHAT}: header 't,a,b,c,d,e,f,g,h', expected "
        r"'t,y_f,y_r,psi_f,psi_r,dy_f,dy_r,dpsi_f,dpsi_r,V'"),
    row(SIML, "11 columns (.csv)", _load_file,
        (br.Simulation.load, TMP, "s.csv", _csv_of(SIM, _extra_column)), None, ValueError,
        rf"s\.csv: not {SIM_WHAT}: 11 columns, expected 10"),
    row("bogie_rs.compare_models", "params not a BogieParams", br.compare_models, (5, 10.0),
        None, TypeError, PARAMS_TYPE.format("int")),
    row("bogie_rs.compare_models", "V = 0", br.compare_models, (P, 0.0), None, ValueError,
        r"V = 0\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row("bogie_rs.compare_models", "method analytic", br.compare_models, (P, 10.0, 0.1, 0.01),
        {"method": "analytic"}, ValueError, r'method = "analytic" is invalid with contact'),
    row("bogie_rs.compare_models", "unknown hertz", br.compare_models, (P, 10.0, 0.1, 0.01),
        {"hertz": "x"}, ValueError, HERTZ),
    # -- contact ------------------------------------------------------------------------
    row("bogie_rs.contact_patch", "Q = 0", br.contact_patch, (0.0, 0.45, 0.3), None,
        ValueError, r"Q = 0\.0 is invalid: it must be finite and > 0 \(N\)"),
    row("bogie_rs.contact_patch", "Q a string", br.contact_patch, ("1", 0.45, 0.3), None,
        TypeError, r"Q must be a real number \(N\), got '1'"),
    row("bogie_rs.contact_patch", "wheel_radius = 0", br.contact_patch, (1e5, 0.0, 0.3), None,
        ValueError, r"wheel_radius = 0\.0 is invalid: it must be finite and > 0 \(m\)"),
    row("bogie_rs.contact_patch", "rail_head_radius < 0", br.contact_patch, (1e5, 0.45, -0.3),
        None, ValueError, r"rail_head_radius = -0\.3 is invalid: it must be finite and > 0"),
    row("bogie_rs.contact_patch", "E = 0", br.contact_patch, (1e5, 0.45, 0.3), {"E": 0.0},
        ValueError, r"E = 0\.0 is invalid: it must be finite and > 0 \(Pa\)"),
    row("bogie_rs.contact_patch", "nu = 0.5", br.contact_patch, (1e5, 0.45, 0.3),
        {"E": 2e11, "nu": 0.5}, ValueError, r"nu = 0\.5 is invalid: it must be in \[0, 0\.5\)"),
    row("bogie_rs.contact_patch", "nu < 0", br.contact_patch, (1e5, 0.45, 0.3),
        {"E": 2e11, "nu": -0.1}, ValueError, r"nu = -0\.1 is invalid: it must be in \[0, 0\.5\)"),
    row("bogie_rs.contact_patch", "yaw beyond pi/4", br.contact_patch, (1e5, 0.45, 0.3),
        {"yaw": 1.0}, ValueError, r"yaw = 1\.0 is invalid: it must satisfy \|yaw\| < pi/4 rad"),
    row("bogie_rs.contact_patch", "unknown hertz", br.contact_patch, (1e5, 0.45, 0.3),
        {"hertz": "x"}, ValueError, HERTZ),
    row(FF, "negative stiffness", br.flange_force, (0.01, -1.0, 9.1e-3), None, ValueError,
        r"stiffness = -1\.0 is invalid: it must be finite and >= 0 \(N/m\)"),
    row(FF, "negative clearance", br.flange_force, (0.01, 1.46e7, -1e-3), None, ValueError,
        r"clearance = -0\.001 is invalid: it must be finite and >= 0 \(m\)"),
    row(FF, "negative width", br.flange_force, (0.01, 1.46e7, 9.1e-3), {"width": -1e-3},
        ValueError, r"width = -0\.001 is invalid: it must be finite and >= 0 \(m\)"),
    row(FF, "width = nan", br.flange_force, (0.01, 1.46e7, 9.1e-3), {"width": math.nan},
        ValueError, r"width = nan is invalid: it must be finite and >= 0 \(m\)"),
    row(FF, "y not finite", br.flange_force, ([0.0, math.inf], 1.46e7, 9.1e-3), None,
        ValueError, r"y\[1\] = inf is invalid: displacements must be finite \(m\)"),
    row(FF, "stiffness a string", br.flange_force, (0.01, "1", 9.1e-3), None, TypeError,
        r"stiffness must be a real number \(N/m\), got '1'"),
    row("bogie_rs.hertz_coefficients", "theta = 0", br.hertz_coefficients, (0.0,), None,
        ValueError, r"theta = 0 is invalid: it must be in \(0, pi/2\] rad"),
    row("bogie_rs.hertz_coefficients", "theta > pi/2", br.hertz_coefficients, (2.0,), None,
        ValueError, r"theta = 2 is invalid: it must be in \(0, pi/2\] rad"),
    row("bogie_rs.hertz_coefficients", "theta > pi/2 (shabana)", br.hertz_coefficients,
        (2.0,), {"hertz": "shabana"}, ValueError,
        r"theta = 2 is invalid: it must be in \(0, pi/2\]"),
    row("bogie_rs.hertz_coefficients", "theta = nan", br.hertz_coefficients, (math.nan,), None,
        ValueError, r"theta = nan is invalid: it must be finite \(rad\)"),
    row("bogie_rs.hertz_coefficients", "unknown hertz", br.hertz_coefficients, (1.0,),
        {"hertz": "x"}, ValueError, HERTZ),
    row(KC, "a_over_b = 0", br.kalker_coefficients, (0.0, 0.3), None, ValueError,
        r"a_over_b = 0\.0 is invalid: it must be finite and > 0"),
    row(KC, "an a_over_b < 0 in an array", br.kalker_coefficients, ([1.0, -1.0], 0.3), None,
        ValueError, r"a_over_b.*-1\.0.*> 0"),
    row(KC, "complex a_over_b array", br.kalker_coefficients, (np.array([1 + 1j]), 0.3), None,
        TypeError, r"a_over_b must be real, got a complex array"),
    row(KC, "nu > 0.5", br.kalker_coefficients, (1.0, 0.6), None, ValueError,
        r"nu = 0\.6 is invalid: it must be finite and in \[0, 0\.5\]"),
    row(KC, "nu < 0", br.kalker_coefficients, (1.0, -1.0), None, ValueError,
        r"nu = -1 is invalid: it must be finite and in \[0, 0\.5\]"),
    row(KC, "nu = nan", br.kalker_coefficients, (1.0, math.nan), None, ValueError,
        r"nu = nan is invalid: it must be finite"),
    row("bogie_rs.linearised_creep", "params not a BogieParams", br.linearised_creep, (1,),
        None, TypeError, PARAMS_TYPE.format("int")),
    row("bogie_rs.linearised_creep", "unknown hertz", br.linearised_creep, (P,), {"hertz": "x"},
        ValueError, HERTZ),
    row("bogie_rs.mu_from_contact", "params not a BogieParams", br.mu_from_contact, ([],),
        None, TypeError, PARAMS_TYPE.format("list")),
    row("bogie_rs.mu_from_contact", "unknown hertz", br.mu_from_contact, (P,), {"hertz": "x"},
        ValueError, HERTZ),
    # -- maps ---------------------------------------------------------------------------
    row(GRID, "params not a BogieParams", br.critical_speed_grid, (None, {"k_x": [1.0]}), None,
        TypeError, PARAMS_TYPE.format("NoneType")),
    row(GRID, "no axes", br.critical_speed_grid, (P, {}), None, ValueError,
        r"axes must name at least one parameter"),
    row(GRID, "unknown axis name", br.critical_speed_grid, (P, {"kx": [1.0]}), None, ValueError,
        r"unknown parameter name 'kx' for values; known: m_f"),
    row(GRID, "empty axis", br.critical_speed_grid, (P, {"k_x": []}), None, ValueError,
        r"values for k_x must be a non-empty 1-D array, got shape \(0,\)"),
    row(GRID, "2-D axis", br.critical_speed_grid, (P, {"k_x": [[1.0]]}), None, ValueError,
        r"values for k_x must be a non-empty 1-D array, got shape \(1, 1\)"),
    row(GRID, "axis of strings", br.critical_speed_grid, (P, {"k_x": ["a"]}), None, TypeError,
        r"values for k_x must be real numbers \(N/m\).*'a'"),
    row(GRID, "axis value nan", br.critical_speed_grid, (P, {"k_x": [math.nan]}), None,
        ValueError, r"values\[0\] = .*nan.* for k_x is not finite"),
    row(GRID, "axis value out of range", br.critical_speed_grid, (P, {"k_x": [-1.0]}), None,
        ValueError, KX_RANGE),
    row(GRID, "v_max = 0", br.critical_speed_grid, (P, {"k_x": [1.0]}), {"v_max": 0.0},
        ValueError, VMAX.format(r"0\.0")),
    row(GRID, "unknown contact", br.critical_speed_grid, (P, {"k_x": [1.0]}), {"contact": "x"},
        ValueError, CONTACT),
    row(GRID, "too large for memory", br.critical_speed_grid,
        (P, {"k_x": BIG_AXIS, "k_y": BIG_AXIS}), None, ValueError,
        r"the grid has 1000000000000 points, " + TOO_BIG.format(r"7\.45e\+03")),
    row(GRID, "client not a dask Client", br.critical_speed_grid, (P, {"k_x": [1.0]}),
        {"client": 3}, TypeError, r"client must be a dask\.distributed\.Client, got int"),
    row("bogie_rs.critical_speeds", "a set not a BogieParams", br.critical_speeds, ([P, 3],),
        None, TypeError, PARAMS_TYPE.format("int")),
    row("bogie_rs.critical_speeds", "v_max < 0", br.critical_speeds, ([P],), {"v_max": -1.0},
        ValueError, VMAX.format(r"-1\.0")),
    row("bogie_rs.critical_speeds", "unknown hertz", br.critical_speeds, ([P],), {"hertz": "x"},
        ValueError, HERTZ),
    row("bogie_rs.critical_speeds", "too large for memory", br.critical_speeds,
        (range(10**11),), None, ValueError,
        r"the list of sets has 100000000000 points, " + TOO_BIG.format(r"1\.94e\+04")),
    row("bogie_rs.critical_speeds", "client not a dask Client", br.critical_speeds, ([P],),
        {"client": "x"}, TypeError, r"client must be a dask\.distributed\.Client, got str"),
    row(SMAP, "same parameter twice", br.stability_map, (P, "k_x", [1.0], "k_x", [2.0]), None,
        ValueError, r"x_name and y_name must differ, got 'k_x' twice"),
    row(SMAP, "unknown name", br.stability_map, (P, "kx", [1.0], "k_y", [2.0]), None,
        ValueError, r"unknown parameter name 'kx' for x_values; known: m_f"),
    row(SMAP, "empty values", br.stability_map, (P, "k_x", [], "k_y", [2.0]), None, ValueError,
        r"x_values for k_x must be a non-empty 1-D array, got shape \(0,\)"),
    row(SMAP, "value nan", br.stability_map, (P, "k_x", [1.0], "k_y", [math.nan]), None,
        ValueError, r"y_values\[0\] = .*nan.* for k_y is not finite"),
    row(SMAP, "value out of range", br.stability_map, (P, "k_x", [-1.0], "k_y", [1.0]), None,
        ValueError, KX_RANGE),
    row(SMAP, "too large for memory", br.stability_map, (P, "k_x", BIG_AXIS, "k_y", BIG_AXIS),
        None, ValueError, r"the grid has 1000000000000 points, " + TOO_BIG.format(r"7\.45e\+03")),
    row(SMAP, "v_max = 0", br.stability_map, (P, "k_x", [1.0], "k_y", [1.0]), {"v_max": 0.0},
        ValueError, VMAX.format(r"0\.0")),
    row("bogie_rs.StabilityMap.save", "unknown suffix", MAP.save, (f"{TMP}/m.txt",), None,
        ValueError, r"unknown map file type '\.txt': use \.npz or \.csv"),
    *_load_rows("StabilityMap", "m", MAP_WHAT, r"\.npz or \.csv", MAP, SIM, "Simulation"),
    row(SML, "x_name not a string (.npz)", _load_file,
        (br.StabilityMap.load, TMP, "m.npz", _npz_of(MAP, x_name=1.0)), None, ValueError,
        rf"m\.npz: not {MAP_WHAT}: 'x_name' is not a string"),
    row(SML, "vcr not 2-D (.npz)", _load_file,
        (br.StabilityMap.load, TMP, "m.npz", _npz_of(MAP, vcr=MAP.vcr.ravel())), None,
        ValueError, rf"m\.npz: not {MAP_WHAT}: 'vcr' must be a 2-D array of numbers, got "
        r"shape \(4,\) of float64"),
    row(SML, "vcr shape not that of the axes (.npz)", _load_file,
        (br.StabilityMap.load, TMP, "m.npz", _npz_of(MAP, vcr=np.ones((3, 2)))), None,
        ValueError, rf"m\.npz: not {MAP_WHAT}: vcr has shape \(3, 2\), expected \(2, 2\) from "
        r"the axes"),
    row(SML, "unknown creepage (.npz)", _load_file,
        (br.StabilityMap.load, TMP, "m.npz", _npz_of(MAP, creepage="x")), None, ValueError,
        r"m\.npz: invalid metadata: " + CREEPAGE),
    row(SML, "k_s missing (.npz)", _load_file,
        (br.StabilityMap.load, TMP, "m.npz", _npz_of(MAP, k_s=None)), None, ValueError,
        rf"m\.npz: not {MAP_WHAT}: missing 'k_s' \(it holds contact, creep_law, creepage, "
        r"format, format_version, hertz, k_a, param_names, params, v_max, vcr, x, x_name, y, "
        r"y_name\)$"),
    row(SML, "v_max = 0 (.npz)", _load_file,
        (br.StabilityMap.load, TMP, "m.npz", _npz_of(MAP, v_max=0.0)), None, ValueError,
        r"m\.npz: invalid metadata: " + VMAX.format(r"0\.0")),
    row(SML, "metadata field missing (.csv)", _load_file,
        (br.StabilityMap.load, TMP, "m.csv", _csv_of(MAP, _footer("; nx=2", ""))), None,
        ValueError, rf"m\.csv: not {MAP_WHAT}: the metadata line has no 'nx'"),
    row(SML, "nx not a count (.csv)", _load_file,
        (br.StabilityMap.load, TMP, "m.csv", _csv_of(MAP, _footer("nx=2", "nx=two"))), None,
        ValueError, r"m\.csv: nx = 'two' in the metadata is not a count"),
    row(SML, "nx = 0 (.csv)", _load_file,
        (br.StabilityMap.load, TMP, "m.csv", _csv_of(MAP, _footer("nx=2", "nx=0"))), None,
        ValueError, rf"m\.csv: not {MAP_WHAT}: nx = 0, ny = 2 in the metadata \(>= 1\)"),
    row(SML, "v_max not a number (.csv)", _load_file,
        (br.StabilityMap.load, TMP, "m.csv", _csv_of(MAP, _footer("v_max_m_s=300.0",
                                                                  "v_max_m_s=fast"))),
        None, ValueError, r"m\.csv: v_max_m_s = 'fast' in the metadata is not a number"),
    row(SML, "header not the metadata's axes (.csv)", _load_file,
        (br.StabilityMap.load, TMP, "m.csv", _csv_of(MAP, _line(0, "k_y,k_x,vcr_m_s"))), None,
        ValueError, rf"m\.csv: not {MAP_WHAT}: the header 'k_y,k_x,vcr_m_s' does not match "
        r"the metadata \(k_x,k_y,vcr_m_s expected\)"),
    row(SML, "4 columns (.csv)", _load_file,
        (br.StabilityMap.load, TMP, "m.csv", _csv_of(MAP, _extra_column)), None, ValueError,
        rf"m\.csv: not {MAP_WHAT}: 4 columns, expected 3"),
    row(SML, "a row missing (.csv)", _load_file,
        (br.StabilityMap.load, TMP, "m.csv",
         _csv_of(MAP, lambda lines: [*lines[:2], *lines[3:]])), None, ValueError,
        rf"m\.csv: not {MAP_WHAT}: 3 rows, expected nx \* ny = 2 \* 2"),
    row(SML, "rows not an x-major grid (.csv)", _load_file,
        (br.StabilityMap.load, TMP, "m.csv",
         _csv_of(MAP, lambda lines: [lines[0], lines[2], lines[1], *lines[3:]])), None,
        ValueError, rf"m\.csv: not {MAP_WHAT}: the rows are not an x-major grid of x and y"),
    # -- plotting -----------------------------------------------------------------------
    row(PTH, "sims not Simulations", br.plot_time_history, (3,), None, TypeError,
        r"sims must be a Simulation or a non-empty sequence of Simulations"),
    row(PTH, "no sims", br.plot_time_history, ([],), None, TypeError,
        r"sims must be a Simulation or a non-empty sequence of Simulations"),
    row(PTH, "coordinate not a name", br.plot_time_history, (SIM,), {"coordinate": ("y_f",)},
        ValueError, r"unknown coordinate \('y_f',\); known: y_f"),
    row(PTH, "unknown coordinate", br.plot_time_history, (SIM,), {"coordinate": "foo"},
        ValueError, r"unknown coordinate 'foo'; known: y_f"),
    row(PTH, "labels of wrong length", br.plot_time_history, (SIM,), {"labels": ["a", "b"]},
        ValueError, r"labels has 2 entries for 1 simulations"),
    row(PTH, "styles of wrong length", br.plot_time_history, (SIM,), {"styles": [{}, {}]},
        ValueError, r"styles has 2 entries for 1 simulations"),
    row("bogie_rs.track_modes", "speed = 0", br.track_modes, (P, [0.0, 1.0]), None, ValueError,
        r"speeds\[0\] = 0\.0 is invalid: speeds must be finite and > 0 \(m/s\)"),
    row("bogie_rs.track_modes", "2-D speeds", br.track_modes, (P, [[1.0]]), None, ValueError,
        r"speeds must be a scalar or a 1-D array of speeds, got shape \(1, 1\)"),
    row("bogie_rs.track_modes", "params not a BogieParams", br.track_modes, (1, [1.0]), None,
        TypeError, PARAMS_TYPE.format("int")),
    row("bogie_rs.track_modes", "unknown contact", br.track_modes, (P, [1.0]),
        {"contact": "x"}, ValueError, CONTACT),
    row(PEIG, "unknown kind", br.plot_eigenvalues, (P, [1.0, 2.0]), {"kind": "x"}, ValueError,
        r"kind = 'x' is invalid: it must be one of 'real', 'frequency', 'damping'$"),
    row(PEIG, "kind 'all' (one kind per Axes)", br.plot_eigenvalues, (P, [1.0, 2.0]),
        {"kind": "all"}, ValueError,
        r"kind = 'all' is invalid: it must be one of 'real', 'frequency', 'damping'$"),
    row(PEIG, "unknown yscale", br.plot_eigenvalues, (P, [1.0, 2.0]), {"yscale": "log"},
        ValueError, r"yscale = 'log' is invalid: it must be one of 'auto', 'linear', 'symlog'"),
    row(PEIG, "speed < 0", br.plot_eigenvalues, (P, [-1.0]), None, ValueError,
        r"speeds\[0\] = -1\.0 is invalid: speeds must be finite and > 0 \(m/s\)"),
    row(PEIG, "params not a BogieParams", br.plot_eigenvalues, ("x", [1.0]), None, TypeError,
        PARAMS_TYPE.format("str")),
    row("bogie_rs.plot_mode_shape", "mode not a CriticalMode", br.plot_mode_shape, (1,), None,
        TypeError, r"mode must be a CriticalMode, got int"),
    row("bogie_rs.plot_sensitivities", "sens not a Sensitivities", br.plot_sensitivities,
        ({"k_x": 1.0},), None, TypeError, r"sens must be a Sensitivities, got dict"),
    row("bogie_rs.plot_sensitivities", "n = 0", br.plot_sensitivities, (SENS_DEFAULT,),
        {"n": 0}, ValueError, r"n = 0 is invalid: it must be an integer >= 1"),
    row(PSM, "m not a StabilityMap", br.plot_stability_map, (1,), None, TypeError,
        r"m must be a StabilityMap, got int"),
    row(PSM, "unknown cmap", br.plot_stability_map, (MAP,), {"cmap": "nope"}, ValueError,
        r"'nope' is not a valid value for cmap"),
    row(PSM, "levels a string", br.plot_stability_map, (MAP,), {"levels": "x"}, TypeError,
        r"levels.*'x'"),
    # -- uncertainty --------------------------------------------------------------------
    row(MC, "n = 0", br.monte_carlo, (P, MC_KX, 0, 1), None, ValueError,
        r"n = 0 is invalid: it must be an integer in \[1, 100000000\]"),
    row(MC, "seed negative", br.monte_carlo, (P, MC_KX, 10, -1), None, TypeError,
        r"seed must be an integer >= 0, got -1"),
    row(MC, "no distributions", br.monte_carlo, (P, {}, 10, 1), None, ValueError,
        r"distributions must name at least one parameter"),
    row(MC, "unknown parameter", br.monte_carlo, (P, {"kx": ("normal", 1.0, 1.0)}, 10, 1),
        None, ValueError, UNKNOWN),
    row(MC, "unknown distribution", br.monte_carlo, (P, {"k_x": ("gauss", 1.0, 1.0)}, 10, 1),
        None, ValueError, r"distributions\['k_x'\]: unknown distribution 'gauss'; known:"),
    row(MC, "wrong number of arguments", br.monte_carlo, (P, {"k_x": ("uniform", 1.0)}, 10, 1),
        None, ValueError, r"'uniform' takes 2 numbers \(lo, hi\), got 1"),
    row(MC, "negative sd", br.monte_carlo, (P, {"k_x": ("normal", 1.0, -1.0)}, 10, 1), None,
        ValueError, r"distributions\['k_x'\] = \('normal', 1\.0, -1\.0\) is invalid: sd must"),
    row(MC, "sample outside the allowed range", br.monte_carlo,
        (P, {"k_x": ("normal", 1e5, 1e5)}, 100, 0), None, ValueError,
        r"distributions\['k_x'\] gave sample \d+ = -[\d.e+]+, outside the allowed values of "
        r"k_x \(finite and >= 0, N/m\)"),
    row(MC, "unknown out_of_domain", br.monte_carlo, (P, MC_KX, 10, 1), {"out_of_domain": "x"},
        ValueError, r"out_of_domain = 'x' is invalid: it must be one of 'raise', 'resample'"),
    row(MC, "v_max = 0", br.monte_carlo, (P, MC_KX, 10, 1), {"v_max": 0.0}, ValueError,
        VMAX.format(r"0\.0")),
    row(MC, "failing sample", br.monte_carlo,
        (JORDAN_SET, {"m_f": ("uniform", 1000.0, 2000.0)}, 2, 1), None, br.ConvergenceError,
        r"monte_carlo sample 0 \(m_f=1\d{3}\.\d+\): finding a regular shift .* singular at every"),
    row(MCQ, "q > 1", MC_RESULT.quantiles, (1.5,), None, ValueError,
        r"q = 1\.5 is invalid: quantile levels must be in \[0, 1\]"),
    row(MCQ, "q a string", MC_RESULT.quantiles, ("a",), None, TypeError,
        r"q must be a probability or an array of them, got 'a'"),
    row(MCP, "v above v_max", MC_RESULT.probability_below, (400.0,), None, ValueError,
        r"v = 400\.0 is invalid: it must be <= v_max = 300\.0 m/s"),
    row(MCP, "v = 0", MC_RESULT.probability_below, (0.0,), None, ValueError,
        r"v = 0\.0 is invalid: it must be finite and > 0 \(m/s\)"),
    row(MCP, "confidence = 1", MC_RESULT.probability_below, (50.0, 1.0), None, ValueError,
        r"confidence = 1\.0 is invalid: it must be in \(0, 1\)"),
    # -- optimisation -------------------------------------------------------------------
    row(OPT, "no bounds", br.optimise, (P, {}), None, ValueError,
        r"bounds must name at least one parameter"),
    row(OPT, "bounds not a mapping", br.optimise, (P, [("k_x", (1.0, 2.0))]), None, TypeError,
        r"bounds must be a mapping \{name: \(lo, hi\)\}, got list"),
    row(OPT, "unknown parameter", br.optimise, (P, {"kx": (1.0, 2.0)}), None, ValueError,
        r"unknown parameter name\(s\) 'kx' \(did you mean 'k_x'\?\) in optimise\(\) bounds"),
    row(OPT, "lo >= hi", br.optimise, (P, {"k_x": (2e6, 1e5)}), None, ValueError,
        r"bounds\['k_x'\] = \(2000000\.0, 100000\.0\) is invalid: lo must be < hi"),
    row(OPT, "bound outside the allowed range", br.optimise, (P, {"k_x": (-1.0, 1e6)}), None,
        ValueError, r"bounds\['k_x'\] lo = -1\.0 is invalid: k_x must be finite and >= 0 \(N/m\)"),
    row(OPT, "bound nan", br.optimise, (P, {"k_x": (1.0, math.nan)}), None, ValueError,
        r"bounds\['k_x'\] hi = nan is invalid: it must be finite \(N/m\)"),
    row(OPT, "bound not a pair", br.optimise, (P, {"k_x": (1.0,)}), None, TypeError,
        r"bounds\['k_x'\] must be a pair \(lo, hi\) in N/m, got \(1\.0,\)"),
    row(OPT, "log scale with lo = 0", br.optimise, (P, {"k_x": (0.0, 1e6)}), {"log_scale": True},
        ValueError, r"log_scale for k_x needs bounds > 0, got lo = 0\.0"),
    row(OPT, "log scale of an unbounded name", br.optimise, (P, {"k_x": (1.0, 1e6)}),
        {"log_scale": ["k_y"]}, ValueError, r"log_scale names \['k_y'\] that have no bounds"),
    row(OPT, "unknown target", br.optimise, (P, {"k_x": (1.0, 1e6)}), {"target": "x"},
        ValueError, r"target = 'x' is invalid: it must be one of 'critical_speed'"),
    row(OPT, "maxiter = 0", br.optimise, (P, {"k_x": (1.0, 1e6)}), {"maxiter": 0},
        ValueError, r"maxiter = 0 is invalid: it must be an integer >= 1"),
    row(OPT, "v_max = 0", br.optimise, (P, {"k_x": (1.0, 1e6)}), {"v_max": 0.0}, ValueError,
        VMAX.format(r"0\.0")),
    row(OPT, "params not a BogieParams", br.optimise, (1, {"k_x": (1.0, 1e6)}), None,
        TypeError, PARAMS_TYPE.format("int")),
    # -- paper --------------------------------------------------------------------------
    row(REPORT, "params not a BogieParams", paper.write_paper_report, (TMP, 1), None,
        TypeError, r"params must be a BogieParams, got int"),
    row(REPORT, "no formats", paper.write_paper_report, (TMP, P), {"formats": []}, ValueError,
        r"formats must name at least one image format"),
    row("bogie_rs.paper.measure_trends", "figure not 5-10", paper.measure_trends, (3, MAP),
        None, ValueError, r"figure 3 is not a stability map \(5-10\)"),
    # -- CLI ----------------------------------------------------------------------------
    row(CS, "--v-max 0", bogie_rs_cli, ("critical-speed", "--v-max", "0"), None, CliExit,
        r"exit 2: bogie-rs: error: v_max = 0\.0 is invalid: it must be finite and > 0"),
    row(CS, "--v-max not a number", bogie_rs_cli, ("critical-speed", "--v-max", "abc"), None,
        CliExit, r"exit 2: .*argument --v-max: invalid float value: 'abc'"),
    row(CS, "--set without =", bogie_rs_cli, ("critical-speed", "--set", "k_x"), None, CliExit,
        r"exit 2: bogie-rs: error: --set 'k_x': expected NAME=VALUE"),
    row(CS, "--set value not a number", bogie_rs_cli, ("critical-speed", "--set", "k_x=abc"),
        None, CliExit, r"exit 2: bogie-rs: error: --set 'k_x=abc': 'abc' is not a number"),
    row(CS, "--set out of range", bogie_rs_cli, ("critical-speed", "--set", "k_x=-1"), None,
        CliExit, r"exit 2: bogie-rs: error: " + KX_RANGE),
    row(CS, "--set unknown name", bogie_rs_cli, ("critical-speed", "--set", "kx=1"), None,
        CliExit, r"exit 2: bogie-rs: error: " + UNKNOWN),
    row(CS, "--params missing file", bogie_rs_cli,
        ("critical-speed", "--params", f"{TMP}/missing.toml"), None, CliExit,
        r"exit 2: bogie-rs: error: .*No such file or directory: '.*missing\.toml'"),
    row(CS, "--contact unknown", bogie_rs_cli, ("critical-speed", "--contact", "x"), None,
        CliExit, r"exit 2: bogie-rs: error: " + CONTACT),
    row(CS, "--hertz unknown", bogie_rs_cli, ("critical-speed", "--hertz", "x"), None, CliExit,
        r"exit 2: bogie-rs: error: " + HERTZ),
    row(CS, "--hertz without --contact kalker", bogie_rs_cli,
        ("critical-speed", "--hertz", "shabana"), None, CliExit,
        r"exit 2: bogie-rs: error: --hertz shabana: the Hertz coefficients belong to Kalker's"),
    row(CS, "--set of a speed", bogie_rs_cli, ("critical-speed", "--set", "V=50"), None,
        CliExit, r"exit 2: bogie-rs: error: unknown parameter name\(s\) 'V' in --set; known "
        r"parameters: m_f, .*; the speed is not a parameter of the bogie: this command "
        r"searches every speed up to --v-max V \(m/s\)"),
    row(CS, "--k-a without --creep-law polach", bogie_rs_cli, ("critical-speed", "--k-a", "0.5"),
        None, CliExit, r"exit 2: bogie-rs: error: --k-a 0\.5: Polach's reduction factors "
        r"belong to --creep-law polach; add --creep-law polach, or drop --k-a"),
    row(CS, "--creepage unknown", bogie_rs_cli, ("critical-speed", "--creepage", "x"), None,
        CliExit, r"exit 2: bogie-rs: error: --creepage x: " + CREEPAGE),
    row(CS, "--creep-law unknown", bogie_rs_cli, ("critical-speed", "--creep-law", "x"), None,
        CliExit, r"exit 2: bogie-rs: error: --creep-law x: " + CREEP_LAW),
    row(CS, "--k-s > --k-a", bogie_rs_cli,
        ("critical-speed", "--creep-law", "polach", "--k-a", "0.2", "--k-s", "0.3"), None,
        CliExit, r"exit 2: bogie-rs: error: --creep-law polach --k-a 0\.2 --k-s 0\.3: k_s = "
        r"0\.3 is invalid: it must be finite and in \(0, k_a\]"),
    row(CS, "numerical failure", bogie_rs_cli,
        ("critical-speed", *(a for k in JORDAN_ZEROS for a in ("--set", f"{k}=0"))), None,
        CliExit, r"exit 3: bogie-rs: numerical failure: finding a regular shift of the Hopf"),
    row(EI, "--speeds malformed", bogie_rs_cli, ("eigen", "--speeds", "1:2"), None, CliExit,
        r"exit 2: bogie-rs: error: --speeds '1:2': expected START:STOP:COUNT"),
    row(EI, "--speeds count 0", bogie_rs_cli, ("eigen", "--speeds", "1:2:0"), None, CliExit,
        r"exit 2: bogie-rs: error: --speeds '1:2:0': expected START:STOP:COUNT"),
    row(EI, "--speeds not numbers", bogie_rs_cli, ("eigen", "--speeds", "a"), None, CliExit,
        r"exit 2: bogie-rs: error: --speeds 'a': expected START:STOP:COUNT"),
    row(EI, "--speeds starting with '-'", bogie_rs_cli, ("eigen", "--speeds", "-1,2"), None,
        CliExit, r"exit 2: .*argument --speeds: expected one argument"),
    row(EI, "--speeds 0", bogie_rs_cli, ("eigen", "--speeds", "0"), None, CliExit,
        r"exit 2: .*--speeds.*0\.0.*> 0"),
    row(MP, "--x malformed", bogie_rs_cli, ("map", "--x", "k_x:1:2", "--y", "k_y:1:2:2"), None,
        CliExit, r"exit 2: bogie-rs: error: --x 'k_x:1:2': expected NAME:START:STOP:COUNT"),
    row(MP, "--x unknown scale", bogie_rs_cli,
        ("map", "--x", "k_x:1:2:2:foo", "--y", "k_y:1:2:2"), None, CliExit,
        r"exit 2: bogie-rs: error: --x 'k_x:1:2:2:foo': expected NAME:START:STOP:COUNT\[:log\]"),
    row(MP, "--x log axis from 0", bogie_rs_cli,
        ("map", "--x", "k_x:0:2:2:log", "--y", "k_y:1:2:2"), None, CliExit,
        r"exit 2: bogie-rs: error: --x 'k_x:0:2:2:log': a log axis needs START and STOP > 0"),
    row(MP, "--x unknown name", bogie_rs_cli, ("map", "--x", "kx:1:2:2", "--y", "k_y:1:2:2"),
        None, CliExit, r"exit 2: bogie-rs: error: unknown parameter name\(s\) 'kx' \(did you "
        r"mean 'k_x'\?\) in --x; known parameters: m_f"),
    row(MP, "--x and --y the same", bogie_rs_cli,
        ("map", "--x", "k_x:1:2:2", "--y", "k_x:1:2:2"), None, CliExit,
        r"exit 2: bogie-rs: error: x_name and y_name must differ, got 'k_x' twice"),
    row(MP, "--x value out of range", bogie_rs_cli,
        ("map", "--x", "k_x:-1:2:2", "--y", "k_y:1:2:2"), None, CliExit,
        r"exit 2: bogie-rs: error: " + KX_RANGE),
    row(MP, "--out unknown suffix", bogie_rs_cli,
        ("map", "--x", "k_x:1:2:2", "--y", "k_y:1:2:2", "--out", f"{TMP}/m.txt"), None,
        CliExit, r"exit 2: bogie-rs: error: --out '.*m\.txt': the file name must end in \.csv"),
    row(MP, "--v-max < 0", bogie_rs_cli,
        ("map", "--x", "k_x:1:2:2", "--y", "k_y:1:2:2", "--v-max", "-1"), None, CliExit,
        r"exit 2: bogie-rs: error: v_max = -1\.0 is invalid: it must be finite and > 0"),
    row(MP, "--x missing", bogie_rs_cli, ("map", "--y", "k_y:1:2:2"), None, CliExit,
        r"exit 2: .*the following arguments are required: --x"),
    row(SM, "--speed 0", bogie_rs_cli, ("simulate", "--speed", "0"), None, CliExit,
        r"exit 2: bogie-rs: error: --speed: V = 0\.0 is invalid: it must be finite and > 0"),
    row(SM, "--speed missing", bogie_rs_cli, ("simulate",), None, CliExit,
        r"exit 2: .*one of the arguments --speed --ramp is required"),
    row(SM, "--ramp with --speed", bogie_rs_cli,
        ("simulate", "--speed", "60", "--ramp", "60", "50", "-1"), None, CliExit,
        r"exit 2: .*argument --ramp: not allowed with argument --speed"),
    row(SM, "--ramp rate 0", bogie_rs_cli, ("simulate", "--ramp", "60", "50", "0"), None,
        CliExit, r"exit 2: bogie-rs: error: --ramp: rate = 0\.0 is invalid: the ramp V = "),
    row(SM, "--ramp rate away from V_END", bogie_rs_cli,
        ("simulate", "--ramp", "111.1", "27.8", "1.389"), None, CliExit,
        r"exit 2: bogie-rs: error: --ramp: rate = 1\.389 is invalid: from v_start = 111\.1 to "
        r"v_end = 27\.8 m/s it must be < 0"),
    row(SM, "--flange-width < 0", bogie_rs_cli,
        ("simulate", "--speed", "60", "--flange-width", "-0.001"), None, CliExit,
        r"exit 2: bogie-rs: error: --flange-width: flange_width = -0\.001 is invalid: it must "
        r"be finite and >= 0"),
    row(SM, "--method analytic with --contact kalker", bogie_rs_cli,
        ("simulate", "--speed", "60", "--method", "analytic", "--contact", "kalker"), None,
        CliExit, r"exit 2: bogie-rs: error: method = \"analytic\" is invalid with contact = "),
    row(SM, "--x0 not 8 numbers", bogie_rs_cli, ("simulate", "--speed", "60", "--x0", "1,2"),
        None, CliExit, r"exit 2: bogie-rs: error: x0 must have shape \(8,\)"),
    row(SM, "--rtol without --method dopri5", bogie_rs_cli,
        ("simulate", "--speed", "60", "--rtol", "1e-6"), None, CliExit,
        r"exit 2: bogie-rs: error: --rtol: the tolerances and the step cap belong to --method "
        r"dopri5"),
    row(SM, "--out unknown suffix", bogie_rs_cli,
        ("simulate", "--speed", "60", "--out", f"{TMP}/r.txt"), None, CliExit,
        r"exit 2: bogie-rs: error: --out '.*r\.txt': the file name must end in \.csv or \.npz"),
    row(SM, "response blew up", bogie_rs_cli,
        ("simulate", "--speed", "65", "--t-end", "20", "--dt", "1e-2", "--contact", "kalker"),
        None, CliExit, r"exit 3: bogie-rs: numerical failure: non-finite value in the contact "
        r"geometry: wheelset yaw .* rad is beyond pi/4"),
    row(PA, "--contact", bogie_rs_cli, ("params", "--contact", "kalker"), None, CliExit,
        r"exit 2: .*--contact is not an option of bogie-rs params: a parameter set does not "
        r"depend on the contact law"),
    row(PA, "--default with --set", bogie_rs_cli, ("params", "--default", "--set", "k_x=1"),
        None, CliExit, r"exit 2: bogie-rs: error: --default .* excludes --params and --set"),
    row(PA, "--creepage", bogie_rs_cli, ("params", "--creepage", "classical"), None, CliExit,
        r"exit 2: .*--creepage is not an option of bogie-rs params: a parameter set does not "
        r"depend on the contact law"),
    row(PA, "--set out of range", bogie_rs_cli, ("params", "--set", "k_x=-1"), None, CliExit,
        r"exit 2: bogie-rs: error: " + KX_RANGE),
    row(PP, "--contact", bogie_rs_cli, ("paper", "--out", TMP, "--contact", "kalker"), None,
        CliExit, r"exit 2: .*--contact is not an option of bogie-rs paper: the report computes "
        r"the simplified and the Kalker contact side by side"),
    row(PP, "--out missing", bogie_rs_cli, ("paper",), None, CliExit,
        r"exit 2: .*the following arguments are required: --out"),
    row(PP, "--format empty", bogie_rs_cli, ("paper", "--out", TMP, "--format", ","), None,
        CliExit, r"exit 2: bogie-rs: error: formats must name at least one image format"),
    row(PP, "--format unknown", bogie_rs_cli,
        ("paper", "--out", TMP, "--quick", "--format", "foo"), None, CliExit,
        r"exit 2: .*--format.*'foo'"),
    row(SE, "stable: V_cr = inf", bogie_rs_cli, ("sensitivities", "--set", "delta0=0"), None,
        CliExit, r"exit 2: bogie-rs: error: no critical speed: stable on all of \(0, 300\] m/s"),
    row(SE, "--v-max 0", bogie_rs_cli, ("sensitivities", "--v-max", "0"), None, CliExit,
        r"exit 2: bogie-rs: error: " + VMAX.format(r"0\.0")),
    row(SE, "--top 0", bogie_rs_cli, ("sensitivities", "--top", "0"), None, CliExit,
        r"exit 2: bogie-rs: error: --top 0: expected a number of rows >= 1"),
    row(SE, "--set out of range", bogie_rs_cli, ("sensitivities", "--set", "k_x=-1"), None,
        CliExit, r"exit 2: bogie-rs: error: " + KX_RANGE),
    row(SE, "numerical failure", bogie_rs_cli,
        ("sensitivities", *(a for k in JORDAN_ZEROS for a in ("--set", f"{k}=0"))), None,
        CliExit, r"exit 3: bogie-rs: numerical failure: finding a regular shift .* singular"),
    row(OP, "--bound missing", bogie_rs_cli, ("optimise",), None, CliExit,
        r"exit 2: .*the following arguments are required: --bound"),
    row(OP, "--bound malformed", bogie_rs_cli, ("optimise", "--bound", "k_x:1"), None, CliExit,
        r"exit 2: bogie-rs: error: --bound 'k_x:1': expected NAME:LO:HI in SI units"),
    row(OP, "--bound not numbers", bogie_rs_cli, ("optimise", "--bound", "k_x:a:2"), None,
        CliExit, r"exit 2: bogie-rs: error: --bound 'k_x:a:2': expected NAME:LO:HI"),
    row(OP, "--bound twice", bogie_rs_cli,
        ("optimise", "--bound", "k_x:1:2", "--bound", "k_x:1:3"), None, CliExit,
        r"exit 2: bogie-rs: error: --bound k_x: given twice"),
    row(OP, "--bound lo >= hi", bogie_rs_cli, ("optimise", "--bound", "k_x:2:1"), None, CliExit,
        r"exit 2: bogie-rs: error: bounds\['k_x'\] = \(2\.0, 1\.0\) is invalid: lo must be"),
    row(OP, "--bound unknown name", bogie_rs_cli, ("optimise", "--bound", "kx:1:2"), None,
        CliExit, r"exit 2: bogie-rs: error: unknown parameter name\(s\) 'kx'"),
    row(OP, "--scale unknown", bogie_rs_cli, ("optimise", "--bound", "k_x:1:2", "--scale", "x"),
        None, CliExit, r"exit 2: .*argument --scale: invalid choice: 'x'"),
    row("bogie-rs", "unknown command", bogie_rs_cli, ("nonsense",), None, CliExit,
        r"exit 2: .*argument COMMAND: invalid choice: 'nonsense'"),
]  # fmt: skip


def _fill(value: Any, tmp: Path) -> Any:
    if isinstance(value, str) and TMP in value:
        return value.replace(TMP, str(tmp))
    return value


@pytest.mark.parametrize("r", REFUSED)
def test_refused(r: Row, tmp_path: Path) -> None:
    args = tuple(_fill(a, tmp_path) for a in r.args)
    if r.func is _bad_toml:  # write the file, then load it
        path = _bad_toml(tmp_path, args[1])
        func: Callable[..., object] = br.BogieParams.load
        args = (path,)
    else:
        func = r.func
    with pytest.raises(BaseException) as info:
        func(*args, **{k: _fill(v, tmp_path) for k, v in r.kwargs.items()})
    assert type(info.value) is r.exc, f"{type(info.value).__name__}: {info.value}"
    message = str(info.value.args[0]) if isinstance(info.value, KeyError) else str(info.value)
    assert re.search(r.match, message, re.DOTALL), message


#: Every function that takes ``creepage=`` and ``creep_law=``, with arguments it accepts
#: otherwise; docs/errors.md names them in the rows "unknown creepage", "unknown creep law"
#: and "creep law not a name" under bogie_rs.critical_speed.
CREEP_OPTION_CALLS: dict[str, tuple[Callable[..., object], tuple[Any, ...]]] = {
    "critical_speed": (br.critical_speed, (P,)),
    "system_matrices": (br.system_matrices, (P,)),
    "state_matrix": (br.state_matrix, (P, 10.0)),
    "eigenvalues": (br.eigenvalues, (P, 10.0)),
    "stability": (br.stability, (P,)),
    "hopf_points": (br.hopf_points, (P,)),
    "stability_intervals": (br.stability_intervals, (P,)),
    "critical_mode": (br.critical_mode, (P,)),
    "sensitivities": (br.sensitivities, (P,)),
    "stability_map": (br.stability_map, (P, "k_x", [1e6], "k_y", [1e6])),
    "critical_speed_grid": (br.critical_speed_grid, (P, {"k_x": [1e6]})),
    "critical_speeds": (br.critical_speeds, ([P],)),
    "monte_carlo": (br.monte_carlo, (P, MC_KX, 2, 1)),
    "track_modes": (br.track_modes, (P, [10.0])),
    "optimise": (br.optimise, (P, {"k_x": (1e5, 1e6)})),
    "damp": (br.damp, (P, 10.0)),
    "plot_eigenvalues": (br.plot_eigenvalues, (P, [10.0])),
}
CREEP_OPTIONS = [
    pytest.param({"creepage": "x"}, ValueError, CREEPAGE, id="unknown creepage"),
    pytest.param({"creep_law": "x"}, ValueError, CREEP_LAW, id="unknown creep law"),
    pytest.param({"creep_law": 0.5}, TypeError, CREEP_LAW_TYPE, id="creep law not a name"),
]


@pytest.mark.parametrize(("kwargs", "exc", "match"), CREEP_OPTIONS)
@pytest.mark.parametrize("name", list(CREEP_OPTION_CALLS))
def test_creep_options_refused_everywhere(
    name: str, kwargs: dict[str, Any], exc: type[BaseException], match: str
) -> None:
    """Each function that docs/errors.md names beside ``critical_speed`` refuses the same
    creepage and creep law with the same message, before computing anything."""
    func, args = CREEP_OPTION_CALLS[name]
    with pytest.raises(exc) as info:
        func(*args, **kwargs)
    assert type(info.value) is exc
    assert re.search(match, str(info.value)), str(info.value)


def test_creep_option_rows_name_every_function() -> None:
    """The docs rows of the creep options name the functions :data:`CREEP_OPTION_CALLS`
    tests, no more and no fewer."""
    text = DOC.read_text(encoding="utf-8")
    for what in ("unknown creepage", "unknown creep law", "creep law not a name"):
        line = next(ln for ln in text.splitlines() if ln.startswith(f"| {what} |"))
        example = line.split("|")[2]
        named = set(re.findall(r"\b([a-z_]+)\(", example)) | set(
            re.findall(r"`([a-z_]+)`", example)
        )
        assert named == set(CREEP_OPTION_CALLS), (what, named ^ set(CREEP_OPTION_CALLS))


class Accepted(NamedTuple):
    input: str
    func: Callable[..., object]
    args: tuple[Any, ...]
    kwargs: dict[str, Any]
    check: Callable[[Any], bool]
    """True if the result is the finite (or documented) value."""


def _finite_positive(x: Any) -> bool:
    return bool(math.isfinite(x) and x > 0)


def _all_finite(x: Any) -> bool:
    return bool(np.all(np.isfinite(x)))


def _sim_finite(s: Any) -> bool:
    return bool(np.all(np.isfinite(s.y)))


def _divergent(p: br.BogieParams) -> dict[str, Any]:
    return {
        "vcr": br.critical_speed(p),
        "mode": br.critical_mode(p),
        "intervals": br.stability_intervals(p),
    }


def _accept(
    what: str,
    func: Callable[..., object],
    args: Sequence[Any],
    kwargs: dict[str, Any] | None,
    check: Callable[[Any], bool],
) -> Any:
    return pytest.param(Accepted(what, func, tuple(args), kwargs or {}, check), id=what)


BIG_K = P.replace(k_y=100 * P.k_y)


def _load_with_bom() -> br.BogieParams:
    """A parameter file that starts with a UTF-8 byte-order mark, loaded."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bom.toml"
        path.write_bytes(codecs.BOM_UTF8 + b"k_x = 2.0e6\n")
        return br.BogieParams.load(path)


ACCEPTED: list[Any] = [
    _accept("k_x = 0", br.critical_speed, [br.BogieParams(k_x=0.0)], None, _finite_positive),
    _accept("k_y = 0", br.critical_speed, [br.BogieParams(k_y=0.0)], None, _finite_positive),
    _accept("k_s = 0", br.critical_speed, [br.BogieParams(k_s=0.0)], None, _finite_positive),
    _accept("K_b = 0", br.critical_speed, [br.BogieParams(K_b=0.0)], None, _finite_positive),
    _accept("all stiffnesses 0: V_cr = 0", br.critical_speed,
            [br.BogieParams(k_x=0.0, k_y=0.0, k_s=0.0, K_b=0.0)], None, lambda v: v == 0.0),
    _accept("all dampings 0", br.critical_speed, [br.BogieParams(c_x=0.0, c_y=0.0, c_s=0.0)],
            None, _finite_positive),
    _accept("1 mm wheelbase", br.critical_speed, [br.BogieParams(l=1e-3)], None,
            _finite_positive),
    _accept("1 mm wheelbase, kalker", br.critical_speed, [br.BogieParams(l=1e-3)],
            {"contact": "kalker"}, _finite_positive),
    _accept("1 mm wheelbase, simulate", br.simulate, [br.BogieParams(l=1e-3), 10.0, 0.5, 1e-3],
            None, _sim_finite),
    _accept("s_a = 0", br.critical_speed, [br.BogieParams(s_a=0.0)], None, _finite_positive),
    _accept("delta0 = 0: V_cr = inf", br.critical_speed, [br.BogieParams(delta0=0.0)], None,
            lambda v: v == math.inf),
    _accept("delta0 = 0: no critical mode", br.critical_mode, [br.BogieParams(delta0=0.0)],
            None, lambda m: m is None),
    _accept("delta0 = 0, kalker simulate", br.simulate,
            [br.BogieParams(delta0=0.0), 10.0, 0.5, 1e-3], {"contact": "kalker"}, _sim_finite),
    _accept("mu_x = mu_y = 0: V_cr = inf", br.critical_speed,
            [br.BogieParams(mu_x=0.0, mu_y=0.0)], None, lambda v: v == math.inf),
    _accept("mu_x = mu_y = 0, kalker (mu unused)", br.critical_speed,
            [br.BogieParams(mu_x=0.0, mu_y=0.0)], {"contact": "kalker"}, _finite_positive),
    _accept("nu = 0", br.critical_speed, [br.BogieParams(nu=0.0)], {"contact": "kalker"},
            _finite_positive),
    _accept("E = 1 Pa, kalker: V_cr = inf", br.critical_speed, [br.BogieParams(E=1.0)],
            {"contact": "kalker"}, lambda v: v == math.inf),
    _accept("det K < 0: V_cr = 0, no mode, unstable everywhere", _divergent, [BIG_K], None,
            lambda d: d["vcr"] == 0.0 and d["mode"] is None
            and d["intervals"] == [(0.0, br.linear_stability.DEFAULT_V_MAX)]),
    # Once a ConvergenceError ("no regular shift of the Hopf pencil"): the unequilibrated
    # pivot tests rejected every shift. 62.24483829 m/s is the reference's sweep+bisection.
    _accept("wheelset mass 1e-9 kg", br.critical_speed, [br.BogieParams(m_f=1e-9)], None,
            lambda v: abs(v - 62.24483829) < 1e-5 * v),
    _accept("eigenvalues at 1e-9 m/s", br.eigenvalues, [P, 1e-9], None, _all_finite),
    _accept("eigenvalues of no speeds", br.eigenvalues, [P, []], None,
            lambda a: a.shape == (0, 8)),
    _accept("critical_speeds of no sets", br.critical_speeds, [[]], None, lambda a: a.size == 0),
    _accept("simulate t_end = 0", br.simulate, [P, 10.0, 0.0, 1e-3], None,
            lambda s: s.y.shape == (8, 1)),
    _accept("contact_patch with equal radii (circle)", br.contact_patch, [1e5, 0.3, 0.3], None,
            lambda c: math.isclose(c.a, c.b)),
    _accept("contact_patch with a 1e9 m wheel", br.contact_patch, [1e5, 1e9, 0.3], None,
            lambda c: math.isfinite(c.a) and math.isfinite(c.b)),
    _accept("hertz_coefficients at theta = 1e-9", br.hertz_coefficients, [1e-9], None,
            _all_finite),
    _accept("kalker_coefficients at a/b = 1e-6 (clamped)", br.kalker_coefficients,
            [1e-6, 0.3], None, _all_finite),
    _accept("kalker_coefficients at nu = 0.5", br.kalker_coefficients, [1.0, 0.5], None,
            _all_finite),
    _accept("parameter file with a UTF-8 byte-order mark", _load_with_bom, [], None,
            lambda p: p.k_x == 2.0e6 and p.replace(k_x=P.k_x) == P),
]  # fmt: skip


@pytest.mark.parametrize("a", ACCEPTED)
def test_accepted(a: Accepted) -> None:
    result = a.func(*a.args, **a.kwargs)
    assert a.check(result), repr(result)


def _doc_headings() -> set[str]:
    text = DOC.read_text(encoding="utf-8")
    return {m.group(1).strip("` ") for m in re.finditer(r"^### (.+)$", text, re.MULTILINE)}


def test_doc_headings_match_rows() -> None:
    names = {p.values[0].name for p in REFUSED}
    headings = _doc_headings()
    assert names - headings == set(), "rows without a heading in docs/errors.md"
    assert headings - names == set(), "headings in docs/errors.md without test rows"


def _first_cells(section: str) -> set[str]:
    """The first column of the table rows in a piece of markdown."""
    return {line.split("|")[1].strip() for line in section.splitlines() if line.startswith("|")}


def test_doc_rows_match() -> None:
    """Every test row appears in the docs table under its heading (by its input text)."""
    text = DOC.read_text(encoding="utf-8")
    sections = {
        m.group(1).strip("` "): m.group(2)
        for m in re.finditer(r"^### (.+)\n((?:(?!##).*\n?)*)", text, re.MULTILINE)
    }
    missing = [
        f"{p.values[0].name}: {p.values[0].input}"
        for p in REFUSED
        if p.values[0].input not in _first_cells(sections[p.values[0].name])
    ]
    assert missing == [], "test rows missing from docs/errors.md"
    accepted = re.search(r"^## Accepted.*?$(.*?)(?=^## )", text, re.MULTILINE | re.DOTALL)
    assert accepted is not None
    assert {p.values[0].input for p in ACCEPTED} <= _first_cells(accepted.group(1))
