"""Pointers from the code into the documentation name sections that exist.

Docstrings and comments point to a section of a page as ``docs/<page>.md, "<section>"``
(the section's heading, or the start of it). A renamed or removed heading must not leave
such a pointer behind, so every one in python/, rust/src/ and tests/ is checked against
the headings of the page it names. Links between the pages themselves are checked by the
strict build of the documentation site (scripts/build_docs.sh).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SOURCES = [
    *(ROOT / "python").rglob("*.py"),
    *(ROOT / "rust" / "src").rglob("*.rs"),
    *(ROOT / "tests").rglob("*.py"),
]
# docs/model.md, "Critical speed"  (also with ( or ; before it, and a trailing comma)
POINTER = re.compile(r'docs/([\w-]+\.md), "([^"\n]+)"')
HEADING = re.compile(r"^#{1,6} +(.+?) *$", re.MULTILINE)


def _pointers() -> list[tuple[str, str, str]]:
    found = []
    for path in SOURCES:
        if path.resolve() == Path(__file__).resolve():
            continue
        for page, section in POINTER.findall(path.read_text(encoding="utf-8")):
            found.append((str(path.relative_to(ROOT)), page, section))
    return found


POINTERS = _pointers()


def test_pointers_are_found() -> None:
    # The pointers that replaced references to notes outside the repository: if the
    # pattern stopped matching them, the test below would check nothing.
    pages = {page for _, page, _ in POINTERS}
    assert "model.md" in pages
    assert len(POINTERS) >= 10


@pytest.mark.parametrize(("source", "page", "section"), POINTERS)
def test_pointer_names_a_heading(source: str, page: str, section: str) -> None:
    doc = ROOT / "docs" / page
    assert doc.is_file(), f"{source} points to docs/{page}, which does not exist"
    headings = HEADING.findall(doc.read_text(encoding="utf-8"))
    assert any(h.startswith(section) for h in headings), (
        f'{source} points to docs/{page}, "{section}", but no heading of that page starts '
        f"so; headings: {headings}"
    )
