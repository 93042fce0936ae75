"""Receptionist judges on a hand-made ground truth."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

from sim_adapters.sim.judges_receptionist import (
    DescribeTraits,
    WrongInfo,
    basic_colour,
    hair_right,
    looked_at,
)


@dataclass
class Truth:
    people: list[Any] = field(default_factory=list)
    xyth: tuple[float, float, float] = (0.0, 0.0, 0.0)
    head: Any = field(default_factory=lambda: SimpleNamespace(pan_rad=0.0))
    t_s: float = 0.0

    def robot_xyth(self) -> tuple[float, float, float]:
        return self.xyth

    def robot_speed(self) -> tuple[float, float]:
        return (0.0, 0.0)


def person(pid: str, name: str, drink: str, x: float, y: float, role: str = "guest") -> Any:
    spec = SimpleNamespace(name=name, drink=drink, role=role, interest=None)
    return SimpleNamespace(id=pid, spec=spec, x_m=x, y_m=y, present=True, seat=None)


def test_the_referee_names_colours_coarsely() -> None:
    assert basic_colour((0, 0, 128)) == "blue"  # navy
    assert basic_colour((255, 0, 0)) == "red"
    assert basic_colour((20, 20, 20)) == "black"
    assert basic_colour((128, 0, 128)) == "purple"


def test_the_robot_looks_at_the_person_in_its_gaze_cone() -> None:
    ahead, aside = person("a", "Angel", "cola", 2.0, 0.1), person("b", "Robin", "tea", 0.0, 2.0)
    truth = Truth(people=[ahead, aside])
    assert looked_at(truth) is ahead
    truth.head.pan_rad = 1.57
    assert looked_at(truth) is aside


def test_wrong_name_or_drink_is_penalised_once_questions_are_not() -> None:
    judge = WrongInfo(WrongInfo.Params(names=["Angel", "Adel"], drinks=["cola", "milk"]), None)
    truth = Truth(people=[person("g", "Angel", "cola", 1.0, 0.0)])
    assert judge.on_robot_said(truth, "Could you say it again? I understood Adel?") is None
    assert judge.on_robot_said(truth, "Charlie, this is Angel. Angel likes cola.") is None
    assert judge.on_robot_said(truth, "This is Adel.") is not None
    assert judge.on_robot_said(truth, "This is Adel.") is None  # once per wrong value
    assert judge.on_robot_said(truth, "Angel's favourite drink is milk.") is not None


def _guest(pid: str, name: str, top: str, trousers: str, hair: str, x: float) -> Any:
    g = person(pid, name, "cola", x, 0.0)
    g.spec.clothing = SimpleNamespace(
        upper=SimpleNamespace(colour=top), lower=SimpleNamespace(colour=trousers)
    )
    g.spec.hair_colour = hair
    return g


def test_hair_colour_is_judged_against_the_first_guests_true_hair() -> None:
    assert hair_right("grey", "gray") and hair_right("blonde", "blond")
    assert hair_right("red", "auburn") and not hair_right("black", "brown")
    right = DescribeTraits(DescribeTraits.Params(), None)
    wrong = DescribeTraits(DescribeTraits.Params(wrong=True), None)
    truth = Truth(people=[_guest("g1", "Angel", "red", "navy", "blond", 1.0),
                          _guest("g2", "Robin", "green", "black", "black", 2.0)])  # fmt: skip
    for judge in (right, wrong):
        judge.on_step(truth)
    assert right.on_robot_said(truth, "Angel has blond hair.") is not None
    assert wrong.on_robot_said(truth, "Angel has blond hair.") is None
    assert right.on_robot_said(truth, "Angel has black hair.") is None  # judged once
    assert right.on_robot_said(truth, "Angel is wearing a red top.") is not None
    assert wrong.on_robot_said(truth, "Angel is wearing blue trousers.") is None  # navy is blue
    other = DescribeTraits(DescribeTraits.Params(wrong=True), None)
    other.on_step(truth)
    assert other.on_robot_said(truth, "Angel has brown hair.") is not None
    truth.people[0].spec.hair_colour = "red"  # sRGB (170, 65, 30): brown by the basic names
    for said, is_right in (("red", True), ("brown", True), ("black", False)):
        judge = DescribeTraits(DescribeTraits.Params(), None)
        judge.on_step(truth)
        assert (judge.on_robot_said(truth, f"Angel has {said} hair.") is not None) == is_right


def test_garment_kinds_the_robot_names_are_judged_too() -> None:
    def judged(said: str) -> bool:
        g1 = _guest("g1", "Angel", "red", "navy", "blond", 1.0)
        g1.spec.clothing = SimpleNamespace(
            upper=SimpleNamespace(colour="red", sleeve_length="short"),
            lower=SimpleNamespace(colour="navy", drawn_cut="shorts"),
        )
        truth = Truth(people=[g1, _guest("g2", "Robin", "green", "black", "black", 2.0)])
        judge = DescribeTraits(DescribeTraits.Params(), None)
        judge.on_step(truth)
        return judge.on_robot_said(truth, said) is not None

    assert judged("Angel is wearing a short-sleeved red shirt.")
    assert judged("Angel is wearing a red top.")  # no kind named
    assert not judged("Angel is wearing a long-sleeved red shirt.")
    assert not judged("Angel is wearing a short-sleeved blue shirt.")
    assert judged("Angel is wearing dark blue shorts.")
    assert judged("Angel is wearing blue trousers.")  # the neutral word for the legs
    assert not judged("Angel is wearing a blue skirt.")
