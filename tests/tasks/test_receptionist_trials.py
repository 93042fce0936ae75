"""Scripted Receptionist trials on the shipped apartment, scored by each year's sheet.

They run the apartment as written (``as_written=True``: Charlie on the sofa, Angel and Robin at
20 s and 120 s), since they assert its names and drinks; randomised trials are tested in
``tests/sim/test_randomise.py``.
"""

from __future__ import annotations

from functools import partial

import pytest

from athome.testing import load, never_answers, run_trial, said
from athome.testing.scenarios import derive, scenario_data

scripted = partial(run_trial, as_written=True)


@pytest.fixture(scope="module")
def trial_2024():  # noqa: ANN201
    return scripted("receptionist", "apartment", seed=1, rules="2024")


def test_2024_both_guests_seated_where_pointed_and_introduced(trial_2024) -> None:  # noqa: ANN001
    t = trial_2024
    t.assert_succeeded()
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("introduce", times=2)
    t.assert_scored("guide_to_group", times=2)
    t.assert_scored("look_nav_direction", times=2)  # the head follows the planned path
    assert t.items["gaze_not_nav"] == 0 and t.items["inappropriate_gaze"] == 0
    t.assert_said("Charlie, this is Angel")
    t.assert_said("Charlie, this is Robin")
    t.assert_said("Angel, this is Robin")
    t.assert_said("Angel is wearing a")  # guest 1 described to guest 2, one trait a sentence
    t.assert_said("Angel has")  # ... and the hair colour seen at the door
    assert t.items["describe_trait_correct"] + t.items["describe_trait_wrong"] == 3


def test_2024_dialogue_is_in_the_trace(trial_2024) -> None:  # noqa: ANN001
    t = trial_2024
    t.assert_heard("my name is angel")
    assert any("favourite drink is cola" in line.text for line in t.said)
    assert t.items["wrong_info"] == 0


def test_2019_one_guest_introduced_to_the_host_and_seated() -> None:
    t = scripted("receptionist", "apartment", seed=3, rules="2019", params={"guests": 1})
    t.assert_succeeded()
    t.assert_scored("seat_guest1", times=1)
    t.assert_scored("introduce_guest1_to_host", times=1)
    assert t.items["seat_guest2"] == 0 and t.items["misunderstood_name"] == 0


def test_2026_reacts_at_once_and_asks_no_confirmation_question() -> None:
    t = scripted("receptionist", "apartment", seed=2, rules="2026")
    t.assert_succeeded()
    t.assert_scored("detect_doorbell", times=2)
    t.assert_scored("say_name_and_drink", times=4)
    t.assert_scored("no_nonessential_questions", times=4)
    t.assert_scored("look_nav_direction", times=2)
    t.assert_never_said("I understood")
    assert t.items["bag_handover"] == 0  # no arm: not attainable in the simulator
    assert t.items["not_acknowledging_people"] == 0  # each guest is spoken to, looked at


def test_2023_introduces_and_seats_both_guests() -> None:
    t = scripted("receptionist", "apartment", seed=2, rules="2023")
    t.assert_succeeded()
    t.assert_scored("introduce_and_seat", times=2)
    t.assert_scored("look_nav_direction", times=1)
    assert t.items["gaze_not_nav"] == 0 and t.items["inappropriate_gaze"] == 0
    t.assert_reached("exit")  # leaves the arena when done


def test_2025_drinks_at_the_beverage_table_interests_and_both_introduced() -> None:
    t = scripted(
        "receptionist", "apartment", seed=2, rules="2025", params={"host_interest": "football"}
    )
    t.assert_succeeded()
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("show_around", times=2)
    t.assert_scored("introduce_both", times=1)
    t.assert_scored("look_nav_direction", times=2)
    # the drink is asked at the table facing the guest (behind the robot), not the host
    assert t.items["wrong_info"] == 0 and t.items["alternative_hri"] == 0
    t.assert_said("Angel likes robotics")
    t.assert_in_order(said("Here are the drinks"), said("What is your favourite drink"))
    t.assert_never_said("you all like")  # nobody in the apartment shares an interest
    t.assert_said("you share no interest")  # ... which the robot says after the last guest
    t.assert_scored("shared_interest", times=1)
    # introduce_wrong_persons is not asserted here: whether the head points nearer Robin or
    # the host beside her on the sofa (8 deg apart from the robot) is a matter of a few
    # degrees of localisation and track error; the rule is tested in test_judges_social.py
    # where the favourite drink stands, from the object detector's boxes on the table top
    t.assert_scored("tell_drink_position", times=2)
    t.assert_said("Your orange juice is in the centre of the table")
    t.assert_said("Your cola is in the centre of the table")


def test_2025_a_drink_missing_from_the_table_is_said_to_be_missing() -> None:
    base = load("apartment")
    data = scenario_data(base)
    drinks = [d for d in data["arena"]["drinks"] if d["name"] != "cola"]
    scenario = derive(base, {"arena": {**data["arena"], "drinks": drinks}}, name="no-cola")
    t = scripted("receptionist", scenario, seed=2, rules="2025", params={"guests": 1})
    t.assert_said("I do not see cola on the table")
    t.assert_scored("tell_drink_position", times=1)


def test_a_guest_who_never_answers_gets_a_loud_help_request_counted_as_deus_ex_machina() -> None:
    scenario = never_answers(load("apartment"), "guest_1")
    t = scripted("receptionist", scenario, seed=1, rules="2024", params={"guests": 1})
    t.assert_said("I need help to understand your name")
    t.assert_scored("alternative_hri", times=1)
    t.assert_never_said("Nice to meet you")  # never goes on with a name it did not understand
    t.assert_reached("exit")


def test_extra_time_is_asked_once_saying_how_long_then_the_robot_leaves() -> None:
    t = scripted(
        "receptionist", "apartment", seed=1, rules="2024", params={"guests": 1},
        time_limit_s=90.0,
    )  # fmt: skip
    t.assert_said("May I have 3 more minutes")
    assert sum("more minutes" in line.text for line in t.said) == 1
    t.assert_scored("offer_seat", times=1)
    t.assert_reached("exit")
