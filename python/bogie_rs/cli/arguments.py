"""The command line's own argument forms, parsed and checked before any work.

Parameter names are checked against the parameter table (an unknown name gets the
library's error with the closest name, and a hint where a speed goes instead); the contact
law goes through the library's own check. Every refusal is a ``ValueError`` whose message
starts with the option as typed.
"""

from __future__ import annotations

import argparse
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TypedDict

import numpy as np

from .. import _checks
from ..creep_law import CreepLaw
from ..model import STATE_NAMES, STATE_UNITS
from ..params import BogieParams, unknown_name_error

__all__ = [
    "Law",
    "known_parameter",
    "law",
    "load_params",
    "name_option",
    "output_suffix",
    "parse_axis",
    "parse_bound",
    "parse_set",
    "parse_speeds",
    "parse_state",
]


class Law(TypedDict):
    """The contact law of a command: the ``contact``, ``hertz``, ``creepage`` and
    ``creep_law`` keywords of the API."""

    contact: str
    hertz: str
    creepage: str
    creep_law: CreepLaw


def known_parameter(name: str, flag: str, speed_hint: str) -> str:
    """``name`` if it is a parameter of the bogie.

    Parameters
    ----------
    name : str
        The name as typed.
    flag : str
        The option that carries it, for the message.
    speed_hint : str
        Where this command takes its speed, added for a name that looks like a speed.

    Returns
    -------
    str
        ``name``.

    Raises
    ------
    ValueError
        The library's error for an unknown name (the closest name, every name).
    """
    if name in BogieParams.names():
        return name
    exc = unknown_name_error([name], flag)
    lowered = name.lower()
    if lowered.startswith("v") or "speed" in lowered or "veloc" in lowered:
        exc = ValueError(f"{exc}; the speed is not a parameter of the bogie: {speed_hint}")
    raise exc


def parse_set(items: Sequence[str], speed_hint: str) -> dict[str, float]:
    """The ``--set NAME=VALUE`` overrides.

    Parameters
    ----------
    items : sequence of str
        The ``--set`` arguments as typed.
    speed_hint : str
        Where the command takes its speed (see :func:`known_parameter`).

    Returns
    -------
    dict of str to float
        Parameter name -> value, SI units.

    Raises
    ------
    ValueError
        For an item without ``=``, an unknown name, a name given twice or a value that is
        not a number.
    """
    out: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ValueError(f"--set {item!r}: expected NAME=VALUE, e.g. --set k_x=2e6")
        known_parameter(name, "--set", speed_hint)
        if name in out:
            raise ValueError(f"--set {name}: given twice ({item!r} after {name}={out[name]!r})")
        try:
            out[name] = float(value)
        except ValueError:
            raise ValueError(f"--set {item!r}: {value!r} is not a number") from None
    return out


def load_params(args: argparse.Namespace) -> BogieParams:
    """The parameter set of a command: ``--params FILE`` or the default, ``--set`` applied.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line (``params``, ``set``, ``speed_hint``).

    Returns
    -------
    BogieParams
        The checked parameter set.
    """
    base = BogieParams.load(args.params) if args.params else BogieParams()
    changes = parse_set(args.set, args.speed_hint)
    return base.replace(**changes) if changes else base


def law(args: argparse.Namespace) -> Law:
    """``contact``, ``hertz``, ``creepage`` and ``creep_law`` of a command with the law
    options, checked by the library's own checks; ``--hertz`` without ``--contact kalker``
    and ``--k-a`` or ``--k-s`` without ``--creep-law polach`` are refused (they would
    change nothing).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line; its ``hertz`` is set to the checked value (``"exact"``
        when not given), its ``creep_law`` to the checked :class:`~bogie_rs.CreepLaw`.

    Returns
    -------
    Law
        The checked contact law.
    """
    given = args.hertz is not None
    contact, hertz = _checks.contact_law(args.contact, args.hertz if given else "exact")
    if given and contact != "kalker":
        raise ValueError(
            f"--hertz {hertz}: the Hertz coefficients belong to Kalker's contact; "
            "add --contact kalker, or drop --hertz (the simplified contact of eq 6 has none)"
        )
    args.hertz = hertz
    try:
        creepage = _checks.creepage(args.creepage)
    except ValueError as exc:
        raise ValueError(f"--creepage {args.creepage}: {exc}") from None
    name = args.creep_law.name if isinstance(args.creep_law, CreepLaw) else args.creep_law
    factors = {k: v for k, v in (("k_a", args.k_a), ("k_s", args.k_s)) if v is not None}
    typed = [f"--{k.replace('_', '-')} {v:g}" for k, v in factors.items()]
    if factors and name != "polach":
        raise ValueError(
            f"{' '.join(typed)}: Polach's reduction factors belong to --creep-law polach; add "
            f"--creep-law polach, or drop {' and '.join(t.split()[0] for t in typed)}"
        )
    try:
        creep_law = CreepLaw(name, **factors)
    except ValueError as exc:
        raise ValueError(f"{' '.join([f'--creep-law {name}', *typed])}: {exc}") from None
    args.creepage, args.creep_law = creepage, creep_law
    return {"contact": contact, "hertz": hertz, "creepage": creepage, "creep_law": creep_law}


