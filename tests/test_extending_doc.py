"""docs/extending.md stays true: every file, folder and ``rh2_sim.…`` name it gives exists.

A back-quoted token with a ``/`` whose first part is a top-level folder of the repository
(``rh2_sim/studies/joint_case.py``, ``tests/planning/test_gait.py``, ``gaits/*.toml``) or a
package of ``rh2_sim`` (``planning/zmp_planner.py`` is ``rh2_sim/planning/zmp_planner.py``)
names a path; a glob must match something. A token starting ``rh2_sim.`` or a package of
it names a module or an attribute of one (``rh2_sim.bus.PerRowNoise``,
``planning.load_scenario``, ``rh2_sim.control.registry.register(SPEC)`` up to the call).
Tokens with a placeholder (``<name>``) are the files a newcomer writes and are not looked
up. Run-directory files (``summary.json``) have no ``/`` and are not paths.
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "extending.md"
TOP = ("rh2_sim", "tests", "docs", "models", "gaits", "scripts")
SECTIONS = ("Add a controller", "Add a robot", "Add a gait", "Add a study",
            "Configuration files", "Layers")
"""The sections, in the page's order (after the overview)."""

_FENCE = re.compile(r"^```.*?^```", re.MULTILINE | re.DOTALL)
_TOKEN = re.compile(r"`([^`\s]+)`")
_DOTTED = re.compile(r"^[a-z_][a-z0-9_]*(?:\.[A-Za-z_]\w*)+")


def sections(text: str) -> dict[str, str]:
    """Heading → body of every ``## `` section."""
    parts = re.split(r"(?m)^## ", text)[1:]
    return {p.splitlines()[0].strip(): p for p in parts}


def references(body: str, root: Path) -> tuple[list[str], list[str]]:
    """(paths, dotted names) that ``body`` gives, fenced code blocks left out."""
    packages = {p.name for p in (root / "rh2_sim").iterdir() if p.is_dir()}
    paths, names = [], []
    for token in _TOKEN.findall(_FENCE.sub("", body)):
        if "<" in token:
            continue
        if "/" in token and token.split("/")[0] in (*TOP, *packages):
            paths.append(token)
        elif (m := _DOTTED.match(token)) is not None:
            first = token.split(".")[0]
            if first == "rh2_sim":
                names.append(m.group(0))
            elif first in packages:
                names.append(f"rh2_sim.{m.group(0)}")
    return paths, names


def missing_paths(paths: list[str], root: Path) -> list[str]:
    out = []
    for path in paths:
        base = root if path.split("/")[0] in TOP else root / "rh2_sim"
        rel = path.rstrip("/")
        found = any(base.glob(rel)) if "*" in rel else (base / rel).exists()
        if not found:
            out.append(path)
    return out


def missing_names(names: list[str]) -> list[str]:
    out = []
    for name in names:
        parts = name.split(".")
        for i in range(len(parts), 0, -1):  # the longest importable module
            try:
                obj = importlib.import_module(".".join(parts[:i]))
            except ImportError:
                continue
            try:
                for attr in parts[i:]:
                    obj = getattr(obj, attr)
            except AttributeError:
                out.append(name)
            break
        else:
            out.append(name)
    return out


TEXT = DOC.read_text(encoding="utf-8")
SECTION_TEXT = sections(TEXT)


def test_the_sections_come_in_order_after_an_overview():
    assert tuple(SECTION_TEXT) == SECTIONS
    overview = TEXT.split("\n## ", 1)[0]
    assert len(overview.split()) > 50, "no overview before the first section"


@pytest.mark.parametrize("title", SECTIONS)
def test_every_path_and_name_of_the_section_exists(title):
    paths, names = references(SECTION_TEXT[title], REPO)
    gone = missing_paths(paths, REPO)
    assert not gone, f"## {title}: no such file or folder: {gone}"
    unknown = missing_names(names)
    assert not unknown, f"## {title}: no such module or attribute: {unknown}"


@pytest.mark.parametrize("title", ("Add a controller", "Add a robot", "Add a gait",
                                   "Add a study", "Configuration files"))
def test_the_section_lists_the_files_it_touches(title):
    body = SECTION_TEXT[title]
    assert "Files touched" in body or "files touched" in body.lower(), title
    rows = re.findall(r"^\| `[^`]+`", body, re.MULTILINE)
    assert len(rows) >= 2, f"## {title}: no table of files"


@pytest.mark.parametrize(("title", "at_least"), (("Add a gait", 10), ("Add a study", 15)))
def test_the_gait_and_study_sections_are_checked(title, at_least):
    paths, _ = references(SECTION_TEXT[title], REPO)
    assert len(set(paths)) >= at_least, paths


def test_the_check_finds_a_stale_path_and_name(tmp_path):
    (tmp_path / "rh2_sim" / "walk").mkdir(parents=True)
    (tmp_path / "rh2_sim" / "walk" / "run.py").write_text("")
    (tmp_path / "gaits").mkdir()
    body = ("`rh2_sim/walk/run.py`, `walk/run.py`, `walk/rundir.py`, `gaits/*.toml`, "
            "`tests/x_<name>.py`, `summary.json`, `<out>.partial/`, `rh2_sim.bus.PerRowNoise`, "
            "`rh2_sim.bus.NoSuchNoise(1)`, `rh2_sim.no_such_module`, `walk.run_walk`, "
            "`bus.cycle_s`\n"
            "```bash\npython `scripts/gone.py`\n```\n")
    paths, names = references(body, tmp_path)
    assert paths == ["rh2_sim/walk/run.py", "walk/run.py", "walk/rundir.py", "gaits/*.toml"]
    assert missing_paths(paths, tmp_path) == ["walk/rundir.py", "gaits/*.toml"]
    assert names == ["rh2_sim.bus.PerRowNoise", "rh2_sim.bus.NoSuchNoise",
                     "rh2_sim.no_such_module", "rh2_sim.walk.run_walk"]  # bus: no package
    assert missing_names(names) == ["rh2_sim.bus.NoSuchNoise", "rh2_sim.no_such_module"]
