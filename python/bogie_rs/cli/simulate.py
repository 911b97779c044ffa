"""``bogie-rs simulate``: the time response at one speed or along a speed ramp (the linear
model of eq 15, or the nonlinear model of section 4), its peaks and measured growth rate
beside the largest eigenvalue real part, optionally written to a file and plotted."""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import FlangeClearanceWarning, NonFiniteError
from ..model import STATE_NAMES, STATE_UNITS, eigenvalues
from ..simulate import DEFAULT_X0, METHOD_ALIASES, METHODS, Simulation, simulate
from .arguments import law, load_params, name_option, output_suffix, parse_state, plot_file
from .options import AddParser, add_json, add_law, add_source
from .output import kmh_given, print_header, print_json

__all__ = [
    "DEFAULT_DT",
    "DEFAULT_T_END",
    "Measured",
    "add_command",
    "growth_rate",
    "measure",
    "run",
    "simulation_json",
]

DEFAULT_T_END = 10.0
"""Default end time of ``bogie-rs simulate``, s (the span of the paper's figures 2-3)."""
DEFAULT_DT = 1e-3
"""Default time step of ``bogie-rs simulate``, s."""

STEADY = 0.01
"""A response is "steady" if its amplitude changes by less than this fraction over the
second half of the run (growth rate x half the run time)."""

# Library argument names that the CLI spells differently: an error raised by the library's
# own check of one of them is prefixed by the option the user typed.
_RENAMED = {"V": "--speed", "flange_width": "--flange-width"}
_RAMP_NAMES = {"V": "--ramp", "v_start": "--ramp", "v_end": "--ramp", "rate": "--ramp"}


def add_command(add_parser: AddParser) -> None:
    """The ``simulate`` command and its options."""
    sm = add_parser(
        "simulate",
        help="time response at one speed or along a ramp (linear or nonlinear model), "
        "CSV/npz and a plot",
        description="Time response of the bogie (bogie_rs.simulate) at a constant speed "
        "(--speed) or along a speed ramp (--ramp): the linear model of eq 15 with the "
        "simplified contact, or the nonlinear model of section 4 with --contact kalker, a "
        "saturating creep law or a flange (--set flange_stiffness=...). Prints the peaks of "
        "|y_f| and |y_r| and a growth rate measured on the peaks of |y_f| over the second "
        "half of the run, beside the largest eigenvalue real part at a constant speed.",
    )
    add_source(sm, "give it with --speed V (m/s) or --ramp V_START V_END RATE")
    add_law(
        sm,
        "simplified (default): the linear model, eq 15; kalker: the nonlinear model of "
        "section 4 (Kalker's creep forces on the Hertz ellipse of the current position)",
    )
    speed = sm.add_mutually_exclusive_group(required=True)
    speed.add_argument("--speed", type=float, metavar="V", help="constant speed, m/s (> 0)")
    speed.add_argument(
        "--ramp",
        type=float,
        nargs=3,
        metavar=("V_START", "V_END", "RATE"),
        help="speed ramp V(t) = V_START + RATE t (m/s, m/s^2) until it reaches V_END (m/s), "
        "then held; RATE < 0 brakes, e.g. --ramp 111.1 27.8 -1.389 (400 to 100 km/h at "
        "5 km/h per second)",
    )
    sm.add_argument(
        "--flange-width",
        type=float,
        default=0.0,
        metavar="W",
        help="smoothing width of the flange law, m (default 0: the exact dead band); the "
        "flange itself is --set flange_stiffness=K (N/m)",
    )
    sm.add_argument(
        "--t-end",
        type=float,
        default=DEFAULT_T_END,
        metavar="T",
        help="end time, s (default %(default)s)",
    )
    sm.add_argument(
        "--dt",
        type=float,
        default=DEFAULT_DT,
        metavar="DT",
        help="time step of rk4 and analytic, output spacing of every method, s "
        "(default %(default)s)",
    )
    sm.add_argument(
        "--method",
        default="rk4",
        metavar="{" + ",".join(METHODS) + "}",
        help="rk4: classical Runge-Kutta, fixed step --dt (default, the paper's); dopri5 "
        "(or RK45): adaptive Dormand-Prince 5(4); analytic: expm(A t) x0, linear model only",
    )
    start = sm.add_mutually_exclusive_group()
    start.add_argument(
        "--x0",
        metavar="STATE",
        help="initial state, 8 comma-separated numbers "
        f"{','.join(STATE_NAMES)} (m, rad, m/s, rad/s)",
    )
    start.add_argument(
        "--offset",
        type=float,
        metavar="Y",
        help="initial lateral displacement y_f of the front wheelset, m, everything else at "
        f"rest (default {DEFAULT_X0[0]:g} m)",
    )
    sm.add_argument(
        "--rtol", type=float, metavar="R", help="relative tolerance of dopri5 (default 1e-8)"
    )
    sm.add_argument(
        "--atol",
        type=float,
        metavar="A",
        help="absolute tolerance of dopri5, state units m, rad, m/s, rad/s (default 1e-12)",
    )
    sm.add_argument(
        "--max-steps", type=int, metavar="N", help="step cap of dopri5 (default 10000000)"
    )
    sm.add_argument(
        "--out",
        metavar="FILE",
        help="write the response: .csv (t and the 8 states, SI units) or .npz (Simulation.save)",
    )
    sm.add_argument(
        "--plot",
        metavar="FILE",
        help="plot y_f, y_r, psi_f, psi_r against time to FILE (.png, .svg, .pdf...; "
        "needs the plot extra)",
    )
    add_json(sm, "no growth rate measured")
    sm.set_defaults(func=run)


