"""Results users take elsewhere: simulations and maps as CSV, .npz, pandas and xarray."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import bogie_rs as br


@pytest.fixture(scope="module")
def sim() -> br.Simulation:
    return br.simulate(br.BogieParams(), 55.0, 0.5, 1e-3)


@pytest.fixture(scope="module")
def smap() -> br.StabilityMap:
    return br.stability_map(
        br.BogieParams(), "k_x", np.geomspace(1e5, 1e7, 4), "k_y", np.geomspace(1e5, 1e7, 3)
    )


def test_simulation_csv_and_npz_round_trip(sim: br.Simulation, tmp_path: Path) -> None:
    sim.save(tmp_path / "s.csv")
    rows = np.loadtxt(tmp_path / "s.csv", delimiter=",", skiprows=1)
    assert np.array_equal(rows[:, 0], sim.t) and np.array_equal(rows[:, 1:], sim.y)
    header = (tmp_path / "s.csv").read_text().splitlines()[0]
    assert header == "t," + ",".join(br.STATE_NAMES)
    sim.save(tmp_path / "s.npz")
    d = np.load(tmp_path / "s.npz")
    assert np.array_equal(d["y"], sim.y) and float(d["V"]) == 55.0 and str(d["method"]) == "rk4"
    with pytest.raises(ValueError, match=r"csv or \.npz"):
        sim.save(tmp_path / "s.txt")


def test_simulation_to_pandas_and_xarray(sim: br.Simulation) -> None:
    pd = pytest.importorskip("pandas")
    df = sim.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(br.STATE_NAMES)
    assert np.array_equal(df["psi_f"].to_numpy(), sim["psi_f"])
    assert np.array_equal(df.index.to_numpy(), sim.t)
    pytest.importorskip("xarray")
    ds = sim.to_xarray()
    assert ds["y_r"].attrs["units"] == "m" and ds["dpsi_f"].attrs["units"] == "rad/s"
    assert np.array_equal(ds["y_r"].values, sim["y_r"])


def test_map_to_pandas_and_xarray(smap: br.StabilityMap) -> None:
    pytest.importorskip("pandas")
    df = smap.to_pandas()
    assert df.shape == (4, 3) and df.index.name == "k_x" and df.columns.name == "k_y"
    assert np.array_equal(df.to_numpy(), smap.vcr)
    pytest.importorskip("xarray")
    da = smap.to_xarray()
    assert da.dims == ("k_x", "k_y") and da.attrs["units"] == "m/s"
    assert da["k_x"].attrs["units"] == "N/m"
    assert np.array_equal(da.sel(k_x=smap.x[2]).values, smap.vcr[2])


def test_params_default_command(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    from bogie_rs.cli import main

    assert main(["params", "--default"]) == 0
    out = capsys.readouterr().out
    f = tmp_path / "bogie.toml"
    f.write_text(out)
    assert br.BogieParams.load(f) == br.BogieParams()
    assert main(["params", "--default", "--set", "k_x=1e6"]) == 2
    assert "--default" in capsys.readouterr().err
