"""The simulator's referee: scores a trial from ground truth, item by item.

Each score sheet item with a ``judge`` mapping gets one :class:`Judge` built from a
:class:`JudgeRegistry` by the mapping's ``type``. Judges are told what happens in the world
(every physics step, each finished robot sentence, each contact onset, the end of the trial)
and return a note each time their item is earned. The referee caps awards at the item's
``times``, honours the generic ``after: <item id>`` ordering key (an award only counts once the
named item has been scored) and emits a SCORE event per award.

Adding a judge type: subclass :class:`Judge` with a pydantic ``Params`` model and register it
on a registry (``registry.register("said_to", SaidTo)``); :func:`default_registry` holds the
built-in ones.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, Literal, Protocol

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from executive.adapter import AdapterError
from executive.events import SCORE, Event, EventSink, NullSink
from executive.scoring import ScoreItem, ScoreSheet, ScoreSummary, first_error, summarise
from world_model.places import SemanticMap, UnknownPlace

OUTSIDE = "outside"
"""Name of the side of a door that lies in no room."""

STILL_LINEAR_MPS = 0.02
STILL_ANGULAR_RADPS = 0.05
"""Below these speeds the robot counts as standing still."""

DOOR_SIDE_PROBE_M = 0.4
"""How far from a door's centre, along its normal, the referee looks for the room on each side."""


class JudgeError(AdapterError):
    """A score sheet item's ``judge`` cannot be used (unknown type, bad parameters)."""


class TruthView(Protocol):
    """What judges may read of the world's ground truth (the simulator implements it)."""

    @property
    def t_s(self) -> float: ...

    def robot_xyth(self) -> tuple[float, float, float]:
        """Robot base pose [m, m, rad]."""
        ...

    def robot_speed(self) -> tuple[float, float]:
        """Robot's actual forward speed [m/s] and turn rate [rad/s]."""
        ...


@dataclass(frozen=True, slots=True)
class JudgeContext:
    """What a judge may use when it is built: the true arena and the sheet."""

    semantic_map: SemanticMap
    sheet: ScoreSheet
    item: ScoreItem


class Judge:
    """Base class of judges; every hook returns a note per award (``None``: nothing earned)."""

    Params: ClassVar[type[BaseModel]]

    def on_step(self, truth: TruthView) -> str | None:
        """Called after every physics step."""
        return None

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        """Called when the robot finishes a sentence."""
        return None

    def on_collision(self, truth: TruthView, with_what: str) -> str | None:
        """Called at the onset of each contact."""
        return None

    def on_robot_pointed(self, truth: TruthView, x_m: float, y_m: float, z_m: float) -> str | None:
        """Called when the robot finishes a pointing gesture at a map point."""
        return None

    def on_finish(self, truth: TruthView | None, outcome: str) -> list[str]:
        """Called once when the trial ends; items decided at the end award here."""
        return []


class JudgeRegistry:
    """Judge types by name; each type has a parameter model and a factory."""

    def __init__(self) -> None:
        self._types: dict[str, type[Judge]] = {}

    def register(self, name: str, judge_type: type[Judge]) -> None:
        if name in self._types:
            raise ValueError(f"judge type {name!r} is already registered")
        self._types[name] = judge_type

    def names(self) -> list[str]:
        return sorted(self._types)

    def build(self, spec: Mapping[str, Any], ctx: JudgeContext) -> Judge:
        """A judge for ``spec`` (the item's ``judge`` mapping without ``after``)."""
        where = f"score sheet {ctx.sheet.task}/{ctx.sheet.rules}, item {ctx.item.id!r}"
        params = dict(spec)
        kind = params.pop("type", None)
        if kind is None:
            raise JudgeError(f"{where}: judge has no 'type' (known: {', '.join(self.names())})")
        judge_type = self._types.get(str(kind))
        if judge_type is None:
            raise JudgeError(
                f"{where}: unknown judge type {kind!r} (known: {', '.join(self.names())})"
            )
        try:
            parsed = judge_type.Params.model_validate(params)
        except ValidationError as exc:
            field, msg = first_error(exc, top="(judge)")
            raise JudgeError(f"{where}: judge {kind}: field {field}: {msg}") from exc
        try:
            return judge_type(parsed, ctx)  # type: ignore[call-arg]
        except (ValueError, UnknownPlace) as exc:
            raise JudgeError(f"{where}: judge {kind}: {exc}") from exc


