"""Gaze and pointing skills: look at a point or keep looking at a (moving) person, look where
the robot is going, point at a place or a person.

People come from the people model; a person's head is taken at
:data:`HEAD_HEIGHT_STANDING_M` (or :data:`HEAD_HEIGHT_SITTING_M` for a track whose posture is
sitting), led by ``lead_s`` of their tracked velocity to make up for the head's lag.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import ClassVar

import numpy as np

from executive import events
from executive.port import ActionHandle, Capability, GoalStatus, Point3D
from executive.skill import ExecutionResult, HandleSkill, SkillBehaviour
from executive.task import TaskContext
from skills.driving import point_ahead
from skills.navigate import PersonRef, describe, find_person
from world_model.people import PersonTrack, Posture

HEAD_HEIGHT_STANDING_M = 1.6
HEAD_HEIGHT_SITTING_M = 1.2
RETARGET_RAD = 0.02
"""A new head goal is sent when the target has moved this much as seen from the head [rad]."""


def head_point(track: PersonTrack, lead_s: float = 0.0) -> Point3D:
    """Where a tracked person's head is (led by ``lead_s`` of their velocity)."""
    vx, vy = track.velocity_mps or (0.0, 0.0)
    z = HEAD_HEIGHT_SITTING_M if track.posture is Posture.SITTING else HEAD_HEIGHT_STANDING_M
    return Point3D(track.pose.x_m + vx * lead_s, track.pose.y_m + vy * lead_s, z)


