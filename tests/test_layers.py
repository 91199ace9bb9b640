"""No module of ``rh2_sim/`` imports a higher layer than its own.

The layers are the numbered list of the section ``## Layers`` of ``docs/extending.md``
(bottom first; each item names its modules and packages in back-quotes inside the
parentheses after its bold title), so the document and the code cannot drift apart. Every
import counts: module-level and inside functions, ``import a.b``, ``from a import b`` (``b``
a module or a name), relative imports and ``importlib.import_module("rh2_sim.…")``.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGE = "rh2_sim"
DOC = REPO / "docs" / "extending.md"

_SECTION = re.compile(r"^## Layers\s*$(.*?)(?=^## |\Z)", re.MULTILINE | re.DOTALL)
_ITEM = re.compile(r"^(\d+)\.\s+\*\*([^*]+)\*\*\s+\(([^)]*)\)", re.MULTILINE)


@dataclass(frozen=True)
class Layer:
    number: int
    """Position in the list, 1 = bottom."""
    title: str
    names: tuple[str, ...]
    """Modules and packages, relative to the package (``robot.generate``); the package
    itself (its ``__init__``) is written as its own name."""


def parse_layers(text: str) -> list[Layer]:
    """The layers of the ``## Layers`` section of ``text``, bottom first."""
    section = _SECTION.search(text)
    if section is None:
        raise AssertionError("no '## Layers' section")
    layers = [Layer(int(n), title.strip(), tuple(re.findall(r"`([^`]+)`", names)))
              for n, title, names in _ITEM.findall(section.group(1))]
    if [layer.number for layer in layers] != list(range(1, len(layers) + 1)):
        raise AssertionError(f"layers not numbered 1, 2, …: {[x.number for x in layers]}")
    return layers


def package_modules(root: Path, package: str) -> dict[str, Path]:
    """Dotted name → file of every module under ``root / package`` (packages by their
    ``__init__.py``)."""
    out = {}
    for path in sorted((root / package).rglob("*.py")):
        parts = path.relative_to(root).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _literal_prefix(node: ast.expr) -> str | None:
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr) and node.values \
            and isinstance(node.values[0], ast.Constant):
        return str(node.values[0].value)
    return None


