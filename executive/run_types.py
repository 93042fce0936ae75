"""What a trial is run with and what it gives: :class:`RunConfig`, :class:`Progress` (what
``on_tick`` gets), :class:`Outcome` and :class:`TrialResult`. Re-exported by
:mod:`executive.runner`, which runs the trial.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from executive.scoring import ScoreSummary

MIN_TICK_HZ = 1.0
MAX_TICK_HZ = 1000.0
"""The tick rates a trial may run at [Hz] (docs/trace.md): slower trees miss the rulebook's
reaction times (and a sim trial at 1e-9 Hz never ends), faster ones only burn CPU."""


class Outcome(enum.Enum):
    SUCCESS = "SUCCESS"
    FAILURE = "FAILURE"
    TIMEOUT = "TIMEOUT"


@dataclass(frozen=True)
class RunConfig:
    """How to run a trial.

    ``tick_hz`` must be within [:data:`MIN_TICK_HZ`, :data:`MAX_TICK_HZ`];
    ``time_limit_s`` None takes the score sheet's; ``record_dir`` None records no trace;
    ``setup_timeout_s`` bounds ``tree.setup()`` (py_trees enforces it with a signal, so only
    when running in the main thread; None: no bound); ``overwrite`` allows replacing a trace.
    """

    tick_hz: float = 10.0
    time_limit_s: float | None = None
    no_progress_s: float = 30.0
    record_dir: Path | None = None
    pose_sample_hz: float = 2.0
    setup_timeout_s: float | None = 30.0
    overwrite: bool = False

    def __post_init__(self) -> None:
        if not MIN_TICK_HZ <= self.tick_hz <= MAX_TICK_HZ:  # also refuses NaN and inf
            raise ValueError(
                f"RunConfig.tick_hz must be between {MIN_TICK_HZ:g} and {MAX_TICK_HZ:g} Hz, "
                f"got {self.tick_hz!r}"
            )
        for what in ("no_progress_s", "pose_sample_hz"):
            v = getattr(self, what)
            if not v > 0:
                raise ValueError(f"RunConfig.{what} must be > 0, got {v!r}")
        for what in ("time_limit_s", "setup_timeout_s"):
            v = getattr(self, what)
            if v is not None and not v > 0:
                raise ValueError(f"RunConfig.{what} must be > 0 or None, got {v!r}")


@dataclass(frozen=True, slots=True)
class Progress:
    """What ``on_tick`` gets: trial time [s], tick number, current task step, score so far."""

    t_s: float
    tick: int
    step: str
    score: int
    max_score: int


@dataclass(frozen=True)
class TrialResult:
    task: str
    rules: str
    seed: int
    scenario: str
    outcome: Outcome
    reason: str
    summary: ScoreSummary
    sim_time_s: float
    wall_time_s: float
    ticks: int
    trace_path: Path | None
    record_error: str | None = None
    """Why the trace stopped early (a full disk), naming the file; None if it is whole."""

    def as_json(self) -> dict[str, Any]:
        """A JSON-ready summary (the CLI's ``--json`` line; ``error`` is the record error)."""
        return {
            "task": self.task,
            "rules": self.rules,
            "seed": self.seed,
            "scenario": self.scenario,
            "outcome": self.outcome.value,
            "reason": self.reason,
            "score": self.summary.score,
            "max_score": self.summary.max_score,
            "items": self.summary.as_json(),
            "sim_time_s": round(self.sim_time_s, 3),
            "wall_time_s": round(self.wall_time_s, 3),
            "ticks": self.ticks,
            "trace_path": None if self.trace_path is None else str(self.trace_path),
            "error": self.record_error,
        }