def name_option(message: str, options: Mapping[str, str]) -> str:
    """Prefix a library error that starts with an argument name by the option carrying it,
    e.g. ``V = -5.0 is invalid...`` -> ``--speed: V = -5.0 is invalid...``.

    Parameters
    ----------
    message : str
        The library's message.
    options : mapping of str to str
        Library argument name -> the option the user typed.

    Returns
    -------
    str
        The message, prefixed if it starts with one of the names.
    """
    m = re.match(r"([A-Za-z_][A-Za-z0-9_]*)\b", message)
    if m and m.group(1) in options:
        return f"{options[m.group(1)]}: {message}"
    return message


def parse_speeds(text: str) -> np.ndarray:
    """``--speeds``: ``a:b:n`` (n evenly spaced speeds from a to b inclusive), ``a,b,c``
    or one number, m/s.

    Parameters
    ----------
    text : str
        The argument as typed.

    Returns
    -------
    numpy.ndarray
        The speeds, m/s (not yet checked for sign).
    """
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


def parse_axis(text: str, flag: str, speed_hint: str) -> tuple[str, np.ndarray]:
    """A map axis, ``NAME:START:STOP:COUNT[:log|lin]``.

    Parameters
    ----------
    text : str
        The argument as typed.
    flag : str
        ``--x`` or ``--y``, for the message.
    speed_hint : str
        Where the command takes its speed (see :func:`known_parameter`).

    Returns
    -------
    tuple of (str, numpy.ndarray)
        The parameter name and its values, SI units.
    """
    parts = text.split(":")
    usage = f"{flag} {text!r}: expected NAME:START:STOP:COUNT[:log], e.g. k_x:1e5:1e7:200:log"
    if len(parts) not in (4, 5):
        raise ValueError(usage)
    name = known_parameter(parts[0], flag, speed_hint)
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


def parse_bound(text: str, speed_hint: str) -> tuple[str, tuple[float, float]]:
    """An optimisation bound, ``NAME:LO:HI``.

    Parameters
    ----------
    text : str
        The argument as typed.
    speed_hint : str
        Where the command takes its speed (see :func:`known_parameter`).

    Returns
    -------
    tuple of (str, (float, float))
        The parameter name and its bounds, SI units (checked by :func:`bogie_rs.optimise`).
    """
    parts = text.split(":")
    usage = f"--bound {text!r}: expected NAME:LO:HI in SI units, e.g. k_x:1e5:5e6"
    if len(parts) != 3 or not parts[0]:
        raise ValueError(usage)
    name = known_parameter(parts[0], "--bound", speed_hint)
    try:
        return name, (float(parts[1]), float(parts[2]))
    except ValueError:
        raise ValueError(usage) from None


def parse_state(text: str) -> list[float]:
    """``--x0``: eight comma-separated numbers (the library checks their count and values).

    Parameters
    ----------
    text : str
        The argument as typed.

    Returns
    -------
    list of float
        The numbers, in the units of :data:`bogie_rs.STATE_UNITS`.
    """
    try:
        return [float(s) for s in text.split(",")]
    except ValueError:
        raise ValueError(
            f"--x0 {text!r}: expected 8 comma-separated numbers "
            f"{','.join(STATE_NAMES)} in {', '.join(STATE_UNITS)}"
        ) from None


def plot_file(path: str | None) -> None:
    """Refuse ``--plot PATH`` before the run: matplotlib missing, or a suffix it cannot
    write; select a non-interactive backend for it."""
    if path is None:
        return
    try:
        import matplotlib
    except ImportError:
        raise ImportError(
            f"--plot {path}: plotting needs matplotlib, the optional plot extra: "
            "pip install 'bogie_rs[plot]'"
        ) from None
    from matplotlib.backend_bases import FigureCanvasBase

    suffix = Path(path).suffix.lstrip(".").lower()
    formats = FigureCanvasBase.get_supported_filetypes()
    if suffix not in formats:
        raise ValueError(
            f"--plot {path!r}: the suffix selects the image format; matplotlib writes "
            f"{', '.join('.' + f for f in sorted(formats))}"
        )
    if matplotlib.get_backend().lower() not in ("agg", "svg", "pdf"):
        matplotlib.use("Agg")


def output_suffix(path: str | None, flag: str, suffixes: Sequence[str]) -> None:
    """Refuse before any work an output file whose suffix selects no writer.

    Parameters
    ----------
    path : str or None
        The file name as typed (``None``: no output file).
    flag : str
        The option, for the message.
    suffixes : sequence of str
        The suffixes with a writer, e.g. ``(".csv", ".npz")``.
    """
    if path is not None and Path(path).suffix not in suffixes:
        raise ValueError(
            f"{flag} {path!r}: the file name must end in {' or '.join(suffixes)} "
            "(the suffix selects the format)"
        )
