"""The Receptionist trees, one per rulebook year.

Every year is the same skeleton, ``receive -> learn -> guide -> seat -> introduce`` per guest;
what differs between years is a subtree chosen here by name, never a flag inside a skill:

- ``receive``: 2019-2025 wait at the door spot watching the entrance; 2026 waits at the start
  spot and goes to the guest at the door.
- ``learn``: name and drink (2025: and interest); confirmation questions except in 2026.
- ``guide``: to the living room, looking where it goes.
- ``seat``: look at the seats, point at one seen free, watch the guest sit on it.
- ``introduce``: to everyone present with name and drink (first moving closer when someone is
  far), looking at the person introduced to (and the reverse, looking at the guest).

After the guests, per year (``FINISH``): 2026 asks the host to show the way to the bag drop
area (the robot has no arm to take the bag) and follows them there; other years nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import py_trees
from py_trees.behaviour import Behaviour

from executive.idioms import retry, selector, sequence
from executive.port import Point3D
from executive.task import TaskContext
from skills.dialogue.ask import Topic
from skills.gaze import LookWhereGoing
from skills.navigate import NavigateTo
from skills.objects import FindObjectsOnTable
from skills.rules import AskForExtraTime, AskForHelp, TimeRunningOut
from skills.speech import Say
from tasks.receptionist.drinks import TellDrinkPosition
from tasks.receptionist.follow import FollowHost, GoNearPerson, ask_for_the_way
from tasks.receptionist.host import IdentifyHost
from tasks.receptionist.params import ReceptionistParams
from tasks.receptionist.state import Person, Reception, head_of
from tasks.receptionist.steps import (
    ApproachGroup,
    AskGuest,
    DescribeAtDoor,
    FaceFollower,
    FindFollower,
    FindSeatFor,
    GoToGuest,
    LookAtSpot,
    PointAtSpot,
    SayNow,
    SeatStillFree,
    StepBack,
    WatchDoor,
    WatchSeatTaken,
    descriptions,
    introduction,
    shared_interest,
)
from tasks.receptionist.vocabulary import DRINKS, INTERESTS, NAMES

CONFIRMING_YEARS = ("2019", "2023", "2024", "2025")
DESCRIBING_YEARS = ("2023", "2024", "2025", "2026")
"""Years whose sheets reward describing the 1st guest to the 2nd."""
"""Years whose rules allow confirmation questions (2026 forbids non-essential ones)."""


def optional(child: Behaviour) -> Behaviour:
    """Run ``child``; its failure does not stop the tree (the points are simply not earned)."""
    return py_trees.decorators.FailureIsSuccess(name=f"Try: {child.name}", child=child)


def while_moving(ctx: TaskContext, drive: Behaviour, name: str | None = None) -> Behaviour:
    """``drive`` with the head looking where the robot goes: along the path it planned."""
    par = py_trees.composites.Parallel(
        name=name or f"{drive.name}, looking ahead",
        policy=py_trees.common.ParallelPolicy.SuccessOnSelected(children=[drive]),
    )
    par.add_children([drive, LookWhereGoing(ctx, path=_planned_path(drive))])
    return par


def _planned_path(drive: Behaviour) -> Callable[[], np.ndarray | None]:
    """The path the running navigation skill inside ``drive`` drives along, if any."""
    navs = [b for b in drive.iterate() if isinstance(b, NavigateTo)]

    def path() -> np.ndarray | None:
        for nav in navs:
            if nav.status is py_trees.common.Status.RUNNING and nav.driver is not None:
                return nav.driver.path_m
        return None

    return path


# --------------------------------------------------------------------------- subtrees


def receive_at_door(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    """2019-2025: wait at the door spot, watching the entrance, and step up to the guest."""
    return _receive(ctx, st, i, p, f"Receive guest {i + 1} at the door", "Go to the door", None)


def receive_from_start(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    """2026: wait at the start spot (where the bell is heard) and go to the guest at once."""
    return _receive(
        ctx, st, i, p, f"Receive guest {i + 1} from the start spot", "Back to the start spot",
        f"Go to guest {i + 1} at once",
    )  # fmt: skip


def _receive(
    ctx: TaskContext,
    st: Reception,
    i: int,
    p: ReceptionistParams,
    title: str,
    wait_name: str,
    go_name: str | None,
) -> Behaviour:
    """Both receptions: drive to the waiting spot, look at the entrance, watch the door, then
    go to the guest (the years differ in where they wait and in their wording)."""
    return sequence(
        title,
        while_moving(ctx, retry(NavigateTo(ctx, p.wait_spot, name=wait_name), 2)),
        LookAtSpot(ctx, lambda: _door_point(ctx, p), name="Look at the entrance"),
        _watch_door(ctx, st, i, p),
        while_moving(ctx, GoToGuest(ctx, st, i), name=go_name),
    )


def _watch_door(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    """Watch the door; when nobody comes, ask for help finding the guest and watch again."""
    return selector(
        f"Find guest {i + 1}",
        WatchDoor(ctx, st, i, p.door_spot),
        sequence(
            f"Help to find guest {i + 1}",
            AskForHelp(ctx, "find the guest", "Please ask the guest to stand at the door."),
            WatchDoor(ctx, st, i, p.door_spot),
        ),
    )


def _door_point(ctx: TaskContext, p: ReceptionistParams) -> Point3D:
    pose = ctx.world.places.pose_of(p.door_spot)
    return Point3D(pose.x_m, pose.y_m, 1.5)


def ask(
    ctx: TaskContext, st: Reception, i: int, topic: Topic, vocab: Sequence[str], confirm: bool
) -> Behaviour:
    """Ask for one fact; if the answer stays unclear, ask loudly for help and ask again."""
    what = {"name": "your name", "drink": "your favourite drink", "interest": "your interest"}
    return selector(
        f"Learn the {topic} of guest {i + 1}",
        AskGuest(ctx, st, i, topic, vocab, confirm=confirm),
        sequence(
            f"Help with the {topic} of guest {i + 1}",
            AskForHelp(ctx, f"understand {what[topic]}", "Please say it slowly, in one word."),
            AskGuest(ctx, st, i, topic, vocab, confirm=confirm),
        ),
    )


def greet(ctx: TaskContext, st: Reception, i: int, rules: str) -> Behaviour:
    """Look at the guest and welcome them; the 1st guest (in years whose sheets reward
    describing them to the 2nd) is looked at over several frames meanwhile, for their
    clothes and hair."""
    welcome = Say(ctx, "Hello, welcome! I am the receptionist robot.",
                  name=f"Welcome guest {i + 1}")  # fmt: skip
    if i == 0 and rules in DESCRIBING_YEARS:
        both = py_trees.composites.Parallel(
            name=f"Welcome guest {i + 1}, looking at them",
            policy=py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True),
        )
        both.add_children([welcome, optional(DescribeAtDoor(ctx, st, i))])
        welcome = both
    return sequence(
        f"Greet guest {i + 1}",
        optional(LookAtSpot(ctx, lambda: head_of(ctx, st.guest(i)), name="Look at the guest")),
        welcome,
    )


def follow_me(ctx: TaskContext, st: Reception, i: int) -> Behaviour:
    return SayNow(
        ctx,
        lambda: f"Nice to meet you, {st.guest(i).name}. Please follow me.",
        name=f"Tell guest {i + 1} to follow",
    )


def describe_first(ctx: TaskContext, st: Reception, i: int) -> Behaviour:
    """Tell guest ``i`` (the 2nd or later) what the 1st guest looks like, one trait per
    sentence, from what the camera saw at the door."""
    return sequence(
        f"Describe guest 1 to guest {i + 1}",
        *(
            SayNow(ctx, lambda k=k: _trait(st, k), name=f"Describe trait {k + 1}")
            for k in range(TRAITS)
        ),
    )


TRAITS = 3
"""Visual attributes the robot can tell: the top's and the trousers' colours, the hair's."""


