"""Referee judges of the Receptionist sheets, scored from the simulator's ground truth.

Ground truth is the world the referee is handed (``SimWorld``): the people with their true
names, drinks, interests and seats, the robot's base pose and head pan, its pointing gestures,
the utterances in the air. A guest is numbered by order of arrival (first time present).

The robot's gaze is its base heading plus the head's pan; it looks at a person when the
bearing to them is within :data:`GAZE_HALF_ANGLE_RAD` of it.
"""

from __future__ import annotations

import colorsys
import math
import re
from collections import deque
from collections.abc import Sequence
from typing import Any, Literal, Protocol

from pydantic import Field

from sim_adapters.sim.judges_follow import FollowedHost
from sim_adapters.sim.referee import Judge, JudgeContext, JudgeParams, TruthView, referee_heard
from sim_adapters.sim.scenario.colours import COLOURS, HAIR_COLOURS

GAZE_HALF_ANGLE_RAD = math.radians(20.0)
SEAT_POINT_M = 0.6
"""A pointing gesture offers the seat nearest to it within this distance [m]."""
MOVING_MPS = 0.1
"""The robot counts as driving above this speed [m/s]."""


class _Person(Protocol):
    id: str
    spec: Any
    x_m: float
    y_m: float
    present: bool
    seat: str | None


def _people(truth: TruthView) -> Sequence[_Person]:
    return getattr(truth, "people", ())


def _gaze_rad(truth: TruthView) -> float:
    _, _, th = truth.robot_xyth()
    head = getattr(truth, "head", None)
    return th + (head.pan_rad if head is not None else 0.0)


def _bearing_off(truth: TruthView, x_m: float, y_m: float) -> float:
    rx, ry, _ = truth.robot_xyth()
    return abs(math.remainder(math.atan2(y_m - ry, x_m - rx) - _gaze_rad(truth), math.tau))


def looked_at(truth: TruthView) -> _Person | None:
    """The present person the robot looks at: the one nearest the gaze axis, within the gaze
    cone, if any."""
    best, best_off = None, GAZE_HALF_ANGLE_RAD
    for p in _people(truth):
        if not p.present:
            continue
        off = _bearing_off(truth, p.x_m, p.y_m)
        if off <= best_off:
            best, best_off = p, off
    return best


class _Guests:
    """Guests in order of arrival (the first step each is seen present)."""

    def __init__(self) -> None:
        self.order: list[str] = []

    def update(self, truth: TruthView) -> None:
        for p in _people(truth):
            if p.present and p.spec.role == "guest" and p.id not in self.order:
                self.order.append(p.id)

    def index(self, person_id: str) -> int | None:
        return self.order.index(person_id) if person_id in self.order else None


class GuestSeatedAsOffered(Judge):
    """A guest sat down on a seat that was free when the robot pointed at it (the seat nearest
    the pointed spot within :data:`SEAT_POINT_M`). ``guest``: only that guest (1 = first)."""

    class Params(JudgeParams):
        guest: int | None = Field(default=None, ge=1)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self._guest = params.guest
        self._seats = {s.id: (s.pose.x_m, s.pose.y_m) for s in ctx.semantic_map.seats()}
        self._offered: set[str] = set()
        self._awarded: set[str] = set()
        self._guests = _Guests()
        self._seated_before: dict[str, str | None] = {}

    def on_robot_pointed(self, truth: TruthView, x_m: float, y_m: float, z_m: float) -> None:
        taken = {p.seat for p in _people(truth) if p.present and p.seat is not None}
        best, best_d = None, SEAT_POINT_M
        for seat, (sx, sy) in self._seats.items():
            d = math.hypot(sx - x_m, sy - y_m)
            if d <= best_d:
                best, best_d = seat, d
        if best is not None and best not in taken:
            self._offered.add(best)
        return None

    def on_step(self, truth: TruthView) -> str | None:
        self._guests.update(truth)
        for p in _people(truth):
            if p.id in self._awarded or p.spec.role != "guest":
                continue
            before = self._seated_before.get(p.id)
            self._seated_before[p.id] = p.seat
            if p.seat is None or p.seat == before or p.seat not in self._offered:
                continue
            i = self._guests.index(p.id)
            if self._guest is not None and (i is None or i + 1 != self._guest):
                continue
            self._awarded.add(p.id)
            self._offered.discard(p.seat)
            return f"{p.id} sat on {p.seat}, a free seat the robot pointed at"
        return None


