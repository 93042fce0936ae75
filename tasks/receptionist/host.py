"""Which of the people seated in the living room is the host.

The robot is told the host's name (and drink) before the test, never what they look like or
where they sit; other people may sit in the room too. :class:`IdentifyHost` takes the
people the camera saw in the room (the seat survey has just looked at every seat) who are
neither a guest nor already known not to be the host. One candidate is the host. With
several, the robot asks them in turn, nearest first: "Excuse me, what is your name?".

People answer the robot when it faces them, and of several in front of it the nearest one
speaks: the person who answers is taken to be the one nearest the robot within
:data:`ANSWERER_HALF_ANGLE_RAD` of its gaze (base heading plus head pan, as the robot reads
them). To ask someone with a nearer person beside them (a guest who just sat down, a
neighbour on the sofa), the robot looks a little to the far side of them, so that the nearer
people are out of that cone (:func:`gaze_for`); someone it cannot single out that way from
where it stands it drives up to (:data:`STAND_M` from them, at most :data:`MAX_MOVES`
times) and asks from there. An answer naming the host (matched against the
year's names like the guests' answers) makes the answerer's track the host, another name
heard clearly marks it as not the host, and an answer with a guest's name means the guest
answered in their place: that candidate is asked again from near. A candidate whose answer
was not understood is asked once more. When everyone else said another name, the one left
is the host; when nobody named the host, the nearest candidate not known to be someone else
is the best guess (as before the robot asked).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import ClassVar

from executive import events
from executive.port import ActionHandle, Capability, Point3D, Pose2D, Utterance
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.dialogue.vocabulary_match import best_match
from skills.people_watch import associate, nearest_seat
from skills.perception.camera.percept import perceive_frame
from skills.speech import SpeakThenListen
from tasks.receptionist.state import HEAD_SEATED_M, Reception, remember
from world_model.people import PersonTrack, Role

ASK_HOST = "Excuse me, what is your name?"
RECENT_S = 30.0
"""People seen in the room this recently are candidates [s]."""
ANSWERER_HALF_ANGLE_RAD = math.radians(60.0)
"""The person who answers is the nearest one within this of the robot's gaze [rad]."""
EARSHOT_M = 4.0
"""People farther than this from the robot do not hear it ask [m]."""
LISTEN_S = 6.0
ASKS_PER_PERSON = 2
CLEAR_CONFIDENCE = 0.72
"""An answer heard at least this confidently and not naming the host is someone else's name
(a misheard one has a lower confidence)."""
NOT_HOST_SIMILARITY = 60.0
"""... when no window of it is this similar to the host's name [0-100]."""
MARGIN_RAD = math.radians(10.0)
"""Safety margin on both sides of the answering cone's edge (people's positions are
perceived to 0.1-0.3 m) [rad]."""
MAX_MOVES = 2
"""At most this many candidates are driven up to, to ask them from near."""
STAND_M = 1.0
"""How far from a candidate (on the way from where it stood) the robot asks them from, when
it drove up [m]."""
SAME_PERSON_M = 0.5
"""Two candidate tracks this close are one person seen twice [m] (seats are 0.65 m apart)."""
AS_NEAR_M = 0.25
"""People up to this much farther than the one asked may still answer in their place [m]."""


def _bearing(x0: float, y0: float, x1: float, y1: float) -> float:
    return math.atan2(y1 - y0, x1 - x0)


def _apart(a: PersonTrack, b: PersonTrack) -> float:
    return math.hypot(a.pose.x_m - b.pose.x_m, a.pose.y_m - b.pose.y_m)


def _off(a: float, b: float) -> float:
    return abs(math.remainder(a - b, math.tau))


