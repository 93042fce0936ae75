"""Run a campaign: check the arguments and the scenario, run the trials through an executor,
summarise them, rerun the worst ones alone with a recorded trace, and write the report."""

from __future__ import annotations

import shlex
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from athome.campaign.executors import BACKENDS, executor
from athome.campaign.summary import summarise, trial_share
from athome.campaign.trial import CRASH, TrialJob


class CampaignError(ValueError):
    """Bad campaign arguments or scenario (one line; the CLI exits 2)."""


@dataclass(frozen=True)
class CampaignConfig:
    task: str
    trials: int
    rules: str | None = None  # None: the scenario's trial.rules, else the task's newest
    scenario: str | None = None  # None: the task's default scenario
    workers: int = 1
    backend: str = "local"
    faults: tuple[str, ...] = ()
    seed: int = 0  # trial i runs seed + i
    params: dict[str, Any] = field(default_factory=dict)
    out: Path | None = None  # None: no report, no reruns
    worst: int = 3  # worst trials rerun alone with their top views (with ``out``)


@dataclass
class Campaign:
    config: CampaignConfig
    records: list[dict[str, Any]]  # by seed
    summary: dict[str, Any]
    files: list[Path]


MAX_TRIALS = 100_000
MAX_WORKERS = 512


def check(config: CampaignConfig) -> tuple[Any, str, Any]:
    """Validate ``config``: ``(task, rules, score sheet)``; CampaignError naming the problem.

    Builds the first trial's session once, so a bad scenario file fails here, before any
    worker starts."""
    from executive.adapter import ScenarioError, adapter_options, honour_trial
    from executive.params import ParamsError
    from executive.registry import RegistryError, load_adapter, load_task
    from executive.scoring import ScoreSheetError

    if not 1 <= config.trials <= MAX_TRIALS:
        raise CampaignError(f"--trials must be between 1 and {MAX_TRIALS}, got {config.trials}")
    if not 1 <= config.workers <= MAX_WORKERS:
        raise CampaignError(f"--workers must be between 1 and {MAX_WORKERS}, got {config.workers}")
    if config.backend not in BACKENDS:
        raise CampaignError(
            f"--backend must be one of {', '.join(BACKENDS)}, got {config.backend!r}"
        )
    if not 0 <= config.seed <= 2**63 - 1 - config.trials:
        raise CampaignError(f"--seed must be between 0 and 2^63-1-trials, got {config.seed}")
    try:
        task = load_task(config.task)
    except RegistryError as exc:
        raise CampaignError(str(exc)) from None
    rules = config.rules or task.default_rules
    if rules not in task.rules:
        raise CampaignError(
            f"task {task.name!r} does not support rules {rules!r} (supported: "
            f"{', '.join(task.rules)})"
        )
    scenario = None if config.scenario is None else Path(config.scenario)
    try:
        factory = load_adapter("sim")
        options = adapter_options(task, rules, scenario, config.seed, faults=config.faults)
        session = factory(options)
        session, rules, _ = honour_trial(
            task, factory, options, session, rules_given=config.rules is not None
        )
        try:
            _check_needs(task, rules, session, config)
        finally:
            session.close()
    except (ScenarioError, RegistryError, ScoreSheetError, ParamsError) as exc:
        raise CampaignError(str(exc)) from None
    return task, rules, task.score_sheet(rules)


def _check_needs(task: Any, rules: str, session: Any, config: CampaignConfig) -> None:
    """CampaignError naming the scenario file and what it lacks of the task's
    ``scenario_needs`` (people by role, named locations, rooms)."""
    from executive.params import validate_params
    from world_model.places import UnknownPlace

    if task.scenario_needs is None:
        return
    from_scenario = getattr(session, "task_params", None)
    params = validate_params(
        task,
        from_scenario() if callable(from_scenario) else None,
        config.params,
        sources=("the scenario's trial.params", "--param"),
    )
    needs = task.scenario_needs(rules, params)
    scenario = getattr(session, "scenario", None)
    people = getattr(scenario, "people", ())
    missing = []
    for role, n in needs.roles:
        have = sum(1 for q in people if q.role == role)
        if have < n:
            missing.append(f"{n} {role}{'s' if n > 1 else ''} (has {have})")
    semantic = session.semantic_map()
    for kind, names, look in (
        ("location", needs.locations, semantic.location),
        ("room", needs.rooms, semantic.room),
    ):
        for name in names:
            try:
                look(name)
            except (UnknownPlace, KeyError):
                missing.append(f"{kind} {name!r}")
    if missing:
        where = config.scenario or task.default_scenario
        raise CampaignError(
            f"{where}: scenario lacks what {task.name} {rules} needs: {', '.join(missing)}"
        )


