"""What the Receptionist tree learns during a trial, shared by its steps.

Only what the robot perceived or was told: people-model track ids from its camera, names,
drinks and interests from what it heard, the seat it saw free. Never the scenario.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from executive.port import Point3D
from executive.task import TaskContext
from world_model.people import PersonTrack, Role

HEAD_STANDING_M = 1.6
HEAD_SEATED_M = 1.2


@dataclass(slots=True)
class Person:
    """One person the robot introduces: the host (told before the test) or a guest."""

    label: str
    name: str | None = None
    drink: str | None = None
    interest: str | None = None
    track_id: int | None = None
    seated: bool = False
    traits: dict[str, str] = field(default_factory=dict)
    """What the camera saw of them at the door: ``{"top": colour, "trousers": colour,
    "hair": colour}`` (each when seen)."""


@dataclass(slots=True)
class Reception:
    """The trial's shared memory: the host, the guests in order of arrival, the offered seat."""

    host: Person
    guests: list[Person] = field(default_factory=list)
    seat_point: Point3D | None = None
    seat_id: str | None = None

    def guest(self, index: int) -> Person:
        while len(self.guests) <= index:
            self.guests.append(Person(label=f"guest {len(self.guests) + 1}"))
        return self.guests[index]

    def present_before(self, index: int) -> list[Person]:
        """Who guest ``index`` is introduced to: the host and the earlier guests."""
        return [self.host, *self.guests[:index]]


def track_of(ctx: TaskContext, person: Person) -> PersonTrack | None:
    """The person's people-model track, if the robot has one."""
    if person.track_id is None or person.track_id not in ctx.world.people:
        return None
    return ctx.world.people.get(person.track_id)


def head_of(ctx: TaskContext, person: Person) -> Point3D | None:
    """Where the person's head is, from their track."""
    track = track_of(ctx, person)
    if track is None:
        return None
    z = HEAD_SEATED_M if person.seated else HEAD_STANDING_M
    return Point3D(track.pose.x_m, track.pose.y_m, z)


def remember(ctx: TaskContext, person: Person, track: PersonTrack, role: Role) -> None:
    """Tie ``person`` to ``track`` in the people model (moving the name off an older track)."""
    people = ctx.world.people
    now = ctx.now_s()
    if person.track_id is not None and person.track_id != track.id and person.track_id in people:
        people.remove(person.track_id, now)
    person.track_id = track.id
    if person.name is not None:
        holder = people.by_name(person.name)
        if holder is not None and holder.id != track.id:
            people.remove(holder.id, now)
    people.identify(
        track.id, name=person.name, favourite_drink=person.drink, interest=person.interest,
        role=role, t_s=now,
    )  # fmt: skip