def gaze_for(bearing_rad: float, others_rad: Sequence[float]) -> float | None:
    """A gaze direction [rad] that has the person at ``bearing_rad`` inside the answering
    cone and every bearing of ``others_rad`` (the people as near as them) outside it, with
    :data:`MARGIN_RAD` to spare; the one closest to looking straight at them, or ``None``
    when there is none."""
    inside = ANSWERER_HALF_ANGLE_RAD - MARGIN_RAD
    outside = ANSWERER_HALF_ANGLE_RAD + MARGIN_RAD
    steps = int(math.degrees(inside) // 2)
    for k in sorted(range(-steps, steps + 1), key=abs):
        g = bearing_rad + math.radians(2.0 * k)
        if all(_off(g, o) >= outside for o in others_rad):
            return g
    return None


class IdentifyHost(SpeakThenListen):
    """Name the host's track (see the module docstring); fails when nobody unnamed who is
    no guest was seen in ``room`` lately."""

    requires: ClassVar[tuple[Capability, ...]] = (
        Capability.CAMERA, Capability.HEAD, Capability.SPEECH_OUT, Capability.SPEECH_IN,
    )  # fmt: skip
    waits_for_people: ClassVar[bool] = True

    def __init__(self, ctx: TaskContext, state: Reception, room: str, names: Sequence[str]) -> None:
        super().__init__("Recognise the host", ctx, 60.0, LISTEN_S)
        self.state, self.room = state, room
        host = [state.host.name] if state.host.name else []
        self.names = tuple(dict.fromkeys([*names, *host]))
        self._queue: list[int] = []
        self._asked: dict[int, int] = {}
        self._not_host: set[int] = set()
        self._current: int | None = None
        self._head: ActionHandle[None] | None = None
        self._done: ExecutionResult | None = None
        self._stamp = -math.inf
        self._drive: ActionHandle[None] | None = None
        self._moved_to: set[int] = set()
        self._closer: set[int] = set()

    # candidates ---------------------------------------------------------------------------
    def candidates(self) -> list[PersonTrack]:
        """Unnamed people seen in the room lately who are no guest and not known not to be
        the host, nearest the robot first; only those seen on a seat if there are any (the
        host sits; a track left behind by a guest walking to their seat does not)."""
        exclude = {g.track_id for g in self.state.guests} | self._not_host
        since = self.ctx.now_s() - RECENT_S
        people = self.ctx.world.people.in_room(self.room, self.ctx.world.places)
        found = [t for t in people if t.name is None and t.id not in exclude
                 and t.last_seen_s >= since and t.role is not Role.PASSIVE]  # fmt: skip
        seats = [(s.id, Point3D(s.pose.x_m, s.pose.y_m, 0.0))
                 for s in self.ctx.world.places.seats(self.room)]  # fmt: skip
        seated = [t for t in found if nearest_seat(t.pose.x_m, t.pose.y_m, seats) is not None]
        pose = self.parts.base.pose()
        return sorted(seated or found, key=lambda t: math.hypot(t.pose.x_m - pose.x_m,
                                                                t.pose.y_m - pose.y_m))  # fmt: skip

    def start(self) -> None:
        self._asked, self._not_host, self._done, self._moved_to = {}, set(), None, set()
        self._closer = set()
        self._head = self._speaking = self._listening = self._drive = None
        self._current = None
        host = self.state.host
        if host.track_id is not None and host.track_id in self.ctx.world.people:
            self._done = ExecutionResult.success("host already known")
            return
        found = self.candidates()
        if not found:
            self._done = ExecutionResult.failure(f"nobody unnamed seen in {self.room}")
        elif len(found) == 1:
            self._done = self._host(found[0], "the only person seen there")
        else:
            self._queue = [t.id for t in found]
            self._ask_next()

    def _host(self, track: PersonTrack, why: str) -> ExecutionResult:
        self.ctx.emit(events.PERCEPTION, {"what": "host", "track": track.id, "why": why})
        remember(self.ctx, self.state.host, track, Role.HOST)
        self.state.host.seated = True
        return ExecutionResult.success(f"host is person {track.id} ({why})")

    # asking -------------------------------------------------------------------------------
    def _live(self) -> list[int]:
        """The candidates still in question: not known to be someone else (a second track
        within :data:`SAME_PERSON_M` of one ruled out is that person seen twice)."""
        people = self.ctx.world.people
        ruled_out = [people.get(t) for t in self._not_host if t in people]
        out: list[int] = []
        for tid in self._queue:
            if tid not in people or tid in self._not_host:
                continue
            t = people.get(tid)
            if all(_apart(t, o) > SAME_PERSON_M for o in ruled_out):
                out.append(tid)
        return out

    def _ask_next(self) -> None:
        """Look so as to ask the next candidate (first driving up to one it cannot single
        out from here), or decide (``self._done``) when none is left."""
        people = self.ctx.world.people
        self._closer -= self._moved_to  # driven up to: asked from there
        live = self._live()
        if (
            live
            and self._not_host
            and all(_apart(people.get(t), people.get(live[0])) <= SAME_PERSON_M for t in live)
        ):  # one person left (maybe seen as two tracks)
            self._done = self._host(people.get(live[0]), "the others said other names")
            return
        fresh = [t for t in live if self._asked.get(t, 0) == 0]
        again = [t for t in live if 0 < self._asked.get(t, 0) < ASKS_PER_PERSON]
        far: list[int] = []
        for pick in [*fresh, *again]:
            gaze = None if pick in self._closer else self._gaze_to_ask(people.get(pick))
            if gaze is None:
                far.append(pick)
                continue
            self._asked[pick] = self._asked.get(pick, 0) + 1
            self._look(pick, gaze)
            return
        far = [t for t in far if t not in self._moved_to]
        if far and len(self._moved_to) < MAX_MOVES:
            self._go_to(people.get(far[0]))
            return
        self._done = self._best_guess(live)

    def _look(self, pick: int, gaze: float) -> None:
        self._current = pick
        pose = self.parts.base.pose()
        t = self.ctx.world.people.get(pick)
        d = max(math.hypot(t.pose.x_m - pose.x_m, t.pose.y_m - pose.y_m), 0.5)
        at = Point3D(pose.x_m + d * math.cos(gaze), pose.y_m + d * math.sin(gaze), HEAD_SEATED_M)
        self._head = self.track(self.parts.head.look_at(at))
        self.feedback(f"asking person {pick} for their name")
        self.ctx.emit(events.PERCEPTION, {
            "what": "ask_host", "track": pick, "gaze_deg": round(math.degrees(gaze)),
            "people": [[t.id if t else None, round(x, 2), round(y, 2), t.name if t else None]
                       for t, x, y in self._heard_by()],
        })  # fmt: skip

    def _go_to(self, track: PersonTrack) -> None:
        """Drive up to :data:`STAND_M` in front of ``track`` (from where the robot is),
        looking at them, to ask them from there."""
        self._moved_to.add(track.id)
        pose = self.parts.base.pose()
        dx, dy = pose.x_m - track.pose.x_m, pose.y_m - track.pose.y_m
        d = max(math.hypot(dx, dy), 1e-6)
        stand = min(STAND_M, d)
        goal = Pose2D(track.pose.x_m + dx / d * stand, track.pose.y_m + dy / d * stand,
                      math.atan2(-dy, -dx))  # fmt: skip
        self.feedback(f"going closer to person {track.id} to ask them")
        self.ctx.emit(events.PERCEPTION, {"what": "ask_host_closer", "track": track.id,
                                          "x_m": round(goal.x_m, 2),
                                          "y_m": round(goal.y_m, 2)})  # fmt: skip
        self.parts.head.look_at(Point3D(track.pose.x_m, track.pose.y_m, HEAD_SEATED_M))
        self._drive = self.track(self.parts.base.navigate_to(goal, tolerance_m=0.3))

    def _heard_by(self) -> list[tuple[PersonTrack | None, float, float]]:
        """The people who may answer, as (track, x, y): those seen lately, named (a guest
        sitting there) or candidates (out of the camera's view while it looks aside), and
        the guest who just sat down on the offered seat (``None``: at the seat, where the
        robot watched them sit; their track may lag behind)."""
        since = self.ctx.now_s() - RECENT_S
        pose = self.parts.base.pose()
        near: list[tuple[PersonTrack | None, float, float]] = [
            (t, t.pose.x_m, t.pose.y_m) for t in self.ctx.world.people
            if t.last_seen_s >= since or t.name is not None or t.id in self._queue
        ]  # fmt: skip
        seat = self.state.seat_point
        if seat is not None and any(g.seated for g in self.state.guests):
            near.append((None, seat.x_m, seat.y_m))
        return [p for p in near if math.hypot(p[1] - pose.x_m, p[2] - pose.y_m) <= EARSHOT_M]

    def _gaze_to_ask(self, track: PersonTrack) -> float | None:
        pose = self.parts.base.pose()
        x, y = pose.x_m, pose.y_m
        d = math.hypot(track.pose.x_m - x, track.pose.y_m - y)
        others = [_bearing(x, y, px, py) for t, px, py in self._heard_by()
                  if t is not track and math.hypot(px - x, py - y) <= d + AS_NEAR_M]  # fmt: skip
        return gaze_for(_bearing(x, y, track.pose.x_m, track.pose.y_m), others)

    def _best_guess(self, live: list[int]) -> ExecutionResult:
        people = self.ctx.world.people
        if not live:
            return ExecutionResult.failure(
                f"nobody in {self.room} said they are {self.state.host.name}"
            )
        return self._host(people.get(live[0]), "best guess: nobody else said their name")

    def _answerer(self) -> PersonTrack | None:
        """Who answered: the person nearest the robot within the answering cone of its
        gaze now (base heading plus head pan); ``None`` for the seated guest or nobody."""
        pose = self.parts.base.pose()
        gaze = pose.theta_rad + self.parts.head.pan_tilt_rad()[0]
        best, best_d = None, math.inf
        for t, px, py in self._heard_by():
            d = math.hypot(px - pose.x_m, py - pose.y_m)
            if d < best_d and _off(_bearing(pose.x_m, pose.y_m, px, py), gaze) <= (
                ANSWERER_HALF_ANGLE_RAD
            ):
                best, best_d = t, d
        return best

    def _watch(self) -> None:
        """Keep the people seen meanwhile up to date (the head turns to each)."""
        frame = self.parts.camera.latest_frame()
        if frame is None or frame.stamp_s <= self._stamp:
            return
        self._stamp = frame.stamp_s
        try:
            associate(self.ctx, perceive_frame(frame), self.ctx.now_s())
        except ValueError as exc:
            self.feedback(f"bad camera frame: {exc}")

    def step(self) -> ExecutionResult | None:
        if self._done is not None:
            return self._done
        self._watch()
        if self._drive is not None:
            if not self._drive.status.done:
                return None
            self._drive = None
            self._ask_next()
            return self._done
        if self._head is not None:
            if not self._head.status.done:
                return None
            self._head = None
            self.say_then_listen(ASK_HOST)
            return None
        return super().step()

    def judge(self, utt: Utterance | None) -> ExecutionResult | None:
        """Who answered, and whether the name they said is the host's."""
        match = None
        if utt is not None and self.names:
            match = best_match(utt.text, self.names, utt.confidence)
        self.emit_heard(utt, topic="host name", match=None if match is None else match.value)
        who = self._answerer()
        self.ctx.emit(events.PERCEPTION, {"what": "host_answer", "asked": self._current,
                                          "answerer": None if who is None else who.id})  # fmt: skip
        guests = {g.name for g in self.state.guests if g.name}
        if match is not None and match.value in guests and match.value != self.state.host.name:
            # a guest answered in their place: ask them from closer
            if self._current is not None:
                self._closer.add(self._current)
        elif who is not None and who.name is None and utt is not None:
            host = self.state.host.name
            if match is not None and match.value == host and match.runner_up < match.similarity:
                return self._host(who, f"said the name {match.value}")
            said_host = best_match(utt.text, [host] if host else [], 1.0, min_similarity=0.0)
            if utt.confidence >= CLEAR_CONFIDENCE and (
                said_host is None or said_host.similarity < NOT_HOST_SIMILARITY
            ):  # heard clearly, and another name: someone else
                self._not_host.add(who.id)
                self.ctx.world.people.identify(who.id, role=Role.PASSIVE, t_s=self.ctx.now_s())
        self._ask_next()
        return self._done
