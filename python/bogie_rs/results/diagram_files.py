"""The ``.npz`` file of a :class:`~bogie_rs.BifurcationDiagram`: what
:meth:`~bogie_rs.BifurcationDiagram.save` writes and the checked fields
:meth:`~bogie_rs.BifurcationDiagram.load` builds the diagram from.

The arrays are stored as they are (float64, complex128, bool, int64: bitwise), the special
points as five parallel arrays, the contact law as in :mod:`.law_files` and the parameter
set with its names (the header of every ``.npz`` result).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _checks, _files
from . import law_files

if TYPE_CHECKING:
    from .bifurcation import BifurcationDiagram

__all__ = ["KIND", "WHAT", "npz_contents", "read_fields"]

KIND = "BifurcationDiagram"
"""The ``format`` name of the file (``bogie_rs.BifurcationDiagram``)."""
WHAT = "a bogie_rs bifurcation diagram"
"""What the error messages say was expected."""

_FLOAT_ARRAYS = {"speed": 1, "period": 1, "state0": 2, "amplitude": 2, "hopf_speeds": 1}
_COMPLEX_ARRAYS = {"multipliers": 2, "trivial": 1}
_SPECIAL = ("special_kind", "special_speed", "special_row", "special_amplitude", "special_branch")
_KEYS = (
    *_FLOAT_ARRAYS,
    *_COMPLEX_ARRAYS,
    "stable",
    "branch",
    *_SPECIAL,
    "steps",
    "linear_speed",
    "hopf_types",
    "v_range",
    "contact",
    "hertz",
    "flange_width",
    "params",
)


def npz_contents(d: BifurcationDiagram) -> dict[str, Any]:
    """The named arrays of the file of ``d`` (for ``numpy.savez``)."""
    sp = d.special_points
    extra: dict[str, Any] = {}
    if d.iterations is not None:
        extra["iterations"] = np.asarray(d.iterations, dtype=np.int64)
    if d.residual is not None:
        extra["residual"] = np.asarray(d.residual, dtype=np.float64)
    if d.nonlinear is not None:
        extra["nonlinear"] = np.array(d.nonlinear, dtype=np.float64)
    return {
        "speed": d.speed,
        "period": d.period,
        "state0": d.state0,
        "amplitude": d.amplitude,
        "multipliers": d.multipliers,
        "trivial": d.trivial,
        "stable": d.stable,
        "branch": d.branch,
        "hopf_speeds": d.hopf_speeds,
        "special_kind": np.array([s.kind for s in sp], dtype=np.str_),
        "special_speed": np.array([s.speed for s in sp], dtype=np.float64),
        "special_row": np.array([s.row for s in sp], dtype=np.int64),
        "special_amplitude": np.array([s.amplitude for s in sp], dtype=np.float64),
        "special_branch": np.array([s.branch for s in sp], dtype=np.int64),
        "steps": np.asarray(d.steps, dtype=np.int64),
        "linear_speed": float(d.linear_speed),
        "hopf_types": np.array(d.hopf_types, dtype=np.str_),
        "v_range": np.array(d.v_range, dtype=np.float64),
        "contact": d.contact,
        "hertz": d.hertz,
        "flange_width": float(d.flange_width),
        **law_files.npz_fields(d.creepage, d.creep_law),
        **_files.npz_header(KIND, d.params),
        **extra,
    }


def _typed(
    data: Mapping[str, np.ndarray], key: str, ndim: int, kinds: str, dtype: Any, path: Path
) -> np.ndarray:
    """An array of ``ndim`` dimensions whose dtype kind is one of ``kinds``, as ``dtype``."""
    a = data[key]
    if a.ndim != ndim or a.dtype.kind not in kinds:
        raise ValueError(
            f"{path}: not {WHAT}: {key!r} must be a {ndim}-D array of kind {kinds!r}, got "
            f"shape {a.shape} of {a.dtype}"
        )
    return np.ascontiguousarray(a, dtype=dtype)


def _strings(data: Mapping[str, np.ndarray], key: str, path: Path) -> list[str]:
    """A list of names stored as a 1-D string array (an empty one of any dtype)."""
    a = data[key]
    if a.ndim != 1 or (a.size and a.dtype.kind != "U"):
        raise ValueError(f"{path}: not {WHAT}: {key!r} is not a list of names")
    return [str(s) for s in a]


def read_fields(path: Path) -> dict[str, Any]:
    """The fields of the diagram stored in ``path`` (an existing ``.npz``), checked for
    their types and the contact law; ``special_points`` as ``(kind, speed, row,
    amplitude, branch)`` tuples. Refusals are ValueErrors naming the path."""
    data = _files.read_npz(path, WHAT)
    _files.check_npz_kind(data, KIND, path, WHAT)
    _files.require_keys(data, _KEYS, path, WHAT)
    fields: dict[str, Any] = {}
    for key, ndim in _FLOAT_ARRAYS.items():
        fields[key] = _files.vector(data[key], key, path, WHAT, ndim=ndim)
    for key, ndim in _COMPLEX_ARRAYS.items():
        fields[key] = _typed(data, key, ndim, "fc", np.complex128, path)
    fields["stable"] = _typed(data, "stable", 1, "b", np.bool_, path)
    fields["branch"] = _typed(data, "branch", 1, "iu", np.int64, path)
    if "iterations" in data:
        fields["iterations"] = _typed(data, "iterations", 1, "iu", np.int64, path)
    if "residual" in data:
        fields["residual"] = _files.vector(data["residual"], "residual", path, WHAT)
    if "nonlinear" in data:
        found = _files.vector(data["nonlinear"], "nonlinear", path, WHAT)
        if found.shape != (3,):
            raise ValueError(f"{path}: not {WHAT}: 'nonlinear' must hold 3 values")
        fields["nonlinear"] = (float(found[0]), float(found[1]), float(found[2]))
    kinds = _strings(data, "special_kind", path)
    columns = [
        _files.vector(data["special_speed"], "special_speed", path, WHAT),
        _typed(data, "special_row", 1, "iu", np.int64, path),
        _files.vector(data["special_amplitude"], "special_amplitude", path, WHAT),
        _typed(data, "special_branch", 1, "iu", np.int64, path),
    ]
    if any(c.shape != (len(kinds),) for c in columns):
        raise ValueError(f"{path}: not {WHAT}: the special point arrays differ in length")
    fields["special_points"] = [
        (k, float(v), int(r), float(a), int(b))
        for k, v, r, a, b in zip(kinds, *columns, strict=True)
    ]
    v_range = _files.vector(data["v_range"], "v_range", path, WHAT)
    if v_range.shape != (2,):
        raise ValueError(f"{path}: not {WHAT}: 'v_range' must hold 2 speeds")
    steps = data["steps"]
    if steps.ndim != 1 or steps.dtype.kind not in "iu":
        raise ValueError(f"{path}: not {WHAT}: 'steps' is not an integer per orbit")
    creepage, law = law_files.from_npz(data, path, WHAT)
    try:
        contact, hertz = _checks.contact_law(
            _files.string(data, "contact", path, WHAT), _files.string(data, "hertz", path, WHAT)
        )
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{path}: invalid metadata: {exc}") from None
    fields.update(
        steps=np.asarray(steps, dtype=np.int64),
        linear_speed=_files.real(data, "linear_speed", path, WHAT),
        hopf_types=tuple(_strings(data, "hopf_types", path)),
        v_range=(float(v_range[0]), float(v_range[1])),
        params=_files.npz_params(data, path, WHAT),
        contact=contact,
        hertz=hertz,
        creepage=creepage,
        creep_law=law,
        flange_width=_files.real(data, "flange_width", path, WHAT),
    )
    return fields
