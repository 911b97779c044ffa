"""``bogie-rs map``: the exact critical speed over a grid of two parameters (the paper's
figures 5-10), as text, JSON, ``.csv`` or ``.npz``; with ``--kind nonlinear`` the
nonlinear critical speed beside it."""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from ..maps import KINDS, StabilityMap, stability_map
from ..results.nonlinear_map import NonlinearStabilityMap
from .arguments import law, load_params, output_suffix, parse_axis
from .options import SEARCHED, AddParser, add_json, add_law, add_source, add_v_max
from .output import KMH_PER_MS, kmh_given, print_header, print_json

__all__ = ["add_command", "map_json", "run"]


def add_command(add_parser: AddParser) -> None:
    """The ``map`` command and its options."""
    mp = add_parser(
        "map",
        help="stability map: critical speed over a grid of two parameters",
        description="Exact critical speed at every point of a grid of two parameters "
        "(the paper's figures 5-10), in parallel.",
    )
    add_source(mp, SEARCHED)
    add_law(mp)
    mp.add_argument(
        "--x",
        required=True,
        metavar="AXIS",
        help="NAME:START:STOP:COUNT[:log] in the parameter's SI unit, e.g. k_x:1e5:1e7:200:log",
    )
    mp.add_argument("--y", required=True, metavar="AXIS", help="second axis, same form")
    add_v_max(mp)
    mp.add_argument(
        "--kind",
        default="linear",
        choices=KINDS,
        help="linear (default): V_cr; nonlinear: also V_nl, the lowest speed of a stable "
        "hunting motion (needs --contact kalker --creep-law she or polach, or a flange)",
    )
    mp.add_argument(
        "--out",
        metavar="FILE",
        help="write the map to FILE: .csv (x, y, V_cr in m/s, inf where stable) or .npz "
        "(--kind nonlinear: .npz only)",
    )
    add_json(mp, "V_cr where stable up to v_max")
    mp.set_defaults(func=run)


def map_json(m: StabilityMap | NonlinearStabilityMap, *, written_to: str | None) -> dict[str, Any]:
    """The JSON of ``map``.

    Parameters
    ----------
    m : StabilityMap or NonlinearStabilityMap
        The map (:meth:`NonlinearStabilityMap.to_dict` for ``--kind nonlinear``).
    written_to : str or None
        The ``--out`` file, if any.

    Returns
    -------
    dict
        The axes with their units, V_cr in m/s (null where stable up to v_max), the point
        counts, v_max, the contact law, ``written_to`` and the parameter set.
    """
    out = m.to_dict()
    params = out.pop("params")
    return {**out, "written_to": written_to, "params": params}


def run(args: argparse.Namespace) -> int:
    """Run ``map``."""
    p = load_params(args)
    contact_law = law(args)
    x_name, x = parse_axis(args.x, "--x", args.speed_hint)
    y_name, y = parse_axis(args.y, "--y", args.speed_hint)
    nonlinear = args.kind == "nonlinear"
    output_suffix(args.out, "--out", (".npz",) if nonlinear else (".csv", ".npz"))
    t0 = time.perf_counter()
    m = stability_map(p, x_name, x, y_name, y, v_max=args.v_max, kind=args.kind, **contact_law)
    elapsed = time.perf_counter() - t0
    if args.out:
        m.save(args.out)
    if args.json:
        print_json(map_json(m, written_to=args.out))
        return 0
    if isinstance(m, NonlinearStabilityMap):
        return _print_nonlinear(args, m, elapsed)
    stable = int(np.isinf(m.vcr).sum())
    from_zero = int((m.vcr == 0).sum())
    finite = m.vcr[np.isfinite(m.vcr) & (m.vcr > 0)]
    print_header(args, "stability map, the exact V_cr at every grid point")
    print(
        f"grid: {x_name} ({len(x)} values, {x[0]:g} .. {x[-1]:g}) x "
        f"{y_name} ({len(y)} values, {y[0]:g} .. {y[-1]:g}), {m.vcr.size} points in "
        f"{elapsed:.3f} s"
    )
    if finite.size:
        lo, hi = float(finite.min()), float(finite.max())
        print(
            f"V_cr from {lo:.4f} to {hi:.4f} m/s "
            f"({lo * KMH_PER_MS:.2f} to {hi * KMH_PER_MS:.2f} km/h)"
        )
    print(
        f"stable up to v_max = {kmh_given(args.v_max)} at {stable} points; "
        f"unstable from zero at {from_zero} points"
    )
    if args.out:
        print(f"written to {args.out}")
    return 0


def _print_nonlinear(args: argparse.Namespace, m: NonlinearStabilityMap, elapsed: float) -> int:
    """The text of ``map --kind nonlinear``."""
    print_header(args, "nonlinear stability map, V_nl and V_cr at every grid point")
    print(
        f"grid: {m.x_name} ({m.x.size} values, {m.x[0]:g} .. {m.x[-1]:g}) x "
        f"{m.y_name} ({m.y.size} values, {m.y[0]:g} .. {m.y[-1]:g}), {m.vnl.size} points in "
        f"{elapsed:.3f} s"
    )
    found = m.vnl[np.isfinite(m.vnl)]
    if found.size:
        lo, hi = float(found.min()), float(found.max())
        print(
            f"V_nl from {lo:.4f} to {hi:.4f} m/s "
            f"({lo * KMH_PER_MS:.2f} to {hi * KMH_PER_MS:.2f} km/h); largest margin "
            f"V_cr - V_nl {float(np.nanmax(m.margin)):.4f} m/s"
        )
    n = m.vnl.size
    sub = int(np.count_nonzero(m.hopf_type == "subcritical"))
    none = int(np.count_nonzero(m.hopf_type == "none"))
    print(
        f"subcritical at {sub} of {n} points; no Hopf point up to v_max at {none}; "
        f"failed at {m.failed}"
    )
    if args.out:
        print(f"written to {args.out}")
    return 0
