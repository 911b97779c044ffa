"""The result of the sensitivity analysis of the nonlinear critical speed:
:class:`NonlinearSensitivities` and its ranked rows, :class:`NonlinearSensitivityRow`.

Plain data: nothing here computes. :func:`bogie_rs.nonlinear_sensitivities` fills it from
the derivatives the Rust core returns (or, where the nonlinear critical speed is the Hopf
point itself, from :func:`bogie_rs.sensitivities`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, NamedTuple

from .. import _display
from ..creep_law import CreepLaw
from ..params import PARAMETERS, BogieParams

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from .bifurcation import BifurcationDiagram

__all__ = ["AT", "NonlinearSensitivities", "NonlinearSensitivityRow"]

AT: dict[str, str] = {
    "fold": "a smooth fold of the branch of cycles (the adjoint of the fold's equations)",
    "graze": "the corner where a cycle grazes a flange (the equations of the graze)",
    "hopf": "the Hopf point itself (the linear sensitivities of V_cr)",
}
"""Where the nonlinear critical speed lies, and how its derivatives were taken."""

_HTML_ROWS = 8


class NonlinearSensitivityRow(NamedTuple):
    """One parameter's line of the ranked table."""

    name: str
    """Parameter name."""
    value: float
    """The parameter's value, SI unit."""
    unit: str
    """SI unit of the parameter."""
    d_speed: float
    """dV_nl/dp, m/s per unit of the parameter (NaN where not computed)."""
    elasticity: float
    """(p / V_nl) dV_nl/dp, dimensionless."""

    def to_dict(self) -> dict[str, Any]:
        """Plain data: ``parameter``, ``value``, ``unit``, ``dVnl_dp``, ``elasticity``."""
        return {
            "parameter": self.name,
            "value": self.value,
            "unit": self.unit,
            "dVnl_dp": self.d_speed,
            "elasticity": self.elasticity,
        }


@dataclass(frozen=True, repr=False)
class NonlinearSensitivities(_display.Displayed):
    """The derivatives of the nonlinear critical speed V_nl with respect to every
    parameter, m/s per SI unit (docs/nonlinear.md, "Sensitivities of the nonlinear
    critical speed")."""

    speed: float
    """V_nl, m/s."""
    linear_speed: float
    """V_cr, m/s."""
    at: str
    """Where V_nl lies: a key of :data:`AT`."""
    d_speed: Mapping[str, float]
    """dV_nl/dp for every parameter name, m/s per SI unit."""
    params: BogieParams = field(default_factory=BogieParams)
    """The parameter set."""
    contact: str = "kalker"
    """Creep coefficients."""
    hertz: str = "exact"
    """Hertz coefficients."""
    creepage: str = "paper"
    """The reading of the creepages."""
    creep_law: CreepLaw = field(default_factory=lambda: CreepLaw("she"))
    """The creep-force law."""
    flange_width: float = 0.0
    """Smoothing width of the flange law, m."""
    diagram: BifurcationDiagram | None = None
    """The diagram V_nl was read from."""

    def __post_init__(self) -> None:
        if self.at not in AT:
            raise ValueError(f"at = {self.at!r} is invalid: it must be one of {tuple(AT)}")
        object.__setattr__(self, "d_speed", MappingProxyType(dict(self.d_speed)))

    @property
    def elasticity(self) -> Mapping[str, float]:
        """(p / V_nl) dV_nl/dp for every parameter, dimensionless."""
        values = self.params.to_dict()
        return MappingProxyType({n: values[n] / self.speed * d for n, d in self.d_speed.items()})

    def ranked(self) -> list[NonlinearSensitivityRow]:
        """Every parameter's row, largest |elasticity| first (NaN last; ties to 1e-9
        relative keep the order of :data:`bogie_rs.PARAMETERS`)."""
        values = self.params.to_dict()
        e = self.elasticity
        rows = [
            NonlinearSensitivityRow(i.name, values[i.name], i.unit, self.d_speed[i.name], e[i.name])
            for i in PARAMETERS
        ]

        def key(r: NonlinearSensitivityRow) -> float:
            return math.inf if math.isnan(r.elasticity) else -float(f"{abs(r.elasticity):.9g}")

        return sorted(rows, key=key)

    def table(self, n: int | None = None) -> str:
        """The ranked table as fixed-width text (the first ``n`` rows, default all)."""
        if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 1):
            raise ValueError(f"n = {n!r} is invalid: it must be an integer >= 1 (rows)")
        rows = self.ranked()[:n] if n is not None else self.ranked()
        head = f"{'parameter':<17} {'value':>12} {'unit':<8} {'dV_nl/dp':>13} {'elasticity':>11}"
        lines = [head, "-" * len(head)]
        for r in rows:
            lines.append(
                f"{r.name:<17} {r.value:>12.6g} {r.unit:<8} {r.d_speed:>13.5e} "
                f"{r.elasticity:>11.5f}"
            )
        return "\n".join(lines)

    def to_pandas(self) -> pd.DataFrame:
        """The ranked table as a DataFrame indexed by parameter name (needs pandas)."""
        import pandas as pd

        rows = self.ranked()
        return pd.DataFrame(
            {
                "value": [r.value for r in rows],
                "unit": [r.unit for r in rows],
                "dVnl_dp": [r.d_speed for r in rows],
                "elasticity": [r.elasticity for r in rows],
            },
            index=pd.Index([r.name for r in rows], name="parameter"),
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain data: ``nonlinear_speed_m_s``, ``linear_speed_m_s``, ``at``, the contact
        law, ``sensitivities`` (the rows of :meth:`ranked`) and ``params``."""
        return {
            "nonlinear_speed_m_s": self.speed,
            "linear_speed_m_s": self.linear_speed,
            "at": self.at,
            "contact": self.contact,
            "hertz": self.hertz if self.contact == "kalker" else None,
            "creepage": self.creepage,
            "creep_law": self.creep_law.to_dict(),
            "flange_width_m": self.flange_width,
            "sensitivities": [r.to_dict() for r in self.ranked()],
            "params": self.params.to_dict(),
        }

    def _summary(self) -> _display.Summary:
        d = _display
        ranked = self.ranked()
        top = ", ".join(f"{r.name} {d.num(r.elasticity)}" for r in ranked[:3])
        table = d.Table(
            f"largest elasticities ({min(_HTML_ROWS, len(ranked))} of {len(ranked)})",
            ("parameter", "value", "unit", "dV_nl/dp (m/s per unit)", "elasticity (-)"),
            [
                (r.name, d.num(r.value), r.unit, d.num(r.d_speed), d.num(r.elasticity))
                for r in ranked[:_HTML_ROWS]
            ],
        )
        rows = [
            *d.speed_rows("V_nl", self.speed),
            *d.speed_rows("V_cr", self.linear_speed),
            d.Row("at", AT[self.at], key="at"),
            d.Row("contact", d.contact(self.contact, self.hertz, self.creepage, self.creep_law)),
            d.Row("top elasticities", top, key="top elasticities"),
            d.Row("parameters", d.params(self.params), brief=False),
        ]
        return d.Summary(
            "Nonlinear sensitivities",
            rows,
            (table,),
            "All rows: table() or ranked().",
        )
