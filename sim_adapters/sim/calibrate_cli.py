"""``athome calibrate-distance``: record seed 000's limb calibration table in the simulator.

Registered under the ``athome.commands`` entry point group; the work is in
:mod:`sim_adapters.sim.calibration`. The shipped table
(``skills/perception/data/limb_calibration.json``) was written by
``athome calibrate-distance --out skills/perception/data/limb_calibration.json``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "calibrate-distance",
        help="record the limb-length table of the 2D-only distance estimate in the simulator",
    )
    p.add_argument("--out", type=Path, required=True, metavar="FILE", help="JSON table to write")
    p.add_argument("--scenario", default=None, help="use this scenario's robot camera")
    p.add_argument("--height-m", type=float, default=1.70, help="calibration person's height")
    p.add_argument("--max-distance-m", type=int, default=8, help="record 1, 2, ... this many m")
    p.add_argument("--frames", type=int, default=15, help="frames per distance")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    import dataclasses
    import json

    from executive.cli import EXIT_USAGE, CliError
    from sim_adapters.sim.calibration import record_limb_table

    if not 2 <= args.max_distance_m <= 15:
        raise CliError("--max-distance-m must be in [2, 15]", EXIT_USAGE)
    if args.out.is_dir() or (args.out.parent.exists() and not args.out.parent.is_dir()):
        raise CliError(f"{args.out}: not a file path that can be written", EXIT_USAGE)
    camera = None
    if args.scenario is not None:
        from executive.adapter import ScenarioError
        from sim_adapters.sim.scenario import load_scenario, resolve_scenario

        try:
            camera = load_scenario(resolve_scenario(args.scenario)).robot.camera
        except ScenarioError as exc:
            raise CliError(str(exc), EXIT_USAGE) from exc
    try:
        table = record_limb_table(
            camera,
            height_m=args.height_m,
            distances_m=tuple(range(1, args.max_distance_m + 1)),
            frames=args.frames,
            seed=args.seed,
        )
    except ValueError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    if args.scenario is not None:
        table = dataclasses.replace(table, source=f"{table.source} --scenario {args.scenario}")
    try:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(table.to_dict(), indent=1) + "\n", encoding="utf-8")
    except OSError as exc:
        raise CliError(f"{args.out}: cannot write ({exc.strerror or exc})", EXIT_USAGE) from exc
    print(args.out)
    return 0
