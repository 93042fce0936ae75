"""Referee judges of the Receptionist's social items (gaze, acknowledging people, who was
introduced to whom, shared interests, the oldest guest on the sofa), from ground truth.

Ground truth as in :mod:`sim_adapters.sim.judges_receptionist`: the people with their true
names, interests, ages and seats, the robot's pose and gaze, the sentences in the air (who
speaks, from when to when) and the robot's pointing gestures.
"""

from __future__ import annotations

import math
import re
from typing import Any

from pydantic import Field

from sim_adapters.sim.judges_receptionist import (
    MOVING_MPS,
    SEAT_POINT_M,
    _bearing_off,
    _Guests,
    _people,
    _Person,
    looked_at,
)
from sim_adapters.sim.referee import Judge, JudgeContext, JudgeParams, TruthView, referee_heard


def _present(truth: TruthView) -> list[_Person]:
    return [p for p in _people(truth) if p.present]


def _statements(text: str) -> list[str]:
    """The sentences of ``text`` that are not questions."""
    parts = re.split(r"(?<=[.!?])\s+", text.strip())
    return [s for s in parts if s and not s.endswith("?")]


class GazeAwayFromPartner(Judge):
    """Persistent gaze away from the conversational partner: while a person speaks to the
    robot (the partner), the robot, standing, looks more than ``away_deg`` off them; once that
    adds up to ``away_s`` within one conversation (the same partner's sentences with pauses
    below ``gap_s``), it is one penalty. Driving time does not count (the robot must look
    where it goes)."""

    class Params(JudgeParams):
        away_deg: float = Field(default=45.0, gt=0, le=180)
        away_s: float = Field(default=3.0, gt=0)
        gap_s: float = Field(default=10.0, gt=0)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._partner: str | None = None
        self._last_heard_s = -math.inf
        self._away_s = 0.0
        self._penalised = False
        self._last_t: float | None = None

    def on_step(self, truth: TruthView) -> str | None:
        now = truth.t_s
        dt = 0.0 if self._last_t is None else now - self._last_t
        self._last_t = now
        speech = getattr(truth, "speech", None)
        if speech is None:
            return None
        speaking = [s for s in speech.bus.in_progress(now) if s.speaker != "robot"]
        speaking = [s for s in speaking if s.start_s <= now <= s.end_s]
        if not speaking:
            return None
        who = min(speaking, key=lambda s: s.start_s).speaker
        if who != self._partner or now - self._last_heard_s > self.p.gap_s:
            self._partner, self._away_s, self._penalised = who, 0.0, False
        self._last_heard_s = now
        v, _ = truth.robot_speed()
        partner = next((q for q in _present(truth) if q.id == who), None)
        if partner is None or abs(v) > MOVING_MPS or self._penalised:
            return None
        if _bearing_off(truth, partner.x_m, partner.y_m) > math.radians(self.p.away_deg):
            self._away_s += dt
        if self._away_s >= self.p.away_s:
            self._penalised = True
            return f"looked away from {who} for {self._away_s:.1f} s while they spoke"
        return None


class NotAcknowledging(Judge):
    """A guest the robot came within ``near_m`` of and did not acknowledge within
    ``within_s``: it finished no sentence while looking at them (once per guest)."""

    class Params(JudgeParams):
        near_m: float = Field(default=1.5, gt=0)
        within_s: float = Field(default=20.0, gt=0)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._met: dict[str, float] = {}
        self._done: set[str] = set()

    def on_step(self, truth: TruthView) -> str | None:
        rx, ry, _ = truth.robot_xyth()
        for p in _present(truth):
            if p.spec.role != "guest" or p.id in self._done:
                continue
            if p.id not in self._met:
                if math.hypot(p.x_m - rx, p.y_m - ry) <= self.p.near_m:
                    self._met[p.id] = truth.t_s
                continue
            if truth.t_s - self._met[p.id] > self.p.within_s:
                self._done.add(p.id)
                return f"did not acknowledge {p.id} within {self.p.within_s:.0f} s"
        return None

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        seen = looked_at(truth)
        if seen is not None and seen.spec.role == "guest":
            self._met.setdefault(seen.id, truth.t_s)
            self._done.add(seen.id)
        return None


