"""Reproduces the measured numbers of docs/sensitivities.md, section "How well it agrees".

python docs/sensitivity_check.py

For each contact law: the worst relative disagreement between the exact sensitivities and
Richardson-extrapolated central differences of ``critical_speed`` (and of the critical
frequency) over the random sets of tests/test_sensitivity.py, where the elasticity is
>= 1e-3; then, for comparison, the same with a plain central difference at h = 1e-5.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import test_sensitivity as ts
from conftest import random_param_sets

import bogie_rs as br


def kalker_sets(sets: list[br.BogieParams]) -> list[br.BogieParams]:
    """The Kalker sets of the test: contact parameters varied as well."""
    rng = np.random.default_rng(77)
    return [
        p.replace(
            E=p.E * math.exp(rng.uniform(-0.5, 0.5)),
            nu=rng.uniform(0.2, 0.35),
            rail_head_radius=p.rail_head_radius * math.exp(rng.uniform(-0.5, 0.5)),
        )
        for p in sets
    ]


def plain_worst(sets: list[br.BogieParams], contact: str, hertz: str, h: float) -> float:
    """Worst relative disagreement of dV_cr/dp with a plain central difference, step h."""
    worst = 0.0
    for p in sets:
        try:
            s = br.sensitivities(p, contact=contact, hertz=hertz)
        except br.SensitivityError:
            continue
        for name in s:
            if abs(s.elasticity[name]) < ts.NEGLIGIBLE:
                continue
            x = getattr(p, name)
            plus = br.critical_speed(p.replace(**{name: x * (1 + h)}), contact=contact, hertz=hertz)
            minus = br.critical_speed(
                p.replace(**{name: x * (1 - h)}), contact=contact, hertz=hertz
            )
            worst = max(worst, abs((plus - minus) / (2 * h * x) / s[name] - 1))
    return worst


def main() -> None:
    base = random_param_sets(2707, 30)
    for contact, hertz in ts.LAWS:
        sets = kalker_sets(base) if contact == "kalker" else base
        w = ts._worst_disagreement(sets, contact, hertz)
        plain = plain_worst(sets, contact, hertz, 1e-5)
        print(
            f"{contact:>10} {hertz:>7}: {w['sets']} sets with a V_cr, {w['significant']} "
            f"derivatives with elasticity >= {ts.NEGLIGIBLE:g}; worst relative disagreement "
            f"dV_cr/dp {w['speed']:.1e}, df/dp {w['frequency']:.1e} (Richardson, h = "
            f"{ts.STEP:g}); plain central difference at h = 1e-5: {plain:.1e}"
        )


if __name__ == "__main__":
    main()
