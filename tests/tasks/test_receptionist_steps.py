"""What the Receptionist says is composed from what it learned."""

from __future__ import annotations

import math

from executive.port import Point3D
from skills.people_watch import seats_taken
from tasks.receptionist.host import ANSWERER_HALF_ANGLE_RAD, MARGIN_RAD, gaze_for
from tasks.receptionist.state import Person
from tasks.receptionist.steps import descriptions, introduction, shared_interest


def test_an_introduction_names_the_person_their_drink_and_interest() -> None:
    angel = Person("guest 1", name="Angel", drink="cola", interest="robotics")
    host = Person("host", name="Charlie", drink="milk")
    assert introduction(angel, host) == (
        "Charlie, this is Angel. Angel's favourite drink is cola. Angel likes robotics."
    )
    assert introduction(host, angel) == "Angel, this is Charlie. Charlie's favourite drink is milk."


def test_a_shared_interest_is_remarked_only_when_two_people_share_it() -> None:
    a = Person("a", name="Angel", interest="chess")
    b = Person("b", name="Robin", interest="cooking")
    assert shared_interest([a, b]) is None
    c = Person("c", name="Jane", interest="Chess")
    assert shared_interest([a, b, c]) == "Angel and Jane, you all like chess."


def test_one_sentence_per_trait_seen() -> None:
    angel = Person("guest 1", name="Angel", traits={"top": "red", "trousers": "dark blue"})
    assert descriptions(angel) == [
        "Angel is wearing a red top.",
        "Angel is wearing dark blue trousers.",
    ]
    assert descriptions(Person("x", name="Robin")) == []
    jane = Person("guest 1", name="Jane", traits={"hair": "grey", "top": "blue"})
    assert descriptions(jane) == ["Jane is wearing a blue top.", "Jane has grey hair."]


def test_the_guest_to_ask_is_singled_out_in_the_answering_cone() -> None:
    near, far = math.radians(-20.0), math.radians(10.0)
    gaze = gaze_for(far, [near])  # the nearer person at -20 deg must be out of the cone
    assert gaze is not None
    assert abs(gaze - far) <= ANSWERER_HALF_ANGLE_RAD - MARGIN_RAD + 1e-9
    assert abs(gaze - near) >= ANSWERER_HALF_ANGLE_RAD + MARGIN_RAD - 1e-9
    assert gaze_for(far, []) == far  # nobody else: look straight at them
    assert gaze_for(0.0, [math.radians(-40.0), math.radians(40.0)]) is None  # flanked


def test_a_person_takes_only_the_seat_nearest_to_them() -> None:
    seats = [("left", Point3D(0.0, 0.0, 0.9)), ("middle", Point3D(0.65, 0.0, 0.9))]
    # seen 0.2 m off the left seat's centre, within 0.55 m of the middle one too
    assert seats_taken([(0.2, -0.1)], seats) == {"left"}
    assert seats_taken([(0.2, -0.1), (0.6, 0.1)], seats) == {"left", "middle"}
    assert seats_taken([(2.0, 2.0)], seats) == set()
