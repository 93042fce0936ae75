"""The Receptionist trees, one per rulebook year.

Every year is the same skeleton, ``receive -> learn -> guide -> seat -> introduce`` per guest;
what differs between years is a subtree chosen here by name, never a flag inside a skill:

- ``receive``: 2019-2025 wait at the door spot watching the entrance; 2026 waits at the start
  spot and goes to the guest at the door.
- ``learn``: name and drink (2025: and interest); confirmation questions except in 2026.
- ``guide``: to the living room, looking where it goes.
- ``seat``: look at the seats, point at one seen free, watch the guest sit on it.
- ``introduce``: to everyone present with name and drink, looking at the person introduced to
  (and the reverse, looking at the guest).
"""

from __future__ import annotations

from collections.abc import Callable

import py_trees
from py_trees.behaviour import Behaviour

from executive.idioms import retry, sequence
from executive.port import Point3D
from executive.task import TaskContext
from skills.gaze import LookWhereGoing
from skills.navigate import NavigateTo
from skills.speech import Say
from tasks.receptionist.params import ReceptionistParams
from tasks.receptionist.state import Person, Reception, head_of
from tasks.receptionist.steps import (
    AskGuest,
    FindHost,
    FindSeatFor,
    GoToGuest,
    LookAtSpot,
    PointAtSpot,
    SayNow,
    WatchDoor,
    WatchSeatTaken,
    introduction,
)
from tasks.receptionist.vocabulary import DRINKS, INTERESTS, NAMES

CONFIRMING_YEARS = ("2019", "2023", "2024", "2025")
"""Years whose rules allow confirmation questions (2026 forbids non-essential ones)."""


def optional(child: Behaviour) -> Behaviour:
    """Run ``child``; its failure does not stop the tree (the points are simply not earned)."""
    return py_trees.decorators.FailureIsSuccess(name=f"Try: {child.name}", child=child)


def while_moving(ctx: TaskContext, drive: Behaviour) -> Behaviour:
    """``drive`` with the head looking where the robot goes."""
    par = py_trees.composites.Parallel(
        name=f"{drive.name}, looking ahead",
        policy=py_trees.common.ParallelPolicy.SuccessOnSelected(children=[drive]),
    )
    par.add_children([drive, LookWhereGoing(ctx)])
    return par


# --------------------------------------------------------------------------- subtrees


def receive_at_door(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    """2019-2025: wait at the door spot, watching the entrance, and step up to the guest."""
    return sequence(
        f"Receive guest {i + 1} at the door",
        while_moving(ctx, retry(NavigateTo(ctx, p.wait_spot, name="Go to the door"), 2)),
        LookAtSpot(ctx, lambda: _door_point(ctx, p), name="Look at the entrance"),
        WatchDoor(ctx, st, i, p.door_spot),
        while_moving(ctx, GoToGuest(ctx, st, i)),
    )


def receive_from_start(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    """2026: wait at the start spot (where the bell is heard) and go to the guest at once."""
    return sequence(
        f"Receive guest {i + 1} from the start spot",
        while_moving(ctx, retry(NavigateTo(ctx, p.wait_spot, name="Back to the start spot"), 2)),
        LookAtSpot(ctx, lambda: _door_point(ctx, p), name="Look at the entrance"),
        WatchDoor(ctx, st, i, p.door_spot),
        while_moving(ctx, GoToGuest(ctx, st, i)),
    )


def _door_point(ctx: TaskContext, p: ReceptionistParams) -> Point3D:
    pose = ctx.world.places.pose_of(p.door_spot)
    return Point3D(pose.x_m, pose.y_m, 1.5)


def learn(ctx: TaskContext, st: Reception, i: int, rules: str, p: ReceptionistParams) -> Behaviour:
    confirm = rules in CONFIRMING_YEARS
    names = p.names or NAMES[rules]
    drinks = p.drinks or DRINKS
    steps: list[Behaviour] = [
        optional(LookAtSpot(ctx, lambda: head_of(ctx, st.guest(i)), name="Look at the guest")),
        Say(ctx, "Hello, welcome! I am the receptionist robot.", name=f"Greet guest {i + 1}"),
        AskGuest(ctx, st, i, "name", names, confirm=confirm),
        AskGuest(ctx, st, i, "drink", drinks, confirm=confirm),
    ]
    if rules == "2025":
        steps.append(AskGuest(ctx, st, i, "interest", p.interests or INTERESTS, confirm=confirm))
    steps.append(
        SayNow(
            ctx,
            lambda: f"Nice to meet you, {st.guest(i).name}. Please follow me.",
            name=f"Tell guest {i + 1} to follow",
        )  # fmt: skip
    )
    return sequence(f"Learn about guest {i + 1}", *steps)


def guide(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    return sequence(
        f"Guide guest {i + 1}",
        while_moving(ctx, retry(NavigateTo(ctx, p.living_room, name="Lead to the living room"), 2)),
    )


def seat(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    return sequence(
        f"Seat guest {i + 1}",
        FindSeatFor(ctx, st, p.room),
        PointAtSpot(ctx, lambda: st.seat_point, name="Point at the free seat"),
        Say(ctx, "Please take a seat there.", name="Offer the seat"),
        optional(WatchSeatTaken(ctx, st, i)),
    )


def introduce(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    """Introduce guest ``i`` to everyone present, and everyone present to the guest."""
    steps: list[Behaviour] = [optional(FindHost(ctx, st, p.room))]
    for k, other in enumerate(st.present_before(i)):
        steps.append(_introduce_pair(ctx, st, lambda i=i: st.guest(i), other, f"{i + 1}.{k}"))
    return sequence(f"Introduce guest {i + 1}", *steps)


def _introduce_pair(
    ctx: TaskContext, st: Reception, guest: Callable[[], Person], other: Person, tag: str
) -> Behaviour:
    return sequence(
        f"Introduce {tag}",
        optional(LookAtSpot(ctx, lambda: head_of(ctx, other), name=f"Look at {other.label}")),
        SayNow(ctx, lambda: introduction(guest(), other), name=f"Introduce to {other.label}"),
        optional(LookAtSpot(ctx, lambda: head_of(ctx, guest()), name="Look at the guest")),
        SayNow(ctx, lambda: introduction(other, guest()), name=f"Introduce {other.label}"),
    )


# --------------------------------------------------------------------------- years

Receive = Callable[[TaskContext, Reception, int, ReceptionistParams], Behaviour]
RECEIVE: dict[str, Receive] = {
    "2019": receive_at_door,
    "2023": receive_at_door,
    "2024": receive_at_door,
    "2025": receive_at_door,
    "2026": receive_from_start,
}


def build(ctx: TaskContext) -> Behaviour:
    """The tree of the context's rulebook year."""
    rules = ctx.rules
    p = ctx.params_of(ReceptionistParams)
    st = Reception(host=Person("host", name=p.host_name, drink=p.host_drink,
                               interest=p.host_interest))  # fmt: skip
    guests = []
    for i in range(p.guests):
        st.guest(i)
        guests.append(
            sequence(
                f"Guest {i + 1}",
                RECEIVE[rules](ctx, st, i, p),
                learn(ctx, st, i, rules, p),
                guide(ctx, st, i, p),
                seat(ctx, st, i, p),
                introduce(ctx, st, i, p),
            )
        )
    return sequence(f"Receptionist {rules}", *guests)
