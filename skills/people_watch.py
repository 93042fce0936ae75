"""Camera skills that keep the people model up to date: look for people, watch a spot, find a
free seat.

Each frame goes through :func:`skills.perception.camera.percept.perceive_frame`; every
percept with a position is associated with the nearest live track within :data:`ASSOCIATE_M`
(else it starts a new track). Seat occupancy is observed, never remembered: a seat is taken when
a person is seen on it (it is the nearest seat to them, within :data:`SEAT_TAKEN_M`) in the
frames taken while looking at it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import ClassVar

from executive import events
from executive.port import ActionHandle, CameraFrame, Capability, GoalStatus, Point3D
from executive.skill import ExecutionResult, SkillBehaviour
from executive.task import TaskContext
from skills.perception.camera.percept import PersonPercept, perceive_frame
from world_model.people import PersonTrack

ASSOCIATE_M = 0.45
"""A percept updates the nearest track within this distance [m] (less than the 0.65 m between
neighbouring sofa seats, so a guest sitting down beside the host does not move the host)."""
SEAT_TAKEN_M = 0.55
"""A person seen this close to a seat's centre occupies it [m]."""
SEAT_LOOK_HEIGHT_M = 0.9
"""Where the head aims on a seat (a seated person's chest) [m]."""


def nearest_seat(
    x_m: float, y_m: float, seats: Sequence[tuple[str, Point3D]]
) -> tuple[str, Point3D] | None:
    """The seat a person seen at (x, y) sits on: the nearest of ``seats`` within
    :data:`SEAT_TAKEN_M`, else ``None``. Only the nearest: a seated person is seen 0.1-0.3 m
    off their seat's centre (toward the camera), which can bring them within
    :data:`SEAT_TAKEN_M` of the neighbouring seat 0.65 m away too."""
    best, best_d = None, SEAT_TAKEN_M
    for seat in seats:
        d = math.hypot(seat[1].x_m - x_m, seat[1].y_m - y_m)
        if d <= best_d:
            best, best_d = seat, d
    return best


def seats_taken(
    points: Iterable[tuple[float, float]], seats: Sequence[tuple[str, Point3D]]
) -> set[str]:
    """The ids of the seats someone seen at one of ``points`` sits on (:func:`nearest_seat`)."""
    taken = set()
    for x, y in points:
        seat = nearest_seat(x, y, seats)
        if seat is not None:
            taken.add(seat[0])
    return taken


def associate(ctx: TaskContext, percepts: list[PersonPercept], t_s: float) -> list[PersonTrack]:
    """Update or add one people-model track per positioned percept; the tracks touched."""
    people = ctx.world.people
    used: set[int] = set()
    touched: list[PersonTrack] = []
    for percept in percepts:
        obs = percept.observation()
        if obs is None or obs.pose is None:
            continue
        best, best_d = None, ASSOCIATE_M
        for track in people:
            if track.id in used:
                continue
            d = math.hypot(track.pose.x_m - obs.pose.x_m, track.pose.y_m - obs.pose.y_m)
            if d < best_d:
                best, best_d = track, d
        track = people.update(best.id, obs, t_s) if best is not None else people.add(obs, t_s)
        used.add(track.id)
        touched.append(track)
    return touched


class _FrameSkill(SkillBehaviour):
    """Takes each new camera frame once and hands its percepts to :meth:`on_frame`."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.CAMERA,)

    def __init__(
        self, name: str, ctx: TaskContext, timeout_s: float, period_s: float = 0.0
    ) -> None:
        super().__init__(name, ctx, timeout_s)
        self.period_s = period_s
        self._last_stamp = -math.inf
        self._last_look_s = -math.inf

    def start(self) -> None:
        self._last_stamp = self._last_look_s = -math.inf

    def new_frame(self) -> CameraFrame | None:
        """The camera's newest frame if it is new (looked for at most every ``period_s``)."""
        now = self.ctx.now_s()
        if now - self._last_look_s < self.period_s - 1e-9:
            return None
        self._last_look_s = now
        frame = self.parts.camera.latest_frame()
        if frame is None or frame.stamp_s <= self._last_stamp:
            return None
        self._last_stamp = frame.stamp_s
        return frame

    def perceive(self) -> list[PersonTrack] | None:
        """The tracks seen in a new frame (``None``: no new frame yet)."""
        frame = self.new_frame()
        if frame is None:
            return None
        try:
            percepts = perceive_frame(frame)
        except ValueError as exc:
            self.feedback(f"bad camera frame: {exc}")
            return []
        return associate(self.ctx, percepts, self.ctx.now_s())