def growth_rate(sim: Simulation, state: str = "y_f") -> tuple[float, int] | None:
    """Measured growth rate of a time response, 1/s, and the number of peaks it rests on.

    The least-squares slope of ``ln |x(t_k)|`` over the local maxima ``t_k`` of ``|x|``
    (``x`` = ``sim[state]``) in the second half of the response, where the least damped
    mode dominates: for one oscillating mode ``A exp(s t) sin(w t + phi)`` the maxima of
    ``|x|`` are ``pi / w`` apart and grow by ``exp(s pi / w)`` from one to the next, so
    the slope is ``s``, the real part of that mode's eigenvalue (up to the sampling of
    the peaks by the time step).

    Parameters
    ----------
    sim : Simulation
        The time response.
    state : str
        The state whose peaks are fitted (one of :data:`bogie_rs.STATE_NAMES`).

    Returns
    -------
    tuple of (float, int) or None
        The growth rate, 1/s, and the number of peaks; ``None`` when the second half has
        fewer than three peaks (too short a run, or no oscillation).
    """
    t = sim.t
    a = np.abs(sim[state])
    late = t >= 0.5 * t[-1]
    t, a = t[late], a[late]
    if a.size < 3:
        return None
    inner = a[1:-1]
    peaks = np.flatnonzero((inner > a[:-2]) & (inner >= a[2:]) & (inner > 0.0)) + 1
    if peaks.size < 3:
        return None
    slope = np.polyfit(t[peaks], np.log(a[peaks]), 1)[0]
    return float(slope), int(peaks.size)


@dataclass(frozen=True)
class Measured:
    """What the command line measures on a time response."""

    peaks: dict[str, tuple[float, float]]
    """``y_f`` and ``y_r``: the largest ``|x|``, m, and its time, s."""
    rate: tuple[float, int] | None
    """:func:`growth_rate` of ``y_f``: 1/s, and the number of peaks fitted."""
    response: str | None
    """``"grows"``, ``"decays"``, ``"steady"`` (see :data:`STEADY`), ``None`` unmeasured."""
    max_real_part: float | None
    """The largest eigenvalue real part of the run's model linearised at the centred
    position, at its speed, 1/s (:func:`bogie_rs.eigenvalues` with the run's contact, Hertz
    coefficients, creepages and creep law); ``None`` for a speed that varies, or a flange
    that pushes at y = 0 (a smoothing wider than twice the clearance)."""


def _linearised_at_rest(sim: Simulation) -> bool:
    """Whether ``eigenvalues(params, V, contact=, hertz=, creepage=, creep_law=)`` is the
    run's model linearised at the centred position: a constant speed, and no flange force
    near y = 0 (no flange, or its dead band, smoothed over ``flange_width``, clear of the
    centre). The creepages and the creep law are the run's own: ``eigenvalues`` takes the
    law's slope at zero creepage (Polach's 2005 factors scale it)."""
    p = sim.params
    return sim.V is not None and (
        p.flange_stiffness == 0.0 or p.flange_clearance > 0.5 * sim.flange_width
    )


