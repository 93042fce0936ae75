"""What an adapter gives the runner: a robot, and optionally a referee.

Adapters register a factory under the ``athome.adapters`` entry point group.
The factory takes :class:`AdapterOptions` and returns an
:class:`AdapterSession`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from executive.events import EventSink
from executive.port import RobotPort
from executive.scoring import Referee, ScoreSheet
from world_model.places import SemanticMap


class AdapterError(RuntimeError):
    """An adapter could not start (bad scenario, missing middleware...)."""


class ScenarioError(AdapterError):
    """A scenario file is malformed; the message names file, field and problem."""


@dataclass(frozen=True)
class AdapterOptions:
    task: str
    rules: str
    score_sheet: ScoreSheet
    scenario: Path | None  # None: the task's default scenario
    default_scenario: str
    seed: int = 0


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