class WaitForPersonNear(_FrameSkill):
    """Watch the camera until someone is seen within ``within_m`` of ``point`` (x, y) [m];
    the track is kept in :attr:`person`. Waits on people, so the no-progress rule spares it."""

    waits_for_people: ClassVar[bool] = True

    def __init__(
        self,
        ctx: TaskContext,
        point: tuple[float, float],
        *,
        within_m: float = 1.5,
        name: str = "Wait for a person",
        timeout_s: float = 240.0,
        period_s: float = 0.5,
    ) -> None:
        super().__init__(name, ctx, timeout_s, period_s)
        self.point = point
        self.within_m = within_m
        self.person: PersonTrack | None = None

    def start(self) -> None:
        super().start()
        self.person = None
        self.feedback(f"watching ({self.point[0]:.1f}, {self.point[1]:.1f})")

    def step(self) -> ExecutionResult | None:
        tracks = self.perceive()
        for track in tracks or ():
            d = math.hypot(track.pose.x_m - self.point[0], track.pose.y_m - self.point[1])
            if d <= self.within_m:
                self.person = track
                return ExecutionResult.success(f"person {track.id} seen {d:.1f} m from the spot")
        return None


class FindFreeSeat(_FrameSkill):
    """Look at each seat of ``room`` in turn (nearest first) and keep the first one nobody is
    seen on in ``frames`` new frames; :attr:`seat` is its id, :attr:`seat_point` where to
    point. ``survey=True`` looks at every seat first (so everyone seated is in the people
    model) and then keeps the nearest free one. People seen on the way update the people
    model. Fails when every seat is taken."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.CAMERA, Capability.HEAD)

    def __init__(
        self,
        ctx: TaskContext,
        room: str,
        *,
        frames: int = 2,
        survey: bool = False,
        name: str = "Find a free seat",
        timeout_s: float = 30.0,
    ) -> None:
        super().__init__(name, ctx, timeout_s)
        self.room = room
        self.frames = frames
        self.survey = survey
        self._free: list[tuple[str, Point3D]] = []
        self.seat: str | None = None
        self.seat_point: Point3D | None = None
        self._queue: list[tuple[str, Point3D]] = []
        self._seats: list[tuple[str, Point3D]] = []
        self._head: ActionHandle[None] | None = None
        self._seen_frames = 0
        self._occupied = False
        self.occupancy: dict[str, bool] = {}

    def start(self) -> None:
        super().start()
        self.seat, self.seat_point, self.occupancy, self._free = None, None, {}, []
        self._seen: list[tuple[float, float]] = []
        self._surveyed: list[tuple[str, Point3D]] = []
        pose = self.parts.base.pose() if self.ctx.robot.base is not None else None
        seats = self.ctx.world.places.seats(self.room)
        if pose is not None:
            seats.sort(key=lambda s: math.hypot(s.pose.x_m - pose.x_m, s.pose.y_m - pose.y_m))
        self._queue = [(s.id, Point3D(s.pose.x_m, s.pose.y_m, SEAT_LOOK_HEIGHT_M)) for s in seats]
        self._seats = list(self._queue)
        self._next()

    def _decide_survey(self) -> None:
        """After looking at every seat: a seat is taken if anyone was seen on it at all."""
        self._free = []
        on = seats_taken(self._seen, self._surveyed)
        for seat, point in self._surveyed:
            taken = seat in on
            self.occupancy[seat] = taken
            if not taken:
                self._free.append((seat, point))
        self.ctx.emit(events.PERCEPTION, {"what": "seats", "occupancy": dict(self.occupancy)})
        self._surveyed = []

    def _next(self) -> None:
        self._head, self._seen_frames, self._occupied = None, 0, False
        if not self.survey:
            self._seen = []
        if self._queue:
            _, point = self._queue[0]
            self._head = self.track(self.parts.head.look_at(point))

    def step(self) -> ExecutionResult | None:
        if not self._queue and self.survey:
            self._decide_survey()
        if not self._queue and self._free:
            self.seat, self.seat_point = self._free[0]
            return ExecutionResult.success(f"{self.seat} is free")
        if not self._queue:
            return ExecutionResult.failure(
                f"no free seat in {self.room}: "
                + ", ".join(f"{s} taken" for s, busy in self.occupancy.items() if busy)
            )
        seat, point = self._queue[0]
        head = self._head
        if head is not None and head.status is GoalStatus.ACTIVE:
            self.new_frame()  # frames taken while the head moves do not count
            return None
        tracks = self.perceive()
        if tracks is None:
            return None
        self._seen.extend((round(t.pose.x_m, 2), round(t.pose.y_m, 2)) for t in tracks)
        if seat in seats_taken(((t.pose.x_m, t.pose.y_m) for t in tracks), self._seats):
            self._occupied = True
        self._seen_frames += 1
        if self._seen_frames < self.frames:
            return None
        self.occupancy[seat] = self._occupied
        self.ctx.emit(
            events.PERCEPTION,
            {"what": "seat", "seat": seat, "occupied": self._occupied, "people_xy": self._seen},
        )
        if not self._occupied and not self.survey:
            self.seat, self.seat_point = seat, point
            return ExecutionResult.success(f"{seat} is free")
        self._surveyed.append((seat, point))
        self._queue.pop(0)
        self._next()
        return None
