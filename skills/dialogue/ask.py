"""Ask a person for one fact (name, drink, interest) until the answer is certain.

Each answer is matched against the vocabulary (:func:`best_match`). An answer is *sure* when
its certainty reaches ``sure_at``; a less certain one is kept as a candidate and the robot asks
again (``confirm=True``: naming what it understood, "Could you tell me your name again? I
understood Robin."; ``confirm=False``: only repeating the question, for rulebooks that forbid
non-essential confirmation questions). Two answers naming the same entry make it sure too; an
answer about as close to another entry as to its best (:data:`AMBIGUOUS_MARGIN`: "an juice"
with orange and apple juice in the vocabulary) names none and is asked again. The robot never
continues with an unsure value while it may still ask: after ``attempts`` questions it takes
the best candidate if it heard one (``settled="best guess"``) or fails.

A question met by silence (nothing heard: the person did not answer, or was not there) is
asked again too, and up to ``silences`` of them do not count toward ``attempts``: a person
who does not answer at first is called again before the task gives up and asks someone for
help.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar, Literal

from executive.port import Capability, Utterance
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.dialogue.vocabulary_match import VocabularyMatch, best_match
from skills.speech import SpeakThenListen

Topic = Literal["name", "drink", "interest"]

QUESTIONS: dict[str, str] = {
    "name": "What is your name?",
    "drink": "What is your favourite drink?",
    "interest": "What is your interest?",
}
WHAT: dict[str, str] = {"name": "your name", "drink": "your favourite drink",
                        "interest": "your interest"}  # fmt: skip


AMBIGUOUS_MARGIN = 8.0
"""An answer whose second-best entry is this close in similarity (0-100) to its best names
neither ("an juice": orange juice 80, apple juice 74)."""


class AskFor(SpeakThenListen):
    """Ask the person in front of the robot for ``topic``; the answer ends up in :attr:`value`."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.SPEECH_OUT, Capability.SPEECH_IN)
    waits_for_people: ClassVar[bool] = True

    def __init__(
        self,
        ctx: TaskContext,
        topic: Topic,
        vocabulary: Sequence[str],
        *,
        confirm: bool,
        attempts: int = 4,
        silences: int = 4,
        sure_at: float = 0.8,
        listen_s: float = 7.0,
        question: str | None = None,
        name: str | None = None,
        timeout_s: float = 150.0,
    ) -> None:
        super().__init__(name or f"Ask for the {topic}", ctx, timeout_s, listen_s)
        if not vocabulary:
            raise ValueError(f"AskFor {topic}: the vocabulary is empty")
        self.topic = topic
        self.vocabulary = tuple(vocabulary)
        self.confirm = confirm
        self.attempts = attempts
        self.silences = silences
        self.sure_at = sure_at
        self.question = question or QUESTIONS[topic]
        self.value: str | None = None
        self.settled: str = ""
        self._asked = 0
        self._silent = 0
        self._heard: list[VocabularyMatch] = []

    def start(self) -> None:
        self.value, self.settled, self._asked, self._heard = None, "", 0, []
        self._silent = 0
        self._ask(self.question)

    def _ask(self, text: str) -> None:
        self._asked += 1
        self.say_then_listen(text)
        self.feedback(f"asked for {self.topic} ({self._asked}, {self._silent} not answered)")

    def _again(self) -> str:
        what = WHAT[self.topic]
        if self.confirm and self._heard:
            return f"Could you tell me {what} again? I understood {self._heard[-1].value}."
        return f"Sorry, I did not understand. Could you tell me {what} again?"

    def judge(self, utt: Utterance | None) -> ExecutionResult | None:
        match = None if utt is None else best_match(utt.text, self.vocabulary, utt.confidence)
        self.emit_heard(
            utt, topic=self.topic, match=None if match is None else match.value,
            certainty=None if match is None else round(match.certainty, 3),
        )  # fmt: skip
        if match is not None and match.runner_up > match.similarity - AMBIGUOUS_MARGIN:
            match = None  # "juice": orange or apple? it names no entry, it is asked again
        if match is not None:
            if match.certainty >= self.sure_at:
                return self._settle(match.value, "sure")
            if any(h.value == match.value for h in self._heard):
                return self._settle(match.value, "heard twice")
            self._heard.append(match)
        if utt is None:
            self._silent += 1
        if self._asked - min(self._silent, self.silences) < self.attempts:
            self._ask(self._again())
            return None
        if self._heard:
            best = max(self._heard, key=lambda h: h.certainty)
            return self._settle(best.value, "best guess")
        return ExecutionResult.failure(
            f"did not understand the {self.topic} after {self._asked} questions"
        )

    def _settle(self, value: str, how: str) -> ExecutionResult:
        self.value, self.settled = value, how
        return ExecutionResult.success(f"{self.topic} is {value} ({how})")
