"""The ``athome`` command line.

``athome tasks`` lists the installed tasks, ``athome run TASK`` runs one trial,
``athome tree TASK`` renders a task's tree offline and ``athome replay DIR``
rebuilds the report of a recorded trial from its trace.

Exit codes: 0 success (of the command; a trial that FAILED still exits 0 and
says so), 1 for an error while running, 2 for bad arguments or a bad scenario
file. Errors are one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import os
import sys
import time
from collections.abc import Callable, Sequence
from importlib.metadata import entry_points
from pathlib import Path
from typing import TYPE_CHECKING, Any

from executive.adapter import (
    AdapterError,
    FaultsError,
    ScenarioError,
    adapter_options,
    honour_trial,
    parse_faults,
)
from executive.registry import RegistryError, load_adapter, load_task, task_names
from executive.scoring import ScoreSheetError
from executive.task import TaskContext, TaskDefinition

if TYPE_CHECKING:
    from executive.runner import Progress, TrialResult

EXIT_ERROR = 1
EXIT_USAGE = 2
COMMAND_GROUP = "athome.commands"
MAX_SEED = 2**63 - 1


class CliError(Exception):
    """An error the CLI reports as one line; ``code`` is the exit status."""

    def __init__(self, message: str, code: int = EXIT_ERROR) -> None:
        super().__init__(message)
        self.code = code


def check_seed(seed: int) -> int:
    """``seed`` if it is a valid ``--seed`` (0 to :data:`MAX_SEED`), else CliError (exit 2)."""
    if not 0 <= seed <= MAX_SEED:
        raise CliError(f"--seed must be between 0 and {MAX_SEED}, got {seed}", EXIT_USAGE)
    return seed


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="athome", description="Behaviour-tree task executive for RoboCup@Home robots."
    )
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    sub.add_parser("tasks", help="list installed tasks and the rulebook years they support")

    run = sub.add_parser("run", help="run one trial of a task")
    run.add_argument("task")
    run.add_argument("--scenario", type=Path, default=None, help="scenario file or shipped name")
    run.add_argument("--seed", type=int, default=0,
                     help="the trial's seed: noise and, for tasks with randomised trials, the "
                     "people, seats, lighting (athome eval's trial S)")  # fmt: skip
    run.add_argument("--as-written", action="store_true",
                     help="run the scenario as written (the seed drives only noise)")  # fmt: skip
    run.add_argument("--rules", default=None, help="rulebook year (default: the newest)")
    run.add_argument("--adapter", default="sim", help="robot adapter (default: sim)")
    run.add_argument(
        "--record",
        default=None,
        metavar="DIR",
        help="write trace.jsonl and the report into DIR (a new or empty one)",
    )
    run.add_argument("--force", action="store_true",
                     help="with --record: replace the trace and report already in DIR")  # fmt: skip
    run.add_argument("--tick-hz", type=float, default=10.0)
    run.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                     help="a task parameter (repeatable; overrides the scenario's)")  # fmt: skip
    run.add_argument("--faults", default="", metavar="LIST",
                     help="comma-separated faults the simulator injects, or 'all'")  # fmt: skip
    run.add_argument("--json", action="store_true", help="end stdout with one JSON line")
    run.add_argument("--quiet", action="store_true", help="no live progress")

    tree = sub.add_parser("tree", help="render a task's behaviour tree")
    tree.add_argument("task")
    tree.add_argument("--format", choices=("unicode", "dot"), default="unicode")
    tree.add_argument("--rules", default=None)

    replay = sub.add_parser("replay", help="rebuild the report of a recorded trial")
    replay.add_argument("dir", metavar="DIR", help="the run's record dir (holding trace.jsonl)")

    for name, register in command_plugins():
        try:
            register(sub)
        except Exception as exc:  # a broken plug-in must not take the CLI down
            _plugin_failed(name, exc)
    return p


def command_plugins() -> list[tuple[str, Callable[[Any], None]]]:
    """Extra subcommands from the ``athome.commands`` entry point group.

    Each entry point is a function ``register(subparsers)`` that adds one subparser and sets
    ``handler`` (a function ``(argparse.Namespace) -> int``) with ``set_defaults``; it should
    import little, doing its real work inside the handler. Handlers report errors by raising
    :class:`CliError`.
    """
    out = []
    for ep in sorted(entry_points(group=COMMAND_GROUP), key=lambda e: e.name):
        try:
            out.append((ep.name, ep.load()))
        except Exception as exc:
            _plugin_failed(ep.name, exc)
    return out


def _plugin_failed(name: str, exc: Exception) -> None:
    print(f"athome: warning: command plug-in {name!r} failed: {exc!r}", file=sys.stderr)


def _task(name: str) -> TaskDefinition:
    try:
        return load_task(name)
    except RegistryError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc


def _rules(task: TaskDefinition, rules: str | None) -> str:
    if rules is None:
        return task.default_rules
    if rules not in task.rules:
        raise CliError(
            f"task {task.name!r} does not support rules {rules!r} (supported: "
            f"{', '.join(task.rules)})",
            EXIT_USAGE,
        )
    return rules


def cmd_tasks() -> int:
    from rich.console import Console
    from rich.table import Table

    table = Table(title="athome tasks")
    for col in ("task", "title", "rules", "default scenario"):
        table.add_column(col)
    for name in task_names():
        try:
            t = load_task(name)
        except RegistryError as exc:
            table.add_row(name, f"[red]{exc}[/red]", "", "")
            continue
        table.add_row(t.name, t.title, ", ".join(t.rules), t.default_scenario)
    Console().print(table)
    return 0


def cmd_tree(args: argparse.Namespace) -> int:
    import py_trees

    from executive.params import ParamsError

    task = _task(args.task)
    try:  # offline: the parameters' defaults
        root = task.build_tree(TaskContext(task.name, _rules(task, args.rules)))
    except ParamsError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    if args.format == "unicode":
        print(py_trees.display.unicode_tree(root, show_status=False))
    else:
        print(py_trees.display.dot_tree(root).to_string())
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from executive.params import ParamsError, parse_param_args
    from executive.record import RecordDirError, prepare_record_dir, remove_record_files
    from executive.runner import MAX_TICK_HZ, MIN_TICK_HZ, RunConfig, Runner

    task = _task(args.task)
    rules = _rules(task, args.rules)
    try:
        params = parse_param_args(args.param)
    except ParamsError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    try:  # RunConfig is the one place the tick rate is checked (it also refuses NaN)
        config = RunConfig(tick_hz=args.tick_hz)
    except ValueError as exc:
        raise CliError(
            f"--tick-hz must be between {MIN_TICK_HZ:g} and {MAX_TICK_HZ:g} (Hz), "
            f"got {args.tick_hz:g}",
            EXIT_USAGE,
        ) from exc
    check_seed(args.seed)
    try:
        faults = parse_faults(args.faults)
    except FaultsError as exc:
        raise CliError(f"--faults: {exc}", EXIT_USAGE) from exc
    record: Path | None = None
    if args.record is not None:
        if not args.record.strip():  # Path("") would be the current directory
            raise CliError("--record: empty path; give a directory", EXIT_USAGE)
        try:
            record = prepare_record_dir(args.record, force=args.force)
        except RecordDirError as exc:
            raise CliError(f"--record: {exc}", EXIT_USAGE) from exc
        config = dataclasses.replace(config, record_dir=record)
    try:
        factory = load_adapter(args.adapter)
        options = adapter_options(
            task, rules, args.scenario, args.seed, as_written=args.as_written, faults=faults
        )
        session = factory(options)
        session, rules, time_limit_s = honour_trial(  # the scenario's trial: {rules, time_limit_s}
            task, factory, options, session, rules_given=args.rules is not None
        )
        if time_limit_s is not None:
            config = dataclasses.replace(config, time_limit_s=time_limit_s)
    except (ScenarioError, RegistryError, ScoreSheetError) as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    except AdapterError as exc:
        raise CliError(str(exc)) from exc

    scenario = str(args.scenario) if args.scenario is not None else task.default_scenario
    try:
        runner: Runner | None = Runner(
            task, session, rules=rules, seed=args.seed, scenario=scenario,
            config=config, params=params,
        )  # fmt: skip
        crash: BaseException | None = None
    except ParamsError as exc:
        session.close()
        raise CliError(str(exc), EXIT_USAGE) from exc
    except Exception as exc:  # the runner itself failed: still close the session, say why
        runner, crash = None, exc
    try:
        if runner is not None:
            if record is not None and args.force:
                remove_record_files(record)
            live = None if args.quiet else _LiveProgress()
            runner.on_tick = None if live is None else live.update
            try:
                runner.run()
            except (Exception, KeyboardInterrupt) as exc:  # the report still shows the record
                crash = exc
            finally:
                if live is not None:
                    live.close()
    except RecordDirError as exc:
        raise CliError(f"--record: {exc}", EXIT_USAGE) from exc
    finally:
        session.close()
    return _after_run(args, task, rules, scenario, runner, crash, record)


def _after_run(
    args: argparse.Namespace,
    task: TaskDefinition,
    rules: str,
    scenario: str,
    runner: Any,
    crash: BaseException | None,
    record: Path | None,
) -> int:
    """Report whatever was recorded, print the summary and the ``--json`` line, then raise
    one error line for a crash or a failed write (exit 1), or the interrupt."""
    from executive.trace import WriteError

    result = None if runner is None else runner.result
    errors: list[str] = []
    why = "" if crash is None else f"{type(crash).__name__}: {crash}"
    if isinstance(crash, WriteError):  # the trace could not be created
        errors.append(str(crash))
    elif crash is not None and not isinstance(crash, KeyboardInterrupt):
        errors.append(f"the trial crashed: {why}")
    reported = False
    if result is not None and result.record_error is not None:  # the disk filled up
        errors.append(
            f"{result.record_error}; no report written (free some space, then "
            f"athome replay {record})"
        )
    elif record is not None:
        reported = _write_run_report(record, errors)
    if result is not None:
        _print_summary(result, record if reported else None)
    if args.json:
        line = (
            result.as_json()
            if result is not None
            else {"task": task.name, "rules": rules, "seed": args.seed, "scenario": scenario,
                  "outcome": "FAILURE", "reason": f"aborted: {why}"}
        )  # fmt: skip
        line["error"] = "; ".join(errors) or None
        sys.stdout.write(json.dumps(line, separators=(",", ":")) + "\n")
    if isinstance(crash, KeyboardInterrupt):
        raise crash
    if errors:
        raise CliError("; ".join(errors))
    return 0


def _write_run_report(record: Path, errors: list[str]) -> bool:
    """Write the report of ``record``'s trace if it has one; problems go to ``errors``."""
    from executive.report import write_report
    from executive.trace import WriteError, trace_path
    from executive.trace_reader import TraceError, load_trace

    file = trace_path(record)
    if not file.is_file() or file.stat().st_size == 0:
        return False  # nothing was recorded
    try:
        write_report(load_trace(record), record)
    except TraceError as exc:
        errors.append(f"no report: {exc}")
        return False
    except WriteError as exc:
        errors.append(str(exc))
        return False
    return True


