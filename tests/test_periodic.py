"""Periodic orbits, bifurcation diagrams and the nonlinear critical speed.

The orbits are checked against what the library computes by other means: their closure
under the NumPy reference's right-hand side integrated by SciPy (another integrator, another
reading of the equations), the Hopf point of the linearised model (the Hopf pencil), and
time responses of ``simulate`` (hunting that persists or dies out).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import bogie_rs as br
from bogie_rs.reference import hunting as ref

FLANGED = br.BogieParams().replace(flange_stiffness=1.46e7)
"""The default bogie with the flange (9.1 mm clearance)."""

MODEL = {"contact": "kalker", "creep_law": "she"}


@pytest.fixture(scope="module")
def diagram() -> br.BifurcationDiagram:
    return br.bifurcation_diagram(FLANGED)


def _scales(x: np.ndarray) -> np.ndarray:
    """Each state component's scale: the largest displacement or velocity of the state."""
    pos = np.max(np.abs(x[:4]))
    vel = np.max(np.abs(x[4:]))
    return np.array([pos] * 4 + [vel] * 4)


def _one_period(diagram: br.BifurcationDiagram, i: int):
    """Row ``i``'s orbit over one period by the NumPy reference's right-hand side (Kalker,
    SHE, the dead band) and SciPy's DOP853 at rtol 1e-12, with dense output."""
    model = ref.HuntingModel(contact="kalker", creep_law="she", flange_width=0.0)
    v, x0 = float(diagram.speed[i]), diagram.state0[i]
    run = solve_ivp(
        lambda _t, x: ref.rhs(FLANGED, v, x, model),
        (0.0, float(diagram.period[i])),
        x0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-14 * float(np.max(np.abs(x0))),
        dense_output=True,
    )
    assert run.success, run.message
    return run


def test_every_orbit_has_its_trivial_multiplier_within_1e_6_of_one(diagram):
    assert len(diagram) > 20
    assert np.max(np.abs(diagram.trivial - 1.0)) <= 1e-6


