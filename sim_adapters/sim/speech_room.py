"""Speech in the air: the robot's sentences, people's sentences, who hears what.

The robot's finished sentences are heard by everyone present (with their distance), a question
is answered by the person the robot addresses, and the robot's listens get what a person in
earshot said, through the recogniser's noise model (:mod:`.speech`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from executive.port import ActionHandle, Capability, Utterance
from sim_adapters.sim.nav.diff_drive import wrap_angle
from sim_adapters.sim.people import HeardSentence, Person
from sim_adapters.sim.speech import (
    ROBOT,
    SpeechBus,
    SpeechNoise,
    Spoken,
    answer_sentence,
    question_topic,
    speech_duration_s,
)

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld


@dataclass(slots=True)
class _Listen:
    handle: ActionHandle[Utterance]
    start_s: float
    deadline_s: float


@dataclass(frozen=True, slots=True)
class Voices:
    """How fast the robot and people speak [words/s], and how people answer."""

    robot_wps: float
    person_wps: float
    answer_delay_s: tuple[float, float]
    earshot_m: float
    addressed_half_angle_rad: float


class SpeechRoom:
    """The sentences being spoken and the robot's open listens."""

    def __init__(
        self,
        world: SimWorld,
        voices: Voices,
        noise: SpeechNoise,
        answer_rng: np.random.Generator,
    ) -> None:
        self._world = world
        self.voices = voices
        self.noise = noise
        self._answer_rng = answer_rng
        self.bus = SpeechBus()
        self._robot_speech: tuple[Spoken, ActionHandle[None]] | None = None
        self._listens: list[_Listen] = []
        self.robot_sentences: list[tuple[float, str]] = []
        """Every sentence the robot finished, ``(t_s, text)``."""
        self.answer_gate: Callable[[Person], bool] | None = None
        """If set: asked before an addressed person answers a question; False keeps them
        silent this time (fault injection)."""

    @property
    def earshot_m(self) -> float:
        return self.voices.earshot_m

    # ------------------------------------------------------------------ the robot
    def say(self, text: str) -> ActionHandle[None]:
        """Start saying ``text``; a sentence still being spoken is cut off (and not heard)."""
        if self._robot_speech is not None:
            old, old_handle = self._robot_speech
            self.bus.cancel(old)
            old_handle.fail("interrupted by a new sentence")
        t = self._world.t_s
        spoken = self.bus.schedule(ROBOT, text, t, speech_duration_s(text, self.voices.robot_wps))
        handle: ActionHandle[None] = ActionHandle("say", on_cancel=lambda: self._cancel_say(spoken))
        self._robot_speech = (spoken, handle)
        return handle

    def _cancel_say(self, spoken: Spoken) -> None:
        if self._robot_speech is not None and self._robot_speech[0] is spoken:
            self.bus.cancel(spoken)
            self._robot_speech = None

    def listen(self, timeout_s: float) -> ActionHandle[Utterance]:
        """Listen for the next utterance starting within ``timeout_s`` [s]."""
        handle: ActionHandle[Utterance] = ActionHandle("listen")
        if not timeout_s > 0:
            handle.fail(f"timeout_s must be positive, got {timeout_s}")
            return handle
        t = self._world.t_s
        self._listens.append(_Listen(handle, t, t + timeout_s))
        return handle

    # ------------------------------------------------------------------ people
    def person_say(self, person_id: str, text: str, start_s: float | None = None) -> float:
        """Start saying ``text`` (now, or at ``start_s``); returns when it ends [s]."""
        start = self._world.t_s if start_s is None else start_s
        spoken = self.bus.schedule(
            person_id, text, start, speech_duration_s(text, self.voices.person_wps)
        )
        return spoken.end_s

    def addressed_person(self) -> Person | None:
        """The person the robot faces or looks at: nearest in earshot within the gaze cone."""
        w = self._world
        r = w.robot
        head = w.head.pan_rad if Capability.HEAD in w.capabilities else 0.0
        gaze = r.theta_rad + head
        best, best_d = None, math.inf
        for p in w.crowd.people:
            if not p.present:
                continue
            d = math.hypot(p.x_m - r.x_m, p.y_m - r.y_m)
            if d > self.voices.earshot_m or d >= best_d:
                continue
            bearing = math.atan2(p.y_m - r.y_m, p.x_m - r.x_m)
            if abs(wrap_angle(bearing - gaze)) <= self.voices.addressed_half_angle_rad:
                best, best_d = p, d
        return best

    def _in_earshot(self, person: Person) -> bool:
        r = self._world.robot
        return (
            person.present
            and math.hypot(person.x_m - r.x_m, person.y_m - r.y_m) <= self.voices.earshot_m
        )

    # ------------------------------------------------------------------ per step
    def step(self) -> None:
        t = self._world.t_s
        if len(self.bus):
            for spoken in self.bus.pop_finished(t):
                if spoken.speaker == ROBOT:
                    self._robot_finished(spoken)
                else:
                    self._person_finished(spoken)
        if self._listens:
            self._expire_listens(t)

    def _robot_finished(self, spoken: Spoken) -> None:
        w = self._world
        if self._robot_speech is not None and self._robot_speech[0] is spoken:
            handle = self._robot_speech[1]
            self._robot_speech = None
            handle.succeed()
        t, text = w.t_s, spoken.text
        self.robot_sentences.append((t, text))
        r = w.robot
        for p in w.crowd.people:
            if p.present:
                p.heard.append(HeardSentence(t, text, math.hypot(p.x_m - r.x_m, p.y_m - r.y_m)))
        if w.referee is not None:
            w.referee.on_robot_said(w, text)
        topic = question_topic(text)
        if topic is None:
            return
        person = self.addressed_person()
        if person is None or not person.spec.answers_questions:
            return
        if self.answer_gate is not None and not self.answer_gate(person):
            return
        answer = person.spec.answers.get(topic) or answer_sentence(
            topic, getattr(person.spec, topic)
        )
        lo, hi = self.voices.answer_delay_s
        self.person_say(person.id, answer, t + float(self._answer_rng.uniform(lo, hi)))

    def _person_finished(self, spoken: Spoken) -> None:
        person = self._world.crowd.get(spoken.speaker)
        if person is None or not self._in_earshot(person):
            return
        waiting = [
            lis
            for lis in self._listens
            if not lis.handle.status.done
            and lis.start_s <= spoken.start_s + 1e-9
            and spoken.start_s < lis.deadline_s - 1e-9
        ]
        if not waiting:
            return
        heard = self.noise.recognise(spoken.text)
        if heard.text is None:
            return
        utterance = Utterance(heard.text, heard.confidence, spoken.end_s)
        for lis in waiting:
            lis.handle.succeed(utterance)

    def _expire_listens(self, t: float) -> None:
        keep: list[_Listen] = []
        for lis in self._listens:
            if lis.handle.status.done:
                continue
            if t >= lis.deadline_s - 1e-9 and not self._pending_for(lis, t):
                lis.handle.succeed(None, "timeout: nothing heard")
                continue
            keep.append(lis)
        self._listens = keep

    def _pending_for(self, lis: _Listen, t: float) -> bool:
        """Whether someone in earshot is still saying something that began in the window."""
        for spoken in self.bus.in_progress(t):
            if spoken.speaker == ROBOT or not (lis.start_s <= spoken.start_s + 1e-9):
                continue
            if spoken.start_s >= lis.deadline_s - 1e-9:
                continue
            person = self._world.crowd.get(spoken.speaker)
            if person is not None and self._in_earshot(person):
                return True
        return False
