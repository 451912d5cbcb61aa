"""No stage imports a later one: the order is the package table of docs/architecture.md.

Every ``import`` of ``src/rovhydro`` is read with ``ast`` (imports inside functions and under
``TYPE_CHECKING`` included), so a lazy import of a later stage is caught as well.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "rovhydro"


def _documented_order() -> tuple[list[str], set[str]]:
    """(packages in the table's order, the shared modules marked ``(module)``)."""
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| `rovhydro\.(\w+)`( \(module\))? \|", text, re.M)
    return [name for name, _ in rows], {name for name, module in rows if module}


def _imported_parts(path: Path) -> list[tuple[int, str]]:
    """(line, first name below ``rovhydro``) of every import of ``rovhydro.X`` in the file."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "rovhydro" and len(parts) > 1:
                    out.append((node.lineno, parts[1]))
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            parts = node.module.split(".")
            if parts[0] != "rovhydro":
                continue
            if len(parts) > 1:
                out.append((node.lineno, parts[1]))
            else:  # from rovhydro import identify
                out.extend((node.lineno, alias.name) for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level >= 2 and node.module:
            out.append((node.lineno, node.module.split(".")[0]))  # from ..spec import x
    return out


def test_the_table_names_every_stage_once_and_exists():
    order, modules = _documented_order()
    assert len(order) == len(set(order)) and {"spec", "identify", "cli"} <= set(order)
    assert modules == {"_jsonio", "labelled"}
    for name in order:
        assert (SRC / name).is_dir() or (SRC / f"{name}.py").is_file(), name


def test_no_stage_imports_a_later_one():
    order, modules = _documented_order()
    rank = {name: i for i, name in enumerate(order)}
    found = []
    for path in sorted(SRC.rglob("*.py")):
        here = path.relative_to(SRC).parts[0].removesuffix(".py")
        if here not in rank:
            continue  # rovhydro/__init__.py, or a package the table does not list yet
        for line, there in _imported_parts(path):
            if there == here or there not in rank:
                continue
            later = there not in modules and rank[there] > rank[here]
            if later or (here in modules and there not in modules):
                found.append(f"{path.relative_to(ROOT)}:{line}: {here} imports {there}")
    assert not found, "imports of a later stage (docs/architecture.md order):\n" + "\n".join(found)


def test_the_check_sees_a_lazy_import(tmp_path):
    """The reader finds an import inside a function (a check that could not fail is none)."""
    probe = tmp_path / "probe.py"
    probe.write_text(
        "def f():\n    from rovhydro.cli import app\n    from ..maneuver import x\n",
        encoding="utf-8",
    )
    assert _imported_parts(probe) == [(2, "cli"), (3, "maneuver")]
