"""Type stubs for the compiled Rust core ``bogie_rs._core``.

Parameters cross the boundary as a float64 array of shape (22,) in the order of
:func:`param_table` (``BogieParams.to_array()``). Use the public Python API instead of
calling these directly: it validates arguments and gives clearer errors.
"""

import numpy as np
import numpy.typing as npt

__version__: str
MAX_SAMPLES: int
"""Largest number of samples one simulation may return."""

class NumericalError(RuntimeError):
    """A computation could not be completed."""

class ConvergenceError(NumericalError):
    """An iterative algorithm reached its iteration cap."""

class NonFiniteError(NumericalError):
    """A NaN or infinite number appeared (e.g. a response that blew up)."""

class InternalError(RuntimeError):
    """A Rust panic, caught before it could abort the interpreter."""

def param_table() -> list[tuple[str, str, str, str]]:
    """(name, unit, description, allowed values) of every parameter, canonical order."""

def check_params(params: npt.NDArray[np.float64]) -> None:
    """Raises ValueError naming the first invalid parameter."""

def system_matrices(
    params: npt.NDArray[np.float64],
) -> tuple[
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
]:
    """(M, C0, C1, K) of eqs 7-10, each (4, 4)."""

def state_matrix(params: npt.NDArray[np.float64], v: float) -> npt.NDArray[np.float64]:
    """A(V) of eq 15, (8, 8); V in m/s."""

def eigenvalues(
    params: npt.NDArray[np.float64], speeds: npt.NDArray[np.float64]
) -> npt.NDArray[np.complex128]:
    """(n, 8) eigenvalues, sorted by real then imaginary part (descending)."""

def stability_analysis(
    params: npt.NDArray[np.float64], v_max: float
) -> tuple[list[tuple[float, float, float, bool]], list[tuple[float, float]]]:
    """([(speed, Re, Im, destabilising)], [(V_start, V_end)]) on (0, v_max]."""

def mode_shape(
    params: npt.NDArray[np.float64], v: float, re: float, im: float
) -> npt.NDArray[np.complex128]:
    """(8,) eigenvector of A(V) for the eigenvalue re + i im, largest entry 1."""

def simulate_linear(
    params: npt.NDArray[np.float64],
    v: float,
    x0: npt.NDArray[np.float64],
    dt: float,
    n_steps: int,
    method: str,
) -> npt.NDArray[np.float64]:
    """(n_steps + 1, 8) states on t_k = k dt; method "rk4" or "analytic"."""

def _force_panic() -> None:
    """Panics in Rust on purpose (tests the panic barrier)."""
