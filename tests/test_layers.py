"""The layering rule: world_model <- executive <- skills <- tasks <- sim_adapters <- athome.

No module may import a package of a higher layer (not even lazily inside a
function): the CLI reaches tasks and adapters only through entry points.
``athome`` is the public facade for teams (docs/composing.md): it re-exports skills and its
testing module drives the simulator adapter, so it sits above every layer.

Every top-level package or module of the repository must be declared: either a product layer
(:data:`LAYERS`, shipped in the wheel) or a non-product directory (:data:`NON_PRODUCT`: tests,
benchmarks, examples, docs, which product code may never import). A new package without a
declared layer fails here, and so does product code importing a first-party name that has none.
"""

from __future__ import annotations

import ast
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ["world_model", "executive", "skills", "tasks", "sim_adapters", "athome"]
RANK = {name: i for i, name in enumerate(LAYERS)}
NON_PRODUCT = {"tests", "benchmarks", "examples", "docs"}
"""Top-level directories that are not shipped as code."""
IGNORED = {"build", "dist", "runs", "node_modules"}
"""Generated or scratch directories (also anything starting with ``.`` or ending ``.egg-info``)."""


def _imports(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append((node.lineno, node.module))
    return found


def top_level_names(root: Path) -> set[str]:
    """First-party top-level names: directories holding Python files, and ``*.py`` modules."""
    names = set()
    for entry in root.iterdir():
        if entry.name.startswith(".") or entry.name in IGNORED or entry.name.endswith(".egg-info"):
            continue
        if entry.is_dir() and next(entry.rglob("*.py"), None) is not None:
            names.add(entry.name)
        elif entry.suffix == ".py":
            names.add(entry.stem)
    return names


def undeclared(root: Path) -> list[str]:
    """Top-level packages or modules with neither a layer nor a non-product declaration."""
    return sorted(top_level_names(root) - set(LAYERS) - NON_PRODUCT)


def bad_imports(root: Path, path: Path) -> list[str]:
    """Imports in product module ``path`` that run upward, into non-product code, or to a
    first-party name without a declared layer."""
    own = RANK[path.relative_to(root).parts[0]]
    first_party = top_level_names(root)
    bad = []
    for line, module in _imports(path):
        top = module.split(".")[0]
        where = f"{path.relative_to(root)}:{line} imports {module}"
        if top in RANK:
            if RANK[top] > own:
                bad.append(f"{where} (a higher layer)")
        elif top in NON_PRODUCT:
            bad.append(f"{where} (not product code)")
        elif top in first_party:
            bad.append(f"{where} (a first-party package with no declared layer)")
    return bad


def _modules() -> list[Path]:
    return sorted(p for layer in LAYERS for p in (ROOT / layer).rglob("*.py"))


def test_there_is_code_in_every_layer() -> None:
    for layer in LAYERS:
        assert list((ROOT / layer).rglob("*.py")), f"layer {layer} has no modules"


def test_every_top_level_package_has_a_declared_layer() -> None:
    missing = undeclared(ROOT)
    assert not missing, (
        f"no layer declared for: {', '.join(missing)} (add to LAYERS or NON_PRODUCT)"
    )


def test_the_wheel_ships_exactly_the_layers() -> None:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    include = config["tool"]["setuptools"]["packages"]["find"]["include"]
    assert sorted(p.rstrip("*") for p in include) == sorted(LAYERS)


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_upward_import(path: Path) -> None:
    bad = bad_imports(ROOT, path)
    assert not bad, "; ".join(bad)


# --------------------------------------------------------------------------- the checker itself


def _tree(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text, encoding="utf-8")
    return root


def test_a_new_top_level_package_is_caught(tmp_path: Path) -> None:
    root = _tree(tmp_path, {
        "executive/__init__.py": "", "perception/__init__.py": "", "tools.py": "",
        "docs/conf.py": "", ".venv/x.py": "", "athome.egg-info/y.py": "", "data/z.csv": "",
    })  # fmt: skip
    assert undeclared(root) == ["perception", "tools"]


def test_an_import_of_an_undeclared_first_party_name_is_caught(tmp_path: Path) -> None:
    root = _tree(tmp_path, {
        "perception/__init__.py": "",
        "executive/a.py": "import perception.x\nimport numpy\nfrom world_model import y\n",
        "world_model/b.py": "def f():\n    from skills import z\n    import benchmarks.common\n",
    })  # fmt: skip
    assert bad_imports(root, root / "executive" / "a.py") == [
        "executive/a.py:1 imports perception.x (a first-party package with no declared layer)"
    ]
    assert bad_imports(root, root / "world_model" / "b.py") == [
        "world_model/b.py:2 imports skills (a higher layer)",
        "world_model/b.py:3 imports benchmarks.common (not product code)",
    ]
