"""``python -m benchmarks [--only NAME ...] [--repeats N]``: run the benchmarks, print a
table, and print one JSON object (all figures) as the last line.

Every module of this package (but ``common`` and this one) may define ``BENCHMARKS``, a dict
from a benchmark's name to ``run(repeats) -> Figure | list[Figure]``; they are collected here,
so a new benchmark is a new module and nothing else changes."""

from __future__ import annotations

import argparse
import importlib
import json
import pkgutil
import platform
import sys
from collections.abc import Callable

from rich.console import Console
from rich.table import Table

import benchmarks
from benchmarks.common import Figure

Runner = Callable[[int], "Figure | list[Figure]"]


def collect() -> dict[str, Runner]:
    """Every module's ``BENCHMARKS``, in module order; a name defined twice is an error."""
    found: dict[str, Runner] = {}
    for info in sorted(pkgutil.iter_modules(benchmarks.__path__), key=lambda m: m.name):
        if info.name in ("common", "__main__") or info.name.startswith("_"):
            continue
        module = importlib.import_module(f"benchmarks.{info.name}")
        for name, run in getattr(module, "BENCHMARKS", {}).items():
            if name in found:
                raise SystemExit(f"benchmark {name!r} is defined twice (benchmarks.{info.name})")
            found[name] = run
    return found


def main(argv: list[str] | None = None) -> int:
    available = collect()
    ap = argparse.ArgumentParser(prog="python -m benchmarks")
    ap.add_argument("--only", nargs="*", choices=sorted(available), default=None)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)
    console = Console(stderr=True)  # progress on stderr; the table and JSON on stdout
    figures: list[Figure] = []
    for name in args.only or list(available):
        with console.status(f"running {name}"):
            result = available[name](args.repeats)
            figures.extend(result if isinstance(result, list) else [result])
    table = Table(title="athome benchmarks")
    for col in ("benchmark", "value", "unit", "goal", "met"):
        table.add_column(col)
    for f in figures:
        table.add_row(f.name, f"{f.value:.3f}", f.unit, f.goal, "yes" if f.ok else "NO")
    Console().print(table)
    sys.stdout.flush()
    out = {f.name: f.as_json() for f in figures}
    out["machine"] = {"python": platform.python_version(), "cpu": platform.machine()}
    sys.stdout.write(json.dumps(out, separators=(",", ":")) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
