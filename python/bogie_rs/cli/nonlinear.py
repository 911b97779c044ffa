"""``bogie-rs nonlinear``: the nonlinear critical speed V_nl (the lowest speed at which a
stable hunting motion exists beside the stable straight running) beside the linear V_cr,
the Hopf type, the amplitude and frequency of the hunting at V_nl, and for the
continuation a plot of the bifurcation diagram."""

from __future__ import annotations

import argparse
import math
from typing import Any

from .. import _checks
from ..linear_stability import critical_speed
from .arguments import law, load_params, name_option, plot_file
from .options import AddParser, add_json, add_law, add_source
from .output import KMH_PER_MS, kmh, print_header, print_json

__all__ = [
    "DEFAULT_FLANGE_WIDTH",
    "DEFAULT_RANGE",
    "METHODS",
    "add_command",
    "default_range",
    "run",
]

METHODS = ("continuation", "ramp", "sweep")
"""The ways of finding V_nl (``method=`` of :func:`bogie_rs.nonlinear_critical_speed`)."""
DEFAULT_RANGE = (0.5, 1.5)
"""The default speed range, as fractions of the linear critical speed V_cr."""
DEFAULT_FLANGE_WIDTH = 0.0
"""The default smoothing width of the flange law, m (that of the nonlinear-hunting
functions)."""

# Library argument names that the CLI spells differently.
_RENAMED = {
    "v_range": "--v-min/--v-max",
    "flange_width": "--flange-width",
    "method": "--method",
}


def add_command(add_parser: AddParser) -> None:
    """The ``nonlinear`` command and its options."""
    nl = add_parser(
        "nonlinear",
        help="nonlinear critical speed (stable hunting below V_cr), Hopf type, bifurcation diagram",
        description="Nonlinear critical speed V_nl (bogie_rs.nonlinear_critical_speed): the "
        "lowest speed at which a stable hunting motion (a periodic orbit of the nonlinear "
        "model) exists beside the stable straight running, the linear critical speed V_cr, "
        "the type of the Hopf point (subcritical: V_nl < V_cr), and the amplitude and "
        "frequency of the hunting at V_nl. With --method continuation (the default) the "
        "branch of periodic orbits is followed over the speed range; ramp and sweep run "
        "time responses.",
    )
    add_source(nl, "the speed range is --v-min V --v-max V (m/s)")
    add_law(
        nl,
        "kalker (default): Kalker's creep forces on the Hertz ellipse of the current "
        "position; simplified: the creep coefficients of eq 6",
        "creep-force law: she (default, Shen-Hedrick-Elkins), polach or linear (then only "
        "the flange limits the hunting)",
    )
    nl.set_defaults(contact="kalker", creep_law="she")
    nl.add_argument(
        "--v-min",
        type=float,
        default=None,
        metavar="V",
        help=f"lower end of the speed range, m/s (default {DEFAULT_RANGE[0]:g} V_cr)",
    )
    nl.add_argument(
        "--v-max",
        type=float,
        default=None,
        metavar="V",
        help=f"upper end of the speed range, m/s (default {DEFAULT_RANGE[1]:g} V_cr)",
    )
    nl.add_argument(
        "--method",
        default="continuation",
        choices=METHODS,
        help="continuation (default): follow the branch of periodic orbits from the Hopf "
        "point; ramp: slow speed ramps down from hunting; sweep: time responses at speeds "
        "stepped down and up",
    )
    nl.add_argument(
        "--flange-width",
        type=float,
        default=DEFAULT_FLANGE_WIDTH,
        metavar="W",
        help="smoothing width of the flange law, m (default %(default)g); the flange "
        "itself is --set flange_stiffness=K (N/m)",
    )
    nl.add_argument(
        "--plot",
        metavar="FILE",
        help="plot the bifurcation diagram (peak |y_f| against V) to FILE (.png, .svg, "
        ".pdf...; --method continuation; needs the plot extra)",
    )
    add_json(nl, "no stable hunting in the range")
    nl.set_defaults(func=run)


def default_range(linear_speed: float) -> tuple[float, float]:
    """The default speed range around the linear critical speed.

    Parameters
    ----------
    linear_speed : float
        V_cr, m/s.

    Returns
    -------
    tuple of float
        :data:`DEFAULT_RANGE` times V_cr, m/s.

    Raises
    ------
    ValueError
        V_cr is not a finite speed > 0 (stable up to the search limit, or unstable at any
        speed): the range must be given.
    """
    if not (math.isfinite(linear_speed) and linear_speed > 0.0):
        raise ValueError(
            f"--v-min/--v-max: the default range is {DEFAULT_RANGE[0]:g} to "
            f"{DEFAULT_RANGE[1]:g} V_cr, but the linear critical speed is {linear_speed:g} "
            "m/s; give the speed range with --v-min V --v-max V (m/s)"
        )
    return DEFAULT_RANGE[0] * linear_speed, DEFAULT_RANGE[1] * linear_speed