def _trait(st: Reception, k: int) -> str:
    said = descriptions(st.guest(0))
    if k < len(said):
        return ("The first guest is here already. " if k == 0 else "") + said[k]
    return "That is all I saw." if k == len(said) else "I will introduce you."


def learn(ctx: TaskContext, st: Reception, i: int, rules: str, p: ReceptionistParams) -> Behaviour:
    """2019-2024, 2026: name and drink at the door (from 2023: describing guest 1 to guest 2)."""
    confirm = rules in CONFIRMING_YEARS
    steps = [
        greet(ctx, st, i, rules),
        ask(ctx, st, i, "name", p.names or NAMES[rules], confirm),
        ask(ctx, st, i, "drink", p.drinks or DRINKS, confirm),
    ]
    if i > 0 and rules in DESCRIBING_YEARS:
        steps.append(describe_first(ctx, st, i))
    return sequence(f"Learn about guest {i + 1}", *steps, follow_me(ctx, st, i))


def learn_2025(
    ctx: TaskContext, st: Reception, i: int, rules: str, p: ReceptionistParams
) -> Behaviour:
    """2025: name and interest at the door, then the drink at the beverage table (asked
    facing the guest, who followed behind)."""
    to_table = NavigateTo(ctx, p.beverage_spot, name="Lead to the beverage table")
    look = FindObjectsOnTable(ctx, p.beverage_spot, name="Look at the drinks")
    return sequence(
        f"Learn about guest {i + 1} (2025)",
        greet(ctx, st, i, rules),
        ask(ctx, st, i, "name", p.names or NAMES[rules], True),
        ask(ctx, st, i, "interest", p.interests or INTERESTS, True),
        *([describe_first(ctx, st, i)] if i > 0 else []),
        follow_me(ctx, st, i),
        while_moving(ctx, retry(to_table, 2)),
        Say(ctx, "Here are the drinks.", name="Show the drinks"),
        optional(look),
        turn_to_follower(ctx, st, i, to_table),
        ask(ctx, st, i, "drink", p.drinks or DRINKS, True),
        TellDrinkPosition(ctx, st, i, look),
        SayNow(
            ctx,
            lambda: f"Thank you. Let me take you to the living room, {st.guest(i).name}.",
            name=f"Tell guest {i + 1} about the living room",
        ),
    )


