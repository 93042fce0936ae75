"""``athome eval TASK --trials N [...]``: a scoring campaign of randomised trials.

Registered under the ``athome.commands`` entry point group; the work is in
:mod:`athome.campaign`. Shows a progress bar on stderr, writes the report into ``--out``
(default ``runs/eval-TASK-RULES-<time>``), prints a summary table, and with ``--json`` ends
stdout with one JSON object. Bad arguments: one line on stderr, exit 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any, NoReturn


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "eval", help="run a scoring campaign of randomised trials and summarise it"
    )
    p.add_argument("task")
    p.add_argument("--rules", default=None, help="rulebook year (default: the newest)")
    p.add_argument("--scenario", default=None, help="scenario file or shipped name")
    p.add_argument("--trials", type=int, required=True, help="how many trials")
    p.add_argument("--workers", type=int, default=1, help="trials at a time (default 1)")
    p.add_argument("--backend", default="local", help="local (processes, default) or ray")
    p.add_argument("--faults", default="", help="faults to inject, comma-separated, or all")
    p.add_argument("--seed", type=int, default=0, help="trial i runs seed S+i (default 0)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="a task parameter for every trial (repeatable)")  # fmt: skip
    p.add_argument("--out", default=None, metavar="DIR", help="where the report goes")
    p.add_argument("--worst", type=int, default=3, help="worst trials rerun with top views")
    p.add_argument("--json", action="store_true", help="end stdout with one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress bar")

    def one_line_error(message: str) -> NoReturn:
        print(f"athome eval: error: {message}", file=sys.stderr)
        sys.exit(2)

    p.error = one_line_error  # type: ignore[method-assign]
    p.set_defaults(handler=_handle)


def _out_dir(arg: str | None, task: str, rules: str | None) -> Path:
    from executive.cli import EXIT_USAGE, CliError

    if arg is None:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        return Path("runs") / f"eval-{task}-{rules or 'default'}-{stamp}"
    if not arg.strip():
        raise CliError("--out: empty path; give a directory", EXIT_USAGE)
    out = Path(arg)
    if out.exists() and not out.is_dir():
        raise CliError(f"--out: {out} is a file, not a directory", EXIT_USAGE)
    return out


def _handle(args: argparse.Namespace) -> int:
    from athome.campaign import CampaignConfig, run_campaign
    from athome.campaign.executors import ExecutorError
    from athome.campaign.run import CampaignError, check
    from executive.adapter import FaultsError, parse_faults
    from executive.cli import EXIT_USAGE, CliError
    from executive.params import ParamsError, parse_param_args

    try:
        faults = parse_faults(args.faults)
    except FaultsError as exc:
        raise CliError(f"--faults: {exc}", EXIT_USAGE) from exc
    try:
        params = parse_param_args(args.param)
    except ParamsError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    if args.worst < 0:
        raise CliError(f"--worst must be >= 0, got {args.worst}", EXIT_USAGE)
    config = CampaignConfig(
        task=args.task, trials=args.trials, rules=args.rules, scenario=args.scenario,
        workers=args.workers, backend=args.backend, faults=faults, seed=args.seed,
        params=params, out=_out_dir(args.out, args.task, args.rules), worst=args.worst,
    )  # fmt: skip
    try:
        check(config)
    except CampaignError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    bar = None if args.quiet else _Bar(args.trials)
    try:
        campaign = run_campaign(
            config,
            on_result=None if bar is None else bar.advance,
            on_start=None if bar is None else bar.started,
        )
    except ExecutorError as exc:
        raise CliError(str(exc)) from exc
    except CampaignError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    finally:
        if bar is not None:
            bar.close()
    _print_summary(campaign.summary, config.out)
    if args.json:
        sys.stdout.write(json.dumps(campaign.summary, separators=(",", ":")) + "\n")
    return 0


class _Bar:
    """A rich progress bar on stderr: trials done, crashes, mean score so far."""

    def __init__(self, total: int) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.progress = Progress(
            TextColumn("[bold]trials"), BarColumn(), MofNCompleteColumn(),
            TimeElapsedColumn(), TimeRemainingColumn(), TextColumn("{task.description}"),
            console=Console(stderr=True),
        )  # fmt: skip
        self.task = self.progress.add_task("starting workers", total=total)
        self.scores: list[int] = []
        self.crashes = 0
        self.progress.start()

    def started(self, start_s: float) -> None:
        self.progress.update(self.task, description=f"workers up in {start_s:.1f} s")

    def advance(self, done: int, record: dict[str, Any]) -> None:
        self.scores.append(int(record["score"]))
        self.crashes += record["outcome"] == "CRASH"
        mean = sum(self.scores) / len(self.scores)
        self.progress.update(
            self.task, completed=done,
            description=f"mean score {mean:.0f}, crashes {self.crashes}",
        )  # fmt: skip

    def close(self) -> None:
        self.progress.stop()


def _print_summary(s: dict[str, Any], out: Path | None) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console()
    table = Table(title=f"{s['task']} {s['rules']} on {s['scenario']}: {s['trials']} trials")
    table.add_column("figure")
    table.add_column("value", justify="right")
    for k in ("max_points", "attainable_points", "mean_share", "p5_share", "min_share",
              "mean_score", "success_rate", "crashes", "timeouts", "no_progress_stops",
              "wall_s"):  # fmt: skip
        table.add_row(k, str(s[k]))
    console.print(table)
    if out is not None:
        console.print(f"report: {out / 'report.md'}  (and report.html)")
