"""The shared people model: one :class:`PersonTrack` per person the robot knows about.

Perception skills feed :class:`PersonObservation` s in through :meth:`PeopleModel.add` and
:meth:`PeopleModel.update` (deciding *which* track an observation belongs to is the job of the
association algorithm, not of this module); dialogue skills fill in names, drinks and roles with
:meth:`PeopleModel.identify`. Every change is announced synchronously to subscribers as a
:class:`PeopleEvent`.

Times are seconds on the caller's clock (``t_s``); poses are in the map frame [m, rad].
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Literal

import numpy as np

from world_model.geometry import Pose2D
from world_model.places import SemanticMap

DEFAULT_POSE_COV = np.diag([0.5**2, 0.5**2, math.pi**2])
"""Covariance given to a new track whose observation carries none [m^2, m^2, rad^2]:
0.5 m position sigma, heading unknown. Read-only."""
DEFAULT_POSE_COV.setflags(write=False)


class Posture(StrEnum):
    STANDING = "standing"
    SITTING = "sitting"
    LYING = "lying"
    UNKNOWN = "unknown"


class WalkingAid(StrEnum):
    NONE = "none"
    CRUTCH = "crutch"
    WALKER = "walker"
    WHEELCHAIR = "wheelchair"
    UNKNOWN = "unknown"


class Role(StrEnum):
    HOST = "host"
    GUEST = "guest"
    PASSIVE = "passive"
    OPERATOR = "operator"
    BARMAN = "barman"
    CAB_DRIVER = "cab_driver"
    REFEREE = "referee"
    UNKNOWN = "unknown"


@dataclass(frozen=True, slots=True)
class Clothing:
    """What a person wears; ``None`` means not observed."""

    upper_colour: str | None = None
    upper_type: str | None = None
    lower_colour: str | None = None
    lower_type: str | None = None
    hair_colour: str | None = None
    glasses: bool | None = None

    def merged(self, newer: Clothing) -> Clothing:
        """This clothing with every attribute that ``newer`` observed (not ``None``) replaced."""
        return Clothing(
            *(
                new if new is not None else old
                for old, new in zip(_clothing_values(self), _clothing_values(newer), strict=True)
            )
        )


_CLOTHING_FIELDS = tuple(f.name for f in dataclasses.fields(Clothing))


def _clothing_values(c: Clothing) -> tuple[str | bool | None, ...]:
    return tuple(getattr(c, name) for name in _CLOTHING_FIELDS)


def _checked_cov(cov: np.ndarray, what: str) -> np.ndarray:
    arr = np.array(cov, dtype=np.float64)  # copy: the track must not alias the caller's array
    if arr.shape != (3, 3):
        raise ValueError(f"{what} must be a 3x3 matrix [m^2, rad^2], got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} contains NaN or inf")
    arr.setflags(write=False)
    return arr


def _checked_embedding(emb: np.ndarray, what: str) -> np.ndarray:
    arr = np.array(emb, dtype=np.float32)  # copy
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{what} must be a non-empty 1-D vector, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} contains NaN or inf")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, slots=True, eq=False)
class PersonObservation:
    """What one perception update says about one person at one time; ``None`` = not observed.

    Arrays are validated and copied on construction (``pose_cov`` to a read-only 3x3 float64
    [m^2, m^2, rad^2] matrix, ``face_embedding`` to a read-only 1-D float32 vector).
    Compared by identity (arrays make value equality ambiguous).
    """

    pose: Pose2D | None = None
    pose_cov: np.ndarray | None = None
    velocity_mps: tuple[float, float] | None = None
    posture: Posture | None = None
    clothing: Clothing | None = None
    face_embedding: np.ndarray | None = None
    age_range: tuple[int, int] | None = None
    walking_aid: WalkingAid | None = None
    source: str = "unknown"
    upper_lab: tuple[float, float, float] | None = None
    """Shirt colour in CIELAB (L* in [0, 100]) for the tracker's colour score."""
    lower_lab: tuple[float, float, float] | None = None
    """Trouser colour in CIELAB."""

    def __post_init__(self) -> None:
        for attr in ("upper_lab", "lower_lab"):
            lab = getattr(self, attr)
            if lab is not None:
                vals = tuple(float(v) for v in lab)
                if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
                    raise ValueError(
                        f"PersonObservation.{attr} must be three finite numbers (L*, a*, b*), "
                        f"got {lab!r}"
                    )
                object.__setattr__(self, attr, vals)
        if self.pose_cov is not None:
            object.__setattr__(
                self, "pose_cov", _checked_cov(self.pose_cov, "PersonObservation.pose_cov")
            )
        if self.face_embedding is not None:
            object.__setattr__(
                self,
                "face_embedding",
                _checked_embedding(self.face_embedding, "PersonObservation.face_embedding"),
            )
        if self.velocity_mps is not None:
            if len(self.velocity_mps) != 2:
                raise ValueError(
                    "PersonObservation.velocity_mps must be (vx, vy) [m/s], "
                    f"got {self.velocity_mps!r}"
                )
            vx, vy = (float(v) for v in self.velocity_mps)
            object.__setattr__(self, "velocity_mps", (vx, vy))
        if self.age_range is not None:
            lo, hi = (int(a) for a in self.age_range)
            if not 0 <= lo <= hi:
                raise ValueError(
                    f"PersonObservation.age_range must be (low, high) with 0 <= low <= high, "
                    f"got {self.age_range!r}"
                )
            object.__setattr__(self, "age_range", (lo, hi))
        if self.posture is not None:
            object.__setattr__(self, "posture", Posture(self.posture))
        if self.walking_aid is not None:
            object.__setattr__(self, "walking_aid", WalkingAid(self.walking_aid))


