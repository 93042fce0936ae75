"""Scripted Receptionist trials on the shipped apartment, scored by each year's sheet."""

from __future__ import annotations

import pytest

from athome.testing import run_trial


@pytest.fixture(scope="module")
def trial_2024():  # noqa: ANN201
    return run_trial("receptionist", "apartment", seed=1, rules="2024")


def test_2024_both_guests_seated_where_pointed_and_introduced(trial_2024) -> None:  # noqa: ANN001
    t = trial_2024
    t.assert_succeeded()
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("introduce", times=2)
    t.assert_scored("guide_to_group", times=2)
    t.assert_said("Charlie, this is Angel")
    t.assert_said("Charlie, this is Robin")
    t.assert_said("Angel, this is Robin")


def test_2024_dialogue_is_in_the_trace(trial_2024) -> None:  # noqa: ANN001
    t = trial_2024
    t.assert_heard("my name is angel")
    assert any("favourite drink is cola" in line.text for line in t.said)
    assert t.items["wrong_info"] == 0


def test_2019_one_guest_introduced_to_the_host_and_seated() -> None:
    t = run_trial("receptionist", "apartment", seed=3, rules="2019", params={"guests": 1})
    t.assert_succeeded()
    t.assert_scored("seat_guest1", times=1)
    t.assert_scored("introduce_guest1_to_host", times=1)
    assert t.items["seat_guest2"] == 0 and t.items["misunderstood_name"] == 0


def test_2026_reacts_at_once_and_asks_no_confirmation_question() -> None:
    t = run_trial("receptionist", "apartment", seed=2, rules="2026")
    t.assert_succeeded()
    t.assert_scored("detect_doorbell", times=2)
    t.assert_scored("say_name_and_drink", times=4)
    t.assert_scored("no_nonessential_questions", times=4)
    t.assert_never_said("I understood")
    assert t.items["bag_handover"] == 0  # no arm: not attainable in the simulator
