"""One campaign trial: what a worker gets (:class:`TrialJob`) and what it sends back.

:func:`run_job` builds the trial exactly as ``athome run`` does (the same adapter options,
the scenario's trial overrides, the same run configuration), so a job's result is the result
of ``athome run TASK --scenario FILE --seed S [--rules R] [--faults F]``. It never raises: an
exception anywhere in the trial is returned as a ``CRASH`` record naming it.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

CRASH = "CRASH"
"""The outcome of a trial that raised (the runner's outcomes are SUCCESS, FAILURE, TIMEOUT)."""
NO_PROGRESS = "no progress for"
"""How the runner's reason starts when the 30 s no-progress rule stopped a trial."""


@dataclass(frozen=True)
class TrialJob:
    """Everything a worker needs to run one trial (plain data: it crosses process borders)."""

    task: str
    rules: str
    rules_given: bool
    scenario: str | None
    seed: int
    faults: tuple[str, ...] = ()
    params: dict[str, Any] = field(default_factory=dict)
    tick_hz: float = 10.0
    record_dir: str | None = None
    adapter: str = "sim"


def run_job(job: TrialJob) -> dict[str, Any]:
    """Run one trial; a JSON-ready record (``outcome`` ``CRASH`` if it raised)."""
    started = time.perf_counter()
    try:
        return _run(job, started)
    except BaseException as exc:  # a trial that raises is counted, never fatal
        if isinstance(exc, KeyboardInterrupt):
            raise
        tb = traceback.extract_tb(exc.__traceback__)
        where = f" at {Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else ""
        return {
            "seed": job.seed,
            "outcome": CRASH,
            "reason": f"{type(exc).__name__}: {exc}{where}",
            "score": 0,
            "max_score": None,
            "attainable_points": None,
            "items": {},
            "sim_time_s": None,
            "wall_s": round(time.perf_counter() - started, 3),
        }


def _run(job: TrialJob, started: float) -> dict[str, Any]:
    from executive.adapter import adapter_options, honour_trial
    from executive.registry import load_adapter, load_task
    from executive.runner import RunConfig, Runner
    from executive.scoring import attainable_points

    task = load_task(job.task)
    scenario = Path(job.scenario) if job.scenario is not None else None
    factory = load_adapter(job.adapter)
    options = adapter_options(task, job.rules, scenario, job.seed, faults=job.faults)
    session = factory(options)
    session, rules, limit_s = honour_trial(
        task, factory, options, session, rules_given=job.rules_given
    )
    try:
        config = RunConfig(
            tick_hz=job.tick_hz,
            time_limit_s=limit_s,
            record_dir=None if job.record_dir is None else Path(job.record_dir),
        )
        label = job.scenario if job.scenario is not None else task.default_scenario
        runner = Runner(
            task, session, rules=rules, seed=job.seed, scenario=label, config=config,
            params=job.params or None,
        )  # fmt: skip
        caps = [getattr(c, "value", str(c)) for c in session.robot.capabilities]
        attainable, unattainable = attainable_points(task.score_sheet(rules), caps)
        result = runner.run()
    finally:
        session.close()
    return {
        "seed": job.seed,
        "rules": rules,
        "outcome": result.outcome.value,
        "reason": result.reason,
        "score": result.summary.score,
        "max_score": result.summary.max_score,
        "attainable_points": attainable,
        "unattainable": unattainable,
        "items": {it.id: it.count for it in result.summary.items},
        "sim_time_s": round(result.sim_time_s, 3),
        "wall_s": round(time.perf_counter() - started, 3),
    }
