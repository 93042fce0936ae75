"""AskForExtraTime waits for a pause in the conversation, asks once, and is granted once."""

from __future__ import annotations

from py_trees.common import Status

from executive.events import EXTRA_TIME, SAID
from skills.dialogue.ask import AskFor
from skills.rules import AskForExtraTime
from skills.speech import Say
from tests.skills.test_speak_then_listen import _setup


def test_the_request_waits_for_the_sentence_being_said_and_is_granted_once() -> None:
    ctx, robot, speech, sink = _setup([])
    say = Say(ctx, "Thank you. Let me take you to the living room.")
    ask = AskForExtraTime(ctx, 180.0)
    say.setup()
    ask.setup()
    say.tick_once()  # the sentence starts (it takes 1 s)
    ask.tick_once()
    robot.clock.advance(0.5)
    ask.tick_once()
    assert [text for _, kind, text in speech.log if kind == "say"] == [say.text]
    assert ctx.extra_time_s == 0.0  # not asked while the robot is still speaking
    for _ in range(30):
        robot.clock.advance(0.1)
        if say.status is Status.RUNNING:
            say.tick_once()
        ask.tick_once()
        if ask.status is not Status.RUNNING:
            break
    assert say.status is Status.SUCCESS  # not cut off
    assert ask.status is Status.SUCCESS and ctx.extra_time_s == 180.0
    said = [e.data["text"] for e in sink.events if e.kind == SAID]
    assert said[-1] == "I need more time. May I have 3 more minutes, please?"
    assert [e.data["seconds"] for e in sink.events if e.kind == EXTRA_TIME] == [180.0]
    again = AskForExtraTime(ctx, 60.0)
    again.setup()
    again.tick_once()
    assert again.status is Status.FAILURE and ctx.extra_time_s == 180.0


def test_the_request_does_not_wait_past_its_limit_for_a_pause() -> None:
    ctx, robot, _, _ = _setup([None] * 10)
    ask_name = AskFor(ctx, "name", ["Robin"], confirm=False, listen_s=30.0, attempts=1)
    extra = AskForExtraTime(ctx, 120.0, pause_within_s=5.0)
    ask_name.setup()
    extra.setup()
    ask_name.tick_once()
    extra.tick_once()
    for _ in range(80):
        robot.clock.advance(0.1)
        ask_name.tick_once()
        extra.tick_once()
    assert ask_name.status is Status.RUNNING  # still listening for the answer
    assert ctx.extra_time_s == 120.0  # asked after waiting 5 s for a pause


class _InterruptingSpeech:
    """Speech out where a new sentence cuts off the one being said (as the simulator's)."""

    def __init__(self, clock) -> None:  # noqa: ANN001
        from executive.port import ActionHandle

        self.clock, self.log, self._live = clock, [], None
        self._handle_type = ActionHandle
        clock.listeners.append(self._advance)

    def say(self, text: str):  # noqa: ANN201
        if self._live is not None and not self._live[1].status.done:
            self._live[1].fail("interrupted by a new sentence")
        h = self._handle_type("say")
        self._live = (self.clock.now_s() + 1.0, h)
        self.log.append((self.clock.now_s(), text))
        return h

    def _advance(self, t_s: float) -> None:
        if self._live is not None and t_s >= self._live[0] and not self._live[1].status.done:
            self._live[1].succeed(None)


def test_a_sentence_cut_off_by_another_is_said_again_after_it() -> None:
    from executive.task import TaskContext
    from tests.executive.fakes import FakeRobot
    from tests.skills.test_speak_then_listen import Sink
    from world_model import WorldModel
    from world_model.places import SemanticMap

    robot = FakeRobot()
    speech = _InterruptingSpeech(robot.clock)
    robot.speech_out = speech  # type: ignore[assignment]
    ctx = TaskContext("t", "2025")
    ctx.bind(robot, WorldModel.create(SemanticMap()), Sink())  # type: ignore[arg-type]
    say = Say(ctx, "Angel is wearing a red top.")
    ask = AskForExtraTime(ctx, 180.0, pause_within_s=0.2)
    say.setup()
    ask.setup()
    say.tick_once()
    for _ in range(100):
        robot.clock.advance(0.1)
        ask.tick_once()  # after 0.2 s it speaks over the sentence
        say.tick_once()
        if say.status is not Status.RUNNING:
            break
    texts = [text for _, text in speech.log]
    assert texts == [
        "Angel is wearing a red top.",
        "I need more time. May I have 3 more minutes, please?",
        "Angel is wearing a red top.",
    ]
    assert say.status is Status.SUCCESS
    # the second time it is said only once the request has ended
    assert speech.log[2][0] >= speech.log[1][0] + 1.0 - 1e-9
