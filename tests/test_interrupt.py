"""Ctrl-C (SIGINT) and other signals stop a long time response (and its contact history)
promptly.

``simulate`` runs in Rust without the GIL; the core checks between chunks of steps whether
a signal's Python handler raised, ends the run and raises that exception. Without the
checks a signal waits until the run returns: tens of seconds for the runs below.
"""

from __future__ import annotations

import signal
import sys
import time
from pathlib import Path

import pytest
from signals import interrupt

import bogie_rs as br

#: Most a run may take to stop after the signal, s (the promise: within 0.5 s).
STOP_WITHIN = 0.5

#: The runs: each lasts tens of seconds (16.7 million output steps of 0.1 ms, the most
#: one call accepts, at a speed below the critical one so that the response stays in the
#: model's range to the end).
RUNS = {
    "kalker rk4": "contact='kalker'",
    "kalker dopri5": "contact='kalker', method='dopri5', rtol=1e-12, atol=1e-15",
}


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child needs POSIX signals")
@pytest.mark.parametrize("options", RUNS.values(), ids=list(RUNS))
def test_ctrl_c_stops_a_long_simulation_within_half_a_second(tmp_path: Path, options: str) -> None:
    line, elapsed = interrupt(
        f"br.simulate(p, 50.0, 1670.0, 1e-4, {options})", tmp_path, setup="p = br.BogieParams()"
    )
    assert line == "interrupted"
    assert elapsed < STOP_WITHIN, f"took {elapsed:.2f} s to stop"


#: The loops of nonlinear hunting, each lasting several seconds: a continuation in small
#: steps (its Newton solves check between iterations), a sweep of many small steps and a
#: slow ramp (checked between runs and between the 10 s pieces of a deceleration).
LOOPS = {
    "continuation": (
        "br.bifurcation_diagram(p, (30.0, 120.0), ds=0.02, ds_max=0.02, max_points=4000)"
    ),
    "sweep": "br.nonlinear_critical_speed(p, method='sweep', step=0.01)",
    "ramp": "br.nonlinear_critical_speed(p, method='ramp', max_halvings=14, tol=1e-6)",
}


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child needs POSIX signals")
@pytest.mark.parametrize("call", LOOPS.values(), ids=list(LOOPS))
def test_ctrl_c_stops_the_nonlinear_loops_within_half_a_second(tmp_path: Path, call: str) -> None:
    setup = "p = br.BogieParams().replace(flange_stiffness=1.46e7)"
    line, elapsed = interrupt(call, tmp_path, setup=setup)
    assert line == "interrupted"
    assert elapsed < STOP_WITHIN, f"took {elapsed:.2f} s to stop"


class Alarm(Exception):
    """What the test's SIGALRM handler raises."""


def raise_alarm(signum: int, frame: object) -> None:
    raise Alarm(f"signal {signum}")


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs signal.setitimer")
def test_the_exception_a_signal_handler_raises_is_the_one_simulate_raises() -> None:
    # Not only KeyboardInterrupt: whatever the handler raised ends the run and comes out
    # of simulate, here after 0.3 s of a run of tens of seconds (in this process, whose
    # main thread runs the test).
    previous = signal.signal(signal.SIGALRM, raise_alarm)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.3)
        start = time.monotonic()
        with pytest.raises(Alarm, match="signal"):
            br.simulate(br.BogieParams(), 50.0, 1670.0, 1e-4, contact="kalker")
        elapsed = time.monotonic() - start
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
    assert elapsed < 0.3 + STOP_WITHIN, f"took {elapsed:.2f} s to stop"


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs signal.setitimer")
def test_a_signal_stops_contact_history_too() -> None:
    # One million samples of contact: about 15 s of work without the checks.
    sim = br.simulate(br.BogieParams(), 50.0, 100.0, 1e-4)
    previous = signal.signal(signal.SIGALRM, raise_alarm)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.3)
        start = time.monotonic()
        with pytest.raises(Alarm, match="signal"):
            br.contact_history(sim)
        elapsed = time.monotonic() - start
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
    assert elapsed < 0.3 + STOP_WITHIN, f"took {elapsed:.2f} s to stop"


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs signal.setitimer")
def test_a_handler_that_does_not_raise_lets_the_run_finish() -> None:
    # A signal whose handler returns normally is no request to stop: the run ends at t_end
    # with the same samples as one without the signal.
    calls: list[int] = []
    previous = signal.signal(signal.SIGALRM, lambda signum, frame: calls.append(signum))
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.02, 0.02)
        sim = br.simulate(br.BogieParams(), 50.0, 30.0, 1e-4, contact="kalker")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
    assert calls, "the run ended before the first alarm"
    quiet = br.simulate(br.BogieParams(), 50.0, 30.0, 1e-4, contact="kalker")
    assert sim.status == 0 and sim.t.size == 300_001
    assert (sim.y == quiet.y).all()
