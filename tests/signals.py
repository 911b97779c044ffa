"""Sending Ctrl-C to a long call in a child process, for the tests that it stops promptly."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path


def interrupt(call: str, cwd: Path, *, setup: str = "", after: float = 1.0) -> tuple[str, float]:
    """Run ``call`` (a Python statement, after ``import bogie_rs as br`` and ``setup``) in a
    child, send it SIGINT ``after`` seconds into the call, and return what the child printed
    (``"interrupted"`` on KeyboardInterrupt, ``"finished"`` if the call returned) and how
    long after the signal it printed it, s.

    The child restores Python's Ctrl-C handler: a shell that starts the suite in the
    background (no job control) leaves SIGINT ignored, and children inherit that."""
    script = "\n".join(
        [
            "import signal",
            "signal.signal(signal.SIGINT, signal.default_int_handler)",
            "import bogie_rs as br",
            textwrap.dedent(setup),
            'print("started", flush=True)',
            "try:",
            textwrap.indent(textwrap.dedent(call).strip(), "    "),
            "except KeyboardInterrupt:",
            '    print("interrupted", flush=True)',
            "else:",
            '    print("finished", flush=True)',
        ]
    )
    with subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, cwd=cwd
    ) as proc:
        try:
            assert proc.stdout is not None
            assert proc.stdout.readline().strip() == "started"
            time.sleep(after)  # inside the call: it lasts much longer
            sent = time.monotonic()
            proc.send_signal(signal.SIGINT)
            line = proc.stdout.readline().strip()  # blocks until the child answers
            elapsed = time.monotonic() - sent
            proc.wait(timeout=60)
        finally:
            proc.kill()  # a child that ignored the signal would run on
    return line, elapsed