def test_orbits_close_under_the_numpy_reference(diagram):
    # Small, before the flange, on the rear flange, on both flanges.
    rows = [3, int(np.argmax(diagram.amplitude[:, 1] > 5e-3)), len(diagram) // 2, len(diagram) - 1]
    for i in rows:
        v, x0 = diagram.speed[i], diagram.state0[i]
        run = _one_period(diagram, i)
        gap = np.max(np.abs(run.y[:, -1] - x0) / _scales(x0))
        assert gap <= 1e-6, f"row {i}, V = {v} m/s: x(T) - x0 is {gap:.2e} of the orbit"


def test_each_flange_contact_is_an_orbit_that_grazes_the_flange(diagram):
    # The point of a contact is located on the branch: its orbit, integrated by the NumPy
    # reference with SciPy's dense output, reaches the clearance with one wheelset.
    clearance = FLANGED.flange_clearance
    contacts = [s for s in diagram.special_points if s.kind == "flange_contact"]
    assert len(contacts) == 2
    for s in contacts:
        (rows,) = np.nonzero(np.abs(diagram.speed - s.speed) <= 1e-9 * s.speed)
        assert len(rows) == 1, f"no point at the contact at {s.speed} m/s"
        i = int(rows[0])
        run = _one_period(diagram, i)
        t = np.linspace(0.0, diagram.period[i], 20001)
        y = np.abs(run.sol(t)[:2])
        # A 20001-point grid finds the peak to (pi / 20000)^2 / 2 = 1.2e-8 of it.
        peaks = y.max(axis=1)
        assert np.min(np.abs(peaks - clearance)) <= 1e-7 * clearance, (s.speed, peaks)
        # Just below its speed (the branch rises in speed here) the cycles are clear of it.
        below = np.nonzero(diagram.speed < s.speed - 1e-6)[0]
        j = int(below[np.argmax(diagram.speed[below])])
        w = int(np.argmin(np.abs(peaks - clearance)))
        assert diagram.amplitude[j, w] < clearance


def test_the_branch_leaves_the_hopf_point_at_the_linear_critical_speed(diagram):
    v_cr = br.critical_speed(FLANGED, **MODEL)
    (hopf,) = [s for s in diagram.special_points if s.kind == "hopf"]
    assert diagram.linear_speed == v_cr
    assert abs(hopf.speed - v_cr) <= 1e-8 * v_cr
    assert diagram.hopf_type == "supercritical"


def test_the_default_bogie_hunts_on_its_flange_from_the_critical_speed(diagram):
    # Supercritical: the stable cycles grow from V_cr; the rear wheelset reaches the flange
    # first, then the front one.
    assert np.all(diagram.stable)
    assert np.all(np.diff(diagram.speed[3:]) > 0.0)
    contacts = [s for s in diagram.special_points if s.kind == "flange_contact"]
    assert len(contacts) == 2 and contacts[0].speed < contacts[1].speed
    result = br.nonlinear_critical_speed(FLANGED)
    assert result.method == "continuation" and result.hopf_type == "supercritical"
    assert abs(result.speed - result.linear_speed) <= 1e-8 * result.linear_speed
    # And the time domain agrees: at 1.02 V_cr a small disturbance grows onto the cycle
    # of the diagram at that speed.
    v = 1.02 * result.linear_speed
    sim = br.simulate(FLANGED, v, 40.0, 1e-3, **MODEL)
    tail = sim.t > 36.0
    peak = float(np.max(np.abs(sim["y_f"][tail])))
    expected = float(np.interp(v, diagram.speed[3:], diagram.amplitude[3:, 0]))
    assert abs(peak - expected) <= 0.02 * expected


def test_an_orbit_whose_monodromy_needs_more_steps_than_its_states_gets_them():
    # Just past the front wheelset's flange contact of the soft bogie, the mesh that the
    # states' local errors ask for at local_tol 1e-12 (1450 steps) leaves the trivial
    # multiplier 4.2e-7 from 1; the orbit is solved again on halved steps until it is
    # within 2.5e4 local_tol = 2.5e-8. Capped at 1600 steps (no halving) it keeps the miss,
    # and it is the same orbit.
    soft = FLANGED.replace(k_y=1e5)
    orbit = br.periodic_orbit(soft, 68.6456, local_tol=1e-12, **MODEL)
    assert abs(orbit.trivial_multiplier - 1.0) <= 2.5e-8
    coarse = br.periodic_orbit(soft, 68.6456, local_tol=1e-12, max_steps=1600, **MODEL)
    assert coarse.steps < orbit.steps and abs(coarse.trivial_multiplier - 1.0) > 2.5e-7
    assert abs(coarse.period - orbit.period) <= 1e-7 * orbit.period
    assert abs(coarse.amplitude["y_f"] - orbit.amplitude["y_f"]) <= 1e-6 * orbit.amplitude["y_f"]


def test_periodic_orbit_from_a_simulation_is_the_diagrams(diagram):
    i = len(diagram) // 2
    orbit = br.periodic_orbit(FLANGED, float(diagram.speed[i]), **MODEL)
    assert orbit.stable and abs(orbit.trivial_multiplier - 1.0) <= 1e-6
    assert abs(orbit.period - diagram.period[i]) <= 1e-7 * orbit.period
    assert abs(orbit.amplitude["y_r"] - diagram.amplitude[i, 1]) <= 1e-6 * orbit.amplitude["y_r"]
    # Multiple shooting finds the same orbit.
    four = br.periodic_orbit(
        FLANGED, orbit.speed, orbit.state0, orbit.period, segments=4, steps=256, **MODEL
    )
    assert abs(four.period - orbit.period) <= 1e-7 * orbit.period
    one_period = orbit.simulation()
    assert one_period.t[-1] == pytest.approx(orbit.period, rel=1e-12)


SUBCRITICAL = br.BogieParams().replace(flange_stiffness=1.46e7, k_y=1e5)
"""Soft lateral axlebox springs: a subcritical Hopf bifurcation (docs/nonlinear.md)."""


@pytest.fixture(scope="module")
def subcritical() -> br.NonlinearCriticalSpeed:
    return br.nonlinear_critical_speed(SUBCRITICAL)


def test_soft_lateral_springs_make_the_hopf_point_subcritical(subcritical):
    r = subcritical
    assert r.hopf_type == "subcritical" and r.diagram is not None
    assert 0.1 < r.margin < 0.5  # m/s below V_cr (53.3 m/s)
    folds = [s for s in r.diagram.special_points if s.kind == "fold"]
    assert folds and folds[0].speed == r.speed
    # The small orbits from the Hopf point are unstable, lie below V_cr, and turn at the
    # fold into the stable ones.
    assert not np.any(r.diagram.stable[:3])
    assert np.all(r.diagram.speed[:3] < r.linear_speed)
    assert r.diagram.stable[folds[0].row + 2]


def test_between_the_two_critical_speeds_both_motions_are_stable(subcritical):
    r = subcritical
    v = 0.5 * (r.speed + r.linear_speed)
    d = r.diagram
    assert d is not None
    # The stable orbit at v (the upper sheet), from the diagram, as the start of a run.
    upper = [i for i in range(len(d)) if d.stable[i] and d.speed[i] > v]
    start = d.orbit(upper[0]).state0
    hunting = br.simulate(SUBCRITICAL, v, 30.0, 1e-3, x0=start, **MODEL)
    straight = br.simulate(SUBCRITICAL, v, 30.0, 1e-3, x0=[1e-4, 0, 0, 0, 0, 0, 0, 0], **MODEL)
    tail = hunting.t > 27.0
    assert np.max(np.abs(hunting["y_f"][tail])) > 3e-3  # still hunting
    assert np.max(np.abs(straight["y_f"][tail])) < 1e-4  # the disturbance died out
    # And an unstable orbit of the lower sheet is found by Newton's method from the diagram.
    lower = 2
    o = br.periodic_orbit(
        SUBCRITICAL, float(d.speed[lower]), d.state0[lower], d.period[lower], **MODEL
    )
    assert not o.stable and abs(o.trivial_multiplier - 1.0) <= 1e-6


def test_linear_forces_without_a_flange_have_no_bounded_hunting():
    for call in (
        lambda: br.periodic_orbit(br.BogieParams(), 70.0, creep_law="linear"),
        lambda: br.bifurcation_diagram(br.BogieParams(), (40.0, 80.0), creep_law="linear"),
        lambda: br.nonlinear_critical_speed(br.BogieParams(), creep_law="linear"),
    ):
        with pytest.raises(ValueError, match="no bounded hunting"):
            call()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"v_range": (0.0, 10.0)}, "v_range"),
        ({"v_range": (20.0, 10.0)}, "v_range"),
        ({"v_range": (10.0, math.inf)}, "v_range"),
        ({"v_range": "fast"}, "v_range"),
        ({"v_range": (1.0, 2.0, 3.0)}, "v_range"),
        ({"steps": 8}, "steps"),
        ({"segments": 0}, "segments"),
        ({"steps": 250, "segments": 4}, "multiple of segments"),
        ({"flange_width": -1e-3}, "flange_width"),
        ({"creep_law": "sticky"}, "creep_law"),
        ({"max_points": 2}, "max_points"),
        ({"ds": -1.0}, "ds"),
    ],
)
def test_bad_input_is_refused_by_name(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        br.bifurcation_diagram(FLANGED, **{"v_range": (40.0, 80.0), **kwargs})


def test_bad_orbit_input_is_refused_by_name():
    with pytest.raises(ValueError, match="guess has shape"):
        br.periodic_orbit(FLANGED, 65.0, np.zeros(7), 0.17)
    with pytest.raises(ValueError, match="non-finite"):
        br.periodic_orbit(FLANGED, 65.0, np.full(8, np.nan), 0.17)
    with pytest.raises(ValueError, match="period"):
        br.periodic_orbit(FLANGED, 65.0, np.full(8, 1e-3), -1.0)
    with pytest.raises(ValueError, match="V"):
        br.periodic_orbit(FLANGED, -65.0)
    with pytest.raises(ValueError, match="no hunting motion"):
        br.periodic_orbit(FLANGED, 40.0)  # stable straight running: nothing to settle on
    with pytest.raises(ValueError, match="method"):
        br.nonlinear_critical_speed(FLANGED, method="guess")


def test_a_newton_solve_that_cannot_converge_raises_convergence_error():
    with pytest.raises(br.ConvergenceError, match=r"V = .* m/s"):
        br.bifurcation_diagram(FLANGED, (40.0, 80.0), max_iterations=1)


@pytest.mark.parametrize("params", [FLANGED, SUBCRITICAL], ids=["default", "subcritical"])
def test_the_three_methods_agree(params, diagram, subcritical):
    # docs/nonlinear.md, "How far the methods agree": the sweep's V_nl is the lowest speed
    # of its 0.5 m/s grid that still hunts, so it lies at most one step above the
    # continuation's; the ramps' speeds, extrapolated to rate 0, within 0.1 m/s of it.
    exact = subcritical.speed if params is SUBCRITICAL else diagram.nonlinear[0]
    sweep = br.nonlinear_critical_speed(params, method="sweep")
    ramp = br.nonlinear_critical_speed(params, method="ramp")
    assert exact <= sweep.speed <= exact + 0.5
    assert abs(ramp.speed - exact) <= 0.1
    assert sweep.linear_speed == ramp.linear_speed == br.critical_speed(params, **MODEL)


def test_the_sensitivities_of_the_nonlinear_critical_speed(subcritical):
    # At the grazing corner of the subcritical set (the Rust tests hold three of them
    # against differences of the fold located again); here what a user reads.
    s = br.nonlinear_sensitivities(SUBCRITICAL)
    assert s.at == "graze" and s.speed == subcritical.speed
    rows = s.ranked()
    assert len(rows) == len(br.PARAMETERS)
    finite = [abs(r.elasticity) for r in rows if math.isfinite(r.elasticity)]
    assert finite == sorted(finite, reverse=True)
    # Parameters the Kalker contact does not use have no effect.
    assert s.d_speed["mu_x"] == 0.0 and s.d_speed["mu_y"] == 0.0
    # A wider clearance lets the unstable cycle grow further before the flange catches it:
    # the corner moves to lower speed.
    assert s.d_speed["flange_clearance"] < 0.0
    assert "dV_nl/dp" in s.table(3) and len(s.to_dict()["sensitivities"]) == len(rows)


def test_a_supercritical_bogie_has_the_linear_sensitivities():
    s = br.nonlinear_sensitivities(FLANGED, v_range=(50.0, 62.0), max_points=30)
    assert s.at == "hopf" and abs(s.speed - s.linear_speed) <= 1e-8 * s.linear_speed
    linear = br.sensitivities(FLANGED, v_max=62.0, **MODEL)
    assert dict(s.d_speed) == dict(linear)


S_SHAPED = br.BogieParams().replace(flange_stiffness=1.46e7, k_y=1e5, c_y=0.0)
"""Soft lateral springs and no lateral axlebox damping: subcritical at the Hopf point, and an
S-shaped branch on the flange (docs/nonlinear.md)."""


def test_an_s_shaped_branch_is_followed_through_both_folds():
    d = br.bifurcation_diagram(S_SHAPED)
    folds = [s for s in d.special_points if s.kind == "fold"]
    assert len(folds) == 3
    low, upper, lower = folds  # the subcritical fold, then the S: up to 65.27, back to 64.60
    assert low.speed < d.linear_speed < lower.speed < upper.speed < lower.speed + 1.0
    assert low.row < upper.row < lower.row
    # The middle sheet is there, unstable, between the two folds of the S: the branch was
    # not left for another sheet.
    middle = range(upper.row + 1, lower.row)
    assert len(middle) >= 5 and not np.any(d.stable[list(middle)])
    assert np.all(d.stable[upper.row - 3 : upper.row]) and np.all(
        d.stable[lower.row + 1 : lower.row + 4]
    )
    assert np.all(np.diff(d.amplitude[upper.row - 3 : lower.row + 4, 0]) > 0.0)
    # Between the folds two stable cycles coexist: each persists in a time response from
    # its own orbit, with its own amplitude.
    v = 0.5 * (upper.speed + lower.speed)
    small = d.orbit(max(i for i in range(upper.row) if d.speed[i] < v and d.stable[i]))
    large = d.orbit(min(i for i in range(lower.row + 1, len(d)) if d.speed[i] > v and d.stable[i]))
    peaks = []
    for o in (small, large):
        sim = br.simulate(S_SHAPED, v, 20.0, 1e-3, x0=o.state0, **MODEL)
        peaks.append(float(np.max(np.abs(sim["y_f"][sim.t > 18.0]))))
    assert peaks[1] - peaks[0] > 0.3e-3, peaks  # m: two different cycles


def test_a_branch_through_a_simulated_orbit_is_the_hopf_branch():
    d = br.bifurcation_diagram(FLANGED, (55.0, 80.0), start_speeds=[75.0])
    assert d.branches == 2 and d.hopf_types == ("supercritical", "")
    hopf = d.branch == 0
    seeded = d.branch == 1
    # Followed down and up from 75 m/s: the same cycles as the branch from the Hopf point,
    # down to the straight running. A seeded point's cycle, solved again at its speed from
    # the nearest point of the Hopf branch, is the seeded one; and its smallest cycle lies
    # on the Hopf branch too.
    rows = np.flatnonzero(seeded)
    hopf_rows = np.flatnonzero(hopf)
    for v in (62.0, 70.5, 78.0):
        i = int(rows[np.argmin(np.abs(d.speed[rows] - v))])
        j = int(hopf_rows[np.argmin(np.abs(d.speed[hopf_rows] - d.speed[i]))])
        again = br.periodic_orbit(FLANGED, float(d.speed[i]), d.state0[j], d.period[j], **MODEL)
        a, b = again.amplitude["y_r"], d.amplitude[i, 1]
        assert abs(a - b) <= 1e-6 * a, (d.speed[i], a, b)
    low = int(np.argmin(d.speed[seeded]))
    a_low, v_low = d.amplitude[seeded][low, 0], d.speed[seeded][low]
    assert a_low < 2e-4  # m: followed down to the Hopf point's small cycles
    small = d.amplitude[hopf][:, 0] < 2e-3
    v_hopf = np.interp(a_low, d.amplitude[hopf][small, 0], d.speed[hopf][small])
    assert abs(v_low - v_hopf) <= 1e-6 * v_hopf
    with pytest.raises(ValueError, match=r"start_speeds\[0\] = 50\.0 is invalid"):
        br.bifurcation_diagram(FLANGED, (55.0, 80.0), start_speeds=[50.0])


def test_an_orbit_whose_trivial_multiplier_misses_by_more_than_1e_6_warns():
    # Polach's spin switch is a kink no step is cut at: the orbit's monodromy matrix stays
    # 1e-5 off, which the result says; SHE's orbit on the same bogie does not warn.
    with pytest.warns(br.TrivialMultiplierWarning, match=r"1 of 1 orbits .* V = 62\.0000"):
        orbit = br.periodic_orbit(FLANGED, 62.0, contact="kalker", creep_law="polach")
    assert abs(orbit.trivial_multiplier - 1.0) > 1e-6
    orbit = br.periodic_orbit(FLANGED, 62.0, **MODEL)  # warnings are errors in the suite
    assert abs(orbit.trivial_multiplier - 1.0) <= 1e-6
