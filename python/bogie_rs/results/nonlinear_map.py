"""The nonlinear critical speed over a grid of two parameters:
:class:`NonlinearStabilityMap`, the result of ``stability_map(..., kind="nonlinear")``.

Plain data with display, export and ``.npz`` files; nothing here computes (the map is
computed by :mod:`bogie_rs.nonlinear_maps`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _display, _files
from ..creep_law import CreepLaw
from ..params import BogieParams
from . import law_files

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["HOPF_TYPES", "NonlinearStabilityMap"]

HOPF_TYPES = ("supercritical", "subcritical", "none", "failed")
"""The values of :attr:`NonlinearStabilityMap.hopf_type`, in the order of their codes:
the Hopf bifurcation at V_cr is super- or subcritical; ``"none"``: no Hopf point (V_cr
infinite or 0); ``"failed"``: the continuation did not converge at that point."""

_KEYS = (
    "x",
    "y",
    "vnl",
    "vcr",
    "hopf_type",
    "amplitude",
    "x_name",
    "y_name",
    "v_max",
    "v_factors",
    "flange_width",
    "contact",
    "hertz",
    "params",
)


def _unit(name: str) -> str:
    try:
        return BogieParams.info(name).unit
    except (ValueError, TypeError):
        return ""


def _label(name: str) -> str:
    unit = _unit(name)
    return f"{name} ({unit})" if unit and unit != "-" else name


@dataclass(frozen=True, repr=False)
class NonlinearStabilityMap(_display.Displayed):
    """The nonlinear critical speed V_nl (the lowest speed of a stable hunting motion)
    over a grid of two parameters, with the linear critical speed V_cr beside it.

    ``vnl[i, j]``, ``vcr[i, j]``, ``hopf_type[i, j]`` and ``amplitude[i, j]`` belong to
    ``x[i], y[j]``. ``repr`` is one line (the axes, the V_nl range, the subcritical and
    failed points) and Jupyter shows a table of the same; :meth:`save` and :meth:`load`
    write and read the map as ``.npz``.
    """

    x_name: str
    """Parameter varied along the first axis."""
    x: np.ndarray
    """Its values (SI units), shape (nx,)."""
    y_name: str
    """Parameter varied along the second axis."""
    y: np.ndarray
    """Its values, shape (ny,)."""
    vnl: np.ndarray
    """Nonlinear critical speeds, m/s, shape (nx, ny); NaN where no stable hunting motion
    exists in the point's speed range, where there is no Hopf point, or where the
    continuation failed."""
    vcr: np.ndarray
    """Linear critical speeds, m/s, shape (nx, ny) (``inf``: stable up to ``v_max``;
    ``0.0``: unstable at arbitrarily low speed)."""
    hopf_type: np.ndarray
    """Per point one of :data:`HOPF_TYPES` (a str array, shape (nx, ny))."""
    amplitude: np.ndarray
    """The peak ``|y_f|`` of the orbit at V_nl, m (0 where V_nl is the Hopf point; NaN
    without V_nl), shape (nx, ny)."""
    v_max: float
    """Upper end of the linear critical speed's search, m/s."""
    v_factors: tuple[float, float]
    """The factors ``(lo, hi)``: each point's continuation covers ``lo V_cr .. hi V_cr``."""
    flange_width: float
    """The smoothing width of the flange law, m (0: the exact dead band)."""
    contact: str
    """The creep coefficients: ``"kalker"`` or ``"simplified"``."""
    hertz: str
    """Hertz coefficients (Kalker contact)."""
    params: BogieParams = field(default_factory=BogieParams, repr=False)
    """The base parameter set."""
    creepage: str = "paper"
    """The reading of the creepages of eq 5: ``"paper"`` or ``"classical"``."""
    creep_law: CreepLaw = field(default_factory=lambda: CreepLaw("she"))
    """The creep-force law."""

    @property
    def margin(self) -> np.ndarray:
        """``vcr - vnl``, m/s, shape (nx, ny): how far below the linear critical speed
        hunting can start (0 at a supercritical point, > 0 at a subcritical one; NaN
        without V_nl)."""
        return np.asarray(self.vcr, dtype=np.float64) - np.asarray(self.vnl, dtype=np.float64)

    @property
    def failed(self) -> int:
        """The number of points whose continuation failed."""
        return int(np.count_nonzero(np.asarray(self.hopf_type) == "failed"))

    def to_dict(self) -> dict[str, Any]:
        """Plain data: ``x`` and ``y`` (``name``, ``unit``, ``values`` in SI units),
        ``vnl_m_s``, ``vcr_m_s``, ``margin_m_s``, ``amplitude_m`` (nested lists, ``[i][j]``
        at ``x.values[i]``, ``y.values[j]``; NaN and inf as floats), ``hopf_type``,
        ``points``, ``subcritical_points``, ``failed_points``, ``v_max_m_s``,
        ``v_factors``, ``flange_width_m``, ``contact``, ``hertz`` (``None`` for the
        simplified contact), ``creepage``, ``creep_law`` and ``params``."""
        types = np.asarray(self.hopf_type)
        return {
            "x": {"name": self.x_name, "unit": _unit(self.x_name), "values": self.x.tolist()},
            "y": {"name": self.y_name, "unit": _unit(self.y_name), "values": self.y.tolist()},
            "vnl_m_s": self.vnl.tolist(),
            "vcr_m_s": self.vcr.tolist(),
            "margin_m_s": self.margin.tolist(),
            "amplitude_m": self.amplitude.tolist(),
            "hopf_type": types.tolist(),
            "points": int(types.size),
            "subcritical_points": int(np.count_nonzero(types == "subcritical")),
            "failed_points": self.failed,
            "v_max_m_s": float(self.v_max),
            "v_factors": [float(f) for f in self.v_factors],
            "flange_width_m": float(self.flange_width),
            "contact": self.contact,
            "hertz": self.hertz if self.contact == "kalker" else None,
            "creepage": self.creepage,
            "creep_law": self.creep_law.to_dict(),
            "params": self.params.to_dict(),
        }

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the map to an ``.npz`` file that :meth:`load` reads back exactly.

        Parameters
        ----------
        path : str or path-like
            ``.npz``: the arrays ``x``, ``y``, ``vnl``, ``vcr`` (m/s), ``amplitude`` (m),
            ``hopf_type`` (str) and the metadata ``x_name``, ``y_name``, ``v_max`` (m/s),
            ``v_factors``, ``flange_width`` (m), ``contact``, ``hertz``, ``creepage``,
            ``creep_law``, ``k_a``, ``k_s``, ``params``, ``format``, ``format_version``.

        Raises
        ------
        ValueError
            Another suffix (nothing is written).
        """
        path = Path(path)
        if path.suffix != ".npz":
            raise ValueError(f"unknown nonlinear map file type {path.suffix!r}: use .npz")
        np.savez(
            path,
            x=self.x,
            y=self.y,
            vnl=self.vnl,
            vcr=self.vcr,
            amplitude=self.amplitude,
            hopf_type=np.asarray(self.hopf_type, dtype=str),
            x_name=self.x_name,
            y_name=self.y_name,
            v_max=self.v_max,
            v_factors=np.asarray(self.v_factors, dtype=np.float64),
            flange_width=self.flange_width,
            contact=self.contact,
            hertz=self.hertz,
            **law_files.npz_fields(self.creepage, self.creep_law),
            **_files.npz_header("NonlinearStabilityMap", self.params),
        )

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> NonlinearStabilityMap:
        """Read a map written by :meth:`save`.

        Parameters
        ----------
        path : str or path-like
            An ``.npz`` file; the arrays come back bitwise, with the metadata.

        Returns
        -------
        NonlinearStabilityMap

        Raises
        ------
        ValueError
            A missing file, another suffix, or a file that is not a bogie_rs nonlinear
            stability map (another result, missing or inconsistent fields).
        """
        what = "a bogie_rs nonlinear stability map"
        p = _files.existing_file(path, what, (".npz",))
        data = _files.read_npz(p, what)
        _files.check_npz_kind(data, "NonlinearStabilityMap", p, what)
        _files.require_keys(data, _KEYS, p, what)
        x = _files.vector(data["x"], "x", p, what)
        y = _files.vector(data["y"], "y", p, what)
        arrays = {
            k: _files.vector(data[k], k, p, what, ndim=2) for k in ("vnl", "vcr", "amplitude")
        }
        types = np.asarray(data["hopf_type"])
        factors = np.asarray(data["v_factors"], dtype=np.float64)
        for name, a in (*arrays.items(), ("hopf_type", types)):
            if a.shape != (x.size, y.size):
                raise ValueError(
                    f"{p}: not {what}: {name} has shape {a.shape}, expected "
                    f"({x.size}, {y.size}) from the axes"
                )
        if types.dtype.kind != "U" or not np.isin(types, HOPF_TYPES).all():
            raise ValueError(f"{p}: not {what}: hopf_type holds values not in {HOPF_TYPES}")
        if factors.shape != (2,):
            raise ValueError(f"{p}: not {what}: v_factors has shape {factors.shape}, not (2,)")
        return cls(
            _files.string(data, "x_name", p, what),
            x,
            _files.string(data, "y_name", p, what),
            y,
            arrays["vnl"],
            arrays["vcr"],
            types,
            arrays["amplitude"],
            _files.real(data, "v_max", p, what),
            (float(factors[0]), float(factors[1])),
            _files.real(data, "flange_width", p, what),
            _files.string(data, "contact", p, what),
            _files.string(data, "hertz", p, what),
            _files.npz_params(data, p, what),
            *law_files.from_npz(data, p, what),
        )

    def _summary(self) -> _display.Summary:
        d = _display
        rows = []
        for axis, name, values in (("x", self.x_name, self.x), ("y", self.y_name, self.y)):
            a = np.asarray(values, dtype=np.float64)
            rows.append(
                d.Row(
                    f"{axis}: {name}",
                    f"{a.size} values in {d.array_span(a)}",
                    _unit(name),
                    key=name,
                )
            )
        vnl = np.asarray(self.vnl, dtype=np.float64)
        found = vnl[np.isfinite(vnl)]
        types = np.asarray(self.hopf_type)
        n = int(types.size)
        rows += [
            d.Row("V_nl", d.array_span(found) if found.size else "none", "m/s", key="V_nl"),
            d.Row(
                "subcritical",
                d.count(int(np.count_nonzero(types == "subcritical")), n),
                key="subcritical",
            ),
            d.Row("failed", d.count(self.failed, n), key="failed", brief=self.failed > 0),
            d.Row("speed range", f"({d.num(self.v_factors[0])}, {d.num(self.v_factors[1])}) V_cr"),
            d.Row("contact", d.contact(self.contact, self.hertz, self.creepage, self.creep_law)),
            d.Row("flange_width", d.num(self.flange_width), "m", brief=False),
            d.Row("base set", d.params(self.params), brief=False),
        ]
        return d.Summary("NonlinearStabilityMap", rows)

    def plot(self, ax: Axes | None = None, *, levels: int = 10, cmap: str = "viridis") -> Axes:
        """Filled contours of V_nl with labelled iso-speed lines, the subcritical region
        (where hunting starts below V_cr) hatched and outlined, failed points marked.

        Needs matplotlib (the ``plot`` extra).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw. Default: a new figure.
        levels : int
            About how many contour levels (m/s).
        cmap : str
            Colour map of the filled contours.

        Returns
        -------
        matplotlib Axes
        """
        try:
            import matplotlib.pyplot as plt
            from matplotlib.patches import Patch
        except ImportError as exc:
            raise ImportError("plot() needs matplotlib: pip install 'bogie_rs[plot]'") from exc
        if ax is None:
            _, ax = plt.subplots(figsize=(7.2, 5.6), layout="constrained")
        x, y = np.asarray(self.x, dtype=float), np.asarray(self.y, dtype=float)
        z = np.ma.masked_invalid(np.asarray(self.vnl, dtype=float).T)  # z[row = y, col = x]
        handles: list[Any] = []
        if z.count() > 0:
            filled = ax.contourf(x, y, z, levels=levels, cmap=cmap)
            lines = ax.contour(x, y, z, levels=filled.levels, colors="k", linewidths=0.6)
            ax.clabel(lines, fmt="%.4g", fontsize=8)
            ax.figure.colorbar(filled, ax=ax, label="V_nl (m/s)")
        types = np.asarray(self.hopf_type).T
        sub = (types == "subcritical").astype(float)
        if sub.any():
            ax.contourf(x, y, sub, levels=[0.5, 1.5], colors="none", hatches=["//"])
            ax.contour(x, y, sub, levels=[0.5], colors="r", linewidths=1.2)
            handles.append(Patch(facecolor="none", edgecolor="r", hatch="//", label="subcritical"))
        bad = np.argwhere(types == "failed")
        if bad.size:
            (marker,) = ax.plot(x[bad[:, 1]], y[bad[:, 0]], "kx", label="failed")
            handles.append(marker)
        if handles:
            ax.legend(handles=handles)
        if x.size > 2 and np.all(x > 0) and np.allclose(np.diff(np.log(x)), np.log(x[1] / x[0])):
            ax.set_xscale("log")
        if y.size > 2 and np.all(y > 0) and np.allclose(np.diff(np.log(y)), np.log(y[1] / y[0])):
            ax.set_yscale("log")
        ax.set_xlabel(_label(self.x_name))
        ax.set_ylabel(_label(self.y_name))
        ax.set_title("Nonlinear critical speed")
        return ax