class _LiveProgress:
    """One status line on stderr: task step, sim time, score so far."""

    def __init__(self) -> None:
        from rich.console import Console

        self.console = Console(stderr=True)
        self._status = self.console.status("starting")
        self._status.start()

    def update(self, p: Progress) -> None:
        self._status.update(
            f"[bold]{p.step}[/bold]  t={p.t_s:6.1f} s  score {p.score}/{p.max_score}"
        )

    def close(self) -> None:
        self._status.stop()


def _print_summary(r: TrialResult, record: Path | None) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console()
    table = Table(title=f"{r.task} ({r.rules}), seed {r.seed}")
    for col in ("item", "kind", "count", "points"):
        table.add_column(col, justify="right" if col in ("count", "points") else "left")
    for it in r.summary.items:
        table.add_row(it.id, it.kind, str(it.count), str(it.points))
    console.print(table)
    colour = {"SUCCESS": "green", "FAILURE": "red", "TIMEOUT": "yellow"}[r.outcome.value]
    reason = f"  ({r.reason})" if r.reason else ""
    console.print(
        f"[bold {colour}]{r.outcome.value}[/]  score {r.summary.score}/{r.summary.max_score}"
        f"  sim {r.sim_time_s:.1f} s  wall {r.wall_time_s:.2f} s{reason}"
    )
    if record is not None:
        console.print(f"report: {record / 'report.md'}  top view: {record / 'topview.png'}")


