"""Camera frames into the people model through the shared tracker.

Every people skill of this package perceives through :class:`PerceivingSkill`: each new
camera frame goes through :func:`~skills.perception.camera.percept.perceive_frame`, the
percepts' observations through the :class:`~world_model.people_tracker.PeopleTracker` of
the context's people model (one tracker per model, kept across skills so its filters and
re-identification outlive a skill), and each tracked person's keypoints through a
:class:`~skills.perception.camera.hand_posture.WaveDetector` of their own (waving takes
several frames). The result is one :class:`Sighting` per positioned person.

With the laser switched on for the model (:func:`skills.people.laser_sightings.fuse_laser`),
:meth:`PerceivingSkill.look` also feeds the robot's newest laser scan, once, to the same
tracker (:mod:`.laser_feed`): tracks stay placed and alive while their person is out of the
camera's view but within the laser's.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field
from typing import ClassVar

from executive.port import ActionHandle, CameraFrame, Capability, GoalStatus
from executive.skill import SkillBehaviour
from executive.task import TaskContext
from skills.people.laser_feed import LaserFeed
from skills.perception.camera.hand_posture import HandPosture, WaveDetector
from skills.perception.camera.percept import PerceptionConfig, PersonPercept, perceive_frame
from world_model.people import PeopleModel, PersonTrack
from world_model.people_tracker import PeopleTracker


@dataclass(frozen=True, slots=True)
class Sighting:
    """One person in one frame: the percept, their track (after the update) and the hand
    posture over their last frames (WAVING needs several)."""

    percept: PersonPercept
    track: PersonTrack
    hand: HandPosture


@dataclass(slots=True)
class _Eyes:
    """What perceives into one people model: the tracker, wave detectors per track and,
    when ``laser`` is on, the laser feed (one per model, so each scan is fed once)."""

    tracker: PeopleTracker
    waves: dict[int, WaveDetector] = field(default_factory=dict)
    laser: bool = False
    laser_feed: LaserFeed = field(default_factory=LaserFeed)


_EYES: weakref.WeakKeyDictionary[PeopleModel, _Eyes] = weakref.WeakKeyDictionary()


def tracker_of(people: PeopleModel) -> PeopleTracker:
    """The tracker that feeds ``people`` (made on first use, one per model)."""
    return _eyes(people).tracker


def eyes_of(people: PeopleModel) -> _Eyes:
    """The perception state of ``people`` (made on first use, one per model)."""
    return _eyes(people)


def _eyes(people: PeopleModel) -> _Eyes:
    eyes = _EYES.get(people)
    if eyes is None:
        eyes = _EYES[people] = _Eyes(PeopleTracker(people))
    return eyes


def sightings(
    people: PeopleModel, frame: CameraFrame, config: PerceptionConfig | None = None
) -> list[Sighting]:
    """The people of ``frame`` (percepts with a position), tracked into ``people`` (each
    percept's face encoding, when it has one, joins its track's face set there).

    A frame with empty or mis-shaped images is a ValueError naming the problem.
    """
    eyes = _eyes(people)
    percepts = perceive_frame(frame, config)
    placed = [(p, o) for p, o in ((p, p.observation()) for p in percepts) if o is not None]
    ids = eyes.tracker.step([o for _, o in placed], frame.stamp_s)
    for tid in [t for t in eyes.waves if t not in people]:
        del eyes.waves[tid]
    out = []
    for (percept, _), tid in zip(placed, ids, strict=True):
        if tid is None or tid not in people:
            continue
        wave = eyes.waves.setdefault(tid, WaveDetector())
        out.append(Sighting(percept, people.get(tid), wave.update(percept.keypoints)))
    return out


class PerceivingSkill(SkillBehaviour):
    """A skill that perceives each new camera frame once (see the module docstring)."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.CAMERA,)

    def __init__(
        self,
        name: str,
        ctx: TaskContext,
        timeout_s: float,
        perception: PerceptionConfig | None = None,
    ) -> None:
        super().__init__(name, ctx, timeout_s)
        self.perception = perception
        """The per-frame pipeline's settings (e.g. a face encoder); None: the defaults."""
        self._last_stamp = -math.inf
        self.frames_seen = 0

    def start(self) -> None:
        self._last_stamp = -math.inf
        self.frames_seen = 0

    def new_frame(self) -> CameraFrame | None:
        """The camera's newest frame if this skill has not seen it yet."""
        frame = self.parts.camera.latest_frame()
        if frame is None or frame.stamp_s <= self._last_stamp:
            return None
        self._last_stamp = frame.stamp_s
        self.frames_seen += 1
        return frame

    def look(self) -> tuple[CameraFrame, list[Sighting]] | None:
        """The sightings of a new frame (``None``: no new frame yet; a bad frame is reported
        in the feedback and gives no sightings)."""
        self.feed_laser()
        frame = self.new_frame()
        if frame is None:
            return None
        try:
            return frame, sightings(self.ctx.world.people, frame, self.perception)
        except ValueError as exc:
            self.feedback(f"bad camera frame: {exc}")
            return frame, []

    def feed_laser(self) -> None:
        """Feed the newest laser scan to the tracker if the laser is on for this model and
        the robot has one (a bad scan is reported in the feedback)."""
        eyes = _eyes(self.ctx.world.people)
        laser = self.ctx.robot.laser if eyes.laser else None
        if laser is None:
            return
        try:
            eyes.laser_feed.feed(eyes.tracker, laser.latest_scan(), self.ctx.world.places)
        except ValueError as exc:
            self.feedback(f"bad laser scan: {exc}")

    def look_when_still(
        self, head: ActionHandle[None] | None
    ) -> tuple[CameraFrame, list[Sighting]] | None:
        """:meth:`look`, but ``None`` while ``head`` is still turning: frames taken meanwhile
        are tracked (the tracker keeps its tracks) but not counted."""
        if head is not None and head.status is GoalStatus.ACTIVE:
            self.look()
            return None
        return self.look()
