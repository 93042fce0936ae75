"""The Receptionist's own steps: thin behaviours over the skills whose targets are only known
during the trial (the guest's track, the seat seen free, the names heard)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from executive.port import ActionHandle, GoalStatus, Point3D, Pose2D
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.dialogue.ask import AskFor, Topic
from skills.driving import point_ahead
from skills.gaze import LookAt, PointAt
from skills.navigate import NavigateTo
from skills.people.describe_guest import DescribeGuest
from skills.people_watch import FindFreeSeat, WaitForPersonNear, seats_taken
from skills.speech import Say
from tasks.receptionist.state import Person, Reception, head_of, remember
from world_model.people import Posture, Role

STILL_FREE_FRAMES = 8
"""Frames the robot looks at an offered seat again after pointing at it ..."""
STILL_FREE_HITS = 2
"""... and in how many of them someone must be seen on it for it to be taken (one frame can
be a neighbour's arm or a detection flicker)."""
TALK_DISTANCE_M = 1.1
"""How far from a guest the robot stops to talk [m]."""


class LookAtSpot(LookAt):
    """Look at a point decided when the step starts (fails if there is none)."""

    def __init__(self, ctx: TaskContext, where: Callable[[], Point3D | None], name: str) -> None:
        super().__init__(ctx, Point3D(0.0, 0.0, 0.0), name=name)
        self.where = where
        self._missing = False

    def start(self) -> None:
        point = self.where()
        self._missing = point is None
        if point is not None:
            self.target = point
            super().start()

    def step(self) -> ExecutionResult | None:
        if self._missing:
            return ExecutionResult.failure("nobody to look at")
        return super().step()


class PointAtSpot(PointAt):
    """Point at a point decided when the step starts."""

    def __init__(self, ctx: TaskContext, where: Callable[[], Point3D | None], name: str) -> None:
        super().__init__(ctx, Point3D(0.0, 0.0, 0.0), name=name)
        self.where = where

    def resolve(self) -> Point3D | str:
        point = self.where()
        return "nothing to point at" if point is None else point


class SayNow(Say):
    """Say a sentence composed when the step starts (from what the robot has learned)."""

    def __init__(self, ctx: TaskContext, text: Callable[[], str], name: str) -> None:
        super().__init__(ctx, "...", name=name, timeout_s=40.0)
        self.compose = text

    def send(self) -> ActionHandle[None]:
        self.text = self.compose()
        return super().send()


class WatchDoor(WaitForPersonNear):
    """Wait until a person is seen at the door spot; they become guest ``index``'s track."""

    def __init__(self, ctx: TaskContext, state: Reception, index: int, at: str) -> None:
        super().__init__(ctx, (0.0, 0.0), name=f"Wait for guest {index + 1} at the door")
        self.state, self.index, self.at = state, index, at

    def start(self) -> None:
        pose = self.ctx.world.places.pose_of(self.at)
        self.point = (pose.x_m, pose.y_m)
        super().start()

    def step(self) -> ExecutionResult | None:
        result = super().step()
        if result is not None and result.ok and self.person is not None:
            guest = self.state.guest(self.index)
            guest.track_id, guest.seated = self.person.id, False
            clothing = self.person.clothing
            if clothing is not None:
                seen = {"top": clothing.upper_colour, "trousers": clothing.lower_colour}
                guest.traits = {part: c for part, c in seen.items() if c}
        return result


class DescribeAtDoor(DescribeGuest):
    """Look at guest ``index`` at the door over several frames and keep what was seen of
    them (top, trousers, hair) as their traits: what the robot tells the next guest."""

    def __init__(self, ctx: TaskContext, state: Reception, index: int) -> None:
        super().__init__(ctx, lambda: state.guest(index).track_id, mention_side=False,
                         name=f"Look at guest {index + 1}", timeout_s=8.0)  # fmt: skip
        self.state, self.index = state, index

    def step(self) -> ExecutionResult | None:
        result = super().step()
        desc = self.description
        if result is not None and result.ok and desc is not None:
            seen = {"top": desc.upper_colour, "trousers": desc.lower_colour,
                    "hair": desc.hair_colour}  # fmt: skip
            traits = self.state.guest(self.index).traits
            traits.update({part: c for part, c in seen.items() if c})
        return result


class GoToGuest(NavigateTo):
    """Drive to :data:`TALK_DISTANCE_M` in front of guest ``index``, facing them."""

    def __init__(self, ctx: TaskContext, state: Reception, index: int) -> None:
        super().__init__(ctx, Pose2D(0.0, 0.0, 0.0), name=f"Go to guest {index + 1}",
                         tolerance_m=0.25)  # fmt: skip
        self.state, self.index = state, index

    def start(self) -> None:
        head = head_of(self.ctx, self.state.guest(self.index))
        pose = self.parts.base.pose()
        if head is not None:
            dx, dy = pose.x_m - head.x_m, pose.y_m - head.y_m
            d = max(math.hypot(dx, dy), 1e-6)
            stand = min(TALK_DISTANCE_M, d)
            x, y = head.x_m + dx / d * stand, head.y_m + dy / d * stand
            self.target = Pose2D(x, y, math.atan2(-dy, -dx))
        else:
            self.target = pose
        super().start()


GROUP_NEAR_M = 2.8
"""Everyone to be introduced should be within this of the robot [m] (heard clearly, and far
enough apart as seen from the robot to look at one of them)."""
GROUP_STAND_M = 1.6
"""How far from the middle of the group the robot stands when it has to move closer [m]."""
GROUP_DRIVE_S = 15.0
"""Moving closer gives up after this long (a blocked way is waited for up to 45 s otherwise;
the introductions are then made from where the robot is) [s]."""
GROUP_MOVE_M = 0.5
"""Shorter moves are not worth it (a guest still sitting down would follow the robot) [m]."""


class ApproachGroup(NavigateTo):
    """Before introducing guest ``index``: if anyone to introduce (the host, the guests so
    far, from their tracks) is farther than :data:`GROUP_NEAR_M`, drive to
    :data:`GROUP_STAND_M` from the middle of them, facing it; else stay."""

    def __init__(self, ctx: TaskContext, state: Reception, index: int) -> None:
        super().__init__(ctx, Pose2D(0.0, 0.0, 0.0), name="Go near everyone",
                         tolerance_m=0.3, timeout_s=GROUP_DRIVE_S)  # fmt: skip
        self.state, self.index = state, index
        self._stay = True

    def start(self) -> None:
        pose = self.parts.base.pose()
        self.target, self._stay = pose, True
        people = [self.state.host, *self.state.guests[: self.index + 1]]
        heads = [h for h in (head_of(self.ctx, p) for p in people) if h is not None]
        if heads and self.state.guest(self.index).seated:  # never in a guest's way to a seat
            far = max(math.hypot(h.x_m - pose.x_m, h.y_m - pose.y_m) for h in heads)
            cx = sum(h.x_m for h in heads) / len(heads)
            cy = sum(h.y_m for h in heads) / len(heads)
            dx, dy = pose.x_m - cx, pose.y_m - cy
            d = math.hypot(dx, dy)
            if far > GROUP_NEAR_M and d > GROUP_STAND_M + GROUP_MOVE_M:
                x, y = cx + dx / d * GROUP_STAND_M, cy + dy / d * GROUP_STAND_M
                self.target, self._stay = Pose2D(x, y, math.atan2(-dy, -dx)), False
        if not self._stay:
            super().start()

    def step(self) -> ExecutionResult | None:
        if self._stay:
            return ExecutionResult.success("everyone is near enough")
        return super().step()


class StepBack(NavigateTo):
    """After the introductions: back to ``place`` if :class:`ApproachGroup` moved the robot
    (near seated people the way out may be too narrow for the base)."""

    def __init__(self, ctx: TaskContext, approach: ApproachGroup, place: str) -> None:
        super().__init__(ctx, place, name="Step back from the group")
        self.approach = approach

    def start(self) -> None:
        if not self.approach._stay:
            super().start()

    def step(self) -> ExecutionResult | None:
        if self.approach._stay:
            return ExecutionResult.success("did not move to the group")
        return super().step()


FOLLOWER_BACK_M = 1.0
"""A guest who follows walks about this far behind the robot along its path [m]."""


class FaceFollower(NavigateTo):
    """Turn on the spot to face where a guest following the robot walks: the point
    :data:`FOLLOWER_BACK_M` back along the path the robot just drove (``drive``), or along the
    way it drove (``drive.trail_m``) when its last plan is shorter than that (a replan's end
    after an aborted goal)."""

    def __init__(self, ctx: TaskContext, drive: NavigateTo, index: int) -> None:
        super().__init__(ctx, Pose2D(0.0, 0.0, 0.0), name=f"Turn to guest {index + 1}",
                         tolerance_m=0.3, tolerance_rad=0.3)  # fmt: skip
        self.drive = drive

    def start(self) -> None:
        pose = self.parts.base.pose()
        heading = pose.theta_rad + math.pi
        here = np.array([pose.x_m, pose.y_m])
        driver = self.drive.driver
        path = driver.path_m if driver is not None else np.zeros((0, 2))
        if len(path) < 2 or float(np.hypot(*np.diff(path, axis=0).T).sum()) < FOLLOWER_BACK_M:
            # the last plan is only a replan's end (after an aborted goal): the way driven
            path = np.array([*self.drive.trail_m, (pose.x_m, pose.y_m)], dtype=np.float64)
        if len(path) >= 2:
            back = point_ahead(path[::-1], here, FOLLOWER_BACK_M)
            if back is not None and float(np.hypot(*(back - here))) > 0.2:
                heading = math.atan2(back[1] - pose.y_m, back[0] - pose.x_m)
        self.target = Pose2D(pose.x_m, pose.y_m, heading)
        super().start()


class FindFollower(WaitForPersonNear):
    """Look for guest ``index`` within ``within_m`` of the robot (they followed it): someone
    not sitting and not another guest; their track becomes the guest's."""

    def __init__(self, ctx: TaskContext, state: Reception, index: int, within_m: float = 2.2):
        super().__init__(ctx, (0.0, 0.0), within_m=within_m, timeout_s=8.0,
                         name=f"Find guest {index + 1} behind")  # fmt: skip
        self.state, self.index = state, index

    def start(self) -> None:
        pose = self.parts.base.pose()
        self.point = (pose.x_m, pose.y_m)
        super().start()

    def step(self) -> ExecutionResult | None:
        others = {g.track_id for k, g in enumerate(self.state.guests) if k != self.index}
        for track in self.perceive() or ():
            if track.posture is Posture.SITTING or track.id in others:
                continue  # the host or a guest on a seat near the table did not follow
            d = math.hypot(track.pose.x_m - self.point[0], track.pose.y_m - self.point[1])
            if d <= self.within_m:
                self.person = track
                guest = self.state.guest(self.index)
                guest.track_id, guest.seated = track.id, False
                return ExecutionResult.success(f"person {track.id} seen {d:.1f} m behind")
        return None


class AskGuest(AskFor):
    """Ask guest ``index`` for one fact and note the answer."""

    def __init__(
        self,
        ctx: TaskContext,
        state: Reception,
        index: int,
        topic: Topic,
        vocabulary: Sequence[str],
        *,
        confirm: bool,
        question: str | None = None,
    ) -> None:
        super().__init__(ctx, topic, vocabulary, confirm=confirm, question=question,
                         name=f"Ask guest {index + 1} for the {topic}")  # fmt: skip
        self.state, self.index = state, index

    def _settle(self, value: str, how: str) -> ExecutionResult:
        guest = self.state.guest(self.index)
        setattr(guest, "drink" if self.topic == "drink" else self.topic, value)
        return super()._settle(value, how)


class FindSeatFor(FindFreeSeat):
    """Find a free seat and keep it in the shared state; name the host on the way."""

    def __init__(self, ctx: TaskContext, state: Reception, room: str) -> None:
        super().__init__(ctx, room, survey=True, name="Look at the seats")
        self.state = state

    def start(self) -> None:
        self.state.seat_point, self.state.seat_id = None, None
        super().start()

    def step(self) -> ExecutionResult | None:
        result = super().step()
        if result is not None and result.ok:
            self._not_where_someone_sat()
            self.state.seat_point, self.state.seat_id = self.seat_point, self.seat
        return result

    def _not_where_someone_sat(self) -> None:
        """A seat the survey saw free but where the robot saw the host or a guest sit (and
        has not seen them elsewhere since) is taken after all (the camera can miss a person
        close by); prefer another free one if there is one. Swaps keep both seats taken."""
        seated = [head_of(self.ctx, p) for p in (self.state.host, *self.state.guests) if p.seated]
        on = seats_taken([(h.x_m, h.y_m) for h in seated if h is not None], self._seats)
        if self.seat_point is None or self.seat not in on:
            return
        for seat, point in self._free:
            if seat not in on:
                self.seat, self.seat_point = seat, point
                return


class SeatStillFree(FindFreeSeat):
    """After pointing: look at the offered seat for ``STILL_FREE_FRAMES`` new frames; fails
    if someone is seen on it in ``STILL_FREE_HITS`` of them (someone sat down meanwhile)."""

    def __init__(self, ctx: TaskContext, state: Reception, room: str) -> None:
        super().__init__(ctx, room, name="Is the seat still free?", timeout_s=10.0)
        self.state = state
        self._hits = self._looked = 0

    def start(self) -> None:
        super().start()
        self._hits = self._looked = 0
        self._queue = [q for q in self._queue if q[0] == self.state.seat_id]
        self._next()

    def step(self) -> ExecutionResult | None:
        point = self.state.seat_point
        if point is None or not self._queue:
            return ExecutionResult.success("no seat to check")
        head = self._head
        if head is not None and head.status is GoalStatus.ACTIVE:
            self.new_frame()  # frames taken while the head moves do not count
            return None
        tracks = self.perceive()
        if tracks is None:
            return None
        self._looked += 1
        self._hits += self.state.seat_id in seats_taken(
            ((t.pose.x_m, t.pose.y_m) for t in tracks), self._seats
        )
        if self._looked < STILL_FREE_FRAMES:
            return None
        if self._hits >= STILL_FREE_HITS:
            return ExecutionResult.failure(f"{self.state.seat_id} is taken now")
        return ExecutionResult.success(f"{self.state.seat_id} is still free")


class WatchSeatTaken(WaitForPersonNear):
    """After pointing: wait until someone sits on the offered seat; that is the guest."""

    def __init__(self, ctx: TaskContext, state: Reception, index: int) -> None:
        super().__init__(ctx, (0.0, 0.0), within_m=0.5, timeout_s=25.0,
                         name=f"Watch guest {index + 1} sit down")  # fmt: skip
        self.state, self.index = state, index
        self.waits_for_people = True

    def start(self) -> None:
        p = self.state.seat_point
        self.point = (p.x_m, p.y_m) if p is not None else (math.nan, math.nan)
        super().start()

    def step(self) -> ExecutionResult | None:
        others = {p.track_id for p in (self.state.host, *self.state.guests)
                  if p is not self.state.guest(self.index)}  # fmt: skip
        for track in self.perceive() or ():
            if track.id in others:  # the host or a guest seated beside the offered seat
                continue
            d = math.hypot(track.pose.x_m - self.point[0], track.pose.y_m - self.point[1])
            if d <= self.within_m:
                self.person = track
                guest = self.state.guest(self.index)
                remember(self.ctx, guest, track, Role.GUEST)
                guest.seated = True
                return ExecutionResult.success(f"person {track.id} sat down {d:.1f} m from it")
        return None


def introduction(who: Person, to: Person) -> str:
    """Introduce ``who`` to ``to`` (said while looking at ``to``), with the interest if known."""
    likes = f" {who.name} likes {who.interest}." if who.interest else ""
    facts = f"{who.name}'s favourite drink is {who.drink}.{likes}"
    return f"{to.name}, this is {who.name}. {facts}" if to.name else f"This is {who.name}. {facts}"


def shared_interest(people: list[Person]) -> str | None:
    """A remark on an interest two or more of ``people`` share, if any."""
    by_interest: dict[str, list[str]] = {}
    for p in people:
        if p.interest and p.name:
            by_interest.setdefault(p.interest.lower(), []).append(p.name)
    for interest, names in by_interest.items():
        if len(names) >= 2:
            return f"{' and '.join(names)}, you all like {interest}."
    return None


def descriptions(who: Person) -> list[str]:
    """One sentence per visual trait the robot saw of ``who`` (empty if it saw none):
    clothes first, then hair."""
    article = {"top": "a ", "trousers": ""}
    said = [
        f"{who.name} is wearing {article.get(part, '')}{colour} {part}."
        for part, colour in who.traits.items()
        if part in article
    ]
    if who.traits.get("hair"):
        said.append(f"{who.name} has {who.traits['hair']} hair.")
    return said