@dataclass(slots=True, eq=False)
class PersonTrack:
    """Everything known about one person. Owned by :class:`PeopleModel`: read freely, change
    only through the model (so that events are emitted). Compared by identity."""

    id: int
    pose: Pose2D
    pose_cov: np.ndarray
    velocity_mps: tuple[float, float] | None = None
    posture: Posture = Posture.UNKNOWN
    clothing: Clothing | None = None
    face_embeddings: list[np.ndarray] = field(default_factory=list)
    name: str | None = None
    favourite_drink: str | None = None
    interest: str | None = None
    walking_aid: WalkingAid = WalkingAid.UNKNOWN
    role: Role = Role.UNKNOWN
    age_range: tuple[int, int] | None = None
    first_seen_s: float = 0.0
    last_seen_s: float = 0.0
    ttl_s: float = 30.0
    greeted: bool = False
    seat_id: str | None = None

    def expired(self, t_s: float) -> bool:
        """True once the track has not been seen for longer than its time-to-live.

        Purely a time test: named tracks can be expired too, but
        :meth:`PeopleModel.forget_expired` keeps them.
        """
        return self.last_seen_s + self.ttl_s < t_s


TRACK_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(PersonTrack))
_ARRAY_FIELDS = frozenset({"pose_cov", "face_embeddings"})
QUERYABLE_FIELDS: tuple[str, ...] = tuple(f for f in TRACK_FIELDS if f not in _ARRAY_FIELDS)
"""Fields usable with :meth:`PeopleModel.with_attribute` (array fields have no plain equality)."""

EventKind = Literal["added", "updated", "identified", "greeted", "forgotten", "removed"]


@dataclass(frozen=True, slots=True)
class PeopleEvent:
    """One change to the people model; ``fields`` names the :class:`PersonTrack` fields that
    changed (empty for ``forgotten`` / ``removed``)."""

    kind: EventKind
    track_id: int
    t_s: float
    fields: tuple[str, ...] = ()


Listener = Callable[[PeopleEvent], None]


class UnknownTrack(KeyError):
    """A track id the people model does not hold."""

    def __str__(self) -> str:  # KeyError quotes its argument; we want plain text
        return str(self.args[0])


