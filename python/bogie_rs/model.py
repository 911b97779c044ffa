"""The linear model: matrices of eqs 7-10, the state matrix of eq 15, eigenvalues over speed.

Coordinates ``q = [y_f, y_r, psi_f, psi_r]`` (m, m, rad, rad); state ``[q, dq/dt]``.
``M q'' + (C0 + C1/V) q' + K q = 0``: the speed V (m/s) enters only through ``C1 / V``.
"""

from __future__ import annotations

from typing import NamedTuple, overload

import numpy as np

from . import _checks, _core, _display
from .params import BogieParams

__all__ = [
    "STATE_NAMES",
    "STATE_UNITS",
    "SystemMatrices",
    "eigenvalues",
    "modal_properties",
    "state_matrix",
    "system_matrices",
]

STATE_NAMES: tuple[str, ...] = ("y_f", "y_r", "psi_f", "psi_r", "dy_f", "dy_r", "dpsi_f", "dpsi_r")
"""Names of the 8 state variables, in state order (eq 15)."""
STATE_UNITS: tuple[str, ...] = ("m", "m", "rad", "rad", "m/s", "m/s", "rad/s", "rad/s")
"""SI units of the 8 state variables."""


class SystemMatrices(NamedTuple):
    """The matrices of ``M q'' + (C0 + C1 / V) q' + K q = 0`` (eqs 7-10), each (4, 4).

    Rows are eqs 7-10, columns ``y_f, y_r, psi_f, psi_r``.
    """

    M: np.ndarray
    """Mass matrix, diag(m_f, m_r, I_f, I_r): kg and kg m^2."""
    C0: np.ndarray
    """Suspension damping (N s/m, N s, N m s)."""
    C1: np.ndarray
    """Creep damping times V; C(V) = C0 + C1 / V."""
    K: np.ndarray
    """Stiffness: suspension plus the creep terms (N/m, N, N m/rad); not symmetric."""

    def damping(self, V: float) -> np.ndarray:
        """C(V) = C0 + C1 / V for a speed V in m/s."""
        V = _checks.positive("V", V, "m/s")
        return self.C0 + self.C1 / V

    def _summary(self) -> _display.Summary:
        d = _display
        rows = [d.Row(name, d.shape(a)) for name, a in zip(self._fields, self, strict=True)]
        rows += [
            d.Row("C(V)", "C0 + C1 / V, V in m/s", brief=False),
            d.Row("rows, columns", "eqs 7-10; y_f, y_r, psi_f, psi_r", brief=False),
        ]
        note = (
            "Units: M kg, kg m^2; C0 N s/m, N s, N m s; C1 those of C0 times m/s; "
            "K N/m, N, N m/rad."
        )
        return d.Summary("SystemMatrices", rows, note=note)

    def __repr__(self) -> str:
        """One line with the shapes (the arrays themselves: ``M``, ``C0``, ``C1``, ``K``)."""
        return _display.text(self._summary())

    def _repr_html_(self) -> str:
        """HTML table for Jupyter and other rich displays."""
        return _display.html(self._summary())


def system_matrices(
    p: BogieParams, *, contact: str = "simplified", hertz: str = "exact"
) -> SystemMatrices:
    """M, C0, C1 and K of eqs 7-10.

    Parameters
    ----------
    p : BogieParams
        The bogie.
    contact : {"simplified", "kalker"}
        Creep law: eq 6 (``mu_x Q``, ``mu_y Q``), or Kalker's linear theory linearised about
        the centred position (``f11``, ``f22`` and the spin coefficient ``f23`` at r0).
    hertz : {"exact", "shabana"}
        Hertz coefficients for ``contact="kalker"``: exact, or the paper's fit (eq 13).

    Returns
    -------
    SystemMatrices
        Named tuple ``(M, C0, C1, K)`` of (4, 4) float64 arrays.
    """
    p = _checks.params(p)
    contact, hertz = _checks.contact_law(contact, hertz)
    return SystemMatrices(*_core.system_matrices(p.to_array(), contact, hertz))


