"""Events: what happened during a trial, as the trace records it.

Anything may emit an :class:`Event` into an :class:`EventSink`: skills (said,
heard, navigation goals), the world model (perception updates), the adapter
(ground-truth samples and collisions in a simulator) and the referee (score
events). ``data`` holds JSON-serialisable values only.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

# Event kinds with a fixed meaning; components may add their own.
SAID = "said"  # data: text
HEARD = "heard"  # data: text, confidence (null text: nothing heard)
NAV_GOAL = "nav_goal"  # data: x_m, y_m, theta_rad, kind ("navigate"|"path")
NAV_RESULT = "nav_result"  # data: status, message
NAV_PLAN = "nav_plan"  # data: why, length_m, cost_m, goal [x, y, theta], path [[x, y], ...]
NAV_FEEDBACK = "nav_feedback"  # data: state (blocked, replanned, no_path, base, ...), message
APPROACH = "approach"  # data: person, goal [x, y, theta], terms (the approach goal's cost terms)
LOOK_AT = "look_at"  # data: x_m, y_m, z_m
POINT_AT = "point_at"  # data: x_m, y_m, z_m
STEP = "step"  # data: step (task step shown to the audience)
EXTRA_TIME = "extra_time"  # data: seconds (granted once per trial)
DEUS_EX_MACHINA = "deus_ex_machina"  # data: need, text (the robot asked a person for help)
SCORE = "score"  # data: item, points (signed), note
COLLISION = "collision"  # data: with, x_m, y_m
DOOR = "door"  # data: door, open (bool)
PERCEPTION = "perception"  # data: what, ...
ROBOT_POSE = "robot_pose"  # data: x_m, y_m, theta_rad (as the robot believes)
TRUTH = "truth"  # data: robot: [x, y, th], people: {id: [x, y, th]} (simulator only)
FAULT = "fault"  # data: fault, ... (simulator only: what an injected fault just did)


@dataclass(frozen=True, slots=True)
class Event:
    kind: str
    t_s: float
    data: Mapping[str, Any] = field(default_factory=dict)


class EventSink(Protocol):
    def emit(self, event: Event) -> None: ...


class NullSink:
    """Drops every event."""

    def emit(self, event: Event) -> None:  # noqa: D102
        return None


class ListSink:
    """Keeps events in memory (tests, benchmarks)."""

    def __init__(self) -> None:
        self.events: list[Event] = []

    def emit(self, event: Event) -> None:  # noqa: D102
        self.events.append(event)

    def of_kind(self, kind: str) -> list[Event]:
        return [e for e in self.events if e.kind == kind]


class FanOut:
    """Sends each event to several sinks."""

    def __init__(self, *sinks: EventSink) -> None:
        self.sinks = list(sinks)

    def emit(self, event: Event) -> None:  # noqa: D102
        for sink in self.sinks:
            sink.emit(event)
