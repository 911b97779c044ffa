"""The nonlinear critical speed by brute force (``bogie_rs.hunting_methods``): the sweep and
the ramp of the default bogie with Kalker's contact, SHE saturation and the flange find the
end of the hunting branch near the linear critical speed and agree; the linear creep law
without the flange has no bounded hunting branch; bad arguments are refused by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

import bogie_rs as br
from bogie_rs.hunting_methods import ramp_critical_speed, sweep_critical_speed

FLANGED = br.BogieParams(flange_stiffness=1.46e7)
"""The default bogie with the flange (1.46e7 N/m, 9.1 mm clearance)."""
V_HIGH, STEP = 62.0, 0.5
"""The sweep's first speed and its step, m/s."""


@pytest.fixture(scope="module")
def swept() -> dict:
    return sweep_critical_speed(FLANGED, v_high=V_HIGH, v_low=50.0, step=STEP)


def test_the_sweep_ends_within_a_step_of_the_linear_critical_speed(swept: dict) -> None:
    v_cr = br.critical_speed(FLANGED, contact="kalker", creep_law="she")
    assert swept["linear_speed"] == v_cr
    assert v_cr - STEP < swept["speed"] <= v_cr + STEP
    details = swept["details"]
    speeds, hunting = details["down_speeds_m_s"], details["down_hunting"]
    np.testing.assert_array_equal(speeds, V_HIGH - STEP * np.arange(speeds.size))
    assert hunting[:-1].all() and not hunting[-1]
    assert swept["speed"] == speeds[-2]
    # On the flange's side of the clearance, hunting at about 6 Hz.
    assert 5e-3 < swept["amplitude"] < FLANGED.flange_clearance
    assert 5.0 < swept["frequency"] < 7.0
    up = details["up_hunting"]
    assert up[-1] and not up[:-1].any()
    assert swept["speed"] <= details["up_speed_m_s"] <= V_HIGH
    assert details["runs"] == speeds.size + details["up_speeds_m_s"].size
    assert not (details["interrupted"] or details["reached_low"])


def test_the_first_run_is_the_simulation_from_the_flange_clearance(swept: dict) -> None:
    details = swept["details"]
    x0 = np.zeros(8)
    x0[0] = FLANGED.flange_clearance
    span = details["settle_s"] + details["measure_s"]
    sim = br.simulate(
        FLANGED, V_HIGH, span, details["dt_s"], x0=x0, contact="kalker", creep_law="she",
        flange_width=0.0,
    )  # fmt: skip
    window = round(details["measure_s"] / details["dt_s"])
    y_f = np.abs(sim["y_f"])
    assert details["down_amplitudes_m"][0] == y_f[-window:].max()
    assert details["down_previous_m"][0] == y_f[-2 * window : -window].max()


def test_the_ramp_rises_towards_the_sweep_and_agrees_with_it(swept: dict) -> None:
    tol = 0.25
    ramped = ramp_critical_speed(FLANGED, v_start=V_HIGH, v_end=50.0, rate=-0.2, tol=tol)
    details = ramped["details"]
    assert details["converged"] and details["start_hunting"]
    speeds = details["speeds_m_s"]
    np.testing.assert_array_equal(details["rates_m_s2"], -0.2 / 2.0 ** np.arange(speeds.size))
    assert (np.diff(speeds) > 0).all()  # a deceleration lags behind the branch
    assert abs(speeds[-1] - speeds[-2]) <= tol
    # Within the sweep's resolution, plus the tail of differences that shrink by about
    # 2^-1/2 a halving after the last one <= tol: tol (1 / (1 - 2^-1/2) - 1) < 2.5 tol.
    assert swept["speed"] - STEP - 2.5 * tol <= ramped["speed"] <= swept["speed"]
    assert abs(details["extrapolated_m_s"] - swept["speed"]) <= STEP
    assert details["threshold_m"] <= ramped["amplitude"] < 2 * details["threshold_m"]
    assert 5.0 < ramped["frequency"] < 7.0


