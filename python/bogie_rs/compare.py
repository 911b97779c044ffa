"""The paper's comparison (figures 2-3): the simplified linear model against the nonlinear
Kalker model, from the same initial condition."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _checks, _display
from .model import STATE_NAMES, STATE_UNITS
from .params import BogieParams
from .simulate import Simulation, simulate

__all__ = ["ModelComparison", "compare_models"]

COORDINATES = STATE_NAMES[:4]


@dataclass(frozen=True, repr=False)
class ModelComparison(_display.Displayed):
    """Two time responses and their difference, per coordinate y_f, y_r, psi_f, psi_r."""

    linear: Simulation
    """The simplified (eq 6) linear model."""
    kalker: Simulation
    """The nonlinear Kalker model."""
    rms: dict[str, float]
    """RMS of (linear - kalker) over time, m or rad."""
    peak: dict[str, float]
    """Largest |linear - kalker| over time, m or rad."""
    peak_kalker: dict[str, float]
    """Largest |kalker| over time (scale of the response), m or rad."""

    @property
    def relative_peak(self) -> dict[str, float]:
        """``peak / peak_kalker`` per coordinate, -."""
        return {k: self.peak[k] / self.peak_kalker[k] for k in self.peak if self.peak_kalker[k]}

    def table(self) -> str:
        """A plain-text table of the differences."""
        head = ("coordinate", "RMS diff", "peak diff", "peak |kalker|", "rel.")
        lines = [f"{head[0]:<10} {head[1]:>12} {head[2]:>12} {head[3]:>14} {head[4]:>8}"]
        for k in COORDINATES:
            rel = self.peak[k] / self.peak_kalker[k] if self.peak_kalker[k] else float("nan")
            lines.append(
                f"{k:<10} {self.rms[k]:12.4e} {self.peak[k]:12.4e} "
                f"{self.peak_kalker[k]:14.4e} {rel:8.4f}"
            )
        return "\n".join(lines)

    def _summary(self) -> _display.Summary:
        d = _display
        t = self.linear.t
        span = d.span(float(t[0]), float(t[-1])) if len(t) else "no samples"
        rel = self.relative_peak
        rel_text = ", ".join(f"{k} {d.num(rel[k])}" for k in COORDINATES if k in rel)
        units = dict(zip(STATE_NAMES, STATE_UNITS, strict=True))
        table = d.Table(
            "linear - kalker, per coordinate",
            (
                "coordinate",
                "RMS diff",
                "peak diff",
                "peak |kalker|",
                "peak diff / peak |kalker|",
                "unit",
            ),
            [
                (
                    k,
                    d.num(self.rms[k]),
                    d.num(self.peak[k]),
                    d.num(self.peak_kalker[k]),
                    d.num(rel[k]) if k in rel else "-",
                    units[k],
                )
                for k in COORDINATES
            ],
        )
        rows = [
            *d.speed_rows("speed V", self.linear.V, key="V"),
            d.Row("t", span, "s"),
            d.Row("samples", str(len(t))),
            d.Row("method", self.linear.method),
            d.Row("hertz (Kalker model)", self.kalker.hertz, key="hertz"),
            d.Row("peak diff / peak |kalker|", rel_text or "-", key="relative peak diff"),
        ]
        return d.Summary("ModelComparison", rows, (table,))


def compare_models(
    p: BogieParams,
    V: float,
    t_end: float = 10.0,
    dt: float = 1e-3,
    x0: np.ndarray | None = None,
    *,
    method: str = "rk4",
    hertz: str = "exact",
) -> ModelComparison:
    """Simulate both models from the same initial state and measure their difference.

    Parameters
    ----------
    p : BogieParams
        The bogie (its ``mu_x``, ``mu_y`` set the simplified model; E, nu and the rail head
        radius the Kalker one).
    V : float
        Speed, m/s.
    t_end, dt : float
        Time span and step (output spacing), s.
    x0 : array_like, optional
        Initial state (default :data:`bogie_rs.DEFAULT_X0`).
    method : {"rk4", "dopri5"}
        Integrator for both models.
    hertz : {"exact", "shabana"}
        Hertz coefficients of the Kalker model.
    """
    p = _checks.params(p)
    lin = simulate(p, V, t_end, dt, x0, method, contact="simplified")
    kal = simulate(p, V, t_end, dt, x0, method, contact="kalker", hertz=hertz)
    diff = lin.y[:, :4] - kal.y[:, :4]
    rms = {k: float(np.sqrt(np.mean(diff[:, i] ** 2))) for i, k in enumerate(COORDINATES)}
    peak = {k: float(np.max(np.abs(diff[:, i]))) for i, k in enumerate(COORDINATES)}
    scale = {k: float(np.max(np.abs(kal.y[:, i]))) for i, k in enumerate(COORDINATES)}
    return ModelComparison(lin, kal, rms, peak, scale)
