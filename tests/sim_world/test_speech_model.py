"""The speech model on its own: timing, questions and answers, and the noise statistics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_adapters.sim.speech import (
    CONFUSABLE_NAMES,
    NoiseConfig,
    SpeechBus,
    SpeechNoise,
    answer_sentence,
    question_topic,
    speech_duration_s,
)
from skills.matching import contains_any, contains_phrase


def test_duration_is_words_over_rate() -> None:
    assert speech_duration_s("My name is Sophie.", 2.0) == pytest.approx(2.0)
    assert speech_duration_s("", 2.0) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="words_per_s"):
        speech_duration_s("hi", 0.0)


@pytest.mark.parametrize(
    ("sentence", "topic"),
    [
        ("What is your name?", "name"),
        ("Could you tell me your favourite drink", "drink"),
        ("What is your hobby?", "interest"),
        ("Tell me one of your interests, please.", "interest"),
        ("My name is Athome.", None),
        ("Hello, what a nice day?", None),
    ],
)
def test_question_topic(sentence: str, topic: str | None) -> None:
    assert question_topic(sentence) == topic


def test_answers_are_natural_sentences() -> None:
    assert answer_sentence("name", "Sophie") == "My name is Sophie."
    assert answer_sentence("drink", "coke") == "I would like a coke."
    assert answer_sentence("drink", "orange juice") == "I would like an orange juice."
    assert answer_sentence("interest", "football") == "I like football."


def test_contains_phrase_needs_whole_words() -> None:
    assert contains_phrase("Please continue and LEAVE.", "leave")
    assert contains_phrase("you may go now", "may go")
    assert not contains_phrase("cleaver", "leave")
    assert not contains_phrase("go to table 3", "table 2"), "digits are words too"
    assert not contains_phrase("anything", "") and not contains_any("", [""])
    assert contains_any("I may go now", ["stay", "may go"])


def test_no_errors_at_rate_zero() -> None:
    noise = SpeechNoise(NoiseConfig(error_rate=0.0), np.random.default_rng(1))
    for _ in range(100):
        r = noise.recognise("My name is Sophie.")
        assert r.text == "My name is Sophie." and r.error == "none"
        assert 0.5 < r.confidence <= 1.0


def test_error_rate_within_three_sigma() -> None:
    rate, n = 0.3, 2000
    cfg = NoiseConfig(error_rate=rate, similar_word=0.5, dropped_words=0.3, silence=0.2)
    noise = SpeechNoise(cfg, np.random.default_rng(7))
    results = [noise.recognise("My name is James and I would like a coke.") for _ in range(n)]
    errors = sum(r.error != "none" for r in results)
    sigma = math.sqrt(n * rate * (1 - rate))
    assert abs(errors - n * rate) < 3 * sigma
    # The mix splits the errors roughly as configured.
    silences = sum(r.error == "silence" for r in results)
    assert abs(silences - errors * 0.2) < 3 * math.sqrt(errors * 0.2 * 0.8)
    assert all(r.text is None for r in results if r.error == "silence")
    # Corrupted text differs from the truth and is less confident on average.
    wrong = [r for r in results if r.error in ("similar_word", "dropped_words")]
    assert all(r.text != "My name is James and I would like a coke." for r in wrong)
    clean = [r.confidence for r in results if r.error == "none"]
    assert np.mean([r.confidence for r in wrong]) < np.mean(clean) - 0.15


def test_similar_word_prefers_a_confusable_name() -> None:
    noise = SpeechNoise(NoiseConfig(error_rate=1.0), np.random.default_rng(3))
    for _ in range(50):
        r = noise.recognise("My name is Sophie.")
        assert r.error == "similar_word"
        assert r.text is not None and r.text.startswith("My name is ")
        heard = r.text.removeprefix("My name is ").rstrip(".")
        assert heard in CONFUSABLE_NAMES["sophie"]


def test_similar_word_without_a_known_word_still_changes_text() -> None:
    noise = SpeechNoise(NoiseConfig(error_rate=1.0), np.random.default_rng(3))
    r = noise.recognise("Xylophones zigzag")
    assert r.text is not None and r.text != "Xylophones zigzag"
    assert len(r.text.split()) == 2


def test_dropped_words_keep_at_least_one() -> None:
    cfg = NoiseConfig(error_rate=1.0, similar_word=0.0, dropped_words=1.0)
    noise = SpeechNoise(cfg, np.random.default_rng(5))
    for _ in range(50):
        r = noise.recognise("please continue and leave through the exit")
        assert r.text is not None and 1 <= len(r.text.split()) < 7


def test_silence_only() -> None:
    cfg = NoiseConfig(error_rate=1.0, similar_word=0.0, silence=1.0)
    r = SpeechNoise(cfg, np.random.default_rng(0)).recognise("hello")
    assert r.text is None and r.error == "silence"


def test_same_seed_same_noise_other_seed_differs() -> None:
    cfg = NoiseConfig(error_rate=0.5, similar_word=1.0, dropped_words=1.0, silence=1.0)

    def run(seed: int) -> list[tuple[str | None, float]]:
        noise = SpeechNoise(cfg, np.random.default_rng(seed))
        return [
            (r.text, r.confidence) for r in (noise.recognise("My name is John") for _ in range(50))
        ]

    assert run(1) == run(1)
    assert run(1) != run(2)


def test_bad_noise_config_is_rejected() -> None:
    with pytest.raises(ValueError, match="error_rate"):
        NoiseConfig(error_rate=1.5)
    with pytest.raises(ValueError, match="error_mix"):
        NoiseConfig(error_rate=0.1, similar_word=0.0)


def test_bus_releases_in_end_order() -> None:
    bus = SpeechBus()
    long = bus.schedule("a", "one two three four", 0.0, 2.0)
    short = bus.schedule("b", "hi", 0.5, 0.5)
    assert bus.pop_finished(0.9) == []
    assert bus.in_progress(0.6) == [long, short] or bus.in_progress(0.6) == [short, long]
    assert bus.pop_finished(1.0) == [short]
    assert bus.speaking("a") and not bus.speaking("b")
    assert bus.pop_finished(5.0) == [long]
    assert len(bus) == 0