def test_the_linear_law_without_the_flange_has_no_bounded_hunting_branch() -> None:
    p = br.BogieParams()
    v = 1.2 * br.critical_speed(p, contact="kalker")
    swept = sweep_critical_speed(p, creep_law="linear", v_high=v, v_low=50.0)
    assert math.isnan(swept["speed"]) and math.isnan(swept["amplitude"])
    assert swept["details"]["left_range_m_s"] == v and swept["details"]["message"]
    ramped = ramp_critical_speed(p, creep_law="linear", v_start=v, v_end=50.0)
    assert math.isnan(ramped["speed"]) and ramped["details"]["runs"] == 0
    assert ramped["details"]["left_range_m_s"] == v


def test_below_the_critical_speed_nothing_hunts() -> None:
    swept = sweep_critical_speed(FLANGED, v_high=50.0, v_low=45.0)
    assert math.isnan(swept["speed"]) and swept["details"]["runs"] == 1
    ramped = ramp_critical_speed(FLANGED, v_start=50.0, v_end=45.0)
    assert math.isnan(ramped["speed"]) and not ramped["details"]["start_hunting"]


@pytest.mark.parametrize(
    ("keywords", "name"),
    [
        ({"v_high": -1.0}, "v_high"),
        ({"v_high": math.nan}, "v_high"),
        ({"v_high": 60.0, "v_low": 60.0}, "v_low"),
        ({"step": 0.0}, "step"),
        ({"step": math.inf}, "step"),
        ({"settle": 1.0}, "settle"),
        ({"measure": 0.0}, "measure"),
        ({"dt": 0.0}, "dt"),
        ({"flange_width": -1e-4}, "flange_width"),
        ({"contact": "rigid"}, "contact"),
        ({"creep_law": "coulomb"}, "creep_law"),
    ],
)
def test_the_sweep_refuses_bad_arguments_by_name(keywords: dict, name: str) -> None:
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        sweep_critical_speed(FLANGED, **keywords)


@pytest.mark.parametrize(
    ("keywords", "name"),
    [
        ({"rate": 0.0}, "rate"),
        ({"rate": 1.0}, "rate"),
        ({"rate": math.nan}, "rate"),
        ({"v_start": 60.0, "v_end": 61.0}, "v_end"),
        ({"v_start": 0.0}, "v_start"),
        ({"tol": -0.1}, "tol"),
        ({"max_halvings": 31}, "max_halvings"),
        ({"dt": math.inf}, "dt"),
    ],
)
def test_the_ramp_refuses_bad_arguments_by_name(keywords: dict, name: str) -> None:
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        ramp_critical_speed(FLANGED, **keywords)


def test_a_speed_range_gives_the_first_and_the_lowest_speed() -> None:
    swept = sweep_critical_speed(FLANGED, v_range=(58.0, V_HIGH))
    assert swept["details"]["down_speeds_m_s"][0] == V_HIGH
    ramped = ramp_critical_speed(FLANGED, v_range=(50.0, 58.0), max_halvings=0)
    assert ramped["details"]["start_speed_m_s"] == 58.0
    assert math.isnan(ramped["speed"]) and not ramped["details"]["start_hunting"]


@pytest.mark.parametrize(
    ("keywords", "name"),
    [
        ({"v_range": (60.0, 55.0)}, r"v_range\[0\]"),
        ({"v_range": (0.0, 55.0)}, r"v_range\[0\]"),
        ({"v_range": (50.0,)}, "v_range"),
        ({"v_range": (50.0, 60.0), "v_high": 60.0}, "v_range"),
    ],
)
def test_a_bad_speed_range_is_refused(keywords: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        sweep_critical_speed(FLANGED, **keywords)


def test_the_halvings_must_be_an_integer() -> None:
    with pytest.raises(TypeError, match="max_halvings"):
        ramp_critical_speed(FLANGED, max_halvings=2.0)  # type: ignore[arg-type]
