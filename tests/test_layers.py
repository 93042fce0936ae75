"""The layering rule: world_model <- executive <- skills <- tasks <- sim_adapters <- athome.

No module may import a package of a higher layer (not even lazily inside a
function): the CLI reaches tasks and adapters only through entry points.
``athome`` is the public facade for teams (docs/composing.md): it re-exports skills and its
testing module drives the simulator adapter, so it sits above every layer.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ["world_model", "executive", "skills", "tasks", "sim_adapters", "athome"]
RANK = {name: i for i, name in enumerate(LAYERS)}


def _imports(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append((node.lineno, node.module))
    return found


def _modules() -> list[Path]:
    return sorted(p for layer in LAYERS for p in (ROOT / layer).rglob("*.py"))


def test_there_is_code_in_every_layer() -> None:
    for layer in LAYERS:
        assert list((ROOT / layer).rglob("*.py")), f"layer {layer} has no modules"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_upward_import(path: Path) -> None:
    own = RANK[path.relative_to(ROOT).parts[0]]
    bad = [
        f"{path.relative_to(ROOT)}:{line} imports {module}"
        for line, module in _imports(path)
        if RANK.get(module.split(".")[0], -1) > own
    ]
    assert not bad, "; ".join(bad)
