"""``athome diff-trace A B``: registered under the ``athome.commands`` entry point group.

Prints the first place where trace B makes another decision than trace A, in words (see
:mod:`athome.testing.golden`), after a note for each run setting that differs (seed, task
parameters...). Exit 0: same decisions; 1: they diverge; 2: a bad trace or option.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "diff-trace", help="print the first decision where two recorded trials differ"
    )
    p.add_argument("a", type=Path, help="trace.jsonl or record dir (the reference)")
    p.add_argument("b", type=Path, help="trace.jsonl or record dir")
    p.add_argument("--pose-tol-m", type=float, default=0.05, help="pose tolerance [m]")
    p.add_argument("--angle-tol-rad", type=float, default=0.05, help="heading tolerance [rad]")
    p.add_argument(
        "--time-tol-s",
        type=float,
        default=0.5,
        help="time tolerance of each decision [s]; negative: compare order only",
    )
    p.add_argument("--all-events", action="store_true",
                   help="compare diagnostic events too (plans, re-plans, perception)")  # fmt: skip
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    from athome.testing.golden import DIAGNOSTIC_EVENTS, first_divergence, header_differences
    from executive.cli import EXIT_USAGE, CliError
    from executive.trace_reader import TraceError, load_trace

    for what in ("pose_tol_m", "angle_tol_rad"):
        v = getattr(args, what)
        if not v >= 0:
            raise CliError(f"--{what.replace('_', '-')} must be >= 0, got {v}", EXIT_USAGE)
    if args.time_tol_s != args.time_tol_s:  # NaN
        raise CliError("--time-tol-s must be a number", EXIT_USAGE)
    try:
        a, b = load_trace(args.a), load_trace(args.b)
    except TraceError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    div = first_divergence(
        a, b, pose_tol_m=args.pose_tol_m, angle_tol_rad=args.angle_tol_rad,
        time_tol_s=None if args.time_tol_s < 0 else args.time_tol_s, header=False,
        ignore_events=() if args.all_events else DIAGNOSTIC_EVENTS,
    )  # fmt: skip
    print(f"A = {a.path}\nB = {b.path}")
    for h in header_differences(a, b):
        print(f"note: {h.where} differs: A {h.a}, B {h.b}")
    if div is None:
        n_status = sum(len(r.changes) for r in a.statuses)
        print(
            f"same decisions: {n_status} status changes, {len(a.events)} events, robot poses "
            f"within {args.pose_tol_m:g} m"
        )
        return 0
    print(div)
    return 1