def state_matrix(
    p: BogieParams, V: float, *, contact: str = "simplified", hertz: str = "exact"
) -> np.ndarray:
    """The state matrix ``A(V) = [[0, I], [-M^-1 K, -M^-1 C(V)]]`` of eq 15.

    Parameters
    ----------
    p : BogieParams
        The bogie.
    V : float
        Speed, m/s (> 0).
    contact, hertz : str
        Creep law, as in :func:`system_matrices`.

    Returns
    -------
    numpy.ndarray
        (8, 8) float64; ``d(eta)/dt = A eta`` with ``eta = [y_f, y_r, psi_f, psi_r, ...']``.
    """
    p = _checks.params(p)
    V = _checks.positive("V", V, "m/s")
    contact, hertz = _checks.contact_law(contact, hertz)
    return _core.state_matrix(p.to_array(), V, contact, hertz)


@overload
def eigenvalues(
    p: BogieParams, V: float, *, contact: str = ..., hertz: str = ...
) -> np.ndarray: ...
@overload
def eigenvalues(
    p: BogieParams, V: np.ndarray, *, contact: str = ..., hertz: str = ...
) -> np.ndarray: ...
def eigenvalues(
    p: BogieParams,
    V: float | np.ndarray,
    *,
    contact: str = "simplified",
    hertz: str = "exact",
) -> np.ndarray:
    """The 8 complex eigenvalues of ``A(V)`` (eq 15), 1/s.

    Computed in Rust with a balanced, capped Francis QR iteration; a 1-D array of speeds
    is processed in parallel (the result does not depend on the number of threads).

    Parameters
    ----------
    p : BogieParams
        The bogie.
    V : float or array_like
        Speed in m/s (> 0): a scalar, or a 1-D array of n speeds.
    contact, hertz : str
        Creep law, as in :func:`system_matrices`.

    Returns
    -------
    numpy.ndarray
        complex128 of shape (8,) for a scalar speed, (n, 8) for an array; at each speed
        sorted by real part (descending), then imaginary part (descending), so
        ``[..., 0].real`` is the spectral abscissa (stable if < 0).

    Raises
    ------
    ValueError
        A speed that is not finite and > 0, or an array that is not 1-D.
    ConvergenceError
        The QR iteration did not converge (never observed on valid input).
    """
    p = _checks.params(p)
    contact, hertz = _checks.contact_law(contact, hertz)
    scalar = np.ndim(V) == 0
    # The eigenvalues, complex128 (n, 8), held twice (core and NumPy): 256 bytes a speed.
    try:
        count = int(np.size(V))
    except ValueError:  # ragged lists: refused by speed_array below
        count = 0
    _checks.check_memory("the speed array", count, 256, "split the speed array")
    speeds = _checks.speed_array(np.atleast_1d(np.asarray(V)) if scalar else V)
    out = _core.eigenvalues(p.to_array(), speeds, contact, hertz)
    return out[0] if scalar else out


def modal_properties(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frequency and damping ratio of eigenvalues.

    Parameters
    ----------
    lam : array_like
        Complex eigenvalues, 1/s, any shape.

    Returns
    -------
    frequency : numpy.ndarray
        ``|Im(lambda)| / (2 pi)``, Hz (0 for real eigenvalues).
    damping_ratio : numpy.ndarray
        ``-Re(lambda) / |lambda|``, -: positive for decaying modes, negative for growing
        ones (NaN for lambda = 0).
    """
    try:
        lam = np.asarray(lam, dtype=np.complex128)
    except (TypeError, ValueError):
        raise TypeError(f"lam must be an array of complex eigenvalues (1/s), got {lam!r}") from None
    frequency = np.abs(lam.imag) / (2.0 * np.pi)
    mod = np.abs(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(mod > 0.0, -lam.real / mod, np.nan)
    return frequency, zeta