class Introduced(Judge):
    """The robot said a guest's true name and facts (``mention``) in one sentence, to the
    other people present: to ``everyone`` (host and earlier guests), the ``host`` only, or
    ``pair`` (one award per guest and listener). ``while_looking``: the listener is the person
    the robot looks at while finishing the sentence (otherwise every present person in
    earshot counts as having heard it). ``guest``: only that guest (1 = first)."""

    class Params(JudgeParams):
        to: Literal["everyone", "host", "pair", "each_other"] = "everyone"
        mention: list[Literal["name", "drink", "interest"]] = Field(
            default_factory=lambda: ["name", "drink"], min_length=1
        )
        while_looking: bool = False
        seated: bool = False
        """Only while the guest sits (2023: introduce and offer a seat is one item)."""
        guest: int | None = Field(default=None, ge=1)
        earshot_m: float = Field(default=4.0, gt=0)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._guests = _Guests()
        self._heard_by: dict[str, set[str]] = {}
        self._awarded: set[tuple[str, str]] = set()

    def on_step(self, truth: TruthView) -> str | None:
        self._guests.update(truth)
        return None

    def _mentions(self, text: str, person: _Person) -> bool:
        for what in self.p.mention:
            value = getattr(person.spec, what, None)
            if value is None or not referee_heard(text, str(value)):
                return False
        return True

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        self._guests.update(truth)
        rx, ry, _ = truth.robot_xyth()
        people = [p for p in _people(truth) if p.present]
        for g in people:
            i = self._guests.index(g.id)
            if i is None or (self.p.guest is not None and i + 1 != self.p.guest):
                continue
            if not self._mentions(text, g) or (self.p.seated and g.seat is None):
                continue
            if self.p.while_looking:
                seen = looked_at(truth)
                listeners = [seen] if seen is not None and seen.id != g.id else []
            else:
                listeners = [
                    q for q in people
                    if q.id != g.id and math.hypot(q.x_m - rx, q.y_m - ry) <= self.p.earshot_m
                ]  # fmt: skip
            heard = self._heard_by.setdefault(g.id, set())
            heard.update(q.id for q in listeners)
            if self.p.to == "pair":
                for q in listeners:
                    if (g.id, q.id) not in self._awarded:
                        self._awarded.add((g.id, q.id))
                        return f"introduced {g.id} to {q.id}"
                continue
            if self.p.to == "each_other":
                if len(self._guests.order) < 2 or (g.id, "") in self._awarded:
                    continue
                first, second = self._guests.order[:2]
                if second in self._heard_by.get(first, set()) and first in self._heard_by.get(
                    second, set()
                ):
                    self._awarded.add((g.id, ""))
                    return f"introduced {first} and {second} to each other"
                continue
            wanted = self._audience(people, g)
            if wanted and wanted <= heard and (g.id, "") not in self._awarded:
                self._awarded.add((g.id, ""))
                return f"introduced {g.id} to {', '.join(sorted(wanted))}"
        return None

    def _audience(self, people: Sequence[_Person], g: _Person) -> set[str]:
        i = self._guests.index(g.id)
        earlier = set(self._guests.order[: i or 0])
        hosts = {p.id for p in people if p.spec.role == "host"}
        return hosts if self.p.to == "host" else hosts | earlier


