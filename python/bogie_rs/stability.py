"""Critical speed, Hopf points, unstable speed intervals and the critical mode.

All speeds come from the Rust core's exact method: the Hopf speeds are the real roots of
the bialternate-product pencil ``det(2A(V) (.) I) = 0`` (a 28 x 28 eigenproblem, no speed
grid), each checked and polished to rounding on the 8 x 8 problem. A narrow window of
instability below a stable range is found like any other crossing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from . import _checks, _core, _display
from .params import BogieParams

__all__ = [
    "CriticalMode",
    "HopfPoint",
    "critical_mode",
    "critical_speed",
    "hopf_points",
    "stability_intervals",
]

DEFAULT_V_MAX = 300.0
"""Upper end of the speed range searched by default, m/s (1080 km/h)."""

LEAD_RATIO = 2.0
"""A wheelset "leads" the critical mode if its amplitude is at least this many times the
other's (amplitude: ``sqrt(|y|^2 + (s/2)^2 |psi|^2)``, the lateral and longitudinal motion
at the wheels); otherwise both take part."""


@dataclass(frozen=True, repr=False)
class HopfPoint(_display.Displayed):
    """A speed at which a complex pair of eigenvalues crosses the imaginary axis."""

    speed: float
    """Speed, m/s."""
    eigenvalue: complex
    """The crossing eigenvalue (imaginary part > 0) at that speed, 1/s."""
    destabilising: bool
    """True if the pair enters the right half-plane as the speed increases."""

    @property
    def frequency(self) -> float:
        """Frequency of the crossing mode, Hz."""
        return self.eigenvalue.imag / (2.0 * math.pi)

    def _summary(self) -> _display.Summary:
        d = _display
        rows = [
            *d.speed_rows("speed", self.speed),
            d.Row("frequency", d.num(self.frequency), "Hz", key="f"),
            d.Row("eigenvalue", d.num(self.eigenvalue), "1/s"),
            d.Row("destabilising", str(self.destabilising)),
        ]
        return d.Summary("HopfPoint", rows)


def _check_v_max(v_max: object) -> float:
    return _checks.positive("v_max", v_max, "m/s")


def _analysis(
    p: BogieParams, v_max: float, contact: str, hertz: str
) -> tuple[list[HopfPoint], list[tuple[float, float]]]:
    p = _checks.params(p)
    contact, hertz = _checks.contact_law(contact, hertz)
    hopf, intervals = _core.stability_analysis(p.to_array(), _check_v_max(v_max), contact, hertz)
    points = [HopfPoint(v, complex(re, im), bool(d)) for v, re, im, d in hopf]
    return points, [(float(a), float(b)) for a, b in intervals]


def hopf_points(
    p: BogieParams,
    v_max: float = DEFAULT_V_MAX,
    *,
    contact: str = "simplified",
    hertz: str = "exact",
) -> list[HopfPoint]:
    """Every Hopf crossing in (0, v_max], by increasing speed.

    Includes crossings of a second mode while another is already unstable, and
    restabilising crossings (``destabilising=False``).

    Parameters
    ----------
    p : BogieParams
        The bogie.
    v_max : float
        Upper end of the speed range, m/s.
    contact : {"simplified", "kalker"}
        Creep law: eq 6, or Kalker's theory linearised about the centred position.
    hertz : {"exact", "shabana"}
        Hertz coefficients for ``contact="kalker"``.
    """
    return _analysis(p, v_max, contact, hertz)[0]


def stability_intervals(
    p: BogieParams,
    v_max: float = DEFAULT_V_MAX,
    *,
    contact: str = "simplified",
    hertz: str = "exact",
) -> list[tuple[float, float]]:
    """The speed intervals in (0, v_max] where the bogie is unstable.

    Parameters
    ----------
    p : BogieParams
        The bogie.
    v_max : float
        Upper end of the speed range, m/s.
    contact : {"simplified", "kalker"}
        Creep law: eq 6, or Kalker's theory linearised about the centred position.
    hertz : {"exact", "shabana"}
        Hertz coefficients for ``contact="kalker"``.

    Returns
    -------
    list of (float, float)
        ``(V_start, V_end)`` in m/s, increasing, disjoint. Inside each interval some
        eigenvalue has a positive real part; outside, none. ``V_start = 0.0`` if unstable
        at arbitrarily low speed; ``V_end = v_max`` if still unstable at ``v_max``.
        An interval of zero length (``V_start == V_end``) is a touch: a pair reaches the
        imaginary axis to rounding there (a tangency, or a window narrower than the Hopf
        pencil resolves) and the speeds after it are stable; :func:`critical_speed`
        returns ``V_start`` for it, as for any interval.
    """
    return _analysis(p, v_max, contact, hertz)[1]


def critical_speed(
    p: BogieParams,
    v_max: float = DEFAULT_V_MAX,
    *,
    contact: str = "simplified",
    hertz: str = "exact",
) -> float:
    """The critical (hunting) speed: the lowest speed at which the bogie becomes unstable.

    Definition (docs/model.md, "Critical speed"): the infimum of the speeds in (0, v_max]
    at which some eigenvalue of ``A(V)`` has a positive real part.

    Parameters
    ----------
    p : BogieParams
        The bogie.
    v_max : float
        Upper end of the speed range, m/s.
    contact : {"simplified", "kalker"}
        Creep law: eq 6, or Kalker's theory linearised about the centred position.
    hertz : {"exact", "shabana"}
        Hertz coefficients for ``contact="kalker"``.

    Returns
    -------
    float
        V_cr in m/s, exact to rounding; ``0.0`` if unstable at arbitrarily low speed,
        ``math.inf`` if stable on all of (0, v_max].

    Examples
    --------
    >>> from bogie_rs import BogieParams, critical_speed
    >>> round(critical_speed(BogieParams()), 2)
    59.22
    """
    p = _checks.params(p)
    contact, hertz = _checks.contact_law(contact, hertz)
    return float(_core.critical_speed(p.to_array(), _check_v_max(v_max), contact, hertz))


Lead = Literal["front", "rear", "both"]


@dataclass(frozen=True, repr=False)
class CriticalMode(_display.Displayed):
    """The mode that goes unstable at the critical speed."""

    speed: float
    """Critical speed, m/s."""
    eigenvalue: complex
    """The crossing eigenvalue at V_cr, 1/s (real part ~ 0)."""
    shape: np.ndarray
    """Complex mode shape of ``[y_f, y_r, psi_f, psi_r]`` (m, m, rad, rad), scaled so that
    the largest wheelset amplitude is 1 and ``y_f`` (or the largest entry) has phase 0."""
    lead: Lead
    """Which wheelset leads: "front", "rear" or "both" (see :data:`LEAD_RATIO`)."""
    amplitude_front: float
    """Front wheelset amplitude ``sqrt(|y_f|^2 + (s/2)^2 |psi_f|^2)`` of the scaled shape."""
    amplitude_rear: float
    """Rear wheelset amplitude, likewise."""

    @property
    def frequency(self) -> float:
        """Hunting frequency, Hz."""
        return self.eigenvalue.imag / (2.0 * math.pi)

    @property
    def amplitude(self) -> np.ndarray:
        """``|shape|``: amplitudes of y_f, y_r (m), psi_f, psi_r (rad) per unit mode."""
        return np.abs(self.shape)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phases of y_f, y_r, psi_f, psi_r relative to the reference entry, degrees."""
        return np.degrees(np.angle(self.shape))

    @property
    def rear_lag_deg(self) -> float:
        """How far the rear wheelset's lateral motion ``y_r`` lags the front's ``y_f`` in
        phase, degrees in (-180, 180] (negative: the rear leads); NaN if either lateral
        amplitude is below 1e-9 of the largest entry (phase undefined)."""
        yf, yr = complex(self.shape[0]), complex(self.shape[1])
        big = float(np.max(np.abs(self.shape)))
        if min(abs(yf), abs(yr)) <= 1e-9 * big:
            return math.nan
        lag = -math.degrees(math.atan2((yr / yf).imag, (yr / yf).real))
        return 180.0 if lag == -180.0 else lag + 0.0

    def describe_phase(self) -> str:
        """One sentence saying which wheelset's lateral motion comes first in time (the
        phase lag of :attr:`rear_lag_deg`, also in milliseconds at the hunting frequency)."""
        lag = self.rear_lag_deg
        if math.isnan(lag):
            return "the phase between the wheelsets' lateral motions is undefined"
        ms = abs(lag) / 360.0 / self.frequency * 1e3
        if lag >= 0.0:
            return (
                f"the front wheelset moves first: the rear's lateral motion lags it by "
                f"{lag:.1f} deg ({ms:.1f} ms)"
            )
        return (
            f"the rear wheelset moves first: the front's lateral motion lags it by "
            f"{-lag:.1f} deg ({ms:.1f} ms)"
        )

    def describe(self) -> str:
        """One sentence saying which wheelset's motion dominates the hunting mode."""
        ratio = self.amplitude_front / self.amplitude_rear if self.amplitude_rear else math.inf
        if self.lead == "both":
            return f"both wheelsets take part (front/rear amplitude ratio {ratio:.2f})"
        return f"the {self.lead} wheelset leads (front/rear amplitude ratio {ratio:.2f})"

    def _summary(self) -> _display.Summary:
        d = _display
        units = ("m", "m", "rad", "rad")
        amplitude, phase = self.amplitude, self.phase_deg
        table = d.Table(
            "mode shape (largest wheelset amplitude 1)",
            ("coordinate", "amplitude", "unit", "phase (deg)"),
            [
                (name, d.num(amplitude[i]), units[i], d.num(phase[i]))
                for i, name in enumerate(("y_f", "y_r", "psi_f", "psi_r"))
                if i < amplitude.size
            ],
        )
        rows = [
            *d.speed_rows("V_cr", self.speed),
            d.Row("frequency", d.num(self.frequency), "Hz", key="f"),
            d.Row("eigenvalue", d.num(self.eigenvalue), "1/s", brief=False),
            d.Row("lead", self.lead),
            d.Row("amplitude front", d.num(self.amplitude_front), key="amplitude_front"),
            d.Row("amplitude rear", d.num(self.amplitude_rear), key="amplitude_rear"),
            d.Row("rear lag", d.num(self.rear_lag_deg), "deg", key="rear_lag"),
            d.Row("shape", d.shape(self.shape), brief=False),
        ]
        return d.Summary(
            "CriticalMode", rows, (table,), self.describe() + "; " + self.describe_phase()
        )