def turn_to_follower(ctx: TaskContext, st: Reception, i: int, drive: NavigateTo) -> Behaviour:
    """Turn to the guest who followed (they stand behind the robot), see them and look at
    them, so that the next question is asked to them and not to whoever is in front."""
    return optional(
        sequence(
            f"Turn to guest {i + 1}",
            FaceFollower(ctx, drive, i),
            FindFollower(ctx, st, i),
            LookAtSpot(ctx, lambda: head_of(ctx, st.guest(i)), name="Look at the guest"),
        )
    )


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
        optional(
            selector(
                "Seat still free, or another",
                SeatStillFree(ctx, st, p.room),
                sequence(
                    "Offer another seat",
                    FindSeatFor(ctx, st, p.room),
                    PointAtSpot(ctx, lambda: st.seat_point, name="Point at another seat"),
                ),
            )
        ),
        Say(ctx, "Please take a seat there.", name="Offer the seat"),
        optional(LookAtSpot(ctx, lambda: st.seat_point, name="Look at the offered seat")),
        optional(WatchSeatTaken(ctx, st, i)),
    )


def introduce(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    """Introduce guest ``i`` to everyone present, and everyone present to the guest."""
    approach = ApproachGroup(ctx, st, i)
    steps: list[Behaviour] = [
        optional(IdentifyHost(ctx, st, p.room, p.names or NAMES[ctx.rules])),
        optional(while_moving(ctx, approach)),
    ]
    for k, other in enumerate(st.present_before(i)):
        steps.append(_introduce_pair(ctx, st, lambda i=i: st.guest(i), other, f"{i + 1}.{k}"))
    steps.append(optional(while_moving(ctx, StepBack(ctx, approach, p.living_room))))
    return sequence(f"Introduce guest {i + 1}", *steps)


def introduce_2025(ctx: TaskContext, st: Reception, i: int, p: ReceptionistParams) -> Behaviour:
    """2025: as every year (the interest is part of each introduction), then a remark on an
    interest shared by the people present, if there is one; after the last guest, if nobody
    shares one, the robot says so (the referee's ``shared_interest`` judge takes either)."""
    remark = py_trees.composites.Selector(
        name="Shared interest",
        memory=True,
        children=[
            sequence(
                "Remark on a shared interest",
                _HasSharedInterest(st, i),
                SayNow(
                    ctx,
                    lambda: shared_interest([*st.present_before(i), st.guest(i)]) or "",
                    name="Say the shared interest",
                ),
            ),
            SayNow(
                ctx, lambda: "As far as I know, you share no interest.", name="No shared interest"
            )
            if i == p.guests - 1
            else py_trees.behaviours.Success(name="No shared interest"),
        ],
    )
    return sequence(f"Introduce guest {i + 1} (2025)", introduce(ctx, st, i, p), remark)


class _HasSharedInterest(py_trees.behaviour.Behaviour):
    """Succeeds when guest ``i`` and the people present share an interest."""

    def __init__(self, st: Reception, i: int) -> None:
        super().__init__(name="Shared interest?")
        self.st, self.i = st, i

    def update(self) -> py_trees.common.Status:
        found = shared_interest([*self.st.present_before(self.i), self.st.guest(self.i)])
        return py_trees.common.Status.SUCCESS if found else py_trees.common.Status.FAILURE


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


def follow_host(ctx: TaskContext, st: Reception, p: ReceptionistParams) -> Behaviour:
    """2026, after the introductions: go near the host, look at them, say that the robot
    cannot take the bag (no arm) and ask to be shown the way to the bag drop area, then
    follow the host's track there (fails with the follower's reason: the host did not set
    off, was lost after a search, or the time ran out)."""
    return sequence(
        "Follow the host to the bag drop area",
        optional(while_moving(ctx, GoNearPerson(ctx, st.host, "Go near the host"))),
        optional(LookAtSpot(ctx, lambda: head_of(ctx, st.host), name="Look at the host")),
        SayNow(ctx, lambda: ask_for_the_way(st), name="Ask the host to show the way"),
        FollowHost(ctx, st),
    )


# --------------------------------------------------------------------------- years

Step = Callable[[TaskContext, Reception, int, ReceptionistParams], Behaviour]
RECEIVE: dict[str, Step] = {
    "2019": receive_at_door,
    "2023": receive_at_door,
    "2024": receive_at_door,
    "2025": receive_at_door,
    "2026": receive_from_start,
}
LearnStep = Callable[[TaskContext, Reception, int, str, ReceptionistParams], Behaviour]
LEARN: dict[str, LearnStep] = {"2025": learn_2025}
INTRODUCE: dict[str, Step] = {"2025": introduce_2025}
FinishStep = Callable[[TaskContext, Reception, ReceptionistParams], Behaviour]
FINISH: dict[str, FinishStep] = {"2026": follow_host}
"""What a year does after the last guest's introduction (2026: follow the host to the bag
drop area); years without an entry do nothing more."""

EXTRA_TIME_S = 180.0
ASK_EXTRA_TIME_AT_S = 75.0
LEAVE_AT_S = 45.0
"""With this much time left the robot asks for extra time (once), then stops and leaves."""


def keep_time(ctx: TaskContext) -> Behaviour:
    return sequence(
        "Keep the time",
        TimeRunningOut(ctx, ASK_EXTRA_TIME_AT_S),
        optional(AskForExtraTime(ctx, EXTRA_TIME_S)),
        TimeRunningOut(ctx, LEAVE_AT_S),
    )


def build(ctx: TaskContext) -> Behaviour:
    """The tree of the context's rulebook year."""
    rules = ctx.rules
    p = ctx.params_of(ReceptionistParams)
    st = Reception(host=Person("host", name=p.host_name, drink=p.host_drink,
                               interest=p.host_interest))  # fmt: skip
    learn_step = LEARN.get(rules, learn)
    introduce_step = INTRODUCE.get(rules, introduce)
    guests = []
    for i in range(p.guests):
        st.guest(i)
        guests.append(
            optional(
                sequence(
                    f"Guest {i + 1}",
                    RECEIVE[rules](ctx, st, i, p),
                    learn_step(ctx, st, i, rules, p),
                    guide(ctx, st, i, p),
                    optional(seat(ctx, st, i, p)),  # no seat seen free: introduce all the same
                    introduce_step(ctx, st, i, p),
                )
            )
        )
    finish = [optional(FINISH[rules](ctx, st, p))] if rules in FINISH else []
    task = py_trees.composites.Parallel(
        name="Receive the guests in time",
        policy=py_trees.common.ParallelPolicy.SuccessOnOne(),
        children=[sequence("Guests", *guests, *finish), keep_time(ctx)],
    )
    return sequence(
        f"Receptionist {rules}",
        task,
        Say(ctx, "I am done. I am leaving the arena now.", name="Announce leaving"),
        while_moving(ctx, retry(NavigateTo(ctx, p.exit_spot, name="Leave the arena"), 2)),
    )