class LookNavDirection(Judge):
    """Gaze while driving: a drive of at least ``min_path_m`` (ended by a stop of ``stop_s``)
    with the gaze within :data:`GAZE_HALF_ANGLE_RAD` of where the robot went for at least
    ``min_share`` of its moving time earns (``penalise=false``); with ``penalise=true``, a
    drive below ``min_share`` is the penalty. Where it went: the bearing from each moving
    sample to the robot's position ``ahead_s`` later (so looking into a curve counts)."""

    class Params(JudgeParams):
        min_path_m: float = Field(default=2.0, gt=0)
        min_share: float = Field(default=0.8, ge=0, le=1)
        stop_s: float = Field(default=1.0, gt=0)
        ahead_s: float = Field(default=1.5, gt=0)
        penalise: bool = False

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._last: tuple[float, float, float] | None = None
        self._pending: deque[tuple[float, float, float, float, float]] = deque()
        self._path_m = 0.0
        self._moving_s = 0.0
        self._aligned_s = 0.0
        self._still_s = 0.0

    def _judge_pending(self, t: float, x: float, y: float, flush: bool) -> None:
        while self._pending and (flush or t - self._pending[0][0] >= self.p.ahead_s):
            _, px, py, gaze, dt = self._pending.popleft()
            if math.hypot(x - px, y - py) < 0.05:
                continue
            went = math.atan2(y - py, x - px)
            self._moving_s += dt
            if abs(math.remainder(went - gaze, math.tau)) <= GAZE_HALF_ANGLE_RAD:
                self._aligned_s += dt

    def on_step(self, truth: TruthView) -> str | None:
        x, y, _ = truth.robot_xyth()
        t = truth.t_s
        last = self._last
        self._last = (t, x, y)
        if last is None:
            return None
        dt = t - last[0]
        v, _ = truth.robot_speed()
        self._judge_pending(t, x, y, flush=False)
        if abs(v) > MOVING_MPS:
            self._still_s = 0.0
            self._path_m += math.hypot(x - last[1], y - last[2])
            self._pending.append((t, x, y, _gaze_rad(truth), dt))
            return None
        self._still_s += dt
        if self._still_s < self.p.stop_s or (self._moving_s <= 0 and not self._pending):
            return None
        self._judge_pending(t, x, y, flush=True)
        path, moving = self._path_m, self._moving_s
        share = self._aligned_s / moving if moving > 0 else 0.0
        self._path_m = self._moving_s = self._aligned_s = 0.0
        if path < self.p.min_path_m:
            return None
        ok = share >= self.p.min_share
        if ok != self.p.penalise:
            return f"drove {path:.1f} m looking where it went {share:.0%} of the time"
        return None


class GuideToRoom(Judge):
    """A guest reached ``room`` for the first time with the robot there too (led there)."""

    class Params(JudgeParams):
        room: str = "living_room"
        within_m: float = Field(default=3.0, gt=0)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self._room = ctx.semantic_map.room(params.room)
        self._within = params.within_m
        self._done: set[str] = set()

    def on_step(self, truth: TruthView) -> str | None:
        rx, ry, _ = truth.robot_xyth()
        if not self._room.contains(rx, ry):
            return None
        for p in _people(truth):
            if not p.present or p.spec.role != "guest" or p.id in self._done:
                continue
            if self._room.contains(p.x_m, p.y_m) and math.hypot(p.x_m - rx, p.y_m - ry) <= (
                self._within
            ):
                self._done.add(p.id)
                return f"led {p.id} into {self._room.name}"
        return None


class LookAtTalker(Judge):
    """A guest's or the host's sentence ended while the robot looked at them (once per person
    and at most ``per_person`` times)."""

    class Params(JudgeParams):
        per_person: int = Field(default=1, ge=1)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self._per = params.per_person
        self._counts: dict[str, int] = {}
        self._speaking: dict[int, Any] = {}

    def on_step(self, truth: TruthView) -> str | None:
        speech = getattr(truth, "speech", None)
        if speech is None:
            return None
        now = truth.t_s
        for spoken in speech.bus.in_progress(now):
            if spoken.speaker != "robot":
                self._speaking[spoken.seq] = spoken
        note = None
        for seq, spoken in list(self._speaking.items()):
            if spoken.end_s > now + 1e-9:
                continue
            del self._speaking[seq]
            seen = looked_at(truth)
            if note is None and seen is not None and seen.id == spoken.speaker:
                n = self._counts.get(seen.id, 0)
                if n < self._per:
                    self._counts[seen.id] = n + 1
                    note = f"looked at {seen.id} while they spoke"
        return note


