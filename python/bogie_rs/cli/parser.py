"""The argument parser of ``bogie-rs``: the program's options and one subcommand per
module of this package, in the order ``--help`` lists them."""

from __future__ import annotations

import argparse

from .. import __version__
from . import (
    critical_speed,
    eigen,
    map,
    nonlinear,
    optimise,
    paper,
    params,
    sensitivities,
    simulate,
)
from .options import parameter_help

__all__ = ["COMMANDS", "build_parser"]

COMMANDS = (
    critical_speed,
    eigen,
    map,
    simulate,
    nonlinear,
    params,
    sensitivities,
    optimise,
    paper,
)
"""The command modules, each with ``add_command`` and ``run``, in the order of ``--help``."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for documentation and tests).

    Returns
    -------
    argparse.ArgumentParser
        ``bogie-rs`` with its commands; each command's parser sets ``func`` to the
        command's ``run``.
    """
    parser = argparse.ArgumentParser(
        prog="bogie-rs",
        description="Hunting stability of a two-axle railway bogie (the 4-DOF model of Sen "
        "2021):\ncritical speeds, eigenvalues, stability maps, time responses, nonlinear "
        "hunting,\nsensitivities, optimisation.\nSpeeds in m/s (text output adds km/h), "
        "parameters in SI units.",
        epilog=parameter_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"bogie_rs {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in COMMANDS:
        command.add_command(sub.add_parser)
    return parser