def rerun_line(config: CampaignConfig, seed: int, record: str | None = None) -> str:
    """The ``athome run`` line that reruns one trial of the campaign alone."""
    parts = ["athome", "run", config.task, "--seed", str(seed)]
    if config.scenario is not None:
        parts += ["--scenario", config.scenario]
    if config.rules is not None:
        parts += ["--rules", config.rules]
    if config.faults:
        parts += ["--faults", ",".join(config.faults)]
    for k, v in config.params.items():
        parts += ["--param", f"{k}={v}"]
    if record is not None:
        parts += ["--record", record]
    return shlex.join(parts)


def run_campaign(
    config: CampaignConfig,
    on_result: Callable[[int, dict[str, Any]], None] | None = None,
    on_start: Callable[[float], None] | None = None,
) -> Campaign:
    """Run the campaign; ``on_result(done, record)`` after each trial, ``on_start(s)`` once
    the executor is up (s: its start-up time)."""
    task, rules, sheet = check(config)
    jobs = [
        TrialJob(
            task=task.name,
            rules=config.rules or task.default_rules,
            rules_given=config.rules is not None,
            scenario=config.scenario,
            seed=config.seed + i,
            faults=config.faults,
            params=dict(config.params),
        )  # fmt: skip
        for i in range(config.trials)
    ]
    t0 = time.perf_counter()
    ex = executor(config.backend, config.workers)
    start_s = time.perf_counter() - t0
    if on_start is not None:
        on_start(start_s)
    records: list[dict[str, Any] | None] = [None] * len(jobs)
    try:
        for n, (i, rec) in enumerate(ex.run(jobs), 1):
            records[i] = rec
            if on_result is not None:
                on_result(n, rec)
        wall_s = time.perf_counter() - t0
        done = [r for r in records if r is not None]
        summary = summarise(
            done, sheet, task=task.name, rules=rules,
            scenario=config.scenario or task.default_scenario, seed=config.seed,
            backend=config.backend, workers=config.workers, faults=list(config.faults),
            executor_start_s=round(start_s, 2), wall_s=round(wall_s, 2),
        )  # fmt: skip
        files: list[Path] = []
        if config.out is not None:
            files = _report(config, ex, jobs, done, summary)
    finally:
        ex.close()
    return Campaign(config, done, summary, files)


def _report(
    config: CampaignConfig,
    ex: Any,
    jobs: list[TrialJob],
    records: list[dict[str, Any]],
    summary: dict[str, Any],
) -> list[Path]:
    from athome.campaign.report import write_campaign_report
    from executive.report import write_report
    from executive.trace_reader import TraceError, load_trace

    out = Path(config.out)  # type: ignore[arg-type]
    attainable = int(summary["attainable_points"])
    shares = [trial_share(r, attainable) for r in records]
    order = sorted(range(len(records)), key=lambda i: (shares[i], records[i]["seed"]))
    picked = order[: max(0, config.worst)]
    reruns = []
    for i in picked:
        d = out / "worst" / f"seed-{records[i]['seed']}"
        d.mkdir(parents=True, exist_ok=True)
        for old in d.iterdir():  # a fresh trace for each rerun
            if old.is_file():
                old.unlink()
        reruns.append(replace(jobs[records[i]["seed"] - config.seed], record_dir=str(d)))
    again = {rec["seed"]: rec for _, rec in ex.run(reruns)} if reruns else {}
    worst = []
    for i in picked:
        r = records[i]
        rel = f"worst/seed-{r['seed']}"
        try:
            write_report(load_trace(out / rel), out / rel)
        except (TraceError, OSError):
            pass  # a crashed rerun leaves no whole trace; the listing says so
        rerun = again.get(r["seed"], {})
        worst.append(
            {"seed": r["seed"], "score": r["score"], "share": shares[i], "outcome": r["outcome"],
             "reason": r.get("reason"), "dir": rel, "rerun_score": rerun.get("score"),
             "rerun_outcome": rerun.get("outcome"),
             "command": rerun_line(config, r["seed"], f"runs/seed-{r['seed']}")}
        )  # fmt: skip
    summary["worst_reruns_identical"] = all(
        w["rerun_score"] == w["score"] and w["rerun_outcome"] == w["outcome"] for w in worst
    )
    return write_campaign_report(out, summary, records, shares, worst)


__all__ = ["CRASH", "Campaign", "CampaignConfig", "CampaignError", "run_campaign"]
