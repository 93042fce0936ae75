"""What the Receptionist says is composed from what it learned."""

from __future__ import annotations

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