def imports_of(module: str, path: Path, modules: dict[str, Path], package: str) -> set[str]:
    """The package's modules (or the closest enclosing package) that ``module`` imports."""
    is_package = path.name == "__init__.py"
    here = module if is_package else module.rpartition(".")[0]
    found: set[str] = set()

    def add(name: str) -> None:
        while name and name not in modules and "." in name:  # a name inside a module
            name = name.rpartition(".")[0]
        if name == package or name.startswith(package + "."):
            found.add(name)

    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here.split(".")[: len(here.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            for alias in node.names:
                full = f"{source}.{alias.name}"
                add(full if full in modules else source)
        elif isinstance(node, ast.Call) and node.args:
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else \
                func.id if isinstance(func, ast.Name) else ""
            prefix = _literal_prefix(node.args[0]) if name == "import_module" else None
            if prefix is not None:
                add(prefix.rstrip("."))
    found.discard(module)
    return found


def layer_of(module: str, layers: list[Layer], package: str) -> Layer | None:
    """The layer whose longest name contains ``module``."""
    rel = package if module == package else module.removeprefix(package + ".")
    best: tuple[int, Layer] | None = None
    for layer in layers:
        for name in layer.names:
            if (rel == name or rel.startswith(name + ".")) and (best is None
                                                                 or len(name) > best[0]):
                best = (len(name), layer)
    return None if best is None else best[1]


def check(root: Path, package: str, layers: list[Layer]) -> tuple[list[str], list[str]]:
    """(modules in no layer, imports of a higher layer), one line each."""
    modules = package_modules(root, package)
    unplaced = sorted(m for m in modules if layer_of(m, layers, package) is None)
    violations = []
    for module, path in modules.items():
        own = layer_of(module, layers, package)
        if own is None:
            continue
        for target in sorted(imports_of(module, path, modules, package)):
            other = layer_of(target, layers, package)
            if other is not None and other.number > own.number:
                violations.append(f"{module} -> {target} (layer {other.number} "
                                  f"{other.title!r} above layer {own.number} {own.title!r})")
    return unplaced, violations


LAYERS = parse_layers(DOC.read_text(encoding="utf-8"))


def test_the_doc_lists_the_layers_bottom_first():
    titles = [layer.title for layer in LAYERS]
    assert len(LAYERS) >= 8, titles
    assert titles[0] == "Utilities" and titles[-1] == "Interfaces", titles
    # the design's order: parameters < plant < bus < control < planning < simulation < studies
    order = [layer_of(f"{PACKAGE}.{name}", LAYERS, PACKAGE).number
             for name in ("params", "plant", "bus", "control", "planning", "simulation",
                          "studies", "commands")]
    assert order == sorted(order) and len(set(order)) == len(order), order


def test_every_name_of_the_doc_exists_once():
    modules = package_modules(REPO, PACKAGE)
    names = [name for layer in LAYERS for name in layer.names]
    assert len(names) == len(set(names)), f"named twice: {sorted(names)}"
    stale = [n for n in names if (PACKAGE if n == PACKAGE else f"{PACKAGE}.{n}") not in modules]
    assert not stale, f"docs/extending.md names modules rh2_sim does not have: {stale}"


def test_every_module_is_in_a_layer():
    unplaced, _ = check(REPO, PACKAGE, LAYERS)
    assert not unplaced, ("modules in no layer of docs/extending.md (## Layers): "
                          + ", ".join(unplaced))


def test_no_module_imports_a_higher_layer():
    _, violations = check(REPO, PACKAGE, LAYERS)
    assert not violations, "imports of a higher layer:\n" + "\n".join(violations)


_TOY_DOC = """\
## Layers

1. **Base** (`pkg`, `low`):
   text.
2. **Top** (`high`, `low.special`):
   text.

## Another section

3. **Not a layer** (`low`): outside the section.
"""


@pytest.fixture
def toy(tmp_path: Path) -> Path:
    files = {
        "pkg/__init__.py": "",
        "pkg/high.py": "from pkg.low import core\nimport pkg.low.core\n",
        "pkg/low/__init__.py": "",
        "pkg/low/core.py": "import json\n",
        "pkg/low/special.py": "from pkg import high\n",
        "pkg/low/lazy.py": "def f():\n    from pkg.high import thing\n    return thing\n",
        "pkg/low/relative.py": "from ..high import thing\nfrom .. import high as h2\n",
        "pkg/low/dynamic.py": "import importlib\n\n\ndef g(name):\n"
                              "    return importlib.import_module(f'pkg.high.{name}')\n",
        "pkg/low/fine.py": "from . import core\nfrom pkg.low.core import json\n",
        "pkg/orphan.py": "",
    }
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    return tmp_path


def test_the_check_sees_every_kind_of_import(toy: Path):
    layers = parse_layers(_TOY_DOC)
    assert [(x.number, x.title, x.names) for x in layers] == [
        (1, "Base", ("pkg", "low")), (2, "Top", ("high", "low.special"))]
    unplaced, violations = check(toy, "pkg", layers)
    assert unplaced == ["pkg.orphan"]
    assert violations == [
        "pkg.low.dynamic -> pkg.high (layer 2 'Top' above layer 1 'Base')",
        "pkg.low.lazy -> pkg.high (layer 2 'Top' above layer 1 'Base')",
        "pkg.low.relative -> pkg.high (layer 2 'Top' above layer 1 'Base')",
    ]  # pkg.low.special is in layer 2 (the longer name), so it may import pkg.high


def test_the_layer_list_needs_its_section():
    with pytest.raises(AssertionError, match="no '## Layers' section"):
        parse_layers("## Layer\n\n1. **A** (`a`): text\n")
