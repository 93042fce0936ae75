"""Dialogue skills: say a sentence, wait for a spoken command.

Recognised text is matched with :func:`skills.matching.contains_any`, which is
tolerant of the recogniser's typical errors (case, punctuation).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar
from weakref import WeakKeyDictionary

from executive import events
from executive.port import ActionHandle, Capability, GoalStatus, Parts, Utterance
from executive.skill import ExecutionResult, HandleSkill, SkillBehaviour
from executive.task import TaskContext
from skills.matching import contains_any


def speaking_time_s(text: str, words_per_s: float = 2.5) -> float:
    """A generous estimate of how long ``text`` takes to say [s]."""
    return 2.0 + len(text.split()) / words_per_s


_IN_PROGRESS: WeakKeyDictionary[TaskContext, list[ActionHandle[Any]]] = WeakKeyDictionary()
"""Per task context: the sentences being said and the listening windows open."""


def _note(ctx: TaskContext, handle: ActionHandle[Any]) -> ActionHandle[Any]:
    live = [h for h in _IN_PROGRESS.get(ctx, []) if not h.status.done]
    _IN_PROGRESS[ctx] = [*live, handle]
    return handle


def speak(ctx: TaskContext, text: str, *, loud: bool = False) -> ActionHandle[None]:
    """Record a SAID event and start saying ``text`` (the robot must have speech output);
    ``loud``: a help request (marked in the event; a real adapter may raise the volume)."""
    ctx.emit(events.SAID, {"text": text, "loud": True} if loud else {"text": text})
    return _note(ctx, Parts(ctx.robot).speech_out.say(text))


def conversing(ctx: TaskContext) -> bool:
    """True while a sentence of :func:`speak` is being said or a :class:`SpeakThenListen`
    window is open (a new sentence now would cut one off or talk over an answer)."""
    return any(not h.status.done for h in _IN_PROGRESS.get(ctx, []))


INTERRUPTED = "interrupted"
"""A sentence's handle fails with a message containing this when another sentence cut it."""


class Say(HandleSkill):
    """Say one sentence and succeed when it has been spoken.

    A sentence cut off by another one (an interjection running beside the task, such as the
    request for extra time) is said again, once, when the other sentence has ended; the
    timeout grows by the time that takes."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.SPEECH_OUT,)

    def __init__(
        self, ctx: TaskContext, text: str, name: str | None = None, timeout_s: float | None = None
    ) -> None:
        super().__init__(
            name or f'Say "{text[:32]}"', ctx, timeout_s or 2.0 * speaking_time_s(text)
        )
        self.text = text
        self._base_timeout_s = self.timeout_s
        self._again = False
        self._retried = False

    def send(self) -> ActionHandle[None]:
        return speak(self.ctx, self.text)

    def start(self) -> None:
        self.timeout_s, self._again, self._retried = self._base_timeout_s, False, False
        super().start()

    def step(self) -> ExecutionResult | None:
        if self._again:
            if conversing(self.ctx):
                return None
            self._again = False
            self.handle = self.track(self.send())
            return None
        h = self.handle
        if (
            h is not None
            and h.status is GoalStatus.FAILED
            and INTERRUPTED in (h.message or "")
            and not self._retried
        ):
            self._retried, self._again = True, True
            self.timeout_s = self.elapsed_s + 2.0 * speaking_time_s(self.text) + 20.0
            self.feedback("cut off by another sentence: saying it again after it")
            return None
        return super().step()


class SpeakThenListen(SkillBehaviour):
    """Base of the skills that say something, listen for one utterance and judge it.

    :meth:`say_then_listen` starts a sentence and opens a listening window of ``listen_s``
    once it has been said; :meth:`listen` opens one at once. :meth:`step` waits for both and
    hands the utterance (``None``: nothing was heard) to :meth:`judge`, which returns the
    skill's result, or ``None`` to go on after calling one of the two again. A listening
    window that fails (no recogniser) fails the skill.
    """

    def __init__(self, name: str, ctx: TaskContext, timeout_s: float, listen_s: float) -> None:
        super().__init__(name, ctx, timeout_s)
        self.listen_s = listen_s
        self._speaking: ActionHandle[None] | None = None
        self._listening: ActionHandle[Utterance] | None = None

    def say_then_listen(self, text: str) -> None:
        """Say ``text``, then listen."""
        self._speaking = self.track(speak(self.ctx, text))
        self._listening = None

    def listen(self) -> None:
        """Listen now (for ``listen_s``)."""
        self._speaking = None
        self._listening = self.track(_note(self.ctx, self.parts.speech_in.listen(self.listen_s)))

    def judge(self, utt: Utterance | None) -> ExecutionResult | None:
        """What the utterance heard means (override)."""
        raise NotImplementedError

    def emit_heard(self, utt: Utterance | None, **extra: object) -> None:
        """Record what was heard (a HEARD event, with ``extra`` fields)."""
        self.ctx.emit(
            events.HEARD,
            {"text": None if utt is None else utt.text,
             "confidence": None if utt is None else utt.confidence, **extra},
        )  # fmt: skip

    def step(self) -> ExecutionResult | None:
        if self._speaking is not None:
            if not self._speaking.status.done:
                return None
            self.listen()
            return None
        handle = self._listening
        assert handle is not None, f"{self.name}: neither speaking nor listening"
        if not handle.status.done:
            return None
        if handle.status is not GoalStatus.SUCCEEDED:
            return ExecutionResult.failure(f"listening failed: {handle.message}")
        self._listening = None
        return self.judge(handle.result)


class WaitForCommand(SpeakThenListen):
    """Listen until someone says one of ``keywords``; re-prompt after silence.

    Each listening window lasts ``listen_s``; after ``reprompt_after`` windows
    without a matching utterance the robot says ``prompt`` (if given) and
    listens again. Fails with a reason at the timeout. Heard text (matching or
    not) is recorded as HEARD events; the matching utterance is kept in
    :attr:`heard`.
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.SPEECH_IN,)
    waits_for_people: ClassVar[bool] = True

    def __init__(
        self,
        ctx: TaskContext,
        keywords: Sequence[str],
        *,
        prompt: str | None = None,
        listen_s: float = 6.0,
        reprompt_after: int = 2,
        name: str = "Wait for command",
        timeout_s: float = 120.0,
    ) -> None:
        super().__init__(name, ctx, timeout_s, listen_s)
        if not keywords:
            raise ValueError("WaitForCommand needs at least one keyword")
        self.keywords = tuple(k.lower() for k in keywords)
        self.prompt = prompt
        self.reprompt_after = reprompt_after
        self.heard: Utterance | None = None
        self._misses = 0

    def on_setup(self) -> None:
        if self.prompt is not None and self.ctx.robot.speech_out is None:
            raise ValueError(f"{self.name}: a prompt needs speech output")

    def start(self) -> None:
        self.heard = None
        self._misses = 0
        self.listen()

    def listen(self) -> None:
        super().listen()
        self.feedback("listening for: " + ", ".join(self.keywords))

    def judge(self, utt: Utterance | None) -> ExecutionResult | None:
        self.emit_heard(utt)
        if utt is not None and contains_any(utt.text, self.keywords):
            self.heard = utt
            return ExecutionResult.success(f'heard "{utt.text}"')
        self._misses += 1
        if self.prompt is not None and self._misses % self.reprompt_after == 0:
            self.say_then_listen(self.prompt)
            self.feedback("asking again")
            return None
        self.listen()
        return None
