"""What an adapter gives the runner: a robot, and optionally a referee.

Adapters register a factory under the ``athome.adapters`` entry point group.
The factory takes :class:`AdapterOptions` and returns an
:class:`AdapterSession`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from executive.events import EventSink
from executive.port import RobotPort
from executive.scoring import Referee, ScoreSheet
from world_model.places import SemanticMap

if TYPE_CHECKING:
    from executive.task import TaskDefinition


class AdapterError(RuntimeError):
    """An adapter could not start (bad scenario, missing middleware...)."""


class ScenarioError(AdapterError):
    """A scenario file is malformed; the message names file, field and problem."""


@dataclass(frozen=True)
class TrialVocabulary:
    """What a task's randomised trials draw people from: the rulebook year's published lists
    (names, drinks, interests), and which task parameters announce the host to the robot
    (``(person field, parameter)`` pairs such as ``("name", "host_name")``: a team is told the
    host before a test). An adapter uses it to randomise trials; the robot side already knows
    the lists, so nothing about the trial reaches it this way."""

    names: tuple[str, ...]
    drinks: tuple[str, ...] = ()
    interests: tuple[str, ...] = ()
    host_params: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class AdapterOptions:
    task: str
    rules: str
    score_sheet: ScoreSheet
    scenario: Path | None  # None: the task's default scenario
    default_scenario: str
    seed: int = 0
    faults: tuple[str, ...] = ()  # names from FAULT_NAMES; the simulator injects them
    vocabulary: TrialVocabulary | None = None
    """Set: the seed also draws the trial's people, seats, lighting and noise from the
    scenario (see the adapter's docs); None: the task has no randomised trials."""
    as_written: bool = False
    """True: run the scenario exactly as written even if the task gives a vocabulary."""


FAULT_NAMES: tuple[str, ...] = (
    "speech_errors",
    "silent_guest",
    "guest_walks_away",
    "blocked_doorway",
    "nav_failures",
    "camera_dropout",
    "laser_bursts",
    "seat_taken",
    "swapped_seats",
)
"""Faults an adapter may inject (``all`` in :func:`parse_faults` picks every one). Only the
adapter sees these names; the robot side never learns that a fault is on."""


class FaultsError(ValueError):
    """A ``--faults`` list names a fault that does not exist (one-line message)."""


def parse_faults(text: str) -> tuple[str, ...]:
    """``"speech_errors,nav_failures"`` -> the names in :data:`FAULT_NAMES` order, once each.

    ``all`` stands for every fault; an empty text means none. Unknown names raise
    :class:`FaultsError` naming them and the valid ones.
    """
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n != "all" and n not in FAULT_NAMES]
    if unknown:
        raise FaultsError(
            f"unknown fault(s) {', '.join(map(repr, unknown))} "
            f"(known: {', '.join(FAULT_NAMES)}, all)"
        )
    if "all" in names:
        return FAULT_NAMES
    return tuple(n for n in FAULT_NAMES if n in names)


def adapter_options(
    task: TaskDefinition,
    rules: str,
    scenario: Path | None,
    seed: int = 0,
    *,
    as_written: bool = False,
    faults: tuple[str, ...] = (),
) -> AdapterOptions:
    """The options of one trial of ``task``: its sheet and vocabulary for ``rules``."""
    return AdapterOptions(
        task=task.name,
        rules=rules,
        score_sheet=task.score_sheet(rules),
        scenario=scenario,
        default_scenario=task.default_scenario,
        seed=seed,
        vocabulary=None if task.vocabulary is None else task.vocabulary(rules),
        as_written=as_written,
        faults=faults,
    )


class AdapterSession(Protocol):
    robot: RobotPort
    referee: Referee | None

    def semantic_map(self) -> SemanticMap:
        """The arena as the team mapped it before the trial (prior knowledge)."""
        ...

    def attach(self, sink: EventSink) -> None:
        """Where the adapter sends its own events (ground truth, collisions, score)."""
        ...

    def describe(self) -> dict[str, Any]:
        """JSON-serialisable description for the trace (arena geometry for the report)."""
        ...

    def close(self) -> None: ...


AdapterFactory = Callable[[AdapterOptions], AdapterSession]


@dataclass(frozen=True)
class TrialOverrides:
    """What a session's scenario says about the trial (None: the task's default): a session
    offers them with an optional ``trial_overrides()`` method; ``source`` names the file."""

    rules: str | None = None
    time_limit_s: float | None = None
    source: str = ""


def honour_trial(
    task: TaskDefinition,
    factory: AdapterFactory,
    options: AdapterOptions,
    session: AdapterSession,
    *,
    rules_given: bool,
) -> tuple[AdapterSession, str, float | None]:
    """Apply the session's :class:`TrialOverrides`: ``(session, rules, time_limit_s)``.

    The scenario's rules replace ``options.rules`` unless the caller chose them
    (``rules_given``); then the session is made again with that rulebook's score sheet, so
    the referee scores by it. Rules the task does not support are a :class:`ScenarioError`
    naming the file either way. ``time_limit_s`` is the scenario's (None: the sheet's).
    """
    get = getattr(session, "trial_overrides", None)
    trial = get() if callable(get) else TrialOverrides()
    if trial.rules is not None and trial.rules not in task.rules:
        session.close()
        raise ScenarioError(
            f"{trial.source}: trial.rules: task {task.name!r} does not support rules "
            f"{trial.rules!r} (supported: {', '.join(task.rules)})"
        )
    if trial.rules is None or rules_given or trial.rules == options.rules:
        return session, options.rules, trial.time_limit_s
    session.close()
    vocabulary = None if task.vocabulary is None else task.vocabulary(trial.rules)
    chosen = replace(
        options,
        rules=trial.rules,
        score_sheet=task.score_sheet(trial.rules),
        vocabulary=vocabulary if options.vocabulary is not None else None,
    )
    return factory(chosen), trial.rules, trial.time_limit_s
