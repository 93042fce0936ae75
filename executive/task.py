"""What a task is to the executive, and the context its skills are built with.

A task package exposes a :class:`TaskDefinition` under the ``athome.tasks``
entry point group. Its ``build_tree`` makes the behaviour tree from a
:class:`TaskContext`; the tree can be built and rendered offline because the
context is only *bound* to a robot, a world model and an event sink when the
runner starts a trial, before ``setup()``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeVar

from executive import events
from executive.events import Event, EventSink, NullSink
from executive.params import ParamsError, TaskParams
from executive.scoring import ScoreSheet

if TYPE_CHECKING:
    import py_trees

    from executive.adapter import TrialVocabulary
    from executive.port import RobotPort
    from world_model import WorldModel


P = TypeVar("P", bound=TaskParams)


MAX_EXTRA_TIME_S = 180.0
"""The most extra time a robot may ask for, once per test (rulebook: 3 minutes)."""


class ContextNotBound(RuntimeError):
    """A skill touched the robot before the runner bound one (e.g. while rendering)."""


class TaskContext:
    """Late-bound dependencies of a task's skills."""

    def __init__(self, task: str, rules: str, params: TaskParams | None = None) -> None:
        self.task = task
        self.rules = rules
        self.params = params
        """The trial's validated parameters (None: the task has none, or the defaults)."""
        self._robot: RobotPort | None = None
        self._world: WorldModel | None = None
        self._sink: EventSink = NullSink()
        self.deadline_s = math.inf
        """When the task's time limit runs out on the robot's clock (set by the runner)."""
        self.extra_time_s = 0.0
        """Extra time granted by :meth:`ask_extra_time` (at most once per trial)."""

    def bind(self, robot: RobotPort, world: WorldModel, sink: EventSink) -> None:
        self._robot, self._world, self._sink = robot, world, sink

    @property
    def bound(self) -> bool:
        return self._robot is not None

    @property
    def robot(self) -> RobotPort:
        if self._robot is None:
            raise ContextNotBound("no robot bound to the task context")
        return self._robot

    @property
    def world(self) -> WorldModel:
        if self._world is None:
            raise ContextNotBound("no world model bound to the task context")
        return self._world

    def params_of(self, model: type[P]) -> P:
        """The parameters as ``model`` (the task's :class:`TaskParams` subclass), typed.

        Without given parameters (a tree built offline, e.g. ``athome tree``) the model's
        defaults; :class:`~executive.params.ParamsError` if it has required fields.
        """
        if self.params is None:
            try:
                return model()
            except ValueError as exc:
                raise ParamsError(
                    f"task {self.task!r} needs parameters ({model.__name__}): {exc}"
                ) from None
        if not isinstance(self.params, model):
            raise TypeError(
                f"task {self.task!r}: parameters are {type(self.params).__name__}, "
                f"not {model.__name__}"
            )
        return self.params

    def time_left_s(self) -> float:
        """Time until the limit (with any extra time granted) [s]; ``inf`` without a limit."""
        return self.deadline_s + self.extra_time_s - self.now_s()

    def ask_extra_time(self, seconds: float) -> bool:
        """The rulebook's extra time: once per trial, at most :data:`MAX_EXTRA_TIME_S`; the
        robot must say how long it asks for (the caller does). False if refused."""
        if self.extra_time_s > 0 or not 0 < seconds <= MAX_EXTRA_TIME_S:
            return False
        self.extra_time_s = float(seconds)
        self.emit(events.EXTRA_TIME, {"seconds": self.extra_time_s})
        return True

    def now_s(self) -> float:
        return self.robot.clock.now_s()

    def emit(self, kind: str, data: dict[str, object] | None = None) -> None:
        """Record an event at the robot's current time (dropped if unbound)."""
        if self._robot is not None:
            self._sink.emit(Event(kind, self._robot.clock.now_s(), data or {}))


@dataclass(frozen=True)
class ScenarioNeeds:
    """What a scenario must hold for a task to be scored on it (``athome eval`` checks it
    before any trial runs): at least ``roles[role]`` people of each role, the named
    ``locations`` and ``rooms`` of the map."""

    roles: tuple[tuple[str, int], ...] = ()
    locations: tuple[str, ...] = ()
    rooms: tuple[str, ...] = ()


@dataclass(frozen=True)
class TaskDefinition:
    """A task as registered under the ``athome.tasks`` entry point group."""

    name: str
    title: str
    rules: tuple[str, ...]  # rulebook years (or other rule sets) supported
    default_scenario: str  # scenario name resolved by the adapter
    build_tree: Callable[[TaskContext], py_trees.behaviour.Behaviour]
    score_sheet: Callable[[str], ScoreSheet]  # rules -> sheet
    params: type[TaskParams] | None = None
    """The task's run-time parameters (see :mod:`executive.params`); None: it takes none."""
    vocabulary: Callable[[str], TrialVocabulary] | None = None
    """rules -> the lists randomised trials draw people from (None: trials run as written)."""
    scenario_needs: Callable[[str, TaskParams | None], ScenarioNeeds] | None = None
    """(rules, the trial's parameters) -> what a scenario must hold (None: anything goes)."""

    @property
    def default_rules(self) -> str:
        return self.rules[-1]