def measure(sim: Simulation) -> Measured:
    """The peaks, growth rate and verdict of a time response, and the largest eigenvalue
    real part of its model linearised at y = 0 (the run's contact, creepages and creep
    law's slope at zero creepage) when the speed is constant.

    Parameters
    ----------
    sim : Simulation
        The time response.

    Returns
    -------
    Measured
        What the text and JSON of ``simulate`` report.
    """
    peaks = {}
    for name in ("y_f", "y_r"):
        a = np.abs(sim[name])
        k = int(np.argmax(a))
        peaks[name] = (float(a[k]), float(sim.t[k]))
    rate = growth_rate(sim)
    max_real_part = None
    if sim.V is not None and _linearised_at_rest(sim):
        lam = eigenvalues(
            sim.params,
            sim.V,
            contact=sim.contact,
            hertz=sim.hertz,
            creepage=sim.creepage,
            creep_law=sim.creep_law,
        )
        max_real_part = float(lam.real.max())
    if rate is None:
        verdict = None
    elif abs(rate[0]) * 0.5 * sim.t[-1] < STEADY:
        verdict = "steady"
    else:
        verdict = "grows" if rate[0] > 0 else "decays"
    return Measured(peaks, rate, verdict, max_real_part)


def simulation_json(
    sim: Simulation,
    *,
    dt: float,
    written_to: str | None,
    plot: str | None,
    notes: list[str] | None = None,
) -> dict[str, Any]:
    """The JSON of ``simulate``.

    Parameters
    ----------
    sim : Simulation
        The time response.
    dt : float
        The ``--dt`` given, s.
    written_to, plot : str or None
        The ``--out`` and ``--plot`` files, if any.
    notes : list of str or None
        The warnings of the run (:class:`bogie_rs.FlangeClearanceWarning`).

    Returns
    -------
    dict
        The run (speed or speed range, time span, method, contact law, creep law, model,
        status, initial state, samples, steps, dopri5 statistics), what :func:`measure`
        finds, the warnings, the files and the parameter set.
    """
    m = measure(sim)
    out = sim.to_dict()
    params = out.pop("params")
    return {
        **out,
        "dt_s": dt,  # the step asked for (a dopri5 response has no fixed one)
        "growth_rate_1_s": None if m.rate is None else m.rate[0],
        "growth_rate_peaks": None if m.rate is None else m.rate[1],
        "response": m.response,
        "linear_max_real_part_1_s": m.max_real_part,
        "warnings": list(notes or []),
        "written_to": written_to,
        "plot": plot,
        "params": params,
    }


