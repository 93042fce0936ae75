"""Navigation skills: drive to a named place or a pose, and guide a person there.

Both plan on the robot's own social costmap (:mod:`skills.navigation`) and drive with the
base's ``follow_path`` through :class:`~skills.driving.SocialDriver`; ``NavigateTo(...,
planner="base")`` hands the goal to the base's own planner instead (``navigate_to``, e.g.
Nav2 on a real robot). Targets are resolved when the skill starts, so a place learned during
the trial can be a target. Pre-emption cancels the goal.

Every navigation skill fails with a reason once its robot has made no progress for
``stall_s`` (:class:`~skills.driving.StallWatch`: it neither moved nor turned, whatever the
base's goal says), so a goal that hangs never outlasts the rulebook's 30 s no-progress rule;
time spent waiting on purpose (for a blocked way, for the guided person) counts as progress
each time the robot asks for what it waits for.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal

from executive import events
from executive.port import ActionHandle, Capability, GoalStatus, Pose2D
from executive.skill import ExecutionResult, SkillBehaviour
from executive.task import TaskContext
from skills.driving import NAV_STALL_S, SocialDriver, StallWatch
from skills.speech import speak
from world_model.people import PersonTrack, UnknownTrack

ASK_WAY_TEXT = "Excuse me, my way is blocked. Please clear the way for me."
ASK_WAY_PERIOD_S = 12.0
"""While its way is blocked the robot asks this often that it be cleared [s] (saying
something is also progress under the no-progress rule)."""

TRAIL_STEP_M = 0.1
TRAIL_RESTART_M = 0.5
"""A start farther than this from the end of :attr:`NavigateTo.trail_m` begins a new
trail [m]."""

PersonRef = int | str
"""A person: a people-model track id, or a name (case-insensitive)."""


def find_person(ctx: TaskContext, who: PersonRef) -> PersonTrack | None:
    """The track for ``who`` (id or name), or None when the people model has none."""
    people = ctx.world.people
    if isinstance(who, str):
        return people.by_name(who)
    try:
        return people.get(who)
    except UnknownTrack:
        return None


def describe(who: PersonRef) -> str:
    return who if isinstance(who, str) else f"person {who}"


def place_label(target: str | Pose2D) -> str:
    """A place's name, or a pose as ``(x, y)`` in metres, for behaviour names."""
    return target if isinstance(target, str) else f"({target.x_m:.1f}, {target.y_m:.1f})"