class JudgeParams(BaseModel):
    """Base of judge parameter models: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True)


# --------------------------------------------------------------------------- built-in judges


class RobotPassedDoor(Judge):
    """The robot's centre crossed the door segment into the given side."""

    class Params(JudgeParams):
        door: str
        into: str = Field(description="inside | outside | a room name")

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        door = ctx.semantic_map.door(params.door)
        self.door = door.name
        self._ax, self._ay = door.a_m
        self._dx, self._dy = door.b_m[0] - door.a_m[0], door.b_m[1] - door.a_m[1]
        length2 = self._dx * self._dx + self._dy * self._dy
        if length2 < 1e-12:
            raise ValueError(f"door {door.name!r} has zero width")
        self._length2 = length2
        # Room on the left (+) and right (-) of the segment a->b.
        cx, cy = door.centre_m
        length = math.sqrt(length2)
        nx, ny = -self._dy / length, self._dx / length
        sides = {}
        for sign in (1, -1):
            room = ctx.semantic_map.room_at(
                cx + sign * DOOR_SIDE_PROBE_M * nx, cy + sign * DOOR_SIDE_PROBE_M * ny
            )
            sides[sign] = OUTSIDE if room is None else room.name
        self._wanted = {s: _side_matches(name, params.into) for s, name in sides.items()}
        if not any(self._wanted.values()):
            raise ValueError(
                f"door {door.name!r} separates {sides[1]!r} and {sides[-1]!r}; neither is "
                f"{params.into!r}"
            )
        self._into = params.into
        self._side = 0  # last non-zero side of the robot centre
        self._px = self._py = math.nan  # robot centre when it was last on that side

    def _cross(self, x: float, y: float) -> float:
        return self._dx * (y - self._ay) - self._dy * (x - self._ax)

    def on_step(self, truth: TruthView) -> str | None:
        x, y, _ = truth.robot_xyth()
        c = self._cross(x, y)
        side = 1 if c > 1e-9 else (-1 if c < -1e-9 else 0)
        if side == 0:
            return None
        previous, px, py = self._side, self._px, self._py
        self._side, self._px, self._py = side, x, y
        if previous == 0 or side == previous:
            return None
        # Where the centre's motion met the door line: it must pass between the jambs.
        c0 = self._cross(px, py)
        f = c0 / (c0 - c)
        mx, my = px + f * (x - px), py + f * (y - py)
        u = ((mx - self._ax) * self._dx + (my - self._ay) * self._dy) / self._length2
        if 0.0 <= u <= 1.0 and self._wanted[side]:
            return f"passed door {self.door} into {self._into}"
        return None


def _side_matches(side_name: str, into: str) -> bool:
    if into == "inside":
        return side_name != OUTSIDE
    return side_name == into


class RobotStoppedAt(Judge):
    """The robot stood still within ``within_m`` of a location for ``still_for_s``.

    Re-arms only after the robot has left the circle, so one long stop earns once.
    """

    class Params(JudgeParams):
        location: str
        within_m: float = Field(default=0.5, gt=0)
        still_for_s: float = Field(default=2.0, ge=0)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        pose = ctx.semantic_map.pose_of(params.location)
        self.location = params.location
        self._x, self._y = pose.x_m, pose.y_m
        self._r2 = params.within_m * params.within_m
        self._still_for_s = params.still_for_s
        self._still_since: float | None = None
        self._armed = True

    def on_step(self, truth: TruthView) -> str | None:
        x, y, _ = truth.robot_xyth()
        dx, dy = x - self._x, y - self._y
        inside = dx * dx + dy * dy <= self._r2
        if not inside:
            self._armed, self._still_since = True, None
            return None
        if not self._armed:
            return None
        v, w = truth.robot_speed()
        if abs(v) > STILL_LINEAR_MPS or abs(w) > STILL_ANGULAR_RADPS:
            self._still_since = None
            return None
        t = truth.t_s
        if self._still_since is None:
            self._still_since = t
        if t - self._still_since >= self._still_for_s - 1e-9:
            self._armed = False
            return f"stood still at {self.location} for {self._still_for_s:g} s"
        return None


class CollisionJudge(Judge):
    """Each contact onset of the robot with anything."""

    class Params(JudgeParams):
        with_kind: list[Literal["wall", "door", "furniture", "person"]] | None = Field(
            default=None, alias="with"
        )

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self._kinds = None if params.with_kind is None else frozenset(params.with_kind)

    def on_collision(self, truth: TruthView, with_what: str) -> str | None:
        kind = with_what.split(":", 1)[0]
        if self._kinds is not None and kind not in self._kinds:
            return None
        return f"touched {with_what}"


_CLAUSE_BREAK = re.compile(r"[.!?;:,\n]")
_REFEREE_WORD = re.compile(r"[a-z0-9]+(?:'[a-z]+)*")


def _referee_words(text: str) -> tuple[str, ...]:
    return tuple(_REFEREE_WORD.findall(text.lower()))


def referee_heard(text: str, phrase: str) -> bool:
    """The referee's own judge of speech: the phrase's words occur in order, adjacent and
    whole, inside one clause of ``text`` (no match across ``. ! ? ; : ,``); case is ignored,
    nothing else is forgiven. Deliberately independent of the robot's ``skills.matching``, so
    that loosening what the robot accepts cannot loosen what the referee awards."""
    wanted = _referee_words(phrase)
    if not wanted:
        return False
    n = len(wanted)
    for clause in _CLAUSE_BREAK.split(text):
        said = _referee_words(clause)
        if any(said[i : i + n] == wanted for i in range(len(said) - n + 1)):
            return True
    return False