def _speed_range(args: argparse.Namespace, contact_law: Any, params: Any) -> tuple[float, float]:
    """``(v_min, v_max)``, m/s: as given, or around V_cr where not given."""
    v_min, v_max = args.v_min, args.v_max
    if v_min is None or v_max is None:
        lo, hi = default_range(critical_speed(params, **contact_law))
        v_min = lo if v_min is None else v_min
        v_max = hi if v_max is None else v_max
    for flag, v in (("--v-min", v_min), ("--v-max", v_max)):
        try:
            _checks.positive(flag.lstrip("-").replace("-", "_"), v, "m/s")
        except ValueError as exc:
            raise ValueError(f"{flag}: {exc}") from None
    if not v_min < v_max:
        raise ValueError(f"--v-min {v_min:g} --v-max {v_max:g}: v_min must be below v_max (m/s)")
    return float(v_min), float(v_max)


def _check_plot(path: str | None, method: str) -> None:
    """Refuse ``--plot`` before the run: another method than the continuation, or a file
    matplotlib cannot write (:func:`.arguments.plot_file`)."""
    if path is not None and method != "continuation":
        raise ValueError(
            f"--plot {path}: the bifurcation diagram comes from --method continuation "
            f"(--method {method} follows no branch)"
        )
    plot_file(path)


def _speed_line(label: str, v: float) -> str:
    return f"{label} = {kmh(v)}" if math.isfinite(v) else f"{label} = not found"


def run(args: argparse.Namespace) -> int:
    """Run ``nonlinear``; the JSON is :meth:`bogie_rs.NonlinearCriticalSpeed.to_dict` with
    ``v_min_m_s``, ``v_max_m_s`` and ``plot``."""
    # The periodic orbits' module is loaded only by this command.
    from ..periodic import nonlinear_critical_speed

    p = load_params(args)
    contact_law = law(args)
    v_min, v_max = _speed_range(args, contact_law, p)
    _check_plot(args.plot, args.method)
    try:
        # Without a range given, the ramp and the sweep start at their own 1.05 V_cr.
        own = args.method != "continuation" and args.v_min is None and args.v_max is None
        result = nonlinear_critical_speed(
            p,
            method=args.method,
            v_range=None if own else (v_min, v_max),
            flange_width=args.flange_width,
            **contact_law,
        )
    except (ValueError, TypeError) as exc:
        raise type(exc)(name_option(str(exc), _RENAMED)) from None
    if args.plot:
        import matplotlib.pyplot as plt

        if result.diagram is None:
            raise ValueError(f"--plot {args.plot}: the continuation returned no diagram")
        ax = result.diagram.plot()
        figure = ax.get_figure(root=True)
        assert figure is not None  # an Axes drawn by plot() lies on a figure
        figure.savefig(args.plot)
        plt.close(figure)
    if args.json:
        data = result.to_dict()
        params = data.pop("params")
        extra = {"v_min_m_s": v_min, "v_max_m_s": v_max, "plot": args.plot}
        print_json({**data, **extra, "params": params})
        return 0
    print_header(
        args, f"nonlinear hunting, method {args.method}", nonlinear=args.contact == "kalker"
    )
    print(f"speed range {kmh(v_min)} to {kmh(v_max)}, flange width {args.flange_width:g} m")
    print(f"linear critical speed     {_speed_line('V_cr', result.linear_speed)}")
    print(f"nonlinear critical speed  {_speed_line('V_nl', result.speed)}")
    print(f"Hopf point: {result.hopf_type or 'type not known'}")
    if math.isfinite(result.speed):
        print(
            f"stable hunting at V_nl: peak |y_f| = {result.amplitude * 1e3:.3f} mm, "
            f"f = {result.frequency:.4f} Hz"
        )
        margin = result.margin
        print(f"margin V_cr - V_nl = {margin:.4f} m/s = {margin * KMH_PER_MS:.2f} km/h")
    else:
        print("no stable hunting motion found in the speed range")
    if result.diagram is not None:
        d = result.diagram
        kinds = [sp.kind for sp in d.special_points]
        special = ", ".join(f"{kinds.count(k)} {k}" for k in dict.fromkeys(kinds)) or "none"
        branches = f"{d.branches} branch" + ("" if d.branches == 1 else "es")
        print(f"diagram: {len(d)} orbits on {branches}; special points: {special}")
    if args.plot:
        print(f"plot written to {args.plot}")
    return 0
