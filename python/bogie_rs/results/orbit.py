"""One hunting motion: :class:`PeriodicOrbit`, a periodic orbit of the nonlinear model
(eqs 1-4 with a creep law and the flange) at a constant speed V, stable if every
nontrivial Floquet multiplier has ``|mu| < 1``; its state at t = 0 is a turning point of
the front wheelset (``y_f' = 0``).

Plain data: nothing here computes. :func:`bogie_rs.periodic_orbit` fills it from the
core's dictionary (:meth:`PeriodicOrbit.from_core`); :meth:`PeriodicOrbit.simulation`
runs :func:`bogie_rs.simulate`, which the package hands over when it is imported
(:func:`use_simulate`), so that this module imports nothing that computes. The contact
law's checks, rows and plain data here are shared with :mod:`.bifurcation`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _checks, _display
from ..creep_law import CreepLaw
from ..params import BogieParams

if TYPE_CHECKING:
    from .simulation import Simulation

__all__ = [
    "AMPLITUDE_NAMES",
    "AMPLITUDE_UNITS",
    "MULTIPLIERS",
    "STATE_SIZE",
    "PeriodicOrbit",
    "checked_law",
    "law_dict",
    "law_rows",
    "use_simulate",
]

AMPLITUDE_NAMES: tuple[str, ...] = ("y_f", "y_r", "psi_f", "psi_r")
"""The coordinates whose peak ``|.|`` over an orbit is its amplitude, in the core's order."""
AMPLITUDE_UNITS: tuple[str, ...] = ("m", "m", "rad", "rad")
"""Their SI units."""
STATE_SIZE = 8
"""Length of the state of eq 15 (``y_f, y_r, psi_f, psi_r`` and their rates)."""
MULTIPLIERS = STATE_SIZE - 1
"""Nontrivial Floquet multipliers of an orbit (the trivial one, 1 up to the accuracy of the
orbit, belongs to the shift along it)."""

SimulateFunction = Callable[..., "Simulation"]
""":func:`bogie_rs.simulate` (its signature)."""

_SIMULATE: list[SimulateFunction] = []


def use_simulate(func: SimulateFunction) -> None:
    """Hand over :func:`bogie_rs.simulate` for :meth:`PeriodicOrbit.simulation`.

    ``import bogie_rs`` does it; the results import nothing that computes.

    Parameters
    ----------
    func : callable
        :func:`bogie_rs.simulate`, or a function with its signature.
    """
    _SIMULATE[:] = [func]


def checked_law(
    contact: str, hertz: str, creepage: str, creep_law: object
) -> tuple[str, str, str, CreepLaw]:
    """The contact law, checked as the API checks it, with ``creep_law`` as a CreepLaw.

    Returns
    -------
    tuple
        ``(contact, hertz, creepage, creep_law)``.
    """
    contact, hertz = _checks.contact_law(contact, hertz)
    return contact, hertz, _checks.creepage(creepage), CreepLaw.of(creep_law)


def law_rows(
    contact: str, hertz: str, creepage: str, creep_law: CreepLaw, width: float, p: BogieParams
) -> list[_display.Row]:
    """The summary rows of the contact law, the flange width (m) and the parameter set."""
    d = _display
    return [
        d.Row("contact", d.contact(contact, hertz, creepage, creep_law)),
        d.Row("flange width", d.num(width), "m", brief=False),
        d.Row("parameters", d.params(p), brief=False),
    ]


def law_dict(
    contact: str, hertz: str, creepage: str, creep_law: CreepLaw, width: float
) -> dict[str, Any]:
    """Plain data of the contact law: ``contact``, ``hertz`` (``None`` for the simplified
    contact), ``creepage``, ``creep_law`` (:meth:`CreepLaw.to_dict`), ``flange_width_m``."""
    return {
        "contact": contact,
        "hertz": hertz if contact == "kalker" else None,
        "creepage": creepage,
        "creep_law": creep_law.to_dict(),
        "flange_width_m": float(width),
    }


# -- one orbit ------------------------------------------------------------------------------