class NavigateTo(SkillBehaviour):
    """Drive to ``target``: a name from the semantic map, or a pose [m, rad].

    ``planner="social"`` (the default) plans around people and the laser's obstacles on the
    robot's costmap and replans when the path ahead gets blocked; ``"base"`` uses the base's
    ``navigate_to``. When the social path keeps failing it hands the goal to the base's
    planner once, within the same ``stall_s``. Succeeds within ``tolerance_m`` of the goal;
    fails with the reason when there is no way, the way stays blocked, the base gives up,
    or the robot has made no progress for ``stall_s``.
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.BASE,)

    def __init__(
        self,
        ctx: TaskContext,
        target: str | Pose2D,
        *,
        name: str | None = None,
        timeout_s: float = 90.0,
        tolerance_m: float = 0.2,
        tolerance_rad: float = 0.35,
        planner: Literal["social", "base"] = "social",
        stall_s: float = NAV_STALL_S,
    ) -> None:
        super().__init__(name or f"Navigate to {place_label(target)}", ctx, timeout_s)
        self.watch = StallWatch(stall_s)
        self.target = target
        self.tolerance_m = tolerance_m
        self.tolerance_rad = tolerance_rad
        self.planner = planner
        self.goal: Pose2D | None = None
        self.driver: SocialDriver | None = None
        self._handle: ActionHandle[None] | None = None
        self._failed: str | None = None
        self._asked_way_s = -math.inf
        self._fell_back = False
        self._planner = planner
        self.trail_m: list[tuple[float, float]] = []
        """Where the robot drove (x, y) [m], a point every :data:`TRAIL_STEP_M`: kept across
        restarts that go on from where it stopped (a retry), unlike the path of the last
        replan (after an aborted goal that is only what was left)."""

    def on_setup(self) -> None:
        if isinstance(self.target, str):
            self.ctx.world.places.pose_of(self.target)  # unknown names fail at setup, clearly

    def _note_trail(self) -> None:
        if self.ctx.robot.base is None:
            return
        pose = self.parts.base.pose()
        here = (pose.x_m, pose.y_m)
        if not self.trail_m or math.dist(self.trail_m[-1], here) >= TRAIL_STEP_M:
            self.trail_m.append(here)

    def start(self) -> None:
        if self.trail_m and self.ctx.robot.base is not None:
            pose = self.parts.base.pose()
            if math.dist(self.trail_m[-1], (pose.x_m, pose.y_m)) > TRAIL_RESTART_M:
                self.trail_m = []  # a new drive, not a retry
        self._note_trail()
        goal = (
            self.ctx.world.places.pose_of(self.target)
            if isinstance(self.target, str)
            else self.target
        )
        self.goal = goal
        self.ctx.emit(
            events.NAV_GOAL,
            {"x_m": goal.x_m, "y_m": goal.y_m, "theta_rad": goal.theta_rad,
             "kind": "navigate" if self.planner == "base" else "path",
             "target": self.target if isinstance(self.target, str) else None},
        )  # fmt: skip
        self._failed = None
        self.watch.restart(self.parts.base.pose(), self.ctx.now_s())
        self.planner, self._fell_back = self._planner, False
        if self.planner == "base":
            self._handle = self.track(
                self.parts.base.navigate_to(goal, self.tolerance_m, self.tolerance_rad)
            )
            return
        if self.driver is None:
            self.driver = SocialDriver(self.ctx, self.track)
        self.driver.replans = 0
        self._failed = self.driver.drive(goal, "start")

    def step(self) -> ExecutionResult | None:
        self._note_trail()
        self.watch.note_pose(self.parts.base.pose(), self.ctx.now_s())
        if self.planner == "base":
            h = self._handle
            assert h is not None
            if h.status is GoalStatus.ACTIVE:
                if h.message:
                    self.feedback(h.message)
                return self._unless_stalled(h.message)
            return self._finish(h.status.value, h.message)
        if self._failed is not None:
            return self._finish("FAILED", f"no path: {self._failed}")
        assert self.driver is not None
        state = self.driver.poll()
        if state == "running":
            h = self.driver.handle
            if h is not None and h.message:
                self.feedback(h.message)
            self._ask_for_way()
            if self.driver.waiting_since is not None:
                return self._unless_stalled("waiting for the way to clear")
            return self._unless_stalled(h.message if h is not None else "")
        if state == "arrived":
            return self._finish("SUCCEEDED", "goal reached")
        if not self._fell_back and self.goal is not None and "stayed blocked" not in state:
            # The social path keeps failing (the base stopped or got stuck): hand the goal to
            # the base's own planner once, which plans around what its laser sees.
            self._fell_back = True
            self.driver.cancel()
            self.ctx.emit(events.NAV_FEEDBACK, {"state": "base_planner", "message": state})
            self.planner = "base"
            self._handle = self.track(
                self.parts.base.navigate_to(self.goal, self.tolerance_m, self.tolerance_rad)
            )
            return None
        return self._finish("FAILED", state)

    def _ask_for_way(self) -> None:
        """While the robot is held up (waiting for a blocked way, or not moving), ask every
        ``ASK_WAY_PERIOD_S`` that the way be cleared, if the robot can speak."""
        assert self.driver is not None
        since = self.driver.held_up_since()
        if since is None:
            self._asked_way_s = -math.inf
            return
        now = self.ctx.now_s()
        if Capability.SPEECH_OUT not in self.ctx.robot.capabilities:
            return
        if now - self._asked_way_s >= ASK_WAY_PERIOD_S:
            self._asked_way_s = now
            self.feedback("waiting for the way to clear")
            self.track(speak(self.ctx, ASK_WAY_TEXT))
            if self.driver.waiting_since is not None:
                self.watch.note_progress(now)  # waiting on purpose, and saying so

    def _unless_stalled(self, doing: str) -> ExecutionResult | None:
        """None while the robot makes progress; else stop and fail, saying why."""
        stalled = self.watch.stalled(self.ctx.now_s())
        if stalled is None:
            return None
        if self.driver is not None:
            self.driver.cancel()
        self.cancel_handles()
        return self._finish("FAILED", f"{stalled} ({doing})" if doing else stalled)

    def _finish(self, status: str, message: str) -> ExecutionResult:
        self.ctx.emit(events.NAV_RESULT, {"status": status, "message": message})
        if status == "SUCCEEDED":
            pose, goal = self.parts.base.pose(), self.goal
            assert goal is not None
            off = math.hypot(pose.x_m - goal.x_m, pose.y_m - goal.y_m)
            if off > self.tolerance_m:
                return ExecutionResult.failure(
                    f"stopped {off:.2f} m from the goal (tolerance {self.tolerance_m} m)"
                )
            return ExecutionResult.success("arrived")
        return ExecutionResult.failure(f"navigation failed: {message}")

    def on_preempt(self) -> None:
        if self.driver is not None:
            self.driver.cancel()


class Guide(SkillBehaviour):
    """Lead ``person`` to ``place`` (a map name or a pose), checking they follow.

    The person follows while the people model has them within ``follow_max_m`` of the robot
    and not ahead of it (bearing from the robot's heading at least 90 deg, or closer than
    ``beside_m``). When they stop following, the robot stops, asks them to follow (if it can
    speak; again every ``call_period_s``) and waits; it drives on once they follow again, and
    fails after waiting ``wait_timeout_s`` in one go (each call counts as progress), and
    while driving once the robot has made no progress for ``stall_s``. The guided person's
    own proxemic layer is left out of the costmap (they walk right behind).
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.BASE,)

    def __init__(
        self,
        ctx: TaskContext,
        person: PersonRef,
        place: str | Pose2D,
        *,
        name: str | None = None,
        timeout_s: float = 240.0,
        follow_max_m: float = 3.0,
        beside_m: float = 1.0,
        wait_timeout_s: float = 30.0,
        call_period_s: float = 10.0,
        check_period_s: float = 0.5,
        call_text: str = "Please follow me.",
        stall_s: float = NAV_STALL_S,
    ) -> None:
        super().__init__(
            name or f"Guide {describe(person)} to {place_label(place)}", ctx, timeout_s
        )
        self.watch = StallWatch(stall_s)
        self.person = person
        self.place = place
        self.follow_max_m = follow_max_m
        self.beside_m = beside_m
        self.wait_timeout_s = wait_timeout_s
        self.call_period_s = call_period_s
        self.check_period_s = check_period_s
        self.call_text = call_text
        self.goal: Pose2D | None = None
        self.driver: SocialDriver | None = None
        self.waits = 0
        self._waiting_since: float | None = None
        self._called_at = -math.inf
        self._last_check = -math.inf
        self._failed: str | None = None

    def on_setup(self) -> None:
        if isinstance(self.place, str):
            self.ctx.world.places.pose_of(self.place)

    def start(self) -> None:
        self.goal = (
            self.ctx.world.places.pose_of(self.place) if isinstance(self.place, str) else self.place
        )
        self.driver = SocialDriver(self.ctx, self.track)
        self.watch.restart(self.parts.base.pose(), self.ctx.now_s())
        self._waiting_since: float | None = None
        self._called_at = -math.inf
        self._last_check = -math.inf
        self._failed: str | None = None
        self.waits = 0
        g = self.goal
        self.ctx.emit(
            events.NAV_GOAL,
            {"x_m": g.x_m, "y_m": g.y_m, "theta_rad": g.theta_rad, "kind": "guide",
             "target": self.place if isinstance(self.place, str) else None},
        )  # fmt: skip
        self._drive("start")

    def _drive(self, why: str) -> None:
        assert self.driver is not None and self.goal is not None
        track = find_person(self.ctx, self.person)
        exclude = (track.id,) if track is not None else ()
        self._failed = self.driver.drive(self.goal, why, exclude_ids=exclude)

    def following(self) -> str | None:
        """None while the person follows, else why not."""
        track = find_person(self.ctx, self.person)
        if track is None or track.expired(self.ctx.now_s()):
            return f"{describe(self.person)} is not in view"
        pose = self.parts.base.pose()
        dx, dy = track.pose.x_m - pose.x_m, track.pose.y_m - pose.y_m
        dist = math.hypot(dx, dy)
        if dist > self.follow_max_m:
            return f"{describe(self.person)} is {dist:.1f} m behind"
        bearing = math.atan2(dy, dx) - pose.theta_rad
        bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
        if dist > self.beside_m and abs(bearing) < math.pi / 2:
            return f"{describe(self.person)} is ahead of the robot"
        return None

    def _call(self) -> None:
        now = self.ctx.now_s()
        speech = self.ctx.robot.speech_out
        if speech is not None and now - self._called_at >= self.call_period_s:
            self._called_at = now
            self.ctx.emit(events.SAID, {"text": self.call_text})
            self.track(speech.say(self.call_text))
            self.watch.note_progress(now)  # waiting for the person on purpose, calling them

    def step(self) -> ExecutionResult | None:
        assert self.driver is not None
        if self._failed is not None:
            return ExecutionResult.failure(f"guiding failed: no path: {self._failed}")
        now = self.ctx.now_s()
        self.watch.note_pose(self.parts.base.pose(), now)
        if self._waiting_since is not None:
            if self.following() is None:
                self._waiting_since = None
                self.ctx.emit(events.NAV_FEEDBACK, {"state": "resumed", "message": "following"})
                self._drive("the person follows again")
                return None
            if now - self._waiting_since > self.wait_timeout_s:
                return ExecutionResult.failure(
                    f"{describe(self.person)} stopped following: waited "
                    f"{now - self._waiting_since:.0f} s ({self.following()})"
                )
            self._call()
            return self._unless_stalled("waiting for the person to follow")
        if now - self._last_check >= self.check_period_s:
            self._last_check = now
            lost = self.following()
            if lost is not None:
                self.driver.cancel()
                self.parts.base.stop()
                self._waiting_since = now
                self.waits += 1
                self.feedback(f"waiting: {lost}")
                self.ctx.emit(events.NAV_FEEDBACK, {"state": "waiting", "message": lost})
                self._call()
                return None
        state = self.driver.poll()
        if state == "running":
            self.feedback(f"guiding {describe(self.person)}")
            h = self.driver.handle
            return self._unless_stalled(h.message if h is not None else "")
        if state == "arrived":
            self.ctx.emit(events.NAV_RESULT, {"status": "SUCCEEDED", "message": "arrived"})
            return ExecutionResult.success(f"arrived with {describe(self.person)}")
        self.ctx.emit(events.NAV_RESULT, {"status": "FAILED", "message": state})
        return ExecutionResult.failure(f"guiding failed: {state}")

    def _unless_stalled(self, doing: str) -> ExecutionResult | None:
        """None while the robot makes progress; else stop and fail, saying why."""
        stalled = self.watch.stalled(self.ctx.now_s())
        if stalled is None:
            return None
        assert self.driver is not None
        self.driver.cancel()
        self.cancel_handles()
        reason = f"{stalled} ({doing})" if doing else stalled
        self.ctx.emit(events.NAV_RESULT, {"status": "FAILED", "message": reason})
        return ExecutionResult.failure(f"guiding failed: {reason}")

    def on_preempt(self) -> None:
        if self.driver is not None:
            self.driver.cancel()