class IntroducedWrong(Judge):
    """The robot introduced the wrong persons: a statement "<name>, this is <name2>" (the cue
    at the start of the sentence or after the addressed name) said while looking at someone
    who is neither <name> (the listener) nor <name2> (the person introduced, whom looking at
    identifies), or, "[<name>,] this is <name2>", at someone who is neither host nor guest
    (once per pair of introduced and looked-at person). When a named person is within
    ``doubt_deg`` as near the gaze axis as the one looked at (neighbours on a sofa seen from
    afar), the referee cannot tell and gives no penalty. A greeting ("Nice to meet you,
    Angel") is no introduction."""

    class Params(JudgeParams):
        cues: list[str] = Field(default_factory=lambda: ["this is"], min_length=1)
        doubt_deg: float = Field(default=5.0, ge=0)
        """A named person this much farther off the gaze axis than the one looked at [deg]
        still counts as looked at: a referee cannot tell neighbours apart more finely."""

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._seen: set[tuple[str, str]] = set()

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        seen = looked_at(truth)
        if seen is None:
            return None
        people = _present(truth)
        for sentence in _statements(text):
            low = sentence.lower()
            cue = next((c for c in self.p.cues if re.match(rf"^(?:[^,]+, )?{c}\b", low)), None)
            if cue is None:
                continue
            head, tail = low.split(cue, 1)
            introduced = [q for q in people if referee_heard(tail, str(q.spec.name))]
            addressed = [q for q in people if referee_heard(head, str(q.spec.name))]
            for who in introduced:
                named = {q.id for q in addressed} | {who.id}
                wrong = seen.spec.role not in ("host", "guest") or (
                    bool(addressed) and seen.id not in named
                )
                # the benefit of the doubt: someone named is about as near the gaze axis
                off = _bearing_off(truth, seen.x_m, seen.y_m)
                doubt = math.radians(self.p.doubt_deg)
                if wrong and any(
                    _bearing_off(truth, q.x_m, q.y_m) - off <= doubt
                    for q in people
                    if q.id in named
                ):
                    wrong = False
                if wrong and (who.id, seen.id) not in self._seen:
                    self._seen.add((who.id, seen.id))
                    return f"introduced {who.id} while looking at {seen.id}"
        return None


class SharedInterest(Judge):
    """A remark on a shared interest, right by ground truth: a statement with a sharing cue
    ("you all like", "both like", "share", "in common") that names an interest two or more
    present persons truly have; or, when nobody present shares one and at least
    ``none_after_guests`` guests are present, a statement that they share none ("no interest
    in common", "share no interest")."""

    class Params(JudgeParams):
        cues: list[str] = Field(
            default_factory=lambda: ["you all like", "both like", "share", "in common"]
        )
        none_cues: list[str] = Field(
            default_factory=lambda: ["share no interest", "no interest in common", "no shared"]
        )
        none_after_guests: int = Field(default=2, ge=1)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._guests = _Guests()

    def on_step(self, truth: TruthView) -> str | None:
        self._guests.update(truth)
        return None

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        self._guests.update(truth)
        people = _present(truth)
        counts: dict[str, int] = {}
        for q in people:
            if q.spec.interest:
                key = str(q.spec.interest).lower()
                counts[key] = counts.get(key, 0) + 1
        shared = sorted(k for k, n in counts.items() if n >= 2)
        guests = sum(1 for q in people if q.spec.role == "guest")
        for sentence in _statements(text):
            low = sentence.lower()
            if any(c in low for c in self.p.none_cues):
                if not shared and guests >= self.p.none_after_guests:
                    return "said, rightly, that nobody shares an interest"
                continue
            if not any(c in low for c in self.p.cues):
                continue
            for interest in shared:
                if referee_heard(sentence, interest):
                    return f'named the shared interest "{interest}"'
        return None


def _age_y(spec: Any) -> float:
    low, high = spec.age_range
    return (low + high) / 2.0


class OldestOnSofa(Judge):
    """At the end: the oldest guest (highest middle of the true age range; ties: any of
    them) sat on a sofa seat that was free when the robot pointed at it (the seat nearest the
    pointed spot within :data:`SEAT_POINT_M`)."""

    class Params(JudgeParams):
        kind: str = "sofa"

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self._seats: dict[str, tuple[float, float, bool]] = {}
        for f in ctx.semantic_map.furniture.values():
            for s in f.seats:
                self._seats[s.id] = (s.pose.x_m, s.pose.y_m, f.kind == params.kind)
        self._offered: set[str] = set()
        self._ages: dict[str, float] = {}
        self._on_sofa: set[str] = set()

    def on_robot_pointed(self, truth: TruthView, x_m: float, y_m: float, z_m: float) -> None:
        taken = {p.seat for p in _present(truth) if p.seat is not None}
        best, best_d = None, SEAT_POINT_M
        for seat, (sx, sy, _) in self._seats.items():
            d = math.hypot(sx - x_m, sy - y_m)
            if d <= best_d:
                best, best_d = seat, d
        if best is not None and best not in taken:
            self._offered.add(best)
        return None

    def on_step(self, truth: TruthView) -> str | None:
        for p in _present(truth):
            if p.spec.role != "guest":
                continue
            self._ages[p.id] = _age_y(p.spec)
            seat = self._seats.get(p.seat) if p.seat is not None else None
            if seat is not None and seat[2] and p.seat in self._offered:
                self._on_sofa.add(p.id)
        return None

    def on_finish(self, truth: TruthView | None, outcome: str) -> list[str]:
        if not self._ages:
            return []
        oldest = max(self._ages.values())
        won = sorted(g for g in self._on_sofa if self._ages[g] == oldest)
        return [f"seated the oldest guest {won[0]} on the sofa"] if won else []


JUDGES: dict[str, type[Judge]] = {
    "gaze_away_from_partner": GazeAwayFromPartner,
    "not_acknowledging": NotAcknowledging,
    "introduced_wrong": IntroducedWrong,
    "shared_interest": SharedInterest,
    "oldest_on_sofa": OldestOnSofa,
}
"""The social judge types, registered by :func:`referee.default_registry`."""
