"""``athome sim-view``: registered under the ``athome.commands`` entry point group.

Kept tiny so that every ``athome`` start stays fast; the work is in :mod:`sim_adapters.sim.view`.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "sim-view",
        help="write the simulated camera (RGB with keypoints, depth) and a top view with laser",
    )
    p.add_argument("scenario", help="scenario file or shipped name")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--at", type=float, default=0.0, metavar="SECONDS", help="simulated time")
    p.add_argument("--out", type=Path, required=True, metavar="DIR")
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    from executive.adapter import AdapterError, ScenarioError
    from executive.cli import EXIT_USAGE, CliError
    from sim_adapters.sim.view import write_views

    if args.at < 0:
        raise CliError("--at must be >= 0", EXIT_USAGE)
    try:
        paths = write_views(args.scenario, seed=args.seed, at_s=args.at, out_dir=args.out)
    except ScenarioError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    except (AdapterError, ValueError) as exc:
        raise CliError(str(exc)) from exc
    for p in paths:
        print(p)
    return 0
