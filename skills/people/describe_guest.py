"""``DescribeGuest``: look at a person, describe them from several frames, enrol their face.

The skill turns the head to the person's track, then takes each new frame's sightings
(:mod:`.sightings`) of that track (or, if the tracker split it, the sighting nearest to it
within :data:`SAME_PERSON_M`) until it has ``frames`` of them; it fuses them
(:func:`~skills.perception.camera.description.fuse_description`, with each frame's hair
colour and, standing, height from :mod:`~skills.perception.camera.head_traits`), writes the
perceived traits into the people model (posture, clothing colours and types, hair colour through
:meth:`~world_model.people.PeopleModel.update`), enrols the person's face (every frame whose
detection has a face, from the camera port's face node or from ``face_encoder`` run on the
image, adds its encoding to the track's face set through the tracker: the set the tracker's
face score matches against, and what a :class:`~world_model.face_gallery.FaceGallery` of the
named people is made from), and words the sentence
(:func:`~skills.perception.camera.description.describe_sentence`) with the track's name and
where the person is in the semantic map ("sitting on the sofa") and, when others were seen
in front of the robot in the last :data:`SIDE_RECENT_S`, on which side of them ("Charlie is
the person on the left, ...").
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import ClassVar

from executive import events
from executive.port import ActionHandle, CameraFrame, Capability
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.navigate import PersonRef, find_person
from skills.people.find_person import head_of
from skills.people.sightings import PerceivingSkill, Sighting
from skills.perception.camera.description import (
    MIN_FRAMES,
    PersonDescription,
    describe_sentence,
    fuse_description,
    side_of,
)
from skills.perception.camera.head_traits import hair_colour, stature_m
from skills.perception.camera.percept import PerceptionConfig, PersonPercept
from skills.perception.camera.posture import BodyPosture
from skills.perception.colour.colour_constancy import correction_gain
from skills.perception.faces.encoder import FaceEncoder
from world_model.geometry import Pose2D
from world_model.people import Clothing, PersonObservation, PersonTrack, Posture
from world_model.places import SemanticMap

SAME_PERSON_M = 0.6
"""A sighting this close to the described track is taken as them if the tracker gave it
another id [m]."""
ON_SEAT_M = 0.5
"""A person this close to a seat is "on" its piece of furniture [m]."""
NEAR_FURNITURE_M = 1.2
"""A person this close to a piece's centre is "near" it [m]."""
REAIM_M = 0.3
"""The head is turned again when the person has moved this far [m]."""
SIDE_RECENT_S = 3.0
"""People seen this recently (in front of the robot) are the others "on the left" is said
among [s]."""


def where_phrase(places: SemanticMap, pose: Pose2D) -> str | None:
    """Where a person is, in words: "on the sofa" (near a seat), "near the table", "in the
    kitchen", or ``None`` outside every room."""
    x, y = pose.x_m, pose.y_m
    best, best_d = None, ON_SEAT_M
    for piece in places.furniture.values():
        for seat in piece.seats:
            d = math.hypot(seat.pose.x_m - x, seat.pose.y_m - y)
            if d <= best_d:
                best, best_d = piece, d
    if best is not None:
        return f"on the {best.kind.replace('_', ' ')}"
    near = places.nearest_furniture(x, y)
    if near is not None and math.hypot(near.centre_m[0] - x, near.centre_m[1] - y) <= (
        NEAR_FURNITURE_M
    ):
        return f"near the {near.kind.replace('_', ' ')}"
    room = places.room_at(x, y)
    return None if room is None else f"in the {room.name.replace('_', ' ')}"


