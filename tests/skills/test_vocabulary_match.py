"""Misheard answers are matched against the vocabulary, with a certainty from the recogniser."""

from __future__ import annotations

from skills.dialogue.vocabulary_match import best_match

NAMES = ("Adel", "Angel", "Axel", "Charlie", "Robin", "Simone")
DRINKS = ("water", "cola", "orange juice", "iced tea")


def test_a_clean_answer_names_the_entry_with_the_recognisers_confidence() -> None:
    m = best_match("My name is Angel.", NAMES, 0.9)
    assert m is not None and m.value == "Angel" and m.similarity == 100
    assert abs(m.certainty - 0.9) < 1e-9


def test_a_misheard_word_is_matched_to_the_nearest_entry_with_less_certainty() -> None:
    m = best_match("My name is Robyn.", NAMES, 0.9)
    assert m is not None and m.value == "Robin" and m.certainty < 0.9


def test_multi_word_entries_match_over_a_window() -> None:
    m = best_match("I would like an orange use.", DRINKS, 0.8)
    assert m is not None and m.value == "orange juice"


def test_nothing_similar_is_no_match() -> None:
    assert best_match("I do not want to say.", NAMES, 0.9) is None
    assert best_match("", NAMES, 0.9) is None


def test_a_drink_inside_a_longer_one_loses_to_it_and_is_no_runner_up() -> None:
    drinks = ["water", "wine", "tea", "red wine", "iced tea"]
    m = best_match("I would like a red wine.", drinks, 0.9)
    assert m is not None and m.value == "red wine" and m.runner_up < 75
    m = best_match("Iced tea please", drinks, 0.9)
    assert m is not None and m.value == "iced tea"
    m = best_match("Just tea", drinks, 0.9)
    assert m is not None and m.value == "tea"
