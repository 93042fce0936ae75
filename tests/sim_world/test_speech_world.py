"""Speech in the world: timing, earshot, who answers, what the robot hears, silence."""

from __future__ import annotations

import math

import pytest
from sim_world_helpers import person, run_until, scenario, wait

from executive.port import GoalStatus, Utterance
from sim_adapters.sim.world import SimWorld

ROBOT_AT = [4.0, 2.6, 0.0]  # living room, facing east
WAIT = [{"do": "wait", "duration_s": 1000}]


def sophie(start: list[float] | None = None, **extra: object) -> dict:
    return person(
        "sophie", "Sophie", start or [5.5, 2.6, math.pi], WAIT,
        role="guest", drink="coke", interest="football", **extra,
    )  # fmt: skip


def world_with(people: list[dict], error_rate: float = 0.0, **speech: object) -> SimWorld:
    sc = scenario(
        {
            "people": people,
            "robot": {"start": ROBOT_AT},
            "speech": {"error_rate": error_rate, "earshot_m": 4.0, **speech},
        }
    )
    return SimWorld(sc, seed=3)


def ask(world: SimWorld, question: str, listen_s: float = 6.0) -> Utterance | None:
    """Say ``question``, then listen; returns what the robot heard."""
    wait(world, world.speech.say(question), 20.0)
    heard = wait(world, world.speech.listen(listen_s), listen_s + 10.0)
    assert heard.status is GoalStatus.SUCCEEDED
    return heard.result


def test_saying_takes_words_over_voice_speed() -> None:
    world = world_with([])
    handle = world.speech.say("What is your name?")  # 4 words at 2.5 words/s
    run_until(world, lambda: handle.status.done, 10.0)
    assert world.t_s == pytest.approx(1.6, abs=world.dt_s)
    said = world.speech.robot_sentences
    assert said == [(pytest.approx(1.6, abs=world.dt_s), "What is your name?")]


@pytest.mark.parametrize(
    ("question", "answer"),
    [
        ("What is your name?", "My name is Sophie."),
        ("What is your favourite drink?", "I would like a coke."),
        ("Tell me your hobby", "I like football."),
    ],
)
def test_people_answer_from_their_profile(question: str, answer: str) -> None:
    world = world_with([sophie()])
    heard = ask(world, question)
    assert heard is not None and heard.text == answer
    assert 0.0 < heard.confidence <= 1.0
    # The answer starts about a second after the question and takes its words' time.
    said_at = world.speech.robot_sentences[-1][0]
    assert heard.stamp_s - said_at == pytest.approx(0.8 + len(answer.split()) / 2.5, abs=0.5)


def test_scenario_answers_override_the_default() -> None:
    world = world_with([sophie(answers={"drink": "Just water, please."})])
    heard = ask(world, "Which drink would you like?")
    assert heard is not None and heard.text == "Just water, please."


def test_a_statement_gets_no_answer() -> None:
    world = world_with([sophie()])
    assert ask(world, "My name is Athome.", listen_s=3.0) is None


def test_the_person_in_front_answers() -> None:
    left = person("lena", "Lena", [4.0, 4.0, -math.pi / 2], WAIT)  # 1.4 m to the robot's left
    world = world_with([sophie(), left])
    heard = ask(world, "What is your name?")
    assert heard is not None and heard.text == "My name is Sophie."
    # Looking at Lena (head turned left) makes her the addressed person.
    wait(world, world.head.move_to(math.pi / 2, 0.0), 5.0)
    heard = ask(world, "What is your name?")
    assert heard is not None and heard.text == "My name is Lena."


def test_nobody_in_earshot_means_no_answer() -> None:
    far = sophie(start=[9.3, 0.9, math.pi])  # 5.6 m away, beyond the 4 m earshot
    world = world_with([far])
    assert world.speech.addressed_person() is None
    assert ask(world, "What is your name?", listen_s=4.0) is None


def test_robot_does_not_hear_people_beyond_earshot() -> None:
    talk = [{"do": "wait", "duration_s": 1.0}, {"do": "say", "text": "Hello robot"}]
    near = person("near", "Near", [5.0, 3.0, math.pi], talk)
    world = world_with([near])
    heard = wait(world, world.speech.listen(5.0), 10.0)
    assert heard.result is not None and heard.result.text == "Hello robot"
    far = person("far", "Far", [9.3, 0.9, math.pi], talk)
    world = world_with([far])
    heard = wait(world, world.speech.listen(5.0), 10.0)
    assert heard.status is GoalStatus.SUCCEEDED and heard.result is None


def test_listen_ignores_what_started_before_it() -> None:
    talk = [{"do": "say", "text": "one two three four five six"}]
    world = world_with([person("p", "P", [5.0, 3.0, math.pi], talk)])
    world.run_for(0.5)  # the sentence (2.4 s) is under way
    heard = wait(world, world.speech.listen(4.0), 10.0)
    assert heard.result is None
    assert world.t_s == pytest.approx(4.5, abs=world.dt_s)


def test_listen_waits_for_a_sentence_started_in_time() -> None:
    talk = [{"do": "wait", "duration_s": 1.0}, {"do": "say", "text": "one two three four five"}]
    world = world_with([person("p", "P", [5.0, 3.0, math.pi], talk)])
    heard = wait(world, world.speech.listen(1.5), 10.0)  # the sentence starts at 1 s, ends at 3 s
    assert heard.result is not None and heard.result.text == "one two three four five"
    assert heard.result.stamp_s == pytest.approx(3.0)


def test_listen_timeout_returns_none() -> None:
    world = world_with([])
    handle = world.speech.listen(2.0)
    world.run_for(1.9)
    assert handle.status is GoalStatus.ACTIVE
    world.run_for(0.2)
    assert handle.status is GoalStatus.SUCCEEDED and handle.result is None
    assert world.speech.listen(0.0).status is GoalStatus.FAILED


def test_silence_returns_nothing() -> None:
    world = world_with(
        [sophie()], error_rate=1.0, error_mix={"similar_word": 0, "dropped_words": 0, "silence": 1}
    )
    assert ask(world, "What is your name?") is None


def test_misheard_names_come_from_the_confusion_table() -> None:
    mix = {"similar_word": 1, "dropped_words": 0, "silence": 0}
    world = world_with([sophie()], error_rate=1.0, error_mix=mix)
    heard = ask(world, "What is your name?")
    assert heard is not None and heard.text == "My name is Sofia."
    assert heard.confidence < 0.85


def test_people_hear_the_robot_within_earshot() -> None:
    listen = [{"do": "wait_for_robot_to_say", "any_of": ["hello"]}, {"do": "say", "text": "Hi"}]
    near = person("near", "Near", [5.5, 2.6, math.pi], listen)
    far = person("far", "Far", [9.3, 0.9, math.pi], listen)
    world = world_with([near, far])
    wait(world, world.speech.say("Hello everyone."), 5.0)
    world.run_for(2.0)
    assert world.person("near").finished
    assert not world.person("far").finished
    assert [h.text for h in world.person("far").heard] == ["Hello everyone."]


def test_interrupted_sentence_is_not_heard() -> None:
    world = world_with([sophie()])
    first = world.speech.say("What is your name?")
    world.run_for(0.5)
    second = world.speech.say("Never mind.")
    assert first.status is GoalStatus.FAILED and "interrupted" in first.message
    wait(world, second, 5.0)
    assert [text for _, text in world.speech.robot_sentences] == ["Never mind."]
    cancelled = world.speech.say("What is your drink?")
    cancelled.cancel()
    world.run_for(3.0)
    assert [text for _, text in world.speech.robot_sentences] == ["Never mind."]
