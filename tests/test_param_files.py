"""Parameter files: garbage, truncated, wrongly typed and unknown keys give
an error naming the file and the line or key at fault; nothing in a file is executed.

The single cases are rows of docs/errors.md (tests/test_refusals.py); these sweep them.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pytest

from bogie_rs import BogieParams

DEFAULT_TEXT = BogieParams().to_toml()


def _load(tmp_path: Path, data: bytes) -> BogieParams:
    path = tmp_path / "p.toml"
    path.write_bytes(data)
    return BogieParams.load(path)


def test_every_truncation_loads_or_names_the_line(tmp_path: Path) -> None:
    data = DEFAULT_TEXT.encode()
    for cut in range(0, len(data), 7):
        try:
            p = _load(tmp_path, data[:cut])
        except ValueError as exc:
            assert str(exc).startswith(str(tmp_path / "p.toml")), exc
            assert re.search(r"line \d+", str(exc)), exc
        else:
            assert isinstance(p, BogieParams)


def test_random_garbage_gives_value_or_type_errors_only(tmp_path: Path) -> None:
    rng = np.random.default_rng(6)
    for _ in range(300):
        data = rng.integers(0, 256, size=int(rng.integers(0, 200)), dtype=np.uint8).tobytes()
        try:
            _load(tmp_path, data)
        except (ValueError, TypeError) as exc:
            assert str(tmp_path / "p.toml") in str(exc)


@pytest.mark.parametrize(
    ("line", "exc", "key"),
    [
        ("k_x = 'a'", TypeError, "k_x"),
        ("k_x = true", TypeError, "k_x"),
        ("k_x = 1979-05-27T07:32:00Z", TypeError, "k_x"),
        ("k_x = [1, 2]", TypeError, "k_x"),
        ("k_x = { a = 1 }", TypeError, "k_x"),
        ("k_x = -5.0", ValueError, "k_x"),
        ("k_x = inf", ValueError, "k_x"),
        ("k_x = nan", ValueError, "k_x"),
        ("kx = 1.0", ValueError, "kx"),
        ('"k_x" = -1.0', ValueError, "k_x"),
        ("[params]", ValueError, "params"),
    ],
)
def test_the_line_and_key_at_fault_are_named(
    tmp_path: Path, line: str, exc: type[Exception], key: str
) -> None:
    # the faulty line is the 5th: four valid lines before it
    text = "m_f = 1500.0\nm_r = 1500.0\n# a comment\n\n" + line + "\n"
    with pytest.raises(exc) as info:
        _load(tmp_path, text.encode())
    message = str(info.value)
    assert "line 5" in message and key in message, message


def test_nothing_in_a_file_is_executed(tmp_path: Path) -> None:
    marker = tmp_path / "executed"
    payloads = [
        f"__import__('pathlib').Path({str(marker)!r}).touch()",
        f"k_x = __import__('pathlib').Path({str(marker)!r}).touch()",
        f"k_x = \"{{__import__('os').system('touch {marker}')}}\"",
        f"!!python/object/apply:os.system ['touch {marker}']",
    ]
    for text in payloads:
        with pytest.raises((ValueError, TypeError)):
            _load(tmp_path, text.encode())
    assert not marker.exists()
    assert os.path.exists(tmp_path / "p.toml")
