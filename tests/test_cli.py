"""The bogie-rs command line: output, JSON, parameter files, errors."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bogie_rs as br
from bogie_rs.cli import main


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_critical_speed_text_for_the_default_set(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "critical-speed")
    assert code == 0
    vcr = br.critical_speed(br.BogieParams())
    assert f"V_cr = {vcr:.4f} m/s = {vcr * 3.6:.2f} km/h" in out
    assert "59.22" in out
    mode = br.critical_mode(br.BogieParams())
    assert mode is not None
    assert f"hunting frequency  f    = {mode.frequency:.4f} Hz" in out
    assert mode.frequency == pytest.approx(5.84, abs=0.01)
    assert "wheelset" in out  # which wheelset's mode goes unstable


def test_critical_speed_json_matches_the_api(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "critical-speed", "--json", "--set", "k_x=2e6")
    assert code == 0
    data = json.loads(out)
    p = br.BogieParams().replace(k_x=2e6)
    assert data["critical_speed_m_s"] == br.critical_speed(p)
    assert data["critical_speed_km_h"] == pytest.approx(3.6 * data["critical_speed_m_s"])
    mode = br.critical_mode(p)
    assert mode is not None
    assert data["hunting_frequency_hz"] == pytest.approx(mode.frequency)
    assert data["leading_wheelset"] == mode.lead
    assert data["params"]["k_x"] == 2e6
    assert [tuple(iv) for iv in data["unstable_intervals_m_s"]] == br.stability_intervals(p)


def test_stable_case_reports_null_in_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "critical-speed", "--json", "--v-max", "40")
    assert code == 0
    data = json.loads(out)
    assert data["critical_speed_m_s"] is None and data["stable_up_to_v_max"] is True
    code, out, _ = run(capsys, "critical-speed", "--v-max", "40")
    assert "stable at every speed up to v_max = 40 m/s" in out


def test_eigen_table_covers_every_speed(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "eigen", "--speeds", "55:65:11")
    assert code == 0
    rows = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    speeds = sorted({float(r[0]) for r in rows})
    assert speeds == pytest.approx([55.0 + k for k in range(11)])
    lam = br.eigenvalues(br.BogieParams(), 60.0)
    first_at_60 = next(r for r in rows if float(r[0]) == 60.0)
    assert float(first_at_60[1]) == pytest.approx(lam[0].real, abs=1e-5)
    assert any("unstable" in line for line in out.splitlines() if line.strip().startswith("65"))


def test_eigen_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "eigen", "--speeds", "50,60", "--json")
    assert code == 0
    data = json.loads(out)
    assert [row["speed_m_s"] for row in data["speeds"]] == [50.0, 60.0]
    ev = data["speeds"][1]["eigenvalues"]
    lam = br.eigenvalues(br.BogieParams(), 60.0)
    assert [e["real_1_s"] for e in ev] == pytest.approx(lam.real.tolist())
    assert all(math.isfinite(e["frequency_hz"]) for e in ev)


def test_params_file_round_trip(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, out, _ = run(capsys, "params", "--set", "k_y=1.5e6")
    assert code == 0
    f = tmp_path / "bogie.toml"
    f.write_text(out)
    assert br.BogieParams.load(f) == br.BogieParams().replace(k_y=1.5e6)
    code, out, _ = run(capsys, "critical-speed", "--params", str(f), "--json")
    assert json.loads(out)["critical_speed_m_s"] == br.critical_speed(br.BogieParams.load(f))


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["critical-speed", "--set", "k_x=-1"], "k_x"),
        (["critical-speed", "--set", "kx=1"], "did you mean 'k_x'"),
        (["critical-speed", "--set", "k_x"], "NAME=VALUE"),
        (["critical-speed", "--set", "k_x=abc"], "not a number"),
        (["critical-speed", "--v-max", "-5"], "v_max"),
        (["critical-speed", "--params", "/nonexistent/bogie.toml"], "bogie.toml"),
        (["eigen", "--speeds", "0:10:5"], "--speeds[0] = 0.0"),
        (["eigen", "--speeds", "1:2"], "START:STOP:COUNT"),
    ],
)
def test_bad_input_exits_2_with_a_message(
    capsys: pytest.CaptureFixture[str], argv: list[str], needle: str
) -> None:
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert needle in err
    assert out == ""


def test_help_lists_every_parameter(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for name in br.BogieParams.names():
        assert f"  {name} " in out
    for sub in ("critical-speed", "eigen", "params"):
        with pytest.raises(SystemExit):
            main([sub, "--help"])
        assert "--set" in capsys.readouterr().out


def test_installed_entry_point_runs() -> None:
    exe = shutil.which("bogie-rs")
    cmd = [exe] if exe else [sys.executable, "-m", "bogie_rs.cli"]
    res = subprocess.run(
        [*cmd, "critical-speed", "--json"], capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["critical_speed_m_s"] == pytest.approx(59.2234, abs=1e-4)


def test_kalker_contact_option(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "critical-speed", "--contact", "kalker", "--json")
    assert code == 0
    data = json.loads(out)
    p = br.BogieParams()
    assert data["critical_speed_m_s"] == br.critical_speed(p, contact="kalker")
    assert data["contact"] == "kalker" and data["hertz"] == "exact"
    code, out, _ = run(capsys, "critical-speed", "--contact", "kalker", "--hertz", "shabana")
    assert "shabana Hertz" in out
    vcr = br.critical_speed(p, contact="kalker", hertz="shabana")
    assert f"V_cr = {vcr:.4f} m/s" in out
    code, out, _ = run(capsys, "eigen", "--speeds", "60", "--contact", "kalker", "--json")
    lam = br.eigenvalues(p, 60.0, contact="kalker")
    ev = json.loads(out)["speeds"][0]["eigenvalues"]
    assert [e["real_1_s"] for e in ev] == pytest.approx(lam.real.tolist())


def test_map_command_writes_the_map(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out_file = tmp_path / "map.npz"
    code, out, _ = run(
        capsys, "map", "--x", "k_x:1e5:1e7:4:log", "--y", "k_y:2e5:4e6:3", "--out", str(out_file)
    )
    assert code == 0, out
    assert "12 points" in out and "written to" in out
    data = np.load(out_file)
    m = br.stability_map(
        br.BogieParams(), "k_x", np.geomspace(1e5, 1e7, 4), "k_y", np.linspace(2e5, 4e6, 3)
    )
    assert np.array_equal(data["vcr"], m.vcr)
    code, out, _ = run(
        capsys,
        "map",
        "--x",
        "k_x:1e5:1e7:4:log",
        "--y",
        "k_y:1e5:1e7:2:log",
        "--out",
        str(tmp_path / "m.csv"),
    )
    rows = np.loadtxt(tmp_path / "m.csv", delimiter=",", skiprows=1)
    assert rows.shape == (8, 3)


@pytest.mark.parametrize(
    "argv",
    [
        ["map", "--x", "k_x:1e5:1e7", "--y", "k_y:1e5:1e7:3"],
        ["map", "--x", "k_x:-1:1e7:3:log", "--y", "k_y:1e5:1e7:3"],
        ["map", "--x", "kx:1e5:1e7:3", "--y", "k_y:1e5:1e7:3"],
        ["map", "--x", "k_x:1e5:1e7:3", "--y", "k_x:1e5:1e7:3"],
        ["map", "--x", "k_x:1e5:1e7:3", "--y", "k_y:1e5:1e7:3", "--out", "m.txt"],
    ],
)
def test_map_command_bad_input(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    code, out, err = run(capsys, *argv)
    assert code == 2 and "error" in err
    assert out == ""
