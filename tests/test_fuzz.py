"""Runs the atheris fuzz target tests/fuzz/fuzz_api.py for a bounded time.

``BOGIE_FUZZ_SECONDS`` sets the time (default 60 s; 0 skips). The fuzzer runs in a
subprocess, so a crash of the interpreter (an abort, a segfault) fails this test instead of
the suite; libFuzzer's ``-timeout`` turns a hang of one input into a failure too.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

TARGET = Path(__file__).resolve().parent / "fuzz" / "fuzz_api.py"
SECONDS = int(os.environ.get("BOGIE_FUZZ_SECONDS", "60"))


def test_fuzz_target_finds_no_crash(tmp_path: Path) -> None:
    if SECONDS <= 0:
        pytest.skip("BOGIE_FUZZ_SECONDS=0")
    if importlib.util.find_spec("atheris") is None:
        if os.environ.get("CI"):
            pytest.fail("atheris is not installed (the test extra installs it)")
        pytest.skip("atheris is not installed")
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    done = subprocess.run(
        [
            sys.executable,
            str(TARGET),
            f"-max_total_time={SECONDS}",
            "-timeout=30",
            "-rss_limit_mb=4096",
            f"-artifact_prefix={tmp_path}/",
            str(corpus),
        ],
        capture_output=True,
        text=True,
        timeout=SECONDS + 120,
        check=False,
    )
    tail = "\n".join(done.stderr.splitlines()[-40:])
    assert done.returncode == 0, tail
    assert "Done" in done.stderr, tail
