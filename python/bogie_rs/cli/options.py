"""The options several commands share: where the parameters come from, the contact law,
``--v-max``, ``--json``, the parameter list of ``--help``, and options refused with a
reason.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from ..linear_stability import DEFAULT_V_MAX
from ..params import PARAMETERS

__all__ = [
    "LAW_OPTIONS",
    "SEARCHED",
    "AddParser",
    "Refuse",
    "add_json",
    "add_law",
    "add_source",
    "add_v_max",
    "parameter_help",
    "refuse",
]

AddParser = Callable[..., argparse.ArgumentParser]
"""``add_parser`` of the subcommands: makes one command's parser (name, help, ...)."""

LAW_OPTIONS = ("--contact", "--hertz", "--creepage", "--creep-law", "--k-a", "--k-s")
"""The options of :func:`add_law`: those a command without a contact law refuses."""

SEARCHED = "this command searches every speed up to --v-max V (m/s)"
"""The speed hint of the commands that search every speed up to ``--v-max``."""


def parameter_help() -> str:
    """The parameter table for ``--help``: name, SI unit and description of each.

    Returns
    -------
    str
        One line per parameter under a heading, then the flange values of the literature.
    """
    width = max(len(i.name) for i in PARAMETERS)
    lines = ["parameters (SI units):"]
    lines += [f"  {i.name:<{width}}  {i.unit:<8} {i.description}" for i in PARAMETERS]
    lines += [
        "friction, flange_clearance and flange_stiffness belong to the nonlinear contact;",
        "flange_stiffness = 1.46e7 N/m with flange_clearance = 9.1e-3 m are the values used",
        "with the Cooperrider bogie in the bifurcation literature (the default 0: no flange).",
    ]
    return "\n".join(lines)


class Refuse(argparse.Action):
    """An option a command does not take, refused with the reason (not shown in --help)."""

    def __init__(self, option_strings: Sequence[str], dest: str, reason: str = "") -> None:
        super().__init__(
            option_strings,
            dest=argparse.SUPPRESS,
            nargs="?",
            default=argparse.SUPPRESS,
            help=argparse.SUPPRESS,
        )
        self.reason = reason

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        parser.error(f"{option_string} is not an option of {parser.prog}: {self.reason}")


def refuse(parser: argparse.ArgumentParser, reasons: Mapping[str, str]) -> None:
    """Refuse each option of ``reasons`` with its reason (argparse's exit status 2).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    reasons : mapping of str to str
        Option -> why the command does not take it.
    """
    for flag, reason in reasons.items():
        parser.add_argument(flag, action=Refuse, reason=reason)


def add_source(parser: argparse.ArgumentParser, speed_hint: str) -> None:
    """``--params FILE`` and ``--set NAME=VALUE``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    speed_hint : str
        Where the command takes its speed, told to a user who ``--set``s a speed.
    """
    parser.add_argument(
        "--params", metavar="FILE", help="TOML parameter file (default: built-in set)"
    )
    parser.add_argument(
        "--set",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="override one parameter, SI units (repeatable), e.g. --set k_x=2e6",
    )
    parser.set_defaults(speed_hint=speed_hint)


def add_law(
    parser: argparse.ArgumentParser,
    contact_help: str | None = None,
    creep_law_help: str | None = None,
) -> None:
    """``--contact``, ``--hertz``, ``--creepage``, ``--creep-law``, ``--k-a`` and ``--k-s``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    contact_help : str or None
        The help of ``--contact`` where it differs from the linear analyses'.
    creep_law_help : str or None
        The help of ``--creep-law`` where it differs from the linear analyses'.
    """
    parser.add_argument(
        "--contact",
        default="simplified",
        metavar="{simplified,kalker}",
        help=contact_help
        or "creep law: eq 6 (default) or Kalker's theory linearised at the centred position",
    )
    parser.add_argument(
        "--hertz",
        default=None,
        metavar="{exact,shabana}",
        help="Hertz coefficients for --contact kalker: exact (default) or the paper's fit "
        "(eq 13); refused without --contact kalker",
    )
    parser.add_argument(
        "--creepage",
        default="paper",
        metavar="{paper,classical}",
        help="reading of the creepages of eq 5: paper (default, as the paper writes them) or "
        "classical (no lever l in the creep terms: Wickens' wheelset)",
    )
    parser.add_argument(
        "--creep-law",
        default="linear",
        metavar="{linear,she,polach}",
        help=creep_law_help
        or "creep-force law: linear (default), she (Shen-Hedrick-Elkins) or polach; a "
        "linear analysis takes its slope at zero creepage",
    )
    parser.add_argument(
        "--k-a",
        type=float,
        default=None,
        metavar="K",
        help="Polach's reduction factor in the area of adhesion, (0, 1] (default 1); "
        "refused without --creep-law polach",
    )
    parser.add_argument(
        "--k-s",
        type=float,
        default=None,
        metavar="K",
        help="Polach's reduction factor in the area of slip, (0, k_a] (default 1); "
        "refused without --creep-law polach",
    )


def add_v_max(parser: argparse.ArgumentParser) -> None:
    """``--v-max V``, m/s.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    parser.add_argument(
        "--v-max",
        type=float,
        default=DEFAULT_V_MAX,
        metavar="V",
        help="upper end of the speed range searched, m/s (default %(default)s)",
    )


def add_json(parser: argparse.ArgumentParser, null: str = "no V_cr up to v_max") -> None:
    """``--json``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    null : str
        An example of a value the command's JSON writes as null.
    """
    parser.add_argument(
        "--json",
        action="store_true",
        help=f"print JSON instead of text (SI units, a _km_h twin beside each _m_s speed; "
        f"null for a value that does not exist or is not finite, e.g. {null})",
    )