class PeopleModel:
    """The tracks of all people currently known, with queries and change events.

    Forgetting: :meth:`forget_expired` drops tracks not seen for longer than their ``ttl_s``,
    **except tracks that have a name** — an identified person is kept (for the rest of the
    trial) until removed explicitly with :meth:`remove`.

    Listeners registered with :meth:`subscribe` are called synchronously after each change, in
    subscription order; a change that alters nothing emits no event.
    """

    def __init__(self, default_ttl_s: float = 30.0, max_face_embeddings: int = 10) -> None:
        if not default_ttl_s > 0:
            raise ValueError(f"default_ttl_s must be > 0 [s], got {default_ttl_s!r}")
        if max_face_embeddings < 1:
            raise ValueError(f"max_face_embeddings must be >= 1, got {max_face_embeddings!r}")
        self.default_ttl_s = float(default_ttl_s)
        self.max_face_embeddings = int(max_face_embeddings)
        self._tracks: dict[int, PersonTrack] = {}
        self._next_id = 1
        self._listeners: dict[int, Listener] = {}  # subscription token -> listener
        self._next_token = 0

    # changes -------------------------------------------------------------------------------
    def add(self, obs: PersonObservation, t_s: float, ttl_s: float | None = None) -> PersonTrack:
        """Start a new track from an observation (which must have a pose); ids count up from 1."""
        if obs.pose is None:
            raise ValueError(
                f"cannot add a person without a pose: PersonObservation.pose is None "
                f"(source {obs.source!r})"
            )
        ttl = self.default_ttl_s if ttl_s is None else float(ttl_s)
        if not ttl > 0:
            raise ValueError(f"ttl_s must be > 0 [s], got {ttl_s!r}")
        track = PersonTrack(
            id=self._next_id,
            pose=obs.pose,
            pose_cov=obs.pose_cov if obs.pose_cov is not None else DEFAULT_POSE_COV,
            first_seen_s=t_s,
            last_seen_s=t_s,
            ttl_s=ttl,
        )
        self._next_id += 1
        changed = ["pose", "first_seen_s", "last_seen_s"]
        if obs.pose_cov is not None:
            changed.append("pose_cov")
        self._merge(track, obs, changed)
        self._tracks[track.id] = track
        self._emit(PeopleEvent("added", track.id, t_s, tuple(changed)))
        return track

    def update(
        self, track_id: int, obs: PersonObservation, t_s: float, ttl_s: float | None = None
    ) -> PersonTrack:
        """Merge an observation into a track: every observed (non-``None``) field replaces the
        old value (clothing attribute by attribute), a face embedding is appended (keeping the
        most recent ``max_face_embeddings``), and ``last_seen_s`` advances to ``t_s`` (never
        backwards). ``ttl_s`` (> 0), when given, becomes the track's new time to live (the
        tracker's forgetting curve lengthens it with every update)."""
        track = self._track(track_id)
        if ttl_s is not None and not ttl_s > 0:
            raise ValueError(f"update(track {track_id}): ttl_s must be > 0 [s], got {ttl_s!r}")
        faces = track.face_embeddings
        if obs.face_embedding is not None and faces and faces[-1].shape != obs.face_embedding.shape:
            raise ValueError(
                f"update(track {track_id}): face embedding of dimension "
                f"{obs.face_embedding.shape[0]} does not match the track's dimension "
                f"{faces[-1].shape[0]}"
            )
        changed: list[str] = []
        if obs.pose is not None and obs.pose != track.pose:
            track.pose = obs.pose
            changed.append("pose")
        if obs.pose_cov is not None and not np.array_equal(obs.pose_cov, track.pose_cov):
            track.pose_cov = obs.pose_cov
            changed.append("pose_cov")
        self._merge(track, obs, changed)
        if ttl_s is not None and float(ttl_s) != track.ttl_s:
            track.ttl_s = float(ttl_s)
            changed.append("ttl_s")
        if t_s > track.last_seen_s:
            track.last_seen_s = t_s
            changed.append("last_seen_s")
        if changed:
            self._emit(PeopleEvent("updated", track.id, t_s, tuple(changed)))
        return track

    def _merge(self, track: PersonTrack, obs: PersonObservation, changed: list[str]) -> None:
        """Copy the observed non-pose fields of ``obs`` into ``track``, noting what changed."""
        if obs.velocity_mps is not None and obs.velocity_mps != track.velocity_mps:
            track.velocity_mps = obs.velocity_mps
            changed.append("velocity_mps")
        if obs.posture is not None and obs.posture != track.posture:
            track.posture = obs.posture
            changed.append("posture")
        if obs.clothing is not None:
            clothing = (
                obs.clothing if track.clothing is None else track.clothing.merged(obs.clothing)
            )
            if clothing != track.clothing:
                track.clothing = clothing
                changed.append("clothing")
        if obs.face_embedding is not None:
            faces = track.face_embeddings
            faces.append(obs.face_embedding)
            if len(faces) > self.max_face_embeddings:
                del faces[: len(faces) - self.max_face_embeddings]
            changed.append("face_embeddings")
        if obs.age_range is not None and obs.age_range != track.age_range:
            track.age_range = obs.age_range
            changed.append("age_range")
        if obs.walking_aid is not None and obs.walking_aid != track.walking_aid:
            track.walking_aid = obs.walking_aid
            changed.append("walking_aid")

    def identify(
        self,
        track_id: int,
        *,
        name: str | None = None,
        favourite_drink: str | None = None,
        interest: str | None = None,
        role: Role | None = None,
        t_s: float,
    ) -> PersonTrack:
        """Record who a person is (from dialogue or face recognition); ``None`` = leave as is.

        Names are stripped and must be unique (case-insensitive) among the tracks: naming a
        second track after someone already known is a ValueError — remove or rename the old
        track first.
        """
        track = self._track(track_id)
        if name is None and favourite_drink is None and interest is None and role is None:
            raise ValueError(f"identify(track {track_id}): nothing given to identify")
        if name is not None:
            name = name.strip()
            if not name:
                raise ValueError(f"identify(track {track_id}): name must not be empty")
            holder = self.by_name(name)
            if holder is not None and holder is not track:
                raise ValueError(
                    f"identify(track {track_id}): name {name!r} already belongs to track "
                    f"{holder.id}"
                )
        if role is not None:
            role = Role(role)
        changed: list[str] = []
        for attr, value in (
            ("name", name),
            ("favourite_drink", favourite_drink),
            ("interest", interest),
            ("role", role),
        ):
            if value is not None and getattr(track, attr) != value:
                setattr(track, attr, value)
                changed.append(attr)
        if changed:
            self._emit(PeopleEvent("identified", track.id, t_s, tuple(changed)))
        return track

    def mark_greeted(self, track_id: int, t_s: float) -> PersonTrack:
        """Note that the robot has greeted this person (emits ``greeted`` the first time)."""
        track = self._track(track_id)
        if not track.greeted:
            track.greeted = True
            self._emit(PeopleEvent("greeted", track.id, t_s, ("greeted",)))
        return track

    def assign_seat(self, track_id: int, seat_id: str | None, t_s: float) -> PersonTrack:
        """Give a person a seat (a :class:`~world_model.places.Seat` id), or ``None`` to free
        it. A seat held by another track is a ValueError: free it first."""
        track = self._track(track_id)
        if seat_id is not None:
            for other in self._tracks.values():
                if other.seat_id == seat_id and other is not track:
                    raise ValueError(
                        f"assign_seat(track {track_id}): seat {seat_id!r} is already assigned "
                        f"to track {other.id}"
                    )
        if track.seat_id != seat_id:
            track.seat_id = seat_id
            self._emit(PeopleEvent("updated", track.id, t_s, ("seat_id",)))
        return track

    def forget_expired(self, t_s: float) -> list[int]:
        """Drop every unnamed track whose ``last_seen_s + ttl_s < t_s``; returns their ids.

        Named (identified) tracks are never forgotten; only :meth:`remove` deletes them.
        """
        gone = [tid for tid, tr in self._tracks.items() if tr.name is None and tr.expired(t_s)]
        for tid in gone:
            del self._tracks[tid]
        for tid in gone:
            self._emit(PeopleEvent("forgotten", tid, t_s))
        return gone

    def remove(self, track_id: int, t_s: float) -> PersonTrack:
        """Delete a track (named or not); returns it."""
        track = self._track(track_id)
        del self._tracks[track_id]
        self._emit(PeopleEvent("removed", track_id, t_s))
        return track

    # queries -------------------------------------------------------------------------------
    def _track(self, track_id: int) -> PersonTrack:
        try:
            return self._tracks[track_id]
        except KeyError:
            known = ", ".join(map(str, self._tracks)) or "none"
            raise UnknownTrack(f"no person track with id {track_id!r} (known: {known})") from None

    def get(self, track_id: int) -> PersonTrack:
        """The track with this id; :class:`UnknownTrack` (a KeyError) if there is none."""
        return self._track(track_id)

    def __contains__(self, track_id: object) -> bool:
        return track_id in self._tracks

    def all(self) -> list[PersonTrack]:
        """All tracks, oldest id first."""
        return list(self._tracks.values())

    def __len__(self) -> int:
        return len(self._tracks)

    def __iter__(self) -> Iterator[PersonTrack]:
        """Iterates over a snapshot, so the model may be changed while iterating."""
        return iter(list(self._tracks.values()))

    def by_name(self, name: str) -> PersonTrack | None:
        """The track with this name (case-insensitive, surrounding whitespace ignored)."""
        key = name.strip().casefold()
        return next(
            (t for t in self._tracks.values() if t.name is not None and t.name.casefold() == key),
            None,
        )

    def by_role(self, role: Role) -> list[PersonTrack]:
        role = Role(role)
        return [t for t in self._tracks.values() if t.role is role]

    def where(self, predicate: Callable[[PersonTrack], bool]) -> list[PersonTrack]:
        return [t for t in self._tracks.values() if predicate(t)]

    def with_attribute(self, field: str, value: object) -> list[PersonTrack]:
        """Tracks whose ``field`` equals ``value`` (enum fields also match their string value,
        e.g. ``with_attribute("posture", "sitting")``)."""
        if field not in QUERYABLE_FIELDS:
            raise ValueError(
                f"with_attribute: {field!r} is not a queryable PersonTrack field "
                f"(valid: {', '.join(QUERYABLE_FIELDS)})"
            )
        return [t for t in self._tracks.values() if getattr(t, field) == value]

    def in_room(self, room: str, places: SemanticMap) -> list[PersonTrack]:
        """Tracks whose position lies in the named room (UnknownPlace if the map has no such
        room)."""
        r = places.room(room)
        return [t for t in self._tracks.values() if r.contains(t.pose.x_m, t.pose.y_m)]

    def nearest(
        self,
        x_m: float,
        y_m: float,
        *,
        max_distance_m: float = math.inf,
        predicate: Callable[[PersonTrack], bool] | None = None,
    ) -> PersonTrack | None:
        """The track nearest to the point within ``max_distance_m`` [m] (inclusive) among those
        satisfying ``predicate``; ties go to the lower id."""
        best: PersonTrack | None = None
        best_d = max_distance_m
        for t in self._tracks.values():
            d = math.hypot(t.pose.x_m - x_m, t.pose.y_m - y_m)
            if d <= best_d and (best is None or d < best_d) and (predicate is None or predicate(t)):
                best, best_d = t, d
        return best

    def not_greeted(self) -> list[PersonTrack]:
        return [t for t in self._tracks.values() if not t.greeted]

    # events --------------------------------------------------------------------------------
    def subscribe(self, listener: Listener) -> Callable[[], None]:
        """Call ``listener`` after every change; returns a function that unsubscribes it
        (calling that more than once is harmless)."""
        token = self._next_token
        self._next_token += 1
        self._listeners[token] = listener

        def unsubscribe() -> None:
            self._listeners.pop(token, None)

        return unsubscribe

    def _emit(self, event: PeopleEvent) -> None:
        """Deliver to every listener; if any raise, the first error is re-raised after all have
        been called (several errors: an ExceptionGroup)."""
        errors: list[Exception] = []
        for listener in tuple(self._listeners.values()):
            try:
                listener(event)
            except Exception as e:
                errors.append(e)
        if len(errors) == 1:
            raise errors[0]
        if errors:
            raise ExceptionGroup(f"{len(errors)} people-event listeners failed", errors)
