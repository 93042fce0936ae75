"""Assertions on a trial that read like the rulebook, and the expectations they take.

Phrases are matched with the robot's own matcher, :func:`skills.matching.contains_phrase`:
whole words, case and punctuation ignored, digits are words, an empty phrase matches nothing.
So ``said("my name is")`` matches "Hello, my name is Athome." but not "my names".

Every failure is a :class:`TrialAssertionError` whose message names the task and the seed,
says what was expected and what happened, and ends with the command that reruns the trial
alone with ``--record`` (open the report it writes) and where this trial's trace is.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from executive import events as ev
from skills.matching import contains_phrase, words

if TYPE_CHECKING:
    from athome.testing.trial import Trial

_STATUS_WORDS = {"R": "RUNNING", "S": "SUCCESS", "F": "FAILURE", "I": "INVALID"}
_STATUS_CODES = {**{v: k for k, v in _STATUS_WORDS.items()}, **{k: k for k in _STATUS_WORDS}}


class TrialAssertionError(AssertionError):
    """A trial assertion failed; the message names the seed and the rerun command."""


@dataclass(frozen=True, slots=True)
class Occurrence:
    """Where an expectation matched: time [s], which stream (events or statuses), index."""

    t: float
    stream: str
    index: int
    text: str


class Expect:
    """Something that may happen in a trial (an event, a status change); see the helpers
    :func:`said`, :func:`heard`, :func:`event`, :func:`status`, :func:`scored`, :func:`step`."""

    description = "something"

    def occurrences(self, trial: Trial) -> list[Occurrence]:
        raise NotImplementedError

    def __repr__(self) -> str:
        return self.description


class _EventExpect(Expect):
    def __init__(self, description: str, kind: str, test: Any) -> None:
        self.description = description
        self.kind = kind
        self.test = test

    def occurrences(self, trial: Trial) -> list[Occurrence]:
        from executive.trace_reader import describe_event

        return [
            Occurrence(e.t, "event", i, describe_event(e) if e.kind in _DESCRIBED else e.kind)
            for i, e in enumerate(trial.trace.events)
            if e.kind == self.kind and self.test(e.data)
        ]


_DESCRIBED = (ev.SAID, ev.HEARD, ev.SCORE, ev.COLLISION, ev.NAV_GOAL, ev.NAV_RESULT)


def said(phrase: str) -> Expect:
    """The robot started a sentence containing ``phrase`` (the robot's matcher)."""
    return _EventExpect(
        f"the robot says {phrase!r}", ev.SAID, lambda d: contains_phrase(str(d["text"]), phrase)
    )


def heard(phrase: str) -> Expect:
    """The robot's recogniser returned text containing ``phrase`` (the robot's matcher)."""
    return _EventExpect(
        f"the robot hears {phrase!r}",
        ev.HEARD,
        lambda d: bool(d.get("text")) and contains_phrase(str(d["text"]), phrase),
    )


def event(kind: str, **where: Any) -> Expect:
    """An event of ``kind`` whose data has every ``where`` value (``event("door", open=True)``)."""
    desc = f"a {kind!r} event" + (f" with {where}" if where else "")
    return _EventExpect(desc, kind, lambda d: all(d.get(k) == v for k, v in where.items()))


def scored(item: str) -> Expect:
    """The referee awarded score sheet item ``item``."""
    return _EventExpect(f"item {item!r} scored", ev.SCORE, lambda d: d.get("item") == item)


def step(name: str) -> Expect:
    """The task step (the running leaf the audience sees) became ``name``."""
    return _EventExpect(f"step {name!r}", ev.STEP, lambda d: d.get("step") == name)


class _StatusExpect(Expect):
    def __init__(self, node: str, code: str) -> None:
        if code not in _STATUS_CODES:
            raise ValueError(
                f"status must be one of {', '.join(_STATUS_WORDS.values())}, got {code!r}"
            )
        self.node = node
        self.code = _STATUS_CODES[code]
        self.description = f"node {node!r} -> {_STATUS_WORDS[self.code]}"

    def occurrences(self, trial: Trial) -> list[Occurrence]:
        return [
            Occurrence(s.t, "status", i, f"{s.node} -> {_STATUS_WORDS[s.status]}")
            for i, s in enumerate(trial.status_changes)
            if s.node == self.node and s.status == self.code
        ]


def status(node: str, code: str = "SUCCESS") -> Expect:
    """Tree node ``node`` changed to ``code`` (``SUCCESS``/``S``, ``FAILURE``/``F``, ...)."""
    return _StatusExpect(node, code)


class _ReachedExpect(Expect):
    def __init__(self, place: str, tolerance_m: float) -> None:
        self.place = place
        self.tolerance_m = tolerance_m
        self.description = f"the robot reaches {place!r}"

    def occurrences(self, trial: Trial) -> list[Occurrence]:
        """Every arrival: the robot's centre coming within ``tolerance_m`` of a named location
        or into a room (the path checked every 5 cm)."""
        inside = trial.inside(self.place, self.tolerance_m)
        dense = trial.dense_path()
        arrivals = np.flatnonzero(inside & ~np.concatenate([[False], inside[:-1]]))
        return [
            Occurrence(float(dense[i, 0]), "pose", int(i), f"reached {self.place}")
            for i in arrivals
        ]


def reached(place: str, tolerance_m: float = 0.5) -> Expect:
    """The robot arrived at a named location (within ``tolerance_m``) or entered a room."""
    return _ReachedExpect(place, tolerance_m)


def _after(a: Occurrence, prev: Occurrence | None) -> bool:
    """``a`` comes after ``prev``: later in time, or at the same time and later in its stream
    (order between streams within one tick is not asserted)."""
    if prev is None:
        return True
    if a.t != prev.t:
        return a.t > prev.t
    return a.stream != prev.stream or a.index > prev.index


class TrialAssertions:
    """The ``assert_*`` methods of :class:`~athome.testing.Trial`."""

    def fail(self, what: str) -> TrialAssertionError:
        """A :class:`TrialAssertionError` for this trial: ``what`` plus the rerun command."""
        return TrialAssertionError(
            f"{self.task} seed {self.seed}: {what}\n"
            f"  outcome {self.outcome} ({self.reason or 'no reason'}), score {self.score}/"
            f"{self.max_score}\n"
            f"  rerun alone: {self.rerun_command}\n"
            f"  this trial: {self.trace.path}"
        )

    def assert_outcome(self, expected: str = "SUCCESS") -> None:
        if self.outcome != expected:
            raise self.fail(f"expected outcome {expected}, got {self.outcome}")

    def assert_succeeded(self) -> None:
        self.assert_outcome("SUCCESS")

    def assert_score(self, expected: int | None = None, *, at_least: int | None = None) -> None:
        """The final score is ``expected`` (and/or at least ``at_least``)."""
        got = self.score
        if expected is not None and got != expected:
            raise self.fail(f"expected score {expected}, got {got} (items {self.items})")
        if at_least is not None and got < at_least:
            raise self.fail(
                f"expected a score of at least {at_least}, got {got} (items {self.items})"
            )

    def assert_scored(self, item: str, times: int | None = None) -> None:
        """Item ``item`` was awarded (exactly ``times`` times if given)."""
        items = self.items
        if item not in items:
            raise self.fail(f"the score sheet has no item {item!r} (items: {', '.join(items)})")
        n = items[item]
        if (times is None and n == 0) or (times is not None and n != times):
            want = "at least once" if times is None else f"{times} times"
            raise self.fail(f"expected item {item!r} scored {want}, it was scored {n} times")

    def assert_in_order(self, *expected: Expect) -> list[Occurrence]:
        """Each expectation happened, each after the previous one; returns where they matched."""
        found: list[Occurrence] = []
        prev: Occurrence | None = None
        for i, exp in enumerate(expected):
            occ = exp.occurrences(self)
            nxt = next((o for o in occ if _after(o, prev)), None)
            if nxt is None:
                before = "; ".join(f"{o.text} at {o.t:.1f} s" for o in occ[:3])
                where = f"it happened only before, at: {before}" if occ else "it never happened"
                after = "" if prev is None else f" after {expected[i - 1]!r} at {prev.t:.1f} s"
                raise self.fail(
                    f"expected {exp!r}{after} (step {i + 1} of {len(expected)}); {where}"
                )
            found.append(nxt)
            prev = nxt
        return found

    def assert_said(
        self, phrase: str, *, within_s: float | None = None, after: Expect | None = None
    ) -> float:
        """The robot said something containing ``phrase`` (the robot's matcher), within
        ``within_s`` of the start (or of ``after``, if given); returns when [s]."""
        t0, start = 0.0, "the start"
        if after is not None:
            t0 = self.assert_in_order(after)[0].t
            start = f"{after!r} ({t0:.1f} s)"
        hits = [ln for ln in self.said if ln.t >= t0 and contains_phrase(ln.text, phrase)]
        if not hits:
            said_text = "; ".join(f"{ln.t:.1f} s: {ln.text!r}" for ln in self.said) or "nothing"
            raise self.fail(
                f"expected the robot to say {phrase!r} after {start}; it said: {said_text}"
            )
        t = hits[0].t
        if within_s is not None and t - t0 > within_s:
            raise self.fail(
                f"expected the robot to say {phrase!r} within {within_s:g} s of {start}; "
                f"it did after {t - t0:.1f} s"
            )
        return t

    def assert_never_said(self, phrase: str) -> None:
        """The robot never said anything containing ``phrase``; ValueError for a phrase with
        no words (it would match nothing, so the check could not fail)."""
        if not words(phrase):
            raise ValueError(f"assert_never_said: phrase {phrase!r} has no words to look for")
        hits = [ln for ln in self.said if contains_phrase(ln.text, phrase)]
        if hits:
            raise self.fail(f"the robot said {phrase!r} at {hits[0].t:.1f} s: {hits[0].text!r}")

    def assert_heard(self, phrase: str) -> float:
        """The recogniser returned text containing ``phrase``; returns when [s]."""
        for ln in self.heard:
            if contains_phrase(ln.text, phrase):
                return ln.t
        heard_text = "; ".join(repr(ln.text) for ln in self.heard) or "nothing"
        raise self.fail(f"expected the robot to hear {phrase!r}; it heard: {heard_text}")

    def assert_reached(
        self, place: str, *, within_s: float | None = None, tolerance_m: float = 0.5
    ) -> float:
        """The robot came within ``tolerance_m`` of location ``place``, or into room ``place``
        (within ``within_s`` of the start if given); returns when [s]."""
        occ = reached(place, tolerance_m).occurrences(self)
        if not occ:
            if self.has_location(place):
                d = self.distance_to(place)
                closest = f"closest was {float(np.nanmin(d)):.2f} m" if d.size else "no poses"
                raise self.fail(
                    f"expected the robot to reach {place!r} (within {tolerance_m:g} m); {closest}"
                )
            raise self.fail(f"expected the robot to enter room {place!r}; it never did")
        t = occ[0].t
        if within_s is not None and t > within_s:
            raise self.fail(
                f"expected the robot at {place!r} within {within_s:g} s; it got there at {t:.1f} s"
            )
        return t

    def assert_never_entered(self, room: str) -> None:
        """The robot's centre was never inside room ``room`` (checked every 5 cm of its path)."""
        hit = np.flatnonzero(self.in_room(room))
        if hit.size:
            t, x, y = self.dense_path()[hit[0]]
            raise self.fail(f"the robot entered room {room!r} at {t:.1f} s, at ({x:.2f}, {y:.2f})")

    def assert_no_collision(self) -> None:
        hits = self.collisions
        if hits:
            c = hits[0]
            what = c.data.get("with") or "something"
            x, y = c.data.get("x_m", math.nan), c.data.get("y_m", math.nan)
            raise self.fail(
                f"expected no collision; {len(hits)} collision(s), the first with {what} at "
                f"{c.t:.1f} s ({x:.2f}, {y:.2f})"
            )

    def assert_same_decisions(
        self,
        golden: Path,
        *,
        update: bool = False,
        pose_tol_m: float = 0.05,
        angle_tol_rad: float = 0.05,
        time_tol_s: float | None = 0.5,
        ignore_events: Collection[str] | None = None,
    ) -> None:
        """This trial makes the same decisions as the golden trace ``golden`` (see
        :mod:`athome.testing.golden` for what is compared). ``update=True`` (pytest:
        ``--athome-update-golden``) records this trial as the golden trace instead."""
        from athome.testing.golden import DIAGNOSTIC_EVENTS, first_divergence, save_golden

        golden = Path(golden)
        if update:
            save_golden(self.trace.path, golden)
            return
        if not golden.is_file():
            raise self.fail(
                f"no golden trace {golden}; record it once with --athome-update-golden "
                "(pytest) or update=True, check it in, and rerun"
            )
        div = first_divergence(
            golden, self.trace, pose_tol_m=pose_tol_m, angle_tol_rad=angle_tol_rad,
            time_tol_s=time_tol_s,
            ignore_events=DIAGNOSTIC_EVENTS if ignore_events is None else ignore_events,
        )  # fmt: skip
        if div is not None:
            raise self.fail(
                f"the trial departs from the golden trace {golden} (A; this run is B)\n{div}\n"
                f"  compare: athome diff-trace {golden} {self.trace.path}\n"
                "  if the change is intended: rerun with --athome-update-golden, check the file in"
            )