def critical_mode(
    p: BogieParams,
    v_max: float = DEFAULT_V_MAX,
    *,
    contact: str = "simplified",
    hertz: str = "exact",
) -> CriticalMode | None:
    """The eigenvalue and mode shape that cross into instability at V_cr.

    Returns ``None`` when V_cr is not a Hopf point: stable up to ``v_max`` (V_cr = inf)
    or unstable from arbitrarily low speed (V_cr = 0).

    Parameters
    ----------
    p : BogieParams
        The bogie.
    v_max : float
        Upper end of the speed range, m/s.
    contact : {"simplified", "kalker"}
        Creep law: eq 6, or Kalker's theory linearised about the centred position.
    hertz : {"exact", "shabana"}
        Hertz coefficients for ``contact="kalker"``.
    """
    p = _checks.params(p)
    contact, hertz = _checks.contact_law(contact, hertz)
    points, intervals = _analysis(p, v_max, contact, hertz)
    if not intervals or intervals[0][0] == 0.0:
        return None
    vcr = intervals[0][0]
    hopf = next((h for h in points if h.speed == vcr), None)
    if hopf is None:  # pragma: no cover - the core reports the boundary as a Hopf point
        return None
    x = _core.mode_shape(
        p.to_array(), vcr, hopf.eigenvalue.real, hopf.eigenvalue.imag, contact, hertz
    )
    q = np.asarray(x[:4], dtype=np.complex128)
    half_s = 0.5 * p.s
    amp_f = float(np.hypot(abs(q[0]), half_s * abs(q[2])))
    amp_r = float(np.hypot(abs(q[1]), half_s * abs(q[3])))
    scale = max(amp_f, amp_r)
    ref = q[0] if abs(q[0]) > 1e-12 * scale else q[np.argmax(np.abs(q))]
    q = q / scale * (abs(ref) / ref)
    amp_f, amp_r = amp_f / scale, amp_r / scale
    if amp_f >= LEAD_RATIO * amp_r:
        lead: Lead = "front"
    elif amp_r >= LEAD_RATIO * amp_f:
        lead = "rear"
    else:
        lead = "both"
    return CriticalMode(vcr, hopf.eigenvalue, q, lead, amp_f, amp_r)
