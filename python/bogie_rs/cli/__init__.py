"""The ``bogie-rs`` command line.

    bogie-rs critical-speed [SOURCE] [LAW] [--v-max V] [--json]
    bogie-rs eigen [--speeds 55:65:11] [SOURCE] [LAW] [--json]
    bogie-rs map --x AXIS --y AXIS [SOURCE] [LAW] [--v-max V] [--out FILE] [--json]
    bogie-rs simulate --speed V [--t-end T] [--dt DT] [--method M] [SOURCE] [LAW]
                      [--x0 STATE | --offset Y] [--out FILE] [--plot FILE] [--json]
    bogie-rs nonlinear [--v-min V] [--v-max V] [--method M] [--flange-width W] [SOURCE]
                       [LAW] [--plot FILE] [--json]
    bogie-rs sensitivities [SOURCE] [LAW] [--v-max V] [--top N] [--json]
    bogie-rs optimise --bound NAME:LO:HI [--bound ...] [SOURCE] [LAW] [--json]
    bogie-rs params [SOURCE] [--default]
    bogie-rs paper --out DIR [SOURCE] [--quick] [--format png,svg]

    SOURCE: [--params FILE] [--set NAME=VALUE ...]
    LAW:    [--contact simplified|kalker] [--hertz exact|shabana]
            [--creepage paper|classical] [--creep-law linear|she|polach [--k-a K] [--k-s K]]

Speeds are in m/s (text output adds km/h); every parameter is in SI units
(``bogie-rs params --help`` lists them). Exit status: 0 ok, 2 bad input, 3 numerical
failure.

One module per command holds its options and its run: ``add_command(add_parser)`` adds the
command to the subcommands (``add_parser`` is theirs) and ``run(args)`` runs it on the
parsed command line and returns the exit status. :mod:`.parser` puts them together,
:mod:`.arguments` parses the CLI's own argument forms, :mod:`.options` adds the shared
options and :mod:`.output` writes speeds, headers and the JSON.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence

from ..errors import NumericalError
from .output import KMH_PER_MS
from .parser import build_parser
from .simulate import DEFAULT_DT, DEFAULT_T_END

__all__ = [
    "DEFAULT_DT",
    "DEFAULT_T_END",
    "EXIT_BAD_INPUT",
    "EXIT_NUMERICAL",
    "EXIT_OK",
    "KMH_PER_MS",
    "build_parser",
    "main",
]

EXIT_OK = 0
"""Exit status of a command that ran."""
EXIT_BAD_INPUT = 2
"""Exit status for bad input: a refused argument, file or option (argparse's too)."""
EXIT_NUMERICAL = 3
"""Exit status for a numerical failure (:class:`bogie_rs.NumericalError`)."""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``bogie-rs``.

    Parameters
    ----------
    argv : sequence of str or None
        The arguments after the program name (``None``: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: :data:`EXIT_OK` (0) ok, :data:`EXIT_BAD_INPUT` (2) bad input
        (argparse's own errors exit with 2 too), :data:`EXIT_NUMERICAL` (3) numerical
        failure.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return int(func(args))
    except BrokenPipeError:
        # Output piped into `head` or similar: stop quietly, as Unix tools do.
        sys.stdout = open(os.devnull, "w")
        return EXIT_OK
    except (ValueError, TypeError, OSError, ImportError) as exc:
        print(f"bogie-rs: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except NumericalError as exc:
        print(f"bogie-rs: numerical failure: {exc}", file=sys.stderr)
        return EXIT_NUMERICAL