class WrongInfo(Judge):
    """The robot went on with a wrong name or drink: a statement (not a question) naming a
    vocabulary name nobody present has, or a person's true name with a vocabulary drink that
    is not theirs (once per wrong value)."""

    class Params(JudgeParams):
        names: list[str] = Field(min_length=1)
        drinks: list[str] = Field(default_factory=list)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._seen: set[str] = set()

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        if "?" in text:
            return None
        people = [p for p in _people(truth) if p.present]
        true_names = {str(p.spec.name).lower() for p in people}
        plain = re.sub(r"'s\b", "", text)  # "Angel's drink" names Angel
        for sentence in plain.replace("!", ".").split("."):
            for name in self.p.names:
                if name.lower() in true_names or not referee_heard(sentence, name):
                    continue
                if name not in self._seen:
                    self._seen.add(name)
                    return f'said the wrong name "{name}"'
            for p in people:
                if not referee_heard(sentence, str(p.spec.name)) or p.spec.drink is None:
                    continue
                for drink in self.p.drinks:
                    if drink.lower() == str(p.spec.drink).lower():
                        continue
                    if referee_heard(sentence, drink) and not referee_heard(
                        sentence, str(p.spec.drink)
                    ):
                        key = f"{p.id}:{drink}"
                        if key not in self._seen:
                            self._seen.add(key)
                            return f'said {p.id} likes "{drink}"'
        return None


class ReactToDoorbell(Judge):
    """A guest arrived at the door (rang) and the robot set off toward them within
    ``within_s`` (it moved ``moved_m`` closer), once per guest."""

    class Params(JudgeParams):
        within_s: float = Field(default=15.0, gt=0)
        moved_m: float = Field(default=0.3, gt=0)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._arrived: dict[str, tuple[float, float]] = {}
        self._done: set[str] = set()

    def on_step(self, truth: TruthView) -> str | None:
        rx, ry, _ = truth.robot_xyth()
        for p in _people(truth):
            if not p.present or p.spec.role != "guest" or p.id in self._done:
                continue
            d = math.hypot(p.x_m - rx, p.y_m - ry)
            if p.id not in self._arrived:
                self._arrived[p.id] = (truth.t_s, d)
                continue
            t0, d0 = self._arrived[p.id]
            if truth.t_s - t0 > self.p.within_s:
                self._done.add(p.id)
            elif d0 - d >= self.p.moved_m:
                self._done.add(p.id)
                return f"went to {p.id} {truth.t_s - t0:.1f} s after they rang"
        return None


class NoConfirmationQuestions(Judge):
    """At the end: one award per fact the robot asked a guest for (``per_guest`` each, for the
    guests it seated or introduced) minus one per confirmation question it asked (a question
    repeating what it understood: "Did you say ...", "I understood ...")."""

    class Params(JudgeParams):
        per_guest: int = Field(default=2, ge=1)
        phrases: list[str] = Field(
            default_factory=lambda: ["did you say", "i understood", "did i understand", "you said"]
        )

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._confirmations = 0
        self._received: set[str] = set()

    def on_step(self, truth: TruthView) -> str | None:
        for p in _people(truth):
            if p.present and p.spec.role == "guest" and p.seat is not None:
                self._received.add(p.id)
        return None

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        if any(referee_heard(text, phrase) for phrase in self.p.phrases):
            self._confirmations += 1
        return None

    def on_finish(self, truth: TruthView | None, outcome: str) -> list[str]:
        n = max(0, len(self._received) * self.p.per_guest - self._confirmations)
        return [f"no confirmation question ({self._confirmations} asked)"] * n


_BASIC_HUES = ((15, "red"), (45, "orange"), (70, "yellow"), (170, "green"), (200, "cyan"),
               (260, "blue"), (320, "purple"), (345, "pink"), (361, "red"))  # fmt: skip


def basic_colour(rgb: tuple[int, int, int]) -> str:
    """The referee's own coarse name of an sRGB colour (black, white, grey, brown or a hue)."""
    h, s, v = colorsys.rgb_to_hsv(*(c / 255.0 for c in rgb))
    if s < 0.2 or v < 0.2:
        return "black" if v < 0.3 else ("white" if v > 0.85 else "grey")
    hue = h * 360.0
    if 10 <= hue < 45 and v < 0.7:
        return "brown"
    if (hue < 15 or hue >= 345) and s < 0.4 and v > 0.8:
        return "pink"
    return next(name for limit, name in _BASIC_HUES if hue < limit)


_HAIR_SPELLING = {"gray": "grey", "blonde": "blond"}
_HAIR_ALSO = {"auburn": ("red", "brown")}
"""Hair words the referee also takes for a true hair colour (auburn is a reddish brown)."""