class _Gaze(SkillBehaviour):
    """Keeps one head goal alive, re-sent when the wanted point moves (not one per tick)."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.HEAD,)

    def __init__(self, name: str, ctx: TaskContext, timeout_s: float) -> None:
        super().__init__(name, ctx, timeout_s)
        self._head: ActionHandle[None] | None = None
        self._aim: tuple[float, float] | None = None  # bearing, elevation last sent [rad]

    def aim(self, point: Point3D) -> None:
        base = self.ctx.robot.base
        if base is not None:
            pose = base.pose()
            dx, dy = point.x_m - pose.x_m, point.y_m - pose.y_m
            aim = (math.atan2(dy, dx) - pose.theta_rad, math.atan2(point.z_m, math.hypot(dx, dy)))
        else:
            aim = (math.atan2(point.y_m, point.x_m), point.z_m)
        last = self._aim
        if last is not None:
            moved = max(abs(math.remainder(aim[0] - last[0], math.tau)), abs(aim[1] - last[1]))
            if moved < RETARGET_RAD:
                return
        self._aim = aim
        self._head = self.parts.head.look_at(point)
        if self._head.status is GoalStatus.FAILED:
            self.feedback(f"cannot look there: {self._head.message}")

    def release(self) -> None:
        if self._head is not None and self._head.status is GoalStatus.ACTIVE:
            self._head.cancel()
        self._head, self._aim = None, None

    def terminate(self, new_status: object) -> None:
        self.release()
        super().terminate(new_status)  # type: ignore[arg-type]


class LookAt(_Gaze):
    """Look at ``target``: a point in the map frame [m], or a person (track id or name).

    A point: one head goal, succeeding once reached. A person: keep the head on their head as
    they move, for ``duration_s`` (``None``: until pre-empted); fails when the person has not
    been seen for ``lost_s``.
    """

    def __init__(
        self,
        ctx: TaskContext,
        target: Point3D | PersonRef,
        *,
        name: str | None = None,
        duration_s: float | None = None,
        timeout_s: float | None = None,
        lead_s: float = 0.2,
        lost_s: float = 3.0,
    ) -> None:
        if isinstance(target, Point3D):
            label, default_timeout = "point", 5.0
        else:
            label = describe(target)
            default_timeout = math.inf if duration_s is None else duration_s + 5.0
        super().__init__(name or f"Look at {label}", ctx, timeout_s or default_timeout)
        self.target = target
        self.duration_s = duration_s
        self.lead_s = lead_s
        self.lost_s = lost_s

    def start(self) -> None:
        if isinstance(self.target, Point3D):
            t = self.target
            self.ctx.emit(events.LOOK_AT, {"x_m": t.x_m, "y_m": t.y_m, "z_m": t.z_m})
            self.aim(t)

    def step(self) -> ExecutionResult | None:
        if isinstance(self.target, Point3D):
            h = self._head
            assert h is not None
            if h.status is GoalStatus.ACTIVE:
                return None
            if h.status is GoalStatus.SUCCEEDED:
                return ExecutionResult.success("looking at the point")
            return ExecutionResult.failure(h.message or "look_at failed")
        track = find_person(self.ctx, self.target)
        now = self.ctx.now_s()
        if track is None:
            return ExecutionResult.failure(f"{describe(self.target)} is not in the people model")
        if now - track.last_seen_s > self.lost_s:
            return ExecutionResult.failure(
                f"lost {describe(self.target)}: not seen for {now - track.last_seen_s:.1f} s"
            )
        if self.duration_s is not None and self.elapsed_s >= self.duration_s:
            return ExecutionResult.success(f"looked at {describe(self.target)}")
        self.aim(head_point(track, self.lead_s))
        return None


class LookWhereGoing(_Gaze):
    """While the base moves, look where it is going; runs until pre-empted (put it in
    parallel with a navigation skill).

    With ``path`` (the planned path the robot drives, as an (N, 2) array in the map frame [m],
    or None when it has none): look at the point ``path_ahead_m`` along the path past the
    robot, which is where it will be about a second later (and at the goal near the end; the
    plan also turns the head before the base turns in place), at ``path_height_m`` (the floor
    that close is below the head's tilt range). Without a path: look at the
    floor ``ahead_m`` ahead along the motion, the heading turned by the turn rate over
    ``lead_s``.
    """

    def __init__(
        self,
        ctx: TaskContext,
        *,
        name: str | None = None,
        path: Callable[[], np.ndarray | None] | None = None,
        path_ahead_m: float = 1.0,
        path_height_m: float = 0.8,
        ahead_m: float = 1.5,
        lead_s: float = 0.75,
        height_m: float = 0.3,
        timeout_s: float = math.inf,
    ) -> None:
        super().__init__(name or "Look where going", ctx, timeout_s)
        self.path = path
        self.path_ahead_m = path_ahead_m
        self.path_height_m = path_height_m
        self.ahead_m = ahead_m
        self.lead_s = lead_s
        self.height_m = height_m

    requires: ClassVar[tuple[Capability, ...]] = (Capability.HEAD, Capability.BASE)

    def step(self) -> ExecutionResult | None:
        base = self.parts.base
        pose, vel = base.pose(), base.velocity()
        path = self.path() if self.path is not None else None
        here = np.array([pose.x_m, pose.y_m])
        ahead = point_ahead(path, here, self.path_ahead_m) if path is not None else None
        if ahead is not None and float(np.hypot(*(ahead - here))) > 0.2:
            self.aim(Point3D(float(ahead[0]), float(ahead[1]), self.path_height_m))
            return None
        heading = pose.theta_rad + vel.angular_radps * self.lead_s
        if vel.linear_mps < -0.05:
            heading += math.pi
        self.aim(
            Point3D(
                pose.x_m + self.ahead_m * math.cos(heading),
                pose.y_m + self.ahead_m * math.sin(heading),
                self.height_m,
            )
        )
        return None


class PointAt(HandleSkill):
    """Point at a place (a map name: furniture at its top, else 0.5 m up) or a person (at
    chest height, 1.2 m)."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.POINTING,)

    def __init__(
        self,
        ctx: TaskContext,
        target: str | PersonRef | Point3D,
        *,
        person: bool = False,
        name: str | None = None,
        timeout_s: float = 10.0,
    ) -> None:
        label = "point" if isinstance(target, Point3D) else describe(target)
        super().__init__(name or f"Point at {label}", ctx, timeout_s)
        self.target = target
        self.person = person or isinstance(target, int)

    def on_setup(self) -> None:
        if isinstance(self.target, str) and not self.person:
            self.ctx.world.places.pose_of(self.target)  # unknown names fail at setup

    def resolve(self) -> Point3D | str:
        t = self.target
        if isinstance(t, Point3D):
            return t
        if self.person:
            track = find_person(self.ctx, t)
            if track is None:
                return f"{describe(t)} is not in the people model"
            return Point3D(track.pose.x_m, track.pose.y_m, 1.2)
        assert isinstance(t, str)
        places = self.ctx.world.places
        pose = places.pose_of(t)
        z = places.furniture[t].height_m if t in places.furniture else 0.5
        return Point3D(pose.x_m, pose.y_m, z)

    def send(self) -> ActionHandle[None]:
        point = self.resolve()
        if isinstance(point, str):
            h: ActionHandle[None] = ActionHandle("point_at")
            h.fail(point)
            return h
        self.ctx.emit(events.POINT_AT, {"x_m": point.x_m, "y_m": point.y_m, "z_m": point.z_m})
        return self.parts.gestures.point_at(point)
