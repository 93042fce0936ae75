"""Test doubles for the executive: a robot with a manual clock, a referee and a session.

The clock's ``sleep_until`` just advances time and lets the fake parts catch up, so a
trial of minutes runs in milliseconds and is exactly repeatable.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import py_trees

from executive.events import SCORE, Event, EventSink, NullSink
from executive.port import ActionHandle, Capability, Twist2D, Utterance
from executive.scoring import ScoreItem, ScoreSheet, ScoreSummary, summarise
from executive.skill import ExecutionResult, HandleSkill, SkillBehaviour
from executive.task import TaskContext, TaskDefinition
from world_model.geometry import Point3D, Pose2D
from world_model.places import SemanticMap


class FakeClock:
    """Manual time [s]; ``sleep_until`` jumps there and notifies the parts."""

    def __init__(self, t0_s: float = 0.0) -> None:
        self.t_s = t0_s
        self.listeners: list[Callable[[float], None]] = []
        self.sleeps = 0

    def now_s(self) -> float:
        return self.t_s

    def sleep_until(self, t_s: float) -> None:
        self.sleeps += 1
        if t_s > self.t_s:
            self.t_s = t_s
        for listener in self.listeners:
            listener(self.t_s)

    def advance(self, dt_s: float) -> None:
        self.sleep_until(self.t_s + dt_s)


class FakeBase:
    """A base whose ``navigate_to`` handle succeeds (or fails) ``nav_time_s`` after the call,
    moving the pose linearly towards the goal meanwhile."""

    def __init__(self, clock: FakeClock, nav_time_s: float = 2.0, fail_with: str | None = None):
        self.clock = clock
        self.nav_time_s = nav_time_s
        self.fail_with = fail_with
        self._pose = Pose2D(0.0, 0.0, 0.0)
        self.goals: list[Pose2D] = []
        self.handles: list[ActionHandle[None]] = []
        self.cancels = 0
        self.stops = 0
        self._active: tuple[ActionHandle[None], float, Pose2D, Pose2D] | None = None
        clock.listeners.append(self._advance)

    def pose(self) -> Pose2D:
        return self._pose

    def set_pose(self, pose: Pose2D) -> None:
        self._pose = pose

    def velocity(self) -> Twist2D:
        return Twist2D()

    def navigate_to(
        self, goal: Pose2D, tolerance_m: float = 0.15, tolerance_rad: float = 0.3
    ) -> ActionHandle[None]:
        h: ActionHandle[None] = ActionHandle("navigate", on_cancel=self._on_cancel)
        h.feedback("planning")
        self.goals.append(goal)
        self.handles.append(h)
        self._active = (h, self.clock.now_s(), self._pose, goal)
        return h

    def follow_path(self, path: Sequence[Pose2D]) -> ActionHandle[None]:
        return self.navigate_to(path[-1])

    def set_velocity(self, cmd: Twist2D) -> None:
        return None

    def stop(self) -> None:
        self.stops += 1
        if self._active is not None:
            self._active[0].cancel()

    def _on_cancel(self) -> None:
        self.cancels += 1
        self._active = None

    def _advance(self, t_s: float) -> None:
        if self._active is None:
            return
        h, t0, a, b = self._active
        frac = min(1.0, (t_s - t0) / self.nav_time_s)
        self._pose = Pose2D(
            a.x_m + frac * (b.x_m - a.x_m),
            a.y_m + frac * (b.y_m - a.y_m),
            a.theta_rad + frac * (b.theta_rad - a.theta_rad),
        )
        if frac >= 1.0:
            self._active = None
            if self.fail_with is None:
                h.succeed()
            else:
                h.fail(self.fail_with)
        else:
            h.feedback(f"{(1.0 - frac) * self.nav_time_s:.1f} s to go")


class FakeSpeech:
    """Speech out: ``say`` succeeds after ``say_s``; speech in: ``listen`` hears nothing."""

    def __init__(self, clock: FakeClock, say_s: float = 1.0) -> None:
        self.clock = clock
        self.say_s = say_s
        self.said: list[str] = []
        self._pending: list[tuple[float, ActionHandle[Any]]] = []
        clock.listeners.append(self._advance)

    def say(self, text: str) -> ActionHandle[None]:
        self.said.append(text)
        h: ActionHandle[None] = ActionHandle("say")
        self._pending.append((self.clock.now_s() + self.say_s, h))
        return h

    def listen(self, timeout_s: float) -> ActionHandle[Utterance]:
        h: ActionHandle[Utterance] = ActionHandle("listen")
        self._pending.append((self.clock.now_s() + timeout_s, h))
        return h

    def _advance(self, t_s: float) -> None:
        keep = []
        for due, h in self._pending:
            if h.status.done:
                continue
            if t_s >= due:
                h.succeed()
            else:
                keep.append((due, h))
        self._pending = keep


class FakeSignals:
    def __init__(self) -> None:
        self.clearance_m = 0.5

    def door_clearance_m(self) -> float:
        return self.clearance_m

    def start_button_pressed(self) -> bool:
        return False


class FakeHead:
    def pan_tilt_rad(self) -> tuple[float, float]:
        return (0.0, 0.0)

    def set_pan_tilt(self, pan_rad: float, tilt_rad: float) -> ActionHandle[None]:
        h: ActionHandle[None] = ActionHandle("pan_tilt")
        h.succeed()
        return h

    def look_at(self, target: Point3D) -> ActionHandle[None]:
        return self.set_pan_tilt(0.0, 0.0)


class FakeRobot:
    """Implements RobotPort; ``parts`` picks which parts exist (default base and speech)."""

    def __init__(
        self,
        clock: FakeClock | None = None,
        parts: Sequence[str] = ("base", "speech_out", "speech_in", "signals"),
        nav_time_s: float = 2.0,
        nav_fail_with: str | None = None,
    ) -> None:
        self.name = "fakebot"
        self.clock = clock or FakeClock()
        self.base = FakeBase(self.clock, nav_time_s, nav_fail_with) if "base" in parts else None
        speech = FakeSpeech(self.clock)
        self.speech_out = speech if "speech_out" in parts else None
        self.speech_in = speech if "speech_in" in parts else None
        self.speech = speech
        self.head = FakeHead() if "head" in parts else None
        self.laser = None
        self.camera = None
        self.gestures = None
        self.signals = FakeSignals() if "signals" in parts else None
        caps = set()
        if self.base is not None:
            caps.add(Capability.BASE)
        if self.head is not None:
            caps.add(Capability.HEAD)
        if self.speech_out is not None:
            caps.add(Capability.SPEECH_OUT)
        if self.speech_in is not None:
            caps.add(Capability.SPEECH_IN)
        if self.signals is not None:
            caps.add(Capability.DOOR_SENSOR)
        self.capabilities = frozenset(caps)


def sheet(time_limit_s: float = 60.0) -> ScoreSheet:
    return ScoreSheet(
        task="fake",
        rules="2026",
        time_limit_s=time_limit_s,
        items=(
            ScoreItem(id="arrive", kind="main", points=100, what="arrive"),
            ScoreItem(id="bump", kind="penalty", points=20, what="bump into something"),
        ),
    )


class FakeReferee:
    """Counts awards; ``award`` emits a SCORE event into the attached sink."""

    def __init__(self, score_sheet: ScoreSheet, clock: FakeClock) -> None:
        self.sheet = score_sheet
        self.clock = clock
        self.counts: dict[str, int] = {}
        self.sink: EventSink = NullSink()
        self.finished: list[tuple[float, str]] = []

    def award(self, item: str) -> None:
        self.counts[item] = self.counts.get(item, 0) + 1
        it = self.sheet.item(item)
        self.sink.emit(
            Event(SCORE, self.clock.now_s(), {"item": item, "points": it.sign * it.points})
        )

    def summary(self) -> ScoreSummary:
        return summarise(self.sheet, self.counts)

    def finish(self, t_s: float, outcome: str) -> ScoreSummary:
        self.finished.append((t_s, outcome))
        return self.summary()


class FakeSession:
    """AdapterSession over a FakeRobot and (optionally) a FakeReferee."""

    def __init__(self, robot: FakeRobot, referee: FakeReferee | None = None) -> None:
        self.robot = robot
        self.referee = referee
        self.sinks: list[EventSink] = []
        self.closed = False

    def semantic_map(self) -> SemanticMap:
        return SemanticMap()

    def attach(self, sink: EventSink) -> None:
        self.sinks.append(sink)
        if self.referee is not None:
            self.referee.sink = sink

    def describe(self) -> dict[str, Any]:
        return {"name": "fake arena", "bounds_m": [0.0, 0.0, 5.0, 4.0], "walls": [[0, 0, 5, 0]]}

    def close(self) -> None:
        self.closed = True


def task(build: Callable[[TaskContext], py_trees.behaviour.Behaviour], time_limit_s: float = 60.0):  # type: ignore[no-untyped-def]
    """A TaskDefinition around ``build`` with the fake score sheet."""
    s = sheet(time_limit_s)
    return TaskDefinition(
        name="fake",
        title="Fake task",
        rules=("2026",),
        default_scenario="none",
        build_tree=build,
        score_sheet=lambda rules: s,
    )


# ------------------------------------------------------------------ skills for tests


class Idle(SkillBehaviour):
    """Runs until its timeout; counts lifecycle calls."""

    def __init__(self, ctx: TaskContext, name: str = "Idle", timeout_s: float = 1e6) -> None:
        super().__init__(name, ctx, timeout_s)
        self.starts = 0
        self.preempts = 0
        self.terminated: list[py_trees.common.Status] = []

    def start(self) -> None:
        self.starts += 1

    def on_preempt(self) -> None:
        self.preempts += 1

    def terminate(self, new_status: py_trees.common.Status) -> None:
        self.terminated.append(new_status)
        super().terminate(new_status)


class WaitForPerson(Idle):
    """Waits on people until ``until_s`` on the clock, then succeeds."""

    waits_for_people = True

    def __init__(self, ctx: TaskContext, until_s: float, name: str = "Wait for person") -> None:
        super().__init__(ctx, name)
        self.until_s = until_s

    def step(self) -> ExecutionResult | None:
        return ExecutionResult.success("person came") if self.ctx.now_s() >= self.until_s else None


class SucceedAfter(Idle):
    def __init__(self, ctx: TaskContext, after_s: float, name: str = "Succeed later") -> None:
        super().__init__(ctx, name)
        self.after_s = after_s

    def step(self) -> ExecutionResult | None:
        return ExecutionResult.success("done") if self.elapsed_s >= self.after_s else None


class FailNow(Idle):
    def __init__(self, ctx: TaskContext, reason: str = "it broke", name: str = "Fail") -> None:
        super().__init__(ctx, name)
        self.reason = reason

    def step(self) -> ExecutionResult | None:
        return ExecutionResult.failure(self.reason)


class Boom(Idle):
    def step(self) -> ExecutionResult | None:
        raise ZeroDivisionError("boom in a skill")


class Drive(HandleSkill):
    """Navigate to a fixed goal."""

    requires = (Capability.BASE,)

    def __init__(
        self, ctx: TaskContext, goal: Pose2D, name: str = "Drive", timeout_s: float = 30.0
    ) -> None:
        super().__init__(name, ctx, timeout_s)
        self.goal = goal
        self.preempts = 0

    def send(self) -> ActionHandle[None]:
        return self.ctx.robot.base.navigate_to(self.goal)  # type: ignore[union-attr]

    def on_preempt(self) -> None:
        self.preempts += 1


class AwardItem(SkillBehaviour):
    """Asks the fake referee to award ``item`` and succeeds."""

    def __init__(self, ctx: TaskContext, referee: FakeReferee, item: str) -> None:
        super().__init__(f"Award {item}", ctx, 5.0)
        self.referee = referee
        self.item = item

    def step(self) -> ExecutionResult | None:
        self.referee.award(self.item)
        return ExecutionResult.success("awarded")


def bound_ctx(robot: FakeRobot, sink: EventSink | None = None) -> TaskContext:
    """A context bound to ``robot`` (world model: a stand-in object)."""
    ctx = TaskContext("fake", "2026")
    ctx.bind(robot, object(), sink or NullSink())  # type: ignore[arg-type]
    return ctx


def tick_until(
    tree: py_trees.trees.BehaviourTree,
    clock: FakeClock,
    done: Callable[[], bool],
    dt_s: float = 0.1,
    max_ticks: int = 10_000,
) -> int:
    """Tick ``tree`` every ``dt_s`` of fake time until ``done()``; returns ticks."""
    for n in range(1, max_ticks + 1):
        tree.tick()
        if done():
            return n
        clock.advance(dt_s)
    raise AssertionError(f"not done after {max_ticks} ticks")


class Scripted(Idle):
    """Each run ends with the next of ``results`` ("S" or "F") after ``after_s``."""

    def __init__(
        self, ctx: TaskContext, results: Sequence[str], name: str = "Scripted", after_s: float = 0.0
    ) -> None:
        super().__init__(ctx, name)
        self.results = list(results)
        self.after_s = after_s
        self._current = "F"

    def start(self) -> None:
        super().start()
        self._current = self.results.pop(0) if self.results else "F"

    def step(self) -> ExecutionResult | None:
        if self.elapsed_s < self.after_s:
            return None
        if self._current == "S":
            return ExecutionResult.success(f"{self.name} run {self.starts} ok")
        return ExecutionResult.failure(f"{self.name} run {self.starts} failed")