def cmd_replay(args: argparse.Namespace) -> int:
    """Rebuild the report of a run directory in place (never beside an arbitrary file)."""
    from executive.report import report_text, write_report
    from executive.trace import TRACE_FILE, WriteError
    from executive.trace_reader import TraceError, load_trace

    if not args.dir.strip():
        raise CliError("replay: empty path; give the run's record dir", EXIT_USAGE)
    run_dir = Path(args.dir)
    if not run_dir.is_dir():
        what = "does not exist" if not (run_dir.exists() or run_dir.is_symlink()) else ("is a file")
        raise CliError(
            f"{run_dir}: {what}; athome replay takes the directory a run recorded into "
            f"(the one holding {TRACE_FILE})",
            EXIT_USAGE,
        )
    try:
        trace = load_trace(run_dir)
    except TraceError as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    try:
        paths = write_report(trace, run_dir)
    except WriteError as exc:
        raise CliError(str(exc)) from exc
    print(report_text(trace))
    for w in trace.warnings:
        print(f"warning: {w}", file=sys.stderr)
    print("wrote " + ", ".join(str(p) for p in paths), file=sys.stderr)
    return 0


class _OneLine(logging.Formatter):
    """Log records as one line each: the message, then the exception's type and message
    instead of its traceback (ATHOME_DEBUG=1 keeps tracebacks)."""

    def format(self, record: logging.LogRecord) -> str:
        text = f"athome: {record.levelname.lower()}: {record.getMessage()}"
        if record.exc_info and record.exc_info[1] is not None:
            exc = record.exc_info[1]
            text += f" ({type(exc).__name__}: {exc})"
        return " ".join(text.splitlines())


def _one_line_logging() -> None:
    if os.environ.get("ATHOME_DEBUG") or logging.getLogger().handlers:
        return
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(_OneLine())
    handler.setLevel(logging.WARNING)
    logging.getLogger().addHandler(handler)


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    _one_line_logging()
    started = time.perf_counter()
    try:
        if args.command == "tasks":
            return cmd_tasks()
        if args.command == "tree":
            return cmd_tree(args)
        if args.command == "run":
            return cmd_run(args)
        if args.command == "replay":
            return cmd_replay(args)
        return int(args.handler(args))
    except CliError as exc:
        print(f"athome: error: {exc}", file=sys.stderr)
        return exc.code
    except KeyboardInterrupt:
        print(f"athome: interrupted after {time.perf_counter() - started:.1f} s", file=sys.stderr)
        return 130
    except Exception as exc:  # one clear line, no traceback (ATHOME_DEBUG=1 shows it)
        if os.environ.get("ATHOME_DEBUG"):
            raise
        print(f"athome: error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":
    # Run the imported module's main, not this __main__ copy, so that plug-ins raising
    # executive.cli.CliError are caught by the same class.
    from executive.cli import main as _main

    sys.exit(_main())
