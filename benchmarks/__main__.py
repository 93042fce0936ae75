"""``python -m benchmarks [--only NAME ...] [--repeats N]``: run the benchmarks, print a
table, and print one JSON object (all figures) as the last line."""

from __future__ import annotations

import argparse
import json
import platform
import sys
from collections.abc import Callable

from rich.console import Console
from rich.table import Table

from benchmarks import executive_overhead, laser_scan, sensor_trial, sim_realtime_factor
from benchmarks.common import Figure

BENCHMARKS: dict[str, Callable[[int], Figure]] = {
    "executive_overhead": executive_overhead.run,
    "sim_realtime_factor": sim_realtime_factor.run,
    "laser_scan": laser_scan.run,
    "camera_frame": sensor_trial.run_camera,
    "sim_realtime_factor_sensors": sensor_trial.run_realtime,
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks")
    ap.add_argument("--only", nargs="*", choices=sorted(BENCHMARKS), default=None)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)
    console = Console(stderr=True)  # progress on stderr; the table and JSON on stdout
    figures: list[Figure] = []
    for name in args.only or list(BENCHMARKS):
        with console.status(f"running {name}"):
            figures.append(BENCHMARKS[name](args.repeats))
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
