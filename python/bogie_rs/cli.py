"""The ``bogie-rs`` command line.

    bogie-rs critical-speed [--params FILE] [--set NAME=VALUE ...] [--v-max V] [--json]
    bogie-rs eigen --speeds 55:65:11 [--params FILE] [--set NAME=VALUE ...] [--json]
    bogie-rs params [--params FILE] [--set NAME=VALUE ...]
    bogie-rs sensitivities [--params FILE] [--set NAME=VALUE ...] [--top N] [--json]
    bogie-rs optimise --bound NAME:LO:HI [--bound ...] [--params FILE] [--set ...] [--json]
    bogie-rs paper --out DIR [--params FILE] [--set NAME=VALUE ...] [--quick] [--format png,svg]

Speeds are in m/s; every parameter is in SI units (``bogie-rs params --help`` lists them).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import __version__, _checks
from .errors import NumericalError
from .maps import stability_map
from .model import STATE_NAMES, eigenvalues, modal_properties
from .params import PARAMETERS, BogieParams
from .sensitivity import sensitivities
from .stability import DEFAULT_V_MAX, critical_mode, hopf_points, stability_intervals

KMH_PER_MS = 3.6


def _parse_set(items: Sequence[str]) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ValueError(f"--set {item!r}: expected NAME=VALUE, e.g. --set k_x=2e6")
        try:
            out[name] = float(value)
        except ValueError:
            raise ValueError(f"--set {item!r}: {value!r} is not a number") from None
    return out


def _params(args: argparse.Namespace) -> BogieParams:
    base = BogieParams.load(args.params) if args.params else BogieParams()
    changes = _parse_set(args.set)
    return base.replace(**changes) if changes else base


def _parse_speeds(text: str) -> np.ndarray:
    """``a:b:n`` (n evenly spaced speeds from a to b inclusive), ``a,b,c`` or one number."""
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1:
                raise ValueError
            return np.linspace(start, stop, count)
        return np.array([float(s) for s in text.split(",")])
    except ValueError:
        raise ValueError(
            f"--speeds {text!r}: expected START:STOP:COUNT (e.g. 55:65:11), "
            "a comma-separated list or one speed, in m/s"
        ) from None


def _json_float(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _print_header(args: argparse.Namespace, what: str) -> None:
    """The first two lines of a text report: version, what is computed and with which
    contact law, and where the parameters came from (file, --set overrides)."""
    law_text = "simplified contact (eq 6)"
    if args.contact == "kalker":
        law_text = f"Kalker contact linearised at the centred position ({args.hertz} Hertz)"
    print(f"bogie_rs {__version__}: {what}, {law_text}")
    print(
        f"parameters: {args.params or 'built-in default set'}"
        + (f", with {' '.join(args.set)}" if args.set else "")
    )


def _cmd_critical_speed(args: argparse.Namespace) -> int:
    p = _params(args)
    v_max = args.v_max
    law = {"contact": args.contact, "hertz": args.hertz}
    intervals = stability_intervals(p, v_max, **law)
    points = hopf_points(p, v_max, **law)
    mode = critical_mode(p, v_max, **law)
    vcr = intervals[0][0] if intervals else math.inf
    if args.json:
        out: dict[str, Any] = {
            "critical_speed_m_s": _json_float(vcr),
            "critical_speed_km_h": _json_float(vcr * KMH_PER_MS),
            "stable_up_to_v_max": not intervals,
            "unstable_from_zero": bool(intervals) and intervals[0][0] == 0.0,
            "v_max_m_s": v_max,
            "contact": args.contact,
            "hertz": args.hertz if args.contact == "kalker" else None,
            "hunting_frequency_hz": mode.frequency if mode else None,
            "critical_eigenvalue": [mode.eigenvalue.real, mode.eigenvalue.imag] if mode else None,
            "leading_wheelset": mode.lead if mode else None,
            "mode_amplitude_front": mode.amplitude_front if mode else None,
            "mode_amplitude_rear": mode.amplitude_rear if mode else None,
            "mode_shape": {
                name: {"amplitude": float(a), "phase_deg": float(ph)}
                for name, a, ph in zip(STATE_NAMES[:4], mode.amplitude, mode.phase_deg, strict=True)
            }
            if mode
            else None,
            "rear_lag_deg": _json_float(mode.rear_lag_deg) if mode else None,
            "unstable_intervals_m_s": [list(iv) for iv in intervals],
            "hopf_points": [
                {
                    "speed_m_s": h.speed,
                    "frequency_hz": h.frequency,
                    "destabilising": h.destabilising,
                }
                for h in points
            ],
            "params": p.to_dict(),
        }
        print(json.dumps(out, indent=2))
        return 0
    _print_header(args, "linear 4-DOF bogie (Sen 2021)")
    if not intervals:
        kmh = v_max * KMH_PER_MS
        print(f"stable at every speed up to v_max = {v_max:g} m/s ({kmh:g} km/h): V_cr > v_max")
    elif vcr == 0.0:
        print("unstable at arbitrarily low speed: V_cr = 0 (no Hopf point; check det K)")
    else:
        print(f"critical speed     V_cr = {vcr:.4f} m/s = {vcr * KMH_PER_MS:.2f} km/h")
    if mode is not None:
        print(f"hunting frequency  f    = {mode.frequency:.4f} Hz")
        print(f"critical mode: {mode.describe()}")
        amp, ph = mode.amplitude, mode.phase_deg
        print(
            "  mode shape |y_f| |y_r| (m), |psi_f| |psi_r| (rad) per unit amplitude: "
            + ", ".join(f"{a:.3f}" for a in amp)
        )
        print("  phases (deg): " + ", ".join(f"{x + 0.0:.1f}" for x in ph))
        print(f"  phase: {mode.describe_phase()}")
    if intervals:
        spans = ", ".join(f"{a:.4f} - {b:.4f}" for a, b in intervals)
        print(f"unstable speed ranges in (0, {v_max:g}] m/s: {spans}")
    if points:
        print("Hopf points (all modes):")
        for h in points:
            kind = "destabilising" if h.destabilising else "restabilising"
            print(f"  V = {h.speed:10.4f} m/s  f = {h.frequency:8.4f} Hz  {kind}")
    return 0


def _cmd_eigen(args: argparse.Namespace) -> int:
    p = _params(args)
    speeds = _checks.speed_array(_parse_speeds(args.speeds), "--speeds")
    lam = eigenvalues(p, speeds, contact=args.contact, hertz=args.hertz)
    freq, zeta = modal_properties(lam)
    if args.json:
        rows = []
        for i, v in enumerate(speeds):
            rows.append(
                {
                    "speed_m_s": float(v),
                    "eigenvalues": [
                        {
                            "real_1_s": float(lam[i, j].real),
                            "imag_1_s": float(lam[i, j].imag),
                            "frequency_hz": float(freq[i, j]),
                            "damping_ratio": _json_float(float(zeta[i, j])),
                        }
                        for j in range(8)
                    ],
                }
            )
        print(json.dumps({"params": p.to_dict(), "speeds": rows}, indent=2))
        return 0
    print("eigenvalues of A(V) (eq 15), one line per mode (conjugate pairs shown once, Im >= 0)")
    print(f"{'V (m/s)':>9} {'Re (1/s)':>12} {'Im (1/s)':>12} {'f (Hz)':>9} {'zeta (-)':>10}")
    for i, v in enumerate(speeds):
        for j in range(8):
            if lam[i, j].imag < 0.0:
                continue
            flag = "  unstable" if lam[i, j].real > 0 else ""
            print(
                f"{v:9.3f} {lam[i, j].real:12.5f} {lam[i, j].imag:12.5f} "
                f"{freq[i, j]:9.4f} {zeta[i, j]:10.5f}{flag}"
            )
    return 0


def _parse_axis(text: str, flag: str) -> tuple[str, np.ndarray]:
    """``NAME:START:STOP:COUNT[:log|lin]`` -> (name, values)."""
    parts = text.split(":")
    usage = f"{flag} {text!r}: expected NAME:START:STOP:COUNT[:log], e.g. k_x:1e5:1e7:200:log"
    if len(parts) not in (4, 5):
        raise ValueError(usage)
    name = parts[0]
    try:
        start, stop, count = float(parts[1]), float(parts[2]), int(parts[3])
    except ValueError:
        raise ValueError(usage) from None
    scale = parts[4] if len(parts) == 5 else "lin"
    if count < 1 or scale not in ("log", "lin"):
        raise ValueError(usage)
    if scale == "log":
        if start <= 0 or stop <= 0:
            raise ValueError(f"{flag} {text!r}: a log axis needs START and STOP > 0")
        return name, np.geomspace(start, stop, count)
    return name, np.linspace(start, stop, count)


def _cmd_map(args: argparse.Namespace) -> int:
    import time

    p = _params(args)
    x_name, x = _parse_axis(args.x, "--x")
    y_name, y = _parse_axis(args.y, "--y")
    if args.out and not args.out.endswith((".csv", ".npz")):
        raise ValueError(f"--out {args.out!r}: the file name must end in .csv or .npz")
    t0 = time.perf_counter()
    m = stability_map(
        p, x_name, x, y_name, y, v_max=args.v_max, contact=args.contact, hertz=args.hertz
    )
    elapsed = time.perf_counter() - t0
    if args.out:
        m.save(args.out)
    finite = m.vcr[np.isfinite(m.vcr) & (m.vcr > 0)]
    print(
        f"stability map: {x_name} ({len(x)} values, {x[0]:g} .. {x[-1]:g}) x "
        f"{y_name} ({len(y)} values, {y[0]:g} .. {y[-1]:g}), {m.vcr.size} points in "
        f"{elapsed:.3f} s"
    )
    if finite.size:
        print(f"V_cr from {finite.min():.4f} to {finite.max():.4f} m/s")
    print(
        f"stable up to v_max = {args.v_max:g} m/s at {int(np.isinf(m.vcr).sum())} points; "
        f"unstable from zero at {int((m.vcr == 0).sum())} points"
    )
    if args.out:
        print(f"written to {args.out}")
    return 0


def _cmd_params(args: argparse.Namespace) -> int:
    if args.default and (args.params or args.set):
        raise ValueError("--default prints the built-in set: it excludes --params and --set")
    p = _params(args)
    source = args.params or "the built-in default set"
    sys.stdout.write(p.to_toml(header=f"bogie_rs parameter set, from {source} (SI units)"))
    return 0


def _parse_bound(text: str) -> tuple[str, tuple[float, float]]:
    """``NAME:LO:HI`` -> (name, (lo, hi)), SI units."""
    parts = text.split(":")
    usage = f"--bound {text!r}: expected NAME:LO:HI in SI units, e.g. k_x:1e5:5e6"
    if len(parts) != 3 or not parts[0]:
        raise ValueError(usage)
    try:
        return parts[0], (float(parts[1]), float(parts[2]))
    except ValueError:
        raise ValueError(usage) from None


def _cmd_optimise(args: argparse.Namespace) -> int:
    from .optimise import optimise

    p = _params(args)
    bounds: dict[str, tuple[float, float]] = {}
    for text in args.bound:
        name, pair = _parse_bound(text)
        if name in bounds:
            raise ValueError(f"--bound {name}: given twice")
        bounds[name] = pair
    scale = {"auto": None, "log": True, "linear": False}[args.scale]
    try:
        r = optimise(
            p,
            bounds,
            v_max=args.v_max,
            contact=args.contact,
            hertz=args.hertz,
            max_iter=args.max_iter,
            log_scale=scale,
        )
    except ImportError as exc:
        print(f"bogie-rs: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(r.to_dict(), indent=2))
        return 0
    names = list(r.bounds)
    units = {n: BogieParams.info(n).unit for n in names}
    _print_header(
        args,
        f"maximise the critical speed over {', '.join(names)} (L-BFGS-B, analytic gradients)",
    )
    for n in names:
        lo, hi = r.bounds[n]
        print(
            f"bound: {n} in [{lo:g}, {hi:g}] {units[n]} ({'log' if r.log_scale[n] else 'linear'})"
        )

    def point(q: BogieParams, vcr: float, active: dict[str, str | None] | None) -> str:
        speed = (
            "inf (stable up to v_max)"
            if vcr == math.inf
            else f"{vcr:.4f} m/s = {vcr * KMH_PER_MS:.2f} km/h"
        )
        vals = ", ".join(
            f"{n} = {getattr(q, n):.6g} {units[n]}"
            + (f" ({active[n]} bound)" if active and active[n] else "")
            for n in names
        )
        return f"V_cr = {speed}  at {vals}"

    print(f"start:   {point(r.start, r.start_critical_speed, None)}")
    print(f"optimum: {point(r.params, r.critical_speed, dict(r.active_bounds))}")
    print(f"status: {r.status} ({len(r.history) - 1} iterations, {r.n_evaluations} evaluations)")
    print("iterations:")
    head = "".join(f" {n + ' (' + units[n] + ')':>16}" for n in names)
    print(f"  {'iter':>4} {'V_cr (m/s)':>12} {'f (Hz)':>9}{head}  mode")
    for it in r.history:
        vals = "".join(f" {it.values[n]:16.6g}" for n in names)
        note = "switched" if it.mode_switch else ""
        if it.modes_cross:
            note = (note + ", " if note else "") + "two modes cross"
        line = f"  {it.iteration:4d} {it.critical_speed:12.4f} {it.frequency:9.4f}{vals}  {note}"
        print(line.rstrip())
    for line in r.message.splitlines():
        print(line)
    return 0


def _cmd_paper(args: argparse.Namespace) -> int:
    from .paper import write_paper_report

    p = _params(args)
    source = args.params or "the built-in default set"
    if args.set:
        source += f", with {' '.join(args.set)}"
    report = write_paper_report(
        args.out,
        p,
        quick=args.quick,
        formats=[f for f in args.format.split(",") if f.strip()],
        progress=True,
        source=source,
    )
    print(f"written {report} and {report.with_suffix('.html')}")
    return 0


def _cmd_sensitivities(args: argparse.Namespace) -> int:
    p = _params(args)
    if args.top is not None and args.top < 1:
        raise ValueError(f"--top {args.top}: expected a number of rows >= 1")
    law = {"contact": args.contact, "hertz": args.hertz}
    sens = sensitivities(p, v_max=args.v_max, **law)
    rows = sens.ranked()[: args.top]
    if args.json:
        out: dict[str, Any] = {
            "critical_speed_m_s": sens.critical_speed,
            "hunting_frequency_hz": sens.hunting_frequency,
            "v_max_m_s": args.v_max,
            "contact": args.contact,
            "hertz": args.hertz if args.contact == "kalker" else None,
            "sensitivities": [
                {
                    "parameter": r.name,
                    "value": r.value,
                    "unit": r.unit,
                    "dVcr_dp": r.d_speed,
                    "elasticity": r.elasticity,
                    "df_dp": r.d_frequency,
                }
                for r in rows
            ],
            "params": p.to_dict(),
        }
        print(json.dumps(out, indent=2))
        return 0
    _print_header(args, "sensitivities of the critical speed")
    vcr = sens.critical_speed
    print(f"critical speed     V_cr = {vcr:.4f} m/s = {vcr * KMH_PER_MS:.2f} km/h")
    print(f"hunting frequency  f    = {sens.hunting_frequency:.4f} Hz")
    mode = critical_mode(p, args.v_max, **law)
    if mode is not None:
        print(f"critical mode: {mode.describe()}; {mode.describe_phase()}")
    print(
        "exact derivatives at the critical Hopf point (left/right eigenvectors), ranked by "
        "|elasticity|;\nelasticity = (p / V_cr) dV_cr/dp: +0.5 means 1 % more p gives "
        "0.5 % more V_cr (first order)"
    )
    unit_w = max(len(r.unit) for r in rows)
    head = (
        f"{'parameter':<16} {'value':>11} {'unit':<{unit_w}} {'dV_cr/dp':>12} "
        f"{'elasticity':>10} {'df/dp':>12}"
    )
    print(head)
    units = (
        f"{'':<16} {'(SI)':>11} {'':<{unit_w}} {'(m/s /unit)':>12} {'(-)':>10} {'(Hz /unit)':>12}"
    )
    print(units)
    for r in rows:
        print(
            f"{r.name:<16} {r.value:>11.5g} {r.unit:<{unit_w}} {r.d_speed:>12.4e} "
            f"{r.elasticity:>+10.4f} {r.d_frequency:>12.4e}"
        )
    return 0


def _parameter_help() -> str:
    width = max(len(i.name) for i in PARAMETERS)
    lines = ["parameters (SI units):"]
    lines += [f"  {i.name:<{width}}  {i.unit:<8} {i.description}" for i in PARAMETERS]
    return "\n".join(lines)


def _add_v_max(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--v-max",
        type=float,
        default=DEFAULT_V_MAX,
        metavar="V",
        help="upper end of the speed range, m/s (default %(default)s)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for documentation and tests)."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--params", metavar="FILE", help="TOML parameter file (default: built-in set)"
    )
    common.add_argument(
        "--contact",
        choices=("simplified", "kalker"),
        default="simplified",
        help="creep law: eq 6 (default) or Kalker's theory linearised at the centred position",
    )
    common.add_argument(
        "--hertz",
        choices=("exact", "shabana"),
        default="exact",
        help="Hertz coefficients for --contact kalker: exact (default) or the paper's fit",
    )
    common.add_argument(
        "--set",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="override one parameter, SI units (repeatable), e.g. --set k_x=2e6",
    )
    parser = argparse.ArgumentParser(
        prog="bogie-rs",
        description="Hunting stability of a two-axle railway bogie (Sen 2021, 4-DOF linear model).",
        epilog=_parameter_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"bogie_rs {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    cs = sub.add_parser(
        "critical-speed",
        parents=[common],
        help="critical speed, hunting frequency, critical mode, unstable speed ranges",
        description="Exact critical speed (no speed grid), hunting frequency, which wheelset "
        "leads the critical mode, every Hopf point and the unstable speed ranges.",
    )
    _add_v_max(cs)
    cs.add_argument("--json", action="store_true", help="print JSON instead of text")
    cs.set_defaults(func=_cmd_critical_speed)

    ei = sub.add_parser(
        "eigen",
        parents=[common],
        help="eigenvalues (real part, frequency, damping ratio) over speed",
        description="Eigenvalues of the state matrix A(V) over speed.",
    )
    ei.add_argument(
        "--speeds",
        default="55:65:11",
        help="START:STOP:COUNT, a comma-separated list or one speed, m/s (default %(default)s)",
    )
    ei.add_argument("--json", action="store_true", help="print JSON instead of text")
    ei.set_defaults(func=_cmd_eigen)

    mp = sub.add_parser(
        "map",
        parents=[common],
        help="stability map: critical speed over a grid of two parameters",
        description="Exact critical speed at every point of a grid of two parameters "
        "(the paper's figures 5-10), in parallel.",
    )
    mp.add_argument(
        "--x",
        required=True,
        metavar="AXIS",
        help="NAME:START:STOP:COUNT[:log], e.g. k_x:1e5:1e7:200:log",
    )
    mp.add_argument("--y", required=True, metavar="AXIS", help="second axis, same form")
    _add_v_max(mp)
    mp.add_argument("--out", metavar="FILE", help="write the map to FILE (.csv or .npz)")
    mp.set_defaults(func=_cmd_map)

    pa = sub.add_parser(
        "params",
        parents=[common],
        help="print a parameter set as a commented TOML file",
        description="Print the parameter set (default, or --params FILE with --set overrides) "
        "as TOML: bogie-rs params > bogie.toml",
        epilog=_parameter_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    pa.add_argument(
        "--default",
        action="store_true",
        help="print the built-in default set (bogie-rs params --default > bogie.toml)",
    )
    pa.set_defaults(func=_cmd_params)

    se = sub.add_parser(
        "sensitivities",
        parents=[common],
        help="which parameter moves the critical speed most: exact dV_cr/dp, ranked",
        description="Exact derivatives of the critical speed and of the hunting frequency "
        "with respect to every parameter (from the eigenvectors at the critical Hopf point, "
        "no finite differences), ranked by |elasticity| = |(p / V_cr) dV_cr/dp|.",
    )
    _add_v_max(se)
    se.add_argument("--top", type=int, metavar="N", help="print the N largest |elasticity| only")
    se.add_argument("--json", action="store_true", help="print JSON instead of text")
    se.set_defaults(func=_cmd_sensitivities)

    op = sub.add_parser(
        "optimise",
        parents=[common],
        help="the design within bounds that maximises the critical speed",
        description="Maximise the critical speed over bounded parameters (SciPy's L-BFGS-B "
        "with the analytic sensitivities; needs the optimise extra: pip install "
        "'bogie_rs[optimise]'). Reports where the critical mode switches and whether the "
        "optimum sits on such a switch (a kink) or V_cr reaches v_max (saturation).",
    )
    op.add_argument(
        "--bound",
        required=True,
        action="append",
        metavar="NAME:LO:HI",
        help="a parameter and its bounds in SI units (repeatable), e.g. k_x:1e5:5e6",
    )
    op.add_argument(
        "--scale",
        choices=("auto", "log", "linear"),
        default="auto",
        help="optimise in log(p) or p; auto (default): log where hi/lo >= 10",
    )
    op.add_argument(
        "--max-iter", type=int, default=100, metavar="N", help="iteration cap (default 100)"
    )
    _add_v_max(op)
    op.add_argument("--json", action="store_true", help="print JSON instead of text")
    op.set_defaults(func=_cmd_optimise)

    pp = sub.add_parser(
        "paper",
        parents=[common],
        help="regenerate the paper's figures 2-10 and a report (report.md, report.html)",
        description="Regenerate every figure of Sen (2021) (figures 2-10) for the parameter "
        "set, with report.md and report.html: critical speed against the paper's, eigenvalue "
        "table, simplified vs. Kalker, and the paper's map trends against the model's.",
    )
    pp.add_argument("--out", required=True, metavar="DIR", help="output directory")
    pp.add_argument("--quick", action="store_true", help="coarse grids (for tests)")
    pp.add_argument(
        "--format",
        default="png,svg",
        metavar="FMTS",
        help="comma-separated image formats (default %(default)s)",
    )
    pp.set_defaults(func=_cmd_paper)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``bogie-rs``.

    Returns the exit status: 0 ok, 2 bad input, 3 numerical failure.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except BrokenPipeError:
        # Output piped into `head` or similar: stop quietly, as Unix tools do.
        sys.stdout = open(os.devnull, "w")
        return 0
    except (ValueError, TypeError, OSError) as exc:
        print(f"bogie-rs: error: {exc}", file=sys.stderr)
        return 2
    except NumericalError as exc:
        print(f"bogie-rs: numerical failure: {exc}", file=sys.stderr)
        return 3


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