@dataclass(frozen=True, repr=False)
class PeriodicOrbit(_display.Displayed):
    """A hunting motion: a periodic orbit of the nonlinear model at a constant speed.

    Made by :func:`bogie_rs.periodic_orbit`, or :meth:`BifurcationDiagram.orbit` for one
    point of a diagram. :meth:`simulation` gives the orbit over one period as a
    :class:`~bogie_rs.Simulation`.
    """

    speed: float
    """The speed V, m/s."""
    period: float
    """The period, s."""
    state0: np.ndarray
    """The state at t = 0, shape (8,), in the units of :data:`bogie_rs.STATE_UNITS`: a
    turning point of the front wheelset (``state0[4]``, ``y_f'``, is 0)."""
    amplitude: Mapping[str, float]
    """Peak ``|.|`` over the orbit of ``"y_f"``, ``"y_r"`` (m), ``"psi_f"``, ``"psi_r"``
    (rad)."""
    multipliers: np.ndarray
    """The 7 nontrivial Floquet multipliers, complex, by decreasing modulus."""
    trivial_multiplier: complex
    """The multiplier of the shift along the orbit (1 up to the orbit's accuracy)."""
    stable: bool
    """True if every nontrivial multiplier has ``|mu| < 1``."""
    steps: int
    """RK4 steps per period."""
    iterations: int
    """Newton iterations that found the orbit (0 where not recorded: a point of a diagram
    whose core does not keep them)."""
    residual: float
    """The shooting residual of the orbit, state units (NaN where not recorded)."""
    params: BogieParams = field(default_factory=BogieParams)
    """The bogie."""
    contact: str = "kalker"
    """``"simplified"`` (eq 6) or ``"kalker"`` (Kalker's coefficients on the current Hertz
    ellipse)."""
    hertz: str = "exact"
    """Hertz coefficients of the Kalker contact."""
    creepage: str = "paper"
    """The reading of the creepages of eq 5: ``"paper"`` or ``"classical"``."""
    creep_law: CreepLaw = field(default_factory=lambda: CreepLaw("she"))
    """The creep-force law of each wheel."""
    flange_width: float = 0.0
    """Smoothing width of the flange law, m (0: the exact dead band)."""

    @property
    def frequency(self) -> float:
        """The hunting frequency ``1 / period``, Hz."""
        return 1.0 / self.period

    @property
    def max_multiplier(self) -> float:
        """The largest modulus of a nontrivial multiplier (< 1: stable)."""
        mu = np.abs(np.asarray(self.multipliers))
        return float(mu.max()) if mu.size else math.nan

    @classmethod
    def from_core(
        cls,
        d: Mapping[str, Any],
        *,
        params: BogieParams,
        contact: str,
        hertz: str,
        creepage: str,
        creep_law: str | CreepLaw,
        flange_width: float,
    ) -> PeriodicOrbit:
        """The orbit of the core's dictionary (``_core.periodic_orbit``).

        Parameters
        ----------
        d : mapping
            ``speed`` (m/s), ``period`` (s), ``state0`` (8,), ``amplitude`` (4,: y_f, y_r,
            psi_f, psi_r in m, m, rad, rad), ``multipliers`` (7,) complex, ``trivial``
            (complex), ``stable``, ``steps``, ``iterations``, ``residual``.
        params, contact, hertz, creepage, creep_law, flange_width
            What the orbit was computed with (flange width in m).

        Returns
        -------
        PeriodicOrbit
        """
        amplitude = np.asarray(d["amplitude"], dtype=np.float64).reshape(len(AMPLITUDE_NAMES))
        contact, hertz, creepage, law = checked_law(contact, hertz, creepage, creep_law)
        return cls(
            speed=float(d["speed"]),
            period=float(d["period"]),
            state0=np.asarray(d["state0"], dtype=np.float64).reshape(STATE_SIZE).copy(),
            amplitude=dict(zip(AMPLITUDE_NAMES, amplitude.tolist(), strict=True)),
            multipliers=np.asarray(d["multipliers"], dtype=np.complex128).reshape(MULTIPLIERS),
            trivial_multiplier=complex(d["trivial"]),
            stable=bool(d["stable"]),
            steps=int(d["steps"]),
            iterations=int(d["iterations"]),
            residual=float(d["residual"]),
            params=params,
            contact=contact,
            hertz=hertz,
            creepage=creepage,
            creep_law=law,
            flange_width=float(flange_width),
        )

    def simulation_arguments(self) -> tuple[tuple[Any, ...], dict[str, Any]]:
        """The positional and keyword arguments of :func:`bogie_rs.simulate` that run the
        orbit over one period: ``(params, speed, period, period / steps)`` and ``x0``,
        ``method="rk4"`` and the contact law."""
        args = (self.params, self.speed, self.period, self.period / self.steps)
        kwargs = {
            "x0": np.array(self.state0, dtype=np.float64),
            "method": "rk4",
            "contact": self.contact,
            "hertz": self.hertz,
            "creepage": self.creepage,
            "creep_law": self.creep_law,
            "flange_width": self.flange_width,
        }
        return args, kwargs

    def simulation(self) -> Simulation:
        """The orbit over one period, from :attr:`state0`, as a time response.

        Returns
        -------
        Simulation
            ``bogie_rs.simulate(params, speed, period, period / steps, x0=state0,
            method="rk4", ...)`` with the orbit's contact law: the RK4 steps the orbit was
            found with, so its last state is :attr:`state0` again to the orbit's accuracy.
        """
        if not _SIMULATE:  # pragma: no cover - import bogie_rs hands it over
            raise RuntimeError("bogie_rs.simulate was not handed over: import bogie_rs")
        args, kwargs = self.simulation_arguments()
        return _SIMULATE[0](*args, **kwargs)

    def to_dict(self) -> dict[str, Any]:
        """Plain data: ``speed_m_s``, ``period_s``, ``frequency_hz``, ``state0`` (8 floats),
        ``amplitude`` (``y_f_m``, ``y_r_m``, ``psi_f_rad``, ``psi_r_rad``),
        ``multipliers`` and ``trivial_multiplier`` as ``[re, im]``, ``max_multiplier``,
        ``stable``, ``steps``, ``iterations``, ``residual``, the contact law and ``params``.
        """
        mu = np.asarray(self.multipliers, dtype=np.complex128)
        return {
            "speed_m_s": float(self.speed),
            "period_s": float(self.period),
            "frequency_hz": self.frequency,
            "state0": [float(v) for v in self.state0],
            "amplitude": {
                f"{n}_{u}": float(self.amplitude[n])
                for n, u in zip(AMPLITUDE_NAMES, AMPLITUDE_UNITS, strict=True)
            },
            "multipliers": [[float(z.real), float(z.imag)] for z in mu],
            "trivial_multiplier": [self.trivial_multiplier.real, self.trivial_multiplier.imag],
            "max_multiplier": self.max_multiplier,
            "stable": bool(self.stable),
            "steps": int(self.steps),
            "iterations": int(self.iterations),
            "residual": float(self.residual),
            **law_dict(self.contact, self.hertz, self.creepage, self.creep_law, self.flange_width),
            "params": self.params.to_dict(),
        }

    def _summary(self) -> _display.Summary:
        d = _display
        mu = np.asarray(self.multipliers, dtype=np.complex128)
        table = d.Table(
            "nontrivial Floquet multipliers",
            ("multiplier", "|mu|"),
            [(d.num(complex(z)), d.num(abs(z))) for z in mu],
        )
        rows = [
            *d.speed_rows("speed V", self.speed, key="V"),
            d.Row("period", d.num(self.period), "s", brief=False),
            d.Row("frequency", d.num(self.frequency), "Hz", key="f"),
            *(
                d.Row(f"peak |{n}|", d.num(self.amplitude[n]), u, brief=n == "y_f")
                for n, u in zip(AMPLITUDE_NAMES, AMPLITUDE_UNITS, strict=True)
            ),
            d.Row("stable", str(bool(self.stable))),
            d.Row("largest |mu|", d.num(self.max_multiplier), key="max_mu", brief=False),
            d.Row("trivial multiplier", d.num(self.trivial_multiplier), brief=False),
            d.Row("RK4 steps per period", str(self.steps), key="steps", brief=False),
            d.Row("Newton iterations", str(self.iterations), brief=False),
            d.Row("residual", d.num(self.residual), brief=False),
            *law_rows(
                self.contact,
                self.hertz,
                self.creepage,
                self.creep_law,
                self.flange_width,
                self.params,
            ),
        ]
        return d.Summary("PeriodicOrbit", rows, (table,))
