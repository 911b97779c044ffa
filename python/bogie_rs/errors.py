"""Exceptions and warnings raised by bogie_rs.

Invalid input raises the built-in ``ValueError`` or ``TypeError`` with a message naming
the parameter, its value and what is allowed. Failures of a computation on valid input
raise :class:`NumericalError` (a ``RuntimeError``) or one of its subclasses; a bug in the
Rust core (a panic) raises :class:`InternalError` instead of aborting the interpreter.

A :class:`NonFiniteError` raised by :func:`bogie_rs.simulate` when the response leaves
the model's range carries what was computed: ``partial``, the
:class:`~bogie_rs.Simulation` up to the last good sample (``status`` -1, ``message``
why), and ``time``, the time of that sample in s. Raised elsewhere (an overflowing
matrix, a blown-up search) both are ``None``.

:class:`FlangeClearanceWarning` tells that a response without a flange took a wheelset
beyond the flange clearance, where the model no longer describes a wheelset on a rail.
:class:`TrivialMultiplierWarning` tells that a periodic orbit's monodromy matrix is less
accurate than the 1e-6 its trivial multiplier is held to.
"""

from ._core import ConvergenceError, InternalError, NonFiniteError, NumericalError

__all__ = [
    "TRIVIAL_LIMIT",
    "ConvergenceError",
    "FlangeClearanceWarning",
    "InternalError",
    "NonFiniteError",
    "NumericalError",
    "TrivialMultiplierWarning",
]

# The class is the core's (every Rust error maps to it); the attributes of a time
# response that stopped are attached in Python, with these defaults for every other one.
NonFiniteError.partial = None
NonFiniteError.time = None


class FlangeClearanceWarning(UserWarning):
    """A response computed without a flange (``flange_stiffness = 0``) in which a wheelset's
    lateral displacement ``|y_f|`` or ``|y_r|`` passes ``flange_clearance``: beyond it a
    real wheelset meets its flange, which the model leaves out, so the response there is
    the model's, not a railway's. :func:`bogie_rs.simulate` warns once per call, naming
    the first wheelset to pass, the time and the clearance; set ``flange_stiffness``
    (e.g. 1.46e7 N/m) for the flange contact, or silence it with ``warnings.filterwarnings
    ("ignore", category=bogie_rs.FlangeClearanceWarning)``."""


class TrivialMultiplierWarning(UserWarning):
    """A periodic orbit (of :func:`bogie_rs.periodic_orbit` or a point of
    :func:`bogie_rs.bifurcation_diagram`) whose trivial Floquet multiplier misses 1 by more
    than ``TRIVIAL_LIMIT`` (1e-6), after the solver's own refinement (halved steps, twice):
    its monodromy matrix is off by about that much, and so is every multiplier, which
    decides the stability only where it lies further than that from the unit circle. The
    orbit itself (its states and period) is accurate to the mesh's local errors. Polach's
    law (whose spin term switches with a kink that no step is cut at) is where this
    happens; a finer ``local_tol`` or more ``max_steps`` moves the miss down slowly."""


TRIVIAL_LIMIT = 1e-6
"""The miss of a trivial multiplier from 1 beyond which :class:`TrivialMultiplierWarning`
is raised."""
