"""``FindPerson``: search actively for a person meeting some criteria.

The skill perceives every new camera frame (:class:`~.sightings.PerceivingSkill`) while it
works through a search plan (:mod:`.search_plan`): if the people model already has a
matching track it first looks where that person was last seen; then it pans the head from
where the robot stands (when that is in the wanted room, or no room is wanted), turns round
and pans again, then drives to each of the room's viewpoints and does the same. It succeeds
as soon as one track meets the criteria in ``confirm_frames`` frames (the track is in
:attr:`FindPerson.person`, in the people model, and under ``store_as`` on the py_trees
blackboard); it fails with a reason saying what it saw once the plan is done or its timeout
passes.
"""

from __future__ import annotations

import math
from collections import Counter
from typing import ClassVar

import py_trees

from executive import events
from executive.port import ActionHandle, Capability, GoalStatus, Point3D
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.people.criteria import PersonCriteria
from skills.people.search_plan import PANS_RAD, Look, aim_point, room_viewpoints, search_looks
from skills.people.sightings import PerceivingSkill, Sighting
from world_model.people import PersonTrack, Posture

LOOK_HEIGHT_M = 1.0
"""Height the head aims at while searching [m]."""
LOOK_DISTANCE_M = 3.0
"""Distance ahead the head aims at while searching [m]."""
HEAD_STANDING_M, HEAD_SITTING_M = 1.55, 1.15
"""Where a known person's head is looked for [m]."""


def head_of(track: PersonTrack) -> Point3D:
    z = HEAD_SITTING_M if track.posture is Posture.SITTING else HEAD_STANDING_M
    return Point3D(track.pose.x_m, track.pose.y_m, z)


def seen_summary(tracks: list[PersonTrack]) -> str:
    """What the robot saw of ``tracks``, in words (perceived traits only)."""
    if not tracks:
        return "nobody seen"
    parts = []
    for t in tracks:
        c = t.clothing
        bits = [f"person {t.id}" + (f" ({t.name})" if t.name else "")]
        if c is not None and c.upper_colour:
            bits.append(f"{c.upper_colour} top")
        if c is not None and c.lower_colour:
            bits.append(f"{c.lower_colour} trousers")
        if t.posture is not Posture.UNKNOWN:
            bits.append(t.posture.value)
        parts.append(" ".join(bits[:1]) + (": " + ", ".join(bits[1:]) if bits[1:] else ""))
    return f"saw {len(tracks)}: " + "; ".join(parts)


