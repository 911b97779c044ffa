"""Exceptions raised by bogie_rs.

Invalid input raises the built-in ``ValueError`` or ``TypeError`` with a message naming
the parameter, its value and what is allowed. Failures of a computation on valid input
raise :class:`NumericalError` (a ``RuntimeError``) or one of its subclasses; a bug in the
Rust core (a panic) raises :class:`InternalError` instead of aborting the interpreter.
"""

from ._core import ConvergenceError, InternalError, NonFiniteError, NumericalError

__all__ = ["ConvergenceError", "InternalError", "NonFiniteError", "NumericalError"]
