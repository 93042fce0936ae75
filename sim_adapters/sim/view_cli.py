"""``athome sim-view``: registered under the ``athome.commands`` entry point group.

Kept tiny so that every ``athome`` start stays fast; the work is in :mod:`sim_adapters.sim.view`.
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path
from typing import Any

MAX_AT_S = 600.0
"""The latest ``--at`` accepted [s]: the longest @Home task time limit (Stage II, 10 min); about
a minute of wall time for five people."""

VIEW_FILES = ("rgb_keypoints.png", "rgb.png", "depth.png", "topview.png")
"""What sim-view writes into ``--out`` (an earlier run's are replaced only with ``--force``)."""


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "sim-view",
        help="write the simulated camera (RGB with keypoints, depth) and a top view with laser",
    )
    p.add_argument("scenario", help="scenario file or shipped name")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--at", type=float, default=0.0, metavar="SECONDS",
                   help=f"simulated time, 0 to {MAX_AT_S:g} s")  # fmt: skip
    p.add_argument("--out", type=Path, required=True, metavar="DIR")
    p.add_argument("--force", action="store_true",
                   help="replace the pictures of an earlier sim-view in --out")  # fmt: skip
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    from executive.adapter import AdapterError, ScenarioError
    from executive.cli import EXIT_USAGE, CliError, check_seed
    from sim_adapters.sim.view import write_views

    check_seed(args.seed)
    if not (math.isfinite(args.at) and 0.0 <= args.at <= MAX_AT_S):
        raise CliError(f"--at must be a time from 0 to {MAX_AT_S:g} s, got {args.at}", EXIT_USAGE)
    problem = _unwritable(args.out) or (None if args.force else _holds_views(args.out))
    if problem is not None:
        raise CliError(f"--out {args.out}: {problem}", EXIT_USAGE)
    try:
        paths = write_views(args.scenario, seed=args.seed, at_s=args.at, out_dir=args.out)
    except ScenarioError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    except OSError as exc:
        raise CliError(f"--out {args.out}: cannot write: {exc.strerror or exc}") from exc
    except (AdapterError, ValueError) as exc:
        raise CliError(str(exc)) from exc
    for p in paths:
        print(p)
    return 0


def _holds_views(out: Path) -> str | None:
    """Why ``out`` must not be written without ``--force`` (an earlier run's pictures), or None."""
    held = [name for name in VIEW_FILES if (out / name).exists()]
    if not held:
        return None
    return f"holds the pictures of an earlier sim-view ({', '.join(held)}); --force replaces them"


def _unwritable(out: Path) -> str | None:
    """Why pictures cannot be written into directory ``out`` (created if missing), or None."""
    if out.exists() and not out.is_dir():
        return "not a directory"
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        return f"cannot write there: {exc.strerror or exc}"
    return None
