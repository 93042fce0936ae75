"""``FindFreeSeat``: which seats of a room are taken, observed now, and a free one.

The skill turns the head to each seat of the room in the semantic map (nearest first) and
takes ``frames`` new frames of it through the shared tracker (:mod:`.sightings`). A seat is
taken when a tracked person is seen within :data:`SEAT_TAKEN_M` of its centre in any frame
of this survey (a seat next to the robot may show its occupant only in the look at the next
seat), sitting or not (someone standing on the spot blocks it too; the occupancy keeps
their posture so a task can tell the two apart). Nothing is remembered from earlier looks:
guests swap seats and get up. When every seat has been seen the people model's seat
assignments of that room are set to what was observed (a seat seen free is freed, one seen
taken goes to its occupant's track), and the nearest free seat is the result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from executive import events
from executive.port import ActionHandle, Capability, GoalStatus, Point3D
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.people.sightings import PerceivingSkill, Sighting
from world_model.places import Seat

SEAT_TAKEN_M = 0.55
"""A person seen this close to a seat's centre takes it [m] (the sofa's seats are 0.65 m
apart)."""
SEAT_LOOK_HEIGHT_M = 0.9
"""Where the head aims on a seat: a seated person's chest [m]."""


@dataclass(frozen=True, slots=True)
class SeatOccupancy:
    """What was seen on one seat: its occupant's track and posture, or nobody (``None``)."""

    seat: str
    track_id: int | None = None
    posture: str | None = None
    distance_m: float | None = None

    @property
    def taken(self) -> bool:
        return self.track_id is not None


def seat_occupancy(seat: Seat, sightings: list[Sighting]) -> SeatOccupancy:
    """The seat's occupant among ``sightings`` (the nearest within :data:`SEAT_TAKEN_M`; on a
    tie the later sighting)."""
    best: Sighting | None = None
    best_d = SEAT_TAKEN_M
    for s in reversed(sightings):
        d = math.hypot(s.track.pose.x_m - seat.pose.x_m, s.track.pose.y_m - seat.pose.y_m)
        if d <= best_d:
            best, best_d = s, d
    if best is None:
        return SeatOccupancy(seat.id)
    return SeatOccupancy(seat.id, best.track.id, best.track.posture.value, round(best_d, 2))


class FindFreeSeat(PerceivingSkill):
    """Look at every seat of ``room`` and keep the nearest free one (see the module).

    Results: :attr:`seat` (the free :class:`~world_model.places.Seat`), :attr:`seat_point`
    (where to point), :attr:`occupancy` (seat id -> :class:`SeatOccupancy`). Fails when the
    room has no seats, when every seat is taken (naming who is on each), or at the timeout.
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.CAMERA, Capability.HEAD)

    def __init__(
        self,
        ctx: TaskContext,
        room: str,
        *,
        frames: int = 4,
        name: str = "Find a free seat",
        timeout_s: float = 40.0,
    ) -> None:
        super().__init__(name, ctx, timeout_s)
        if frames < 1:
            raise ValueError(f"FindFreeSeat: frames must be >= 1, got {frames}")
        self.room = room
        self.frames = frames
        self.seat: Seat | None = None
        self.seat_point: Point3D | None = None
        self.occupancy: dict[str, SeatOccupancy] = {}
        self._queue: list[Seat] = []
        self._order: list[str] = []
        self._head: ActionHandle[None] | None = None
        self._looks: list[Sighting] = []
        self._frames = 0

    def start(self) -> None:
        super().start()
        self.seat, self.seat_point, self.occupancy, self._looks = None, None, {}, []
        seats = self.ctx.world.places.seats(self.room)
        base = self.ctx.robot.base
        if base is not None:
            pose = base.pose()
            seats.sort(key=lambda s: math.hypot(s.pose.x_m - pose.x_m, s.pose.y_m - pose.y_m))
        self._queue, self._order = seats, [s.id for s in seats]
        self._next()

    def _next(self) -> None:
        self._head, self._frames = None, 0
        if self._queue:
            seat = self._queue[0]
            self.feedback(f"looking at {seat.id}")
            point = Point3D(seat.pose.x_m, seat.pose.y_m, SEAT_LOOK_HEIGHT_M)
            self._head = self.track(self.parts.head.look_at(point))

    def step(self) -> ExecutionResult | None:
        if not self._order:
            return ExecutionResult.failure(f"no seats in {self.room} on the map")
        if self._queue:
            head = self._head
            if head is not None and head.status is GoalStatus.ACTIVE:
                self.look()  # frames taken while the head turns are tracked, not counted
                return None
            seen = self.look()
            if seen is None:
                return None
            self._looks.extend(seen[1])
            self._frames += 1
            if self._frames < self.frames:
                return None
            self._queue.pop(0)
            self._next()
            return None
        return self._decide()

    def _decide(self) -> ExecutionResult:
        places = self.ctx.world.places
        people = self.ctx.world.people
        live = [s for s in self._looks if s.track.id in people]
        for seat in places.seats(self.room):
            self.occupancy[seat.id] = seat_occupancy(seat, live)
        self._record()
        free = [sid for sid in self._order if not self.occupancy[sid].taken]
        if not free:
            taken = ", ".join(
                f"{o.seat} taken (person {o.track_id}, {o.posture})"
                for o in self.occupancy.values()
            )
            return ExecutionResult.failure(f"no free seat in {self.room}: {taken}")
        self.seat = next(s for s in places.seats(self.room) if s.id == free[0])
        self.seat_point = Point3D(self.seat.pose.x_m, self.seat.pose.y_m, SEAT_LOOK_HEIGHT_M)
        return ExecutionResult.success(f"{self.seat.id} is free")

    def _record(self) -> None:
        """Set the people model's seat assignments of this room to what was just seen."""
        people, now = self.ctx.world.people, self.ctx.now_s()
        for track in people:
            if track.seat_id in self.occupancy and (
                self.occupancy[track.seat_id].track_id != track.id
            ):
                people.assign_seat(track.id, None, now)
        for occ in self.occupancy.values():
            if occ.track_id is not None and occ.track_id in people:
                held = people.get(occ.track_id).seat_id
                if held != occ.seat and held in self.occupancy:
                    continue  # one person seen on two seats keeps the first
                people.assign_seat(occ.track_id, occ.seat, now)
        seen = {s: {"track": o.track_id, "posture": o.posture} for s, o in self.occupancy.items()}
        self.ctx.emit(events.PERCEPTION, {"what": "seats", "occupancy": seen})