class FindPerson(PerceivingSkill):
    """Search for a person meeting ``criteria`` (see the module docstring).

    Args:
        criteria: who (default: anyone).
        confirm_frames: frames a track must meet the criteria in (3: the tracker no longer
            drops it as tentative).
        dwell_s: time spent on each view once the head is there [s] (waving needs about a
            second of frames to tell).
        pans_rad, turn: the head pans at each stand, and whether to turn round there.
        store_as: a py_trees blackboard key that gets the found track's id.
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.CAMERA, Capability.HEAD)

    def __init__(
        self,
        ctx: TaskContext,
        criteria: PersonCriteria | None = None,
        *,
        name: str | None = None,
        timeout_s: float = 120.0,
        confirm_frames: int = 3,
        dwell_s: float | None = None,
        pans_rad: tuple[float, ...] = PANS_RAD,
        turn: bool = True,
        store_as: str | None = None,
    ) -> None:
        self.criteria = criteria or PersonCriteria()
        super().__init__(name or f"Find {self.criteria.label()}", ctx, timeout_s)
        if confirm_frames < 1:
            raise ValueError(f"FindPerson: confirm_frames must be >= 1, got {confirm_frames}")
        self.confirm_frames = confirm_frames
        self.dwell_s = dwell_s if dwell_s is not None else (1.5 if self.criteria.waving else 0.8)
        self.pans_rad = pans_rad
        self.turn = turn
        self.store_as = store_as
        self._bb: py_trees.blackboard.Client | None = None
        if store_as is not None:
            self._bb = self.attach_blackboard_client(name=f"{self.name} writer")
            self._bb.register_key(key=store_as, access=py_trees.common.Access.WRITE)
        self.person: PersonTrack | None = None
        self._plan: list[Look | Point3D] = []
        self._drive: ActionHandle[None] | None = None
        self._head: ActionHandle[None] | None = None
        self._dwell_until = math.inf
        self._hits: Counter[int] = Counter()
        self._seen: dict[int, None] = {}
        self._views = 0
        self._problems: list[str] = []

    def start(self) -> None:
        super().start()
        self.person = None
        self._hits, self._seen, self._views, self._problems = Counter(), {}, 0, []
        self._drive = self._head = None
        self._dwell_until = math.inf
        c, world = self.criteria, self.ctx.world
        if c.room is not None:
            world.places.room(c.room)  # UnknownPlace now, not later
        known: list[Look | Point3D] = [
            head_of(t) for t in world.people.where(lambda t: c.matches(t, None, world.places))
            if not c.waving
        ]  # fmt: skip
        base = self.ctx.robot.base
        if base is None:
            self._plan = [*known, *(Look(None, p, "here") for p in self.pans_rad)]
        else:
            pose = base.pose()
            here = c.room is None or world.places.room(c.room).contains(pose.x_m, pose.y_m)
            vps = room_viewpoints(world.places, c.room) if c.room is not None else []
            looks = search_looks(pose, vps, pans_rad=self.pans_rad, turn=self.turn, here=here)
            self._plan = [*known, *looks]
        self._next()

    # the plan ------------------------------------------------------------------------------
    def _next(self) -> None:
        """Start the next view of the plan (or nothing if it is done)."""
        self._drive = self._head = None
        self._dwell_until = math.inf
        if not self._plan:
            return
        view = self._plan[0]
        self._views += 1
        if isinstance(view, Point3D):
            self.feedback(f"looking where a match was last seen ({view.x_m:.1f}, {view.y_m:.1f})")
            self._head = self.track(self.parts.head.look_at(view))
            return
        self.feedback(f"looking from {view.where}, pan {view.pan_rad:+.1f} rad")
        if view.goal is not None:
            self._drive = self.track(self.parts.base.navigate_to(view.goal, tolerance_m=0.3))
        else:
            self._aim(view)

    def _aim(self, view: Look) -> None:
        base = self.ctx.robot.base
        if base is None:
            self._head = self.track(self.parts.head.set_pan_tilt(view.pan_rad, 0.0))
            return
        x, y = aim_point(base.pose(), view.pan_rad, LOOK_DISTANCE_M)
        self._head = self.track(self.parts.head.look_at(Point3D(x, y, LOOK_HEIGHT_M)))

    def _advance(self) -> None:
        """Move the plan on when the current view's motion and dwell are over."""
        if not self._plan:
            return
        view = self._plan[0]
        drive = self._drive
        if drive is not None:
            if drive.status is GoalStatus.ACTIVE:
                return
            self._drive = None
            if drive.status is not GoalStatus.SUCCEEDED:
                assert isinstance(view, Look)
                self._problems.append(f"could not reach {view.where}: {drive.message}")
                stand = view.where
                self._plan = [
                    v for v in self._plan[1:] if not (isinstance(v, Look) and v.where == stand)
                ]
                self._next()
                return
            assert isinstance(view, Look)
            self._aim(view)
            return
        head = self._head
        if head is not None and head.status is GoalStatus.ACTIVE:
            return
        now = self.ctx.now_s()
        if self._dwell_until == math.inf:
            self._dwell_until = now + self.dwell_s
        if now >= self._dwell_until:
            self._plan.pop(0)
            self._next()

    # each tick -----------------------------------------------------------------------------
    def _matches(self, s: Sighting) -> bool:
        return self.criteria.matches(s.track, s.hand, self.ctx.world.places)

    def step(self) -> ExecutionResult | None:
        seen = self.look()
        if seen is not None:
            _, sightings = seen
            for s in sightings:
                self._seen[s.track.id] = None
                if self._matches(s):
                    self._hits[s.track.id] += 1
                    if self._hits[s.track.id] >= self.confirm_frames:
                        return self._found(s)
        self._advance()
        if not self._plan:
            return ExecutionResult.failure(self._reason("searched everywhere planned"))
        return None

    def _found(self, s: Sighting) -> ExecutionResult:
        self.person = s.track
        x, y = s.track.pose.x_m, s.track.pose.y_m
        if self._bb is not None and self.store_as is not None:
            self._bb.set(self.store_as, s.track.id)
        self.ctx.emit(events.PERCEPTION, {"what": "found_person", "track": s.track.id,
                                          "x_m": round(x, 2), "y_m": round(y, 2),
                                          "criteria": self.criteria.label()})  # fmt: skip
        return ExecutionResult.success(
            f"found {self.criteria.label()}: person {s.track.id} at ({x:.1f}, {y:.1f})"
        )

    def _reason(self, how: str) -> str:
        people = self.ctx.world.people
        tracks = [people.get(t) for t in self._seen if t in people]
        text = (f"did not find {self.criteria.label()}: {how} ({self._views} views, "
                f"{self.frames_seen} frames); {seen_summary(tracks)}")  # fmt: skip
        if self._problems:
            text += "; " + "; ".join(self._problems)
        return text

    def timeout_reason(self) -> str:
        return self._reason(f"timed out after {self.timeout_s:g} s")