class DescribeGuest(PerceivingSkill):
    """Describe the person ``who`` (a track id, a name, or a function giving one when the
    skill starts) from ``frames`` frames; see the module docstring.

    Results: :attr:`description` (the fused traits), :attr:`sentence`, :attr:`faces_enrolled`.
    Fails when there is no such track, or at the timeout with how many frames showed them.
    The person is followed by track id, or (if the tracker dropped or split the track) by
    position: the description goes to the track that was seen last.
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.CAMERA, Capability.HEAD)

    def __init__(
        self,
        ctx: TaskContext,
        who: PersonRef | Callable[[], PersonRef | None],
        *,
        frames: int = 5,
        face_encoder: FaceEncoder | None = None,
        mention_side: bool = True,
        name: str = "Describe the guest",
        timeout_s: float = 20.0,
    ) -> None:
        perception = PerceptionConfig(face_encoder=face_encoder, garments=True)
        super().__init__(name, ctx, timeout_s, perception)
        if frames < MIN_FRAMES:
            raise ValueError(f"DescribeGuest: frames must be >= {MIN_FRAMES}, got {frames}")
        self.who = who
        self.frames = frames
        self.mention_side = mention_side
        self.description: PersonDescription | None = None
        self.sentence: str | None = None
        self.faces_enrolled = 0
        self._track_id: int | None = None
        self._percepts: list[PersonPercept] = []
        self._hair: list[str | None] = []
        self._heights: list[float | None] = []
        self._head: ActionHandle[None] | None = None
        self._aimed_at: tuple[float, float] | None = None
        self._last_xy: tuple[float, float] | None = None
        self._missing: str | None = None

    def start(self) -> None:
        super().start()
        self.description, self.sentence, self.faces_enrolled = None, None, 0
        self._percepts, self._head, self._aimed_at = [], None, None
        self._hair, self._heights = [], []
        who = self.who() if callable(self.who) else self.who
        track = None if who is None else find_person(self.ctx, who)
        self._track_id = None if track is None else track.id
        self._last_xy = None if track is None else (track.pose.x_m, track.pose.y_m)
        self._missing = None
        if track is None:
            self._missing = "nobody to describe" + ("" if who is None else f": no track for {who}")
            return
        self.feedback(f"looking at person {track.id}")
        self._aim(track)

    def _aim(self, track: PersonTrack) -> None:
        self._aimed_at = (track.pose.x_m, track.pose.y_m)
        self._head = self.track(self.parts.head.look_at(head_of(track)))

    def _pick(self, sightings: list[Sighting]) -> Sighting | None:
        """The sighting of the described person: their track, else (the tracker dropped or
        split it) the one nearest to where they were last, within :data:`SAME_PERSON_M`."""
        for s in sightings:
            if s.track.id == self._track_id:
                return s
        assert self._last_xy is not None
        x, y = self._last_xy
        best, best_d = None, SAME_PERSON_M
        for s in sightings:
            d = math.hypot(s.track.pose.x_m - x, s.track.pose.y_m - y)
            if d < best_d:
                best, best_d = s, d
        return best

    def step(self) -> ExecutionResult | None:
        if self._missing is not None:
            return ExecutionResult.failure(self._missing)
        seen = self.look_when_still(self._head)
        if seen is None:
            return None
        frame, sightings = seen
        s = self._pick(sightings)
        if s is None:
            return None
        target = s.track
        self._track_id, self._last_xy = target.id, (target.pose.x_m, target.pose.y_m)
        self._percepts.append(s.percept)
        self._head_traits(frame, s.percept)
        got = len(self._percepts)
        self.feedback(f"person {target.id} seen in {got} of {self.frames} frames")
        assert self._aimed_at is not None
        if math.hypot(target.pose.x_m - self._aimed_at[0],
                      target.pose.y_m - self._aimed_at[1]) > REAIM_M:  # fmt: skip
            self._aim(target)
        if got < self.frames:
            return None
        return self._finish(target)

    def _head_traits(self, frame: CameraFrame, p: PersonPercept) -> None:
        """This frame's hair word and (standing) height of the person, when seen."""
        hair = height = None
        if p.body is not None:
            gain = correction_gain(frame.rgb)
            hair = hair_colour(p.keypoints, p.body, frame.rgb, frame.depth_m, frame.intrinsics,
                               gain)  # fmt: skip
            if p.posture is BodyPosture.STANDING:
                height = stature_m(p.body)
        self._hair.append(hair)
        self._heights.append(height)

    def _finish(self, target: PersonTrack) -> ExecutionResult:
        people, now = self.ctx.world.people, self.ctx.now_s()
        desc = fuse_description(self._percepts, hair_colours=self._hair,
                                statures_m=self._heights)  # fmt: skip
        if not desc.traits():
            ranges = [p.range_m for p in self._percepts if math.isfinite(p.range_m)]
            at = f" at {min(ranges):.1f} m" if ranges else ""
            return ExecutionResult.failure(
                f"person {target.id} seen in {desc.frames} frames{at} but nothing about them "
                "could be made out (no posture, colours or hair agreed)"
            )
        clothing = Clothing(upper_colour=desc.upper_colour, upper_type=desc.upper_type,
                            lower_colour=desc.lower_colour, lower_type=desc.lower_type,
                            hair_colour=desc.hair_colour, glasses=desc.glasses)  # fmt: skip
        posture = Posture(desc.posture) if desc.posture is not None else None
        people.update(target.id, PersonObservation(posture=posture, clothing=clothing,
                                                   source="description"), now)  # fmt: skip
        self.faces_enrolled = sum(p.face is not None for p in self._percepts)
        self.description = desc
        where = where_phrase(self.ctx.world.places, target.pose)
        side = self._side(target) if self.mention_side else None
        self.sentence = describe_sentence(desc, name=target.name, where=where, side=side)
        self.ctx.emit(events.PERCEPTION, {"what": "description", "track": target.id,
                                          "traits": desc.traits(), "sentence": self.sentence,
                                          "faces_enrolled": self.faces_enrolled})  # fmt: skip
        return ExecutionResult.success(self.sentence)

    def _side(self, target: PersonTrack) -> str | None:
        """Where the person is among the others seen just now in front of the robot."""
        base = self.ctx.robot.base
        if base is None:
            return None
        pose, since = base.pose(), self.ctx.now_s() - SIDE_RECENT_S

        def bearing(t: PersonTrack) -> float:
            a = math.atan2(t.pose.y_m - pose.y_m, t.pose.x_m - pose.x_m) - pose.theta_rad
            return math.remainder(a, math.tau)

        others = [bearing(t) for t in self.ctx.world.people
                  if t.id != target.id and t.last_seen_s >= since
                  and abs(bearing(t)) < math.pi / 2]  # fmt: skip
        return side_of(bearing(target), others)

    def timeout_reason(self) -> str:
        return (f"timed out after {self.timeout_s:g} s: person {self._track_id} seen in "
                f"{len(self._percepts)} of the {self.frames} frames wanted "
                f"({self.frames_seen} frames taken)")  # fmt: skip
