"""Sensitivities of the critical speed and the hunting frequency to every parameter.

At the critical Hopf point the crossing eigenvalue ``lambda = i omega`` of ``A(V, p)`` moves
with the parameters by first-order perturbation theory,
``d lambda / d theta = w^T (dA/d theta) x / (w^T x)`` (``x``, ``w`` the right and left
eigenvectors), and along ``Re lambda(V_cr(p), p) = 0``::

    dV_cr/dp = -Re(d lambda/dp) / Re(d lambda/dV)
    d omega/dp = Im(d lambda/dp) + Im(d lambda/dV) dV_cr/dp

The Rust core computes ``dA/dp`` exactly (dual numbers through the matrix assembly and,
for Kalker's contact, through the Hertz ellipse and Kalker's table): no finite
differences. See docs/sensitivities.md.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, Literal, NamedTuple

from . import _checks, _core, _display
from .params import PARAMETERS, BogieParams

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["Sensitivities", "SensitivityError", "SensitivityRow", "sensitivities"]

_HTML_ROWS = 8  # rows of the ranked table in the HTML summary (table() has them all)

Reason = Literal[
    "stable",
    "unstable_at_low_speed",
    "not_hopf",
    "simultaneous_crossing",
    "tangential",
    "defective",
]


class SensitivityError(ValueError):
    """The sensitivities of a parameter set are not defined at its critical speed.

    ``reason`` says why: ``"stable"`` (V_cr = inf on (0, v_max]), ``"unstable_at_low_speed"``
    (V_cr = 0), ``"not_hopf"`` (the stability boundary is not a Hopf crossing),
    ``"simultaneous_crossing"`` (two modes cross together at V_cr: V_cr has a kink),
    ``"tangential"`` (the eigenvalue touches the axis, d Re lambda / dV = 0) or
    ``"defective"`` (a defective critical eigenvalue). ``speed`` is V_cr in m/s
    (``inf`` or ``0.0`` for the first two).
    """

    def __init__(self, message: str, reason: Reason, speed: float) -> None:
        super().__init__(message)
        self.reason: Reason = reason
        self.speed: float = speed


class SensitivityRow(NamedTuple):
    """One parameter's line of the ranked table."""

    name: str
    """Parameter name (the paper's symbol)."""
    value: float
    """The parameter's value, SI unit."""
    unit: str
    """SI unit of the parameter."""
    d_speed: float
    """dV_cr/dp, m/s per unit of the parameter."""
    elasticity: float
    """(p / V_cr) dV_cr/dp, dimensionless: % change of V_cr per % change of p."""
    d_frequency: float
    """d f_hunting / dp, Hz per unit of the parameter."""


