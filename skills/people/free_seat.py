"""``FindFreeSeat``: which seats of a room are taken, observed now, and a free one.

The skill turns the head to each seat of the room in the semantic map (nearest first) and
takes ``frames`` new frames of it through the shared tracker (:mod:`.sightings`). A seat is
taken when a tracked person is seen within :data:`SEAT_TAKEN_M` of its centre in any frame
of this survey (a seat next to the robot may show its occupant only in the look at the next
seat), sitting or not (someone standing on the spot blocks it too; the occupancy keeps
their posture so a task can tell the two apart). A seat with nobody on it is free only if
it was in view (:func:`seat_in_view`: in the image, within :data:`SEAT_RANGE_M`, not behind
a wall) in its own look; else it is "not seen" and never offered. Nothing is remembered
from earlier looks: guests swap seats and get up. When every seat has been looked at, the
people model's seat assignments of that room are set to what was observed (a seat seen free
is freed, one seen taken goes to its occupant's track, one not seen is left as it was), and
the nearest free seat is the result.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from executive import events
from executive.port import ActionHandle, CameraFrame, Capability, Point3D
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.people.sightings import PerceivingSkill, Sighting
from world_model.places import Seat

SEAT_TAKEN_M = 0.55
"""A person seen this close to a seat's centre takes it [m] (the sofa's seats are 0.65 m
apart)."""
SEAT_LOOK_HEIGHT_M = 0.9
"""Where the head aims on a seat: a seated person's chest [m]."""
SEAT_RANGE_M = 4.5
"""A seat farther than this from the camera is not judged [m]: the per-frame pipeline's
depth positions degrade past it, and a person there may be missed."""
OCCLUDED_M = 0.8
"""A depth reading this much nearer than the seat at its pixel means something (a wall)
hides it [m]."""


def seat_in_view(frame: CameraFrame, point: Point3D, max_range_m: float = SEAT_RANGE_M) -> bool:
    """Whether ``point`` (a seat at chest height) is in ``frame``'s image, within
    ``max_range_m`` of the camera and not behind something nearer than it (the depth at its
    pixel, when there is a reading, is not :data:`OCCLUDED_M` nearer)."""
    m = frame.camera_pose.matrix()
    p = m[:3, :3].T @ (np.array([point.x_m, point.y_m, point.z_m]) - m[:3, 3])
    if not 0.1 < p[2] <= max_range_m:
        return False
    k = frame.intrinsics
    u, v = k.fx_px * p[0] / p[2] + k.cx_px, k.fy_px * p[1] / p[2] + k.cy_px
    if not (0 <= u < k.width_px and 0 <= v < k.height_px):
        return False
    d = float(frame.depth_m[int(v), int(u)])
    return not (math.isfinite(d) and d < p[2] - OCCLUDED_M)


@dataclass(frozen=True, slots=True)
class SeatOccupancy:
    """What was seen on one seat: its occupant's track and posture, or nobody (``None``)."""

    seat: str
    track_id: int | None = None
    posture: str | None = None
    distance_m: float | None = None
    seen: bool = True
    """False: the seat was never in view within range (taken or not is unknown)."""

    @property
    def taken(self) -> bool:
        return self.track_id is not None


def nearest_seat(x_m: float, y_m: float, seats: Sequence[Seat]) -> Seat | None:
    """The seat a person seen at (x, y) is on: the nearest of ``seats`` within
    :data:`SEAT_TAKEN_M`, else ``None``. Only the nearest: a seated person is seen 0.1-0.3 m
    off their seat's centre (toward the camera), which can bring them within
    :data:`SEAT_TAKEN_M` of the neighbouring seat 0.65 m away too."""
    best, best_d = None, SEAT_TAKEN_M
    for seat in seats:
        d = math.hypot(seat.pose.x_m - x_m, seat.pose.y_m - y_m)
        if d <= best_d:
            best, best_d = seat, d
    return best


def seat_occupancy(
    seat: Seat, sightings: list[Sighting], seats: Sequence[Seat] = ()
) -> SeatOccupancy:
    """The seat's occupant among ``sightings`` (the nearest within :data:`SEAT_TAKEN_M`; on a
    tie the later sighting). With the room's ``seats``, a sighting counts only on the seat
    nearest to it (:func:`nearest_seat`): one person does not take two neighbouring seats."""
    best: Sighting | None = None
    best_d = SEAT_TAKEN_M
    for s in reversed(sightings):
        x, y = s.track.pose.x_m, s.track.pose.y_m
        if seats:
            on = nearest_seat(x, y, seats)
            if on is None or on.id != seat.id:
                continue
        d = math.hypot(x - seat.pose.x_m, y - seat.pose.y_m)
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
        self._in_view: set[str] = set()
        self._frames = 0

    def start(self) -> None:
        super().start()
        self.seat, self.seat_point, self.occupancy, self._looks = None, None, {}, []
        self._in_view = set()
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
            seen = self.look_when_still(self._head)
            if seen is None:
                return None
            frame, sightings = seen
            self._looks.extend(sightings)
            seat = self._queue[0]
            point = Point3D(seat.pose.x_m, seat.pose.y_m, SEAT_LOOK_HEIGHT_M)
            if seat_in_view(frame, point):
                self._in_view.add(seat.id)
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
        seats = places.seats(self.room)
        for seat in seats:
            occ = seat_occupancy(seat, live, seats)
            # an occupant seen from another seat's look counts; a seat with nobody seen is
            # free only if it was in view in its own look
            if not occ.taken:
                occ = replace(occ, seen=seat.id in self._in_view)
            self.occupancy[seat.id] = occ
        self._record()
        free = [sid for sid in self._order
                if not self.occupancy[sid].taken and self.occupancy[sid].seen]  # fmt: skip
        if not free:
            said = ", ".join(
                f"{o.seat} taken (person {o.track_id}, {o.posture})" if o.taken
                else f"{o.seat} not seen (out of view or past {SEAT_RANGE_M:g} m)"
                for o in self.occupancy.values()
            )  # fmt: skip
            return ExecutionResult.failure(f"no free seat seen in {self.room}: {said}")
        self.seat = next(s for s in places.seats(self.room) if s.id == free[0])
        self.seat_point = Point3D(self.seat.pose.x_m, self.seat.pose.y_m, SEAT_LOOK_HEIGHT_M)
        return ExecutionResult.success(f"{self.seat.id} is free")

    def _record(self) -> None:
        """Set the people model's seat assignments of this room to what was just seen."""
        people, now = self.ctx.world.people, self.ctx.now_s()
        for track in people:
            occ = self.occupancy.get(track.seat_id) if track.seat_id is not None else None
            if occ is not None and occ.seen and occ.track_id != track.id:
                people.assign_seat(track.id, None, now)
        for occ in self.occupancy.values():
            if occ.track_id is not None and occ.track_id in people:
                held = people.get(occ.track_id).seat_id
                other = self.occupancy.get(held) if held is not None else None
                if held != occ.seat and other is not None and other.track_id == occ.track_id:
                    continue  # one person seen on two seats keeps the first
                people.assign_seat(occ.track_id, occ.seat, now)
        seen = {s: {"track": o.track_id, "posture": o.posture, "seen": o.seen}
                for s, o in self.occupancy.items()}  # fmt: skip
        self.ctx.emit(events.PERCEPTION, {"what": "seats", "occupancy": seen})