class SaidContains(Judge):
    """The robot finished a sentence containing any of the phrases (:func:`referee_heard`)."""

    class Params(JudgeParams):
        any_of: list[str] = Field(min_length=1)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self._phrases = tuple(params.any_of)

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        for phrase in self._phrases:
            if referee_heard(text, phrase):
                return f'said "{phrase}"'
        return None


def default_registry() -> JudgeRegistry:
    """A registry with the built-in judge types."""
    reg = JudgeRegistry()
    reg.register("robot_passed_door", RobotPassedDoor)
    reg.register("robot_stopped_at", RobotStoppedAt)
    reg.register("collision", CollisionJudge)
    reg.register("said_contains", SaidContains)
    from sim_adapters.sim.judges_drinks import JUDGES as DRINK_JUDGES  # imports this module
    from sim_adapters.sim.judges_receptionist import JUDGES  # imports this module
    from sim_adapters.sim.judges_social import JUDGES as SOCIAL

    for name, judge_type in {**JUDGES, **SOCIAL, **DRINK_JUDGES}.items():
        reg.register(name, judge_type)
    return reg


# --------------------------------------------------------------------------- the referee


@dataclass(slots=True)
class _Slot:
    item: ScoreItem
    judge: Judge
    after: str | None


class SimReferee:
    """Implements :class:`executive.scoring.Referee` from the simulator's ground truth."""

    def __init__(
        self,
        sheet: ScoreSheet,
        semantic_map: SemanticMap,
        registry: JudgeRegistry | None = None,
        sink: EventSink | None = None,
    ) -> None:
        self.sheet = sheet
        self._sink: EventSink = sink if sink is not None else NullSink()
        registry = registry if registry is not None else default_registry()
        ids = {it.id for it in sheet.items}
        self._slots: list[_Slot] = []
        for item in sheet.items:
            if item.judge is None:
                continue
            spec = dict(item.judge)
            after = spec.pop("after", None)
            if after is not None and (after not in ids or after == item.id):
                raise JudgeError(
                    f"score sheet {sheet.task}/{sheet.rules}, item {item.id!r}: 'after' names "
                    f"{after!r}, which is not another item of the sheet"
                )
            ctx = JudgeContext(semantic_map, sheet, item)
            self._slots.append(_Slot(item, registry.build(spec, ctx), after))
        self._counts: dict[str, int] = {it.id: 0 for it in sheet.items}
        self._finished: ScoreSummary | None = None
        self._last_truth: TruthView | None = None

    def attach(self, sink: EventSink) -> None:
        self._sink = sink

    @property
    def counts(self) -> Mapping[str, int]:
        """How often each item has been awarded so far (capped at ``times``)."""
        return self._counts

    # world hooks ---------------------------------------------------------------
    def on_step(self, truth: TruthView) -> None:
        self._last_truth = truth
        self._offer(truth, (s.judge.on_step(truth) for s in self._slots))

    def on_robot_said(self, truth: TruthView, text: str) -> None:
        self._offer(truth, (s.judge.on_robot_said(truth, text) for s in self._slots))

    def on_collision(self, truth: TruthView, with_what: str) -> None:
        self._offer(truth, (s.judge.on_collision(truth, with_what) for s in self._slots))

    def on_robot_pointed(self, truth: TruthView, x_m: float, y_m: float, z_m: float) -> None:
        self._offer(truth, (s.judge.on_robot_pointed(truth, x_m, y_m, z_m) for s in self._slots))

    def _offer(self, truth: TruthView, notes: Iterator[str | None]) -> None:
        """Award each slot whose judge returned a note (``notes`` yields one per slot, in
        order; it is not evaluated once the trial is finished)."""
        if self._finished is not None:
            return
        for slot, note in zip(self._slots, notes, strict=True):
            if note is not None:
                self._award(slot, truth.t_s, note)

    def _award(self, slot: _Slot, t_s: float, note: str) -> None:
        item = slot.item
        if slot.after is not None and self._counts[slot.after] == 0:
            return
        if 0 <= item.times <= self._counts[item.id]:
            return
        self._counts[item.id] += 1
        self._sink.emit(
            Event(SCORE, t_s, {"item": item.id, "points": item.sign * item.points, "note": note})
        )

    # Referee protocol ---------------------------------------------------------
    def summary(self) -> ScoreSummary:
        return summarise(self.sheet, self._counts)

    def finish(self, t_s: float, outcome: str) -> ScoreSummary:
        if self._finished is not None:
            return self._finished
        for slot in self._slots:
            for note in slot.judge.on_finish(self._last_truth, outcome):
                self._award(slot, t_s, note)
        self._finished = self.summary()
        return self._finished