class Sensitivities(Mapping[str, float]):
    """A read-only mapping from every parameter name to dV_cr/dp (m/s per SI unit).

    Attributes ``elasticity`` ((p / V_cr) dV_cr/dp, dimensionless) and ``frequency``
    (d f_hunting / dp, Hz per SI unit) are read-only mappings with the same names.
    Parameters that do not enter the chosen contact law (E, nu, rail_head_radius for the
    simplified law; mu_x, mu_y for Kalker's) have derivatives exactly 0.
    """

    __slots__ = (
        "_d_speed",
        "contact",
        "critical_speed",
        "eigenvalue",
        "elasticity",
        "frequency",
        "hertz",
        "params",
    )

    def __init__(
        self,
        params: BogieParams,
        critical_speed: float,
        eigenvalue: complex,
        d_speed: Mapping[str, float],
        d_frequency: Mapping[str, float],
        contact: str,
        hertz: str,
    ) -> None:
        self.params: BogieParams = params
        """The parameter set."""
        self.critical_speed: float = critical_speed
        """V_cr, m/s."""
        self.eigenvalue: complex = eigenvalue
        """The critical eigenvalue at V_cr, 1/s (real part ~ 0)."""
        self.contact: str = contact
        """The contact law."""
        self.hertz: str = hertz
        """The Hertz method (for contact="kalker")."""
        self._d_speed: Mapping[str, float] = MappingProxyType(dict(d_speed))
        self.frequency: Mapping[str, float] = MappingProxyType(dict(d_frequency))
        """d f_hunting / dp, Hz per SI unit of each parameter."""
        values = params.to_dict()
        self.elasticity: Mapping[str, float] = MappingProxyType(
            {n: values[n] / critical_speed * d for n, d in self._d_speed.items()}
        )
        """(p / V_cr) dV_cr/dp, dimensionless."""

    def __setattr__(self, name: str, value: object) -> None:
        if hasattr(self, "elasticity"):
            raise AttributeError(f"Sensitivities is read-only (cannot set {name!r})")
        object.__setattr__(self, name, value)

    def __reduce__(self) -> tuple[type[Sensitivities], tuple[object, ...]]:
        # The read-only views do not pickle; rebuild from the data (for dask, multiprocessing).
        return (
            Sensitivities,
            (
                self.params,
                self.critical_speed,
                self.eigenvalue,
                dict(self._d_speed),
                dict(self.frequency),
                self.contact,
                self.hertz,
            ),
        )

    def __getitem__(self, name: str) -> float:
        try:
            return self._d_speed[name]
        except KeyError:
            raise KeyError(
                f"{name!r} is not a parameter name; the names are {', '.join(self._d_speed)}"
            ) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._d_speed)

    def __len__(self) -> int:
        return len(self._d_speed)

    @property
    def hunting_frequency(self) -> float:
        """Frequency of the critical mode at V_cr, Hz."""
        return self.eigenvalue.imag / (2.0 * math.pi)

    def ranked(self) -> list[SensitivityRow]:
        """Every parameter's row, largest |elasticity| first.

        Elasticities equal to 1e-9 relative count as ties and keep the canonical order of
        :data:`PARAMETERS` (e.g. ``r0`` before ``delta0``, whose elasticities are exactly
        opposite for the simplified law), so the order does not depend on rounding.
        """
        values = self.params.to_dict()
        rows = [
            SensitivityRow(
                info.name,
                values[info.name],
                info.unit,
                self._d_speed[info.name],
                self.elasticity[info.name],
                self.frequency[info.name],
            )
            for info in PARAMETERS
        ]
        return sorted(rows, key=lambda r: -float(f"{abs(r.elasticity):.9g}"))

    def table(self, n: int | None = None) -> str:
        """The ranked table as fixed-width text (the first ``n`` rows, default all)."""
        if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 1):
            raise ValueError(f"n = {n!r} is invalid: it must be an integer >= 1 (rows)")
        rows = self.ranked()[:n] if n is not None else self.ranked()
        head = (
            f"{'parameter':<17} {'value':>12} {'unit':<8} {'dV_cr/dp':>13} "
            f"{'elasticity':>11} {'df/dp':>13}"
        )
        lines = [head, "-" * len(head)]
        for r in rows:
            lines.append(
                f"{r.name:<17} {r.value:>12.6g} {r.unit:<8} {r.d_speed:>13.5e} "
                f"{r.elasticity:>11.5f} {r.d_frequency:>13.5e}"
            )
        return "\n".join(lines)

    def to_pandas(self) -> pd.DataFrame:
        """The ranked table as a DataFrame indexed by parameter name, with columns
        ``value, unit, dVcr_dp, elasticity, df_dp`` (SI units; needs pandas)."""
        import pandas as pd

        rows = self.ranked()
        return pd.DataFrame(
            {
                "value": [r.value for r in rows],
                "unit": [r.unit for r in rows],
                "dVcr_dp": [r.d_speed for r in rows],
                "elasticity": [r.elasticity for r in rows],
                "df_dp": [r.d_frequency for r in rows],
            },
            index=pd.Index([r.name for r in rows], name="parameter"),
        )

    def _summary(self) -> _display.Summary:
        d = _display
        ranked = self.ranked()
        top = ", ".join(f"{r.name} {d.num(r.elasticity)}" for r in ranked[:3])
        table = d.Table(
            f"largest elasticities ({min(_HTML_ROWS, len(ranked))} of {len(ranked)})",
            (
                "parameter",
                "value",
                "unit",
                "dV_cr/dp (m/s per unit)",
                "elasticity (-)",
                "df/dp (Hz per unit)",
            ),
            [
                (
                    r.name,
                    d.num(r.value),
                    r.unit,
                    d.num(r.d_speed),
                    d.num(r.elasticity),
                    d.num(r.d_frequency),
                )
                for r in ranked[:_HTML_ROWS]
            ],
        )
        rows = [
            *d.speed_rows("V_cr", self.critical_speed),
            d.Row("hunting frequency", d.num(self.hunting_frequency), "Hz", key="f"),
            d.Row("contact", d.contact(self.contact, self.hertz)),
            d.Row("top elasticities", top, key="top elasticities"),
            d.Row("parameters", d.params(self.params), brief=False),
        ]
        return d.Summary("Sensitivities", rows, (table,), "All rows: table() or ranked().")

    def __repr__(self) -> str:
        return _display.text(self._summary())

    def _repr_html_(self) -> str:
        """HTML table for Jupyter and other rich displays."""
        return _display.html(self._summary())


def sensitivities(
    params: BogieParams,
    *,
    v_max: float = 300.0,
    contact: str = "simplified",
    hertz: str = "exact",
) -> Sensitivities:
    """dV_cr/dp, the elasticities and d f_hunting/dp for every parameter, exactly.

    Computed in the Rust core from the left and right eigenvectors of the critical
    eigenvalue at V_cr (see the module docstring), with exact derivatives of the state
    matrix: not by finite differences.

    Parameters
    ----------
    params : BogieParams
        The bogie (or a dict of overrides to the defaults).
    v_max : float
        Upper end of the speed range searched for V_cr, m/s.
    contact : {"simplified", "kalker"}
        Creep law: eq 6, or Kalker's theory linearised about the centred position (then
        the derivatives include those of the Hertz ellipse and Kalker's coefficients).
    hertz : {"exact", "shabana"}
        Hertz coefficients for ``contact="kalker"``.

    Returns
    -------
    Sensitivities
        ``sens["k_x"]`` is dV_cr/dk_x in (m/s)/(N/m); ``sens.elasticity["k_x"]`` and
        ``sens.frequency["k_x"]`` (Hz per N/m) likewise.

    Raises
    ------
    SensitivityError
        (a ``ValueError``) where the derivatives are undefined: V_cr = inf on (0, v_max],
        V_cr = 0, two modes crossing together at V_cr, a tangential crossing; its
        ``reason`` names the case.

    Examples
    --------
    >>> import bogie_rs as br
    >>> s = br.sensitivities(br.BogieParams())
    >>> round(s.critical_speed, 2), s.ranked()[0].name
    (59.22, 'delta0')
    """
    p = _checks.params(params)
    contact, hertz = _checks.contact_law(contact, hertz)
    v_max = _checks.positive("v_max", v_max, "m/s")
    code, message, vcr, re, im, d_speed, d_freq = _core.sensitivities(
        p.to_array(), v_max, contact, hertz
    )
    if code:
        raise SensitivityError(message, code, float(vcr))  # type: ignore[arg-type]
    names = BogieParams.names()
    return Sensitivities(
        p,
        float(vcr),
        complex(re, im),
        dict(zip(names, map(float, d_speed), strict=True)),
        dict(zip(names, map(float, d_freq), strict=True)),
        contact,
        hertz,
    )
