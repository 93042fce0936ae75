"""The example package (examples/greeter) uses only athome's public API."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
INTERNAL = {"executive", "skills", "tasks", "world_model", "sim_adapters"}
EXAMPLE_FILES = sorted((ROOT / "examples").rglob("*.py"))


def test_there_is_an_example_package() -> None:
    assert (ROOT / "examples" / "greeter" / "pyproject.toml").is_file()
    assert len(EXAMPLE_FILES) >= 3


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_examples_import_only_the_public_api(path: Path) -> None:
    bad = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        bad += [f"line {node.lineno}: {n}" for n in names if n.split(".")[0] in INTERNAL]
    assert not bad, f"{path.name} imports athome internals: {'; '.join(bad)}"