def _run_simulation(args: argparse.Namespace) -> tuple[Simulation, list[str]]:
    """Check the options of ``simulate`` and run it (errors name the options): the
    response and the text of its warnings."""
    p = load_params(args)
    contact_law = law(args)
    method = args.method
    tolerances = {"--rtol": args.rtol, "--atol": args.atol, "--max-steps": args.max_steps}
    given = [flag for flag, value in tolerances.items() if value is not None]
    if given and METHOD_ALIASES.get(method, method) != "dopri5":
        raise ValueError(
            f"{', '.join(given)}: the tolerances and the step cap belong to --method dopri5 "
            f"(adaptive); --method {method} takes fixed steps of --dt"
        )
    options = dict(_RENAMED)
    speed: Any = args.speed
    if args.ramp is not None:
        speed = tuple(args.ramp)
        options.update(_RAMP_NAMES)
    if args.x0 is not None:
        x0: list[float] = parse_state(args.x0)
    else:
        x0 = DEFAULT_X0.tolist()
        if args.offset is not None:
            x0[0] = args.offset
            options["x0"] = "--offset"
    output_suffix(args.out, "--out", (".csv", ".npz"))
    plot_file(args.plot)
    extra: dict[str, Any] = {}
    for key, value in (("rtol", args.rtol), ("atol", args.atol), ("max_steps", args.max_steps)):
        if value is not None:
            extra[key] = value
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", FlangeClearanceWarning)
            sim = simulate(
                p,
                speed,
                args.t_end,
                args.dt,
                x0=np.array(x0),
                method=method,
                flange_width=args.flange_width,
                **contact_law,
                **extra,
            )
    except (ValueError, TypeError) as exc:
        raise type(exc)(name_option(str(exc), options)) from None
    notes = [str(w.message) for w in caught if issubclass(w.category, FlangeClearanceWarning)]
    for w in caught:  # any other warning goes on as it came
        if not issubclass(w.category, FlangeClearanceWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return sim, notes


def _speed_text(sim: Simulation) -> str:
    """``V = 65 m/s = 234 km/h``, or the ramp's ends: ``V from ... to ...``."""
    if sim.V is not None:
        return f"V = {kmh_given(sim.V)}"
    return f"V from {kmh_given(float(sim.speed[0]))} to {kmh_given(float(sim.speed[-1]))}"


def _model_line(sim: Simulation) -> str | None:
    """What the nonlinear model adds to the contact law, or ``None`` for the defaults."""
    parts = []
    if sim.creep_law.name != "linear":
        parts.append(f"creep law {sim.creep_law} (friction {sim.params.friction:g})")
    if sim.creepage != "paper":
        parts.append(f"{sim.creepage} creepages")
    k0 = sim.params.flange_stiffness
    if k0 > 0.0:
        width = f", smoothed over {sim.flange_width:g} m" if sim.flange_width > 0.0 else ""
        parts.append(
            f"flange {k0:g} N/m beyond the clearance {sim.params.flange_clearance:g} m{width}"
        )
    return "; ".join(parts) or None


def run(args: argparse.Namespace) -> int:
    """Run ``simulate``."""
    try:
        sim, notes = _run_simulation(args)
    except NonFiniteError as exc:
        if args.json and exc.partial is not None:
            # the response up to where it stopped (status -1), then the failure (exit 3)
            print_json(simulation_json(exc.partial, dt=args.dt, written_to=None, plot=None))
        raise
    if args.out:
        sim.save(args.out)
    if args.plot:
        import matplotlib.pyplot as plt

        from ..plotting import plot_time_history

        fig, grid = plt.subplots(2, 2, figsize=(10.0, 6.5), sharex=True, layout="constrained")
        for ax, name in zip(grid.flat, STATE_NAMES[:4], strict=True):
            plot_time_history(sim, coordinate=name, ax=ax)
        fig.suptitle(f"Time responses at {_speed_text(sim)}")
        fig.savefig(args.plot)
        plt.close(fig)
    if args.json:
        data = simulation_json(sim, dt=args.dt, written_to=args.out, plot=args.plot, notes=notes)
        print_json(data)
        _print_notes(notes)
        return 0
    m = measure(sim)
    linear = sim.model == "linear"
    what = f"time response at {_speed_text(sim)}"
    if not linear and sim.contact == "simplified":
        what += ", nonlinear model"
    print_header(args, what, nonlinear=linear or sim.contact == "kalker")
    extra = _model_line(sim)
    if extra:
        print(f"  {extra}")
    if sim.V is None:
        print(f"  speed ramp: {args.ramp[2]:g} m/s^2, held at the end")
    print(f"method {sim.method}, dt = {args.dt:g} s, t_end = {sim.t[-1]:g} s: {len(sim)} samples")
    if sim.stats:
        st = sim.stats
        events = f", {st['events']} flange contacts located" if st.get("events") else ""
        print(
            f"  dopri5: {st['accepted']} accepted and {st['rejected']} rejected steps, "
            f"{st['evaluations']} right-hand-side evaluations{events}"
        )
    else:
        print(f"  {len(sim) - 1} steps of {args.dt:g} s")
    nonzero = [
        f"{n} = {v:g} {u}"
        for n, v, u in zip(STATE_NAMES, sim.y[:, 0], STATE_UNITS, strict=True)
        if v
    ]
    rest = " (others 0)" if 0 < len(nonzero) < len(STATE_NAMES) else ""
    print(f"initial state: {', '.join(nonzero) or 'at rest, centred'}{rest}")
    for name in ("y_f", "y_r"):
        peak, at = m.peaks[name]
        print(f"peak |{name}| = {peak:.4e} m at t = {at:.3f} s")
    if m.rate is None:
        print("growth rate: not measured (fewer than 3 peaks of |y_f| in the second half)")
    else:
        s, n = m.rate
        if m.response == "steady":
            what = "steady: the amplitude changes by less than 1 % over the second half"
        elif s > 0:
            what = f"grows, doubling in {math.log(2.0) / s:.3g} s"
        else:
            what = f"decays, halving in {math.log(2.0) / -s:.3g} s"
        print(f"response {what}: growth rate {s:+.4f} 1/s (fit to {n} peaks of |y_f|, second half)")
    if m.max_real_part is not None:
        if sim.contact == "kalker":
            lin = "Kalker contact linearised at y = 0"
        elif linear:
            lin = "linear model"
        else:
            lin = "the model linearised at y = 0"
        print(f"  largest eigenvalue real part at this speed ({lin}): {m.max_real_part:+.4f} 1/s")
    print(f"status: {sim.message}")
    if args.out:
        print(f"written to {args.out}")
    if args.plot:
        print(f"plot written to {args.plot}")
    _print_notes(notes)
    return 0


def _print_notes(notes: list[str]) -> None:
    """The warnings of the run on stderr, after the report."""
    sys.stdout.flush()
    for note in notes:
        print(f"bogie-rs: warning: {note}", file=sys.stderr)
