"""SpeakThenListen, the one speak-then-listen loop of AskFor and WaitForCommand: a window opens
only once the sentence has been said, what is heard is judged and recorded, and a recogniser
that fails fails the skill."""

from __future__ import annotations

from typing import Any

from py_trees.common import Status

from executive.events import HEARD, Event
from executive.port import ActionHandle, Utterance
from executive.task import TaskContext
from skills.dialogue.ask import AskFor
from skills.speech import SpeakThenListen, WaitForCommand
from tests.executive.fakes import FakeClock, FakeRobot
from world_model import WorldModel
from world_model.places import SemanticMap

SAY_S = 1.0


class ScriptedSpeech:
    """Speech out and in: a sentence takes ``SAY_S``; the n-th listening window hears
    ``answers[n]`` (``None``: nothing) after 0.5 s, or fails if it is ``"fail"``."""

    def __init__(self, clock: FakeClock, answers: list[str | None]) -> None:
        self.clock, self.answers = clock, list(answers)
        self.log: list[tuple[float, str, str]] = []
        """(time, "say" | "listen", text)."""
        self._pending: list[tuple[float, ActionHandle[Any], Utterance | None]] = []
        clock.listeners.append(self._advance)

    def say(self, text: str) -> ActionHandle[None]:
        self.log.append((self.clock.now_s(), "say", text))
        h: ActionHandle[None] = ActionHandle("say")
        self._pending.append((self.clock.now_s() + SAY_S, h, None))
        return h

    def listen(self, timeout_s: float) -> ActionHandle[Utterance]:
        answer = self.answers.pop(0) if self.answers else None
        self.log.append((self.clock.now_s(), "listen", str(answer)))
        h: ActionHandle[Utterance] = ActionHandle("listen")
        if answer == "fail":
            h.fail("no microphone")
            return h
        utt = None if answer is None else Utterance(answer, 0.6, self.clock.now_s())
        self._pending.append((self.clock.now_s() + (0.5 if utt else timeout_s), h, utt))
        return h

    def _advance(self, t_s: float) -> None:
        keep = []
        for due, h, utt in self._pending:
            if t_s >= due:
                h.succeed(utt)
            else:
                keep.append((due, h, utt))
        self._pending = keep


class Sink:
    def __init__(self) -> None:
        self.events: list[Event] = []

    def emit(self, event: Event) -> None:
        self.events.append(event)


def _run(skill: SpeakThenListen, robot: FakeRobot, max_s: float = 120.0) -> Status:
    skill.setup()
    while robot.clock.now_s() < max_s:
        skill.tick_once()
        if skill.status is not Status.RUNNING:
            return skill.status
        robot.clock.advance(0.1)
    return skill.status


def _setup(answers: list[str | None]) -> tuple[TaskContext, FakeRobot, ScriptedSpeech, Sink]:
    robot = FakeRobot()
    speech = ScriptedSpeech(robot.clock, answers)
    robot.speech_out = robot.speech_in = speech  # type: ignore[assignment]
    ctx, sink = TaskContext("t", "2025"), Sink()
    ctx.bind(robot, WorldModel.create(SemanticMap()), sink)  # type: ignore[arg-type]
    return ctx, robot, speech, sink


def _listens_after_each_sentence(log: list[tuple[float, str, str]]) -> None:
    for (t0, kind0, _), (t1, kind1, _) in zip(log, log[1:], strict=False):
        if kind0 == "say":
            assert kind1 == "listen" and t1 >= t0 + SAY_S - 1e-9


def test_ask_for_confirms_an_unsure_answer_and_listens_only_after_speaking() -> None:
    ctx, robot, speech, sink = _setup([None, "My name is Robyn.", "Robin"])
    ask = AskFor(ctx, "name", ["Robin", "Simone", "Adel"], confirm=True)
    assert _run(ask, robot) is Status.SUCCESS
    assert ask.value == "Robin" and ask.settled == "heard twice"
    said = [text for _, kind, text in speech.log if kind == "say"]
    assert said == [
        "What is your name?",
        "Sorry, I did not understand. Could you tell me your name again?",
        "Could you tell me your name again? I understood Robin.",
    ]
    _listens_after_each_sentence(speech.log)
    heard = [e.data for e in sink.events if e.kind == HEARD]
    assert [h["text"] for h in heard] == [None, "My name is Robyn.", "Robin"]
    assert heard[1]["topic"] == "name" and heard[1]["match"] == "Robin"


def test_ask_for_calls_a_silent_person_again_before_giving_up() -> None:
    # silence 6 times, then an unsure answer confirmed: 8 questions (4 of them silent are free)
    ctx, robot, speech, _ = _setup([None] * 6 + ["My name is Adel.", "Adel"])
    ask = AskFor(ctx, "name", ["Robin", "Adel"], confirm=True)
    assert _run(ask, robot, max_s=200.0) is Status.SUCCESS
    assert ask.value == "Adel" and ask.settled == "heard twice"
    said = [text for _, kind, text in speech.log if kind == "say"]
    assert len(said) == 8 and said[1].startswith("Sorry, I did not understand.")
    assert said[-1] == "Could you tell me your name again? I understood Adel."
    # silence only: at most attempts + silences questions, then it fails
    ctx, robot, speech, _ = _setup([None] * 20)
    ask = AskFor(ctx, "name", ["Robin", "Adel"], confirm=True, attempts=3, silences=2)
    assert _run(ask, robot, max_s=200.0) is Status.FAILURE
    assert sum(kind == "say" for _, kind, _ in speech.log) == 5
    # misheard answers count in full
    ctx, robot, speech, _ = _setup(["I do not want to say."] * 20)
    ask = AskFor(ctx, "name", ["Robin", "Adel"], confirm=True, attempts=3, silences=2)
    assert _run(ask, robot, max_s=200.0) is Status.FAILURE
    assert sum(kind == "say" for _, kind, _ in speech.log) == 3


def test_an_answer_naming_two_entries_alike_is_no_candidate() -> None:
    drinks = ["orange juice", "apple juice", "water"]
    ctx, robot, speech, _ = _setup(["I wood like an apple juice.", "I would like an juice."] * 2)
    ask = AskFor(ctx, "drink", drinks, confirm=True, attempts=4)
    assert _run(ask, robot) is Status.SUCCESS
    assert ask.value == "apple juice"
    said = [text for _, kind, text in speech.log if kind == "say"]
    assert "I understood orange juice" not in " ".join(said)


def test_wait_for_command_prompts_after_silence_then_hears_the_keyword() -> None:
    ctx, robot, speech, sink = _setup([None, "what?", "please start now"])
    wait = WaitForCommand(ctx, ["start"], prompt="Say start.", listen_s=2.0, reprompt_after=2)
    assert _run(wait, robot) is Status.SUCCESS
    assert wait.heard is not None and wait.heard.text == "please start now"
    kinds = [kind for _, kind, _ in speech.log]
    assert kinds == ["listen", "listen", "say", "listen"]
    _listens_after_each_sentence(speech.log)
    assert [e.data["text"] for e in sink.events if e.kind == HEARD] == [
        None, "what?", "please start now",
    ]  # fmt: skip


def test_a_failing_recogniser_fails_both_skills() -> None:
    for make in (
        lambda c: AskFor(c, "drink", ["water"], confirm=False),
        lambda c: WaitForCommand(c, ["go"]),
    ):
        ctx, robot, _, _ = _setup(["fail"])
        skill = make(ctx)
        assert _run(skill, robot) is Status.FAILURE
        assert "listening failed: no microphone" in skill.feedback_message
