"""The project stands alone: its code and docs cite only documents of this repository.

No file cites the notes that lived outside the repository (their names are built below, so
that this file does not mention them either), and every ``docs/<file>.md`` reference in the
code, scripts, tests and docs names an existing file; with a section (``§N``) the file has a
heading numbered N (``## §N …`` or ``## N. …``).
"""

from __future__ import annotations

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SCANNED = ["rh2_sim", "docs", "scripts", "tests", "models", "gaits", ".ci", "README.md"]
SUFFIXES = {".py", ".md", ".toml", ".txt", ".cfg", ".json", ".yaml", ".yml", ".sh"}

OUTSIDE = ["ERR" + "ATA", "WALK" + "-NOTES", "WALK" + "_NOTES", "../" + "shared"]
"""Names of the notes outside the repository that nothing may cite."""

REFERENCE = re.compile(r"docs/([A-Za-z0-9_.-]+?\.md)(?:\s*§\s*(\d+))?")
HEADING = re.compile(r"^#+\s+(?:§\s*)?(\d+)[.\s]", re.MULTILINE)


def _files() -> list[Path]:
    out = []
    for name in SCANNED:
        path = REPO / name
        if path.is_file():
            out.append(path)
        else:
            out += [p for p in sorted(path.rglob("*"))
                    if p.is_file() and p.suffix in SUFFIXES and "__pycache__" not in p.parts]
    return out


FILES = _files()


def test_the_scan_sees_the_project():
    names = {p.relative_to(REPO).as_posix() for p in FILES}
    assert {"README.md", "docs/paper-readings.md", "rh2_sim/params/motor.py",
            "tests/test_docs_references.py"} <= names


def test_no_citation_of_notes_outside_the_repository():
    bad = []
    for path in FILES:
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            found = [word for word in OUTSIDE if word.lower() in line.lower()]
            if found:
                bad.append(f"{path.relative_to(REPO)}:{number} cites {', '.join(found)}")
    assert not bad, "\n".join(bad)


def _sections(doc: Path) -> set[str]:
    return set(HEADING.findall(doc.read_text(encoding="utf-8")))


def test_every_docs_reference_points_to_an_existing_file_and_section():
    bad = []
    for path in FILES:
        for match in REFERENCE.finditer(path.read_text(encoding="utf-8")):
            doc = REPO / "docs" / match.group(1)
            where = f"{path.relative_to(REPO)}: {match.group(0)!r}"
            if not doc.is_file():
                bad.append(f"{where} (no such file)")
            elif match.group(2) and match.group(2) not in _sections(doc):
                bad.append(f"{where} (no heading numbered {match.group(2)})")
    assert not bad, "\n".join(bad)


def test_the_readings_are_numbered_sections():
    sections = _sections(REPO / "docs" / "paper-readings.md")
    assert {str(n) for n in range(1, 17)} <= sections