def hair_right(said: str, true: str) -> bool:
    """Whether the hair colour word ``said`` names the true hair colour ``true`` (grey or
    gray, blond or blonde)."""
    s = _HAIR_SPELLING.get(said.lower(), said.lower())
    t = _HAIR_SPELLING.get(true.lower(), true.lower())
    return s == t or s in _HAIR_ALSO.get(t, ())


def _kind_right(spec: Any, sleeves: str, word: str) -> bool:
    """Whether the garment kind the robot named (``sleeves`` "short" / "long" or "", the
    garment ``word``) is the true one; neutral words name none."""
    if sleeves and getattr(spec, "sleeve_length", sleeves) != sleeves:
        return False
    if word == "shorts":
        return getattr(spec, "drawn_cut", "shorts") == "shorts"
    if word == "skirt":
        return getattr(spec, "drawn_cut", "skirt") in ("skirt", "long_skirt")
    return True


class DescribeTraits(Judge):
    """The robot described the 1st guest to the 2nd (who is present): a sentence with the 1st
    guest's true name and "<colour> top" (or "shirt"), "<colour> trousers" (or "shorts",
    "skirt") or "<colour> hair" (the rulebook's visual attributes: clothing colours and hair
    colour; one judgement per attribute). A clothing colour is right when its last word is
    the referee's basic name of the true clothing colour (or the true name itself) and the
    garment's kind, when the robot named one, is the true one ("short-sleeved" /
    "long-sleeved" before the colour, "shorts" or "skirt"; "top", "shirt" and "trousers" name
    no kind, the robot's neutral words); a hair colour when it is the true
    hair colour (grey/gray, blond/blonde; auburn is red or brown) or, as for clothes, the
    referee's basic name of its colour (the scenarios' "red" hair, sRGB (170, 65, 30), is a
    dark orange the basic names call brown). ``wrong=true`` scores the
    wrong ones."""

    class Params(JudgeParams):
        wrong: bool = False

    _PART = re.compile(
        r"(?:\b(short|long)-sleeved )?(?:(?:dark|light) )?([a-z]+) "
        r"(top|shirt|trousers|shorts|skirt|hair)\b"
    )
    _PART_OF = {"top": "top", "shirt": "top", "trousers": "trousers", "shorts": "trousers",
                "skirt": "trousers", "hair": "hair"}  # fmt: skip

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.wrong = params.wrong
        self._guests = _Guests()
        self._judged: set[str] = set()

    def on_step(self, truth: TruthView) -> str | None:
        self._guests.update(truth)
        return None

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        if len(self._guests.order) < 2:
            return None
        people = {p.id: p for p in _people(truth)}
        first, second = people.get(self._guests.order[0]), people.get(self._guests.order[1])
        if first is None or second is None or not second.present:
            return None
        if not referee_heard(text, str(first.spec.name)):
            return None
        for sleeves, colour, word in self._PART.findall(text.lower()):
            part = self._PART_OF[word]
            if part in self._judged:
                continue
            self._judged.add(part)
            if part == "hair":
                true = str(first.spec.hair_colour).lower()
                right = hair_right(colour, true) or colour == basic_colour(
                    HAIR_COLOURS.get(true, (128, 128, 128))
                )
            else:
                spec = first.spec.clothing.upper if part == "top" else first.spec.clothing.lower
                true = str(spec.colour).lower()
                right = colour == true or colour == basic_colour(COLOURS.get(true, (128, 128, 128)))
                right = right and _kind_right(spec, sleeves, word)
            if right != self.wrong:
                return f"{part} described as {colour} (true: {true})"
        return None


JUDGES: dict[str, type[Judge]] = {
    "describe_traits": DescribeTraits,
    "react_to_doorbell": ReactToDoorbell,
    "no_confirmation_questions": NoConfirmationQuestions,
    "guest_seated_as_offered": GuestSeatedAsOffered,
    "introduced": Introduced,
    "look_nav_direction": LookNavDirection,
    "guide_to_room": GuideToRoom,
    "look_at_talker": LookAtTalker,
    "wrong_info": WrongInfo,
    "followed_host": FollowedHost,
}
"""The Receptionist's judge types, registered by :func:`referee.default_registry`."""
