"""The 2025 beverage-table judge on a hand-made ground truth."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

import numpy as np

from sim_adapters.sim.judges_drinks import TellDrinkPosition, true_side

TABLE = SimpleNamespace(
    name="beverage_table",
    polygon=lambda: [(3.5, 0.2), (4.5, 0.2), (4.5, 0.7), (3.5, 0.7)],
)


@dataclass
class Truth:
    drinks: list[tuple[str, float]]
    people: list[Any] = field(default_factory=list)
    xyth: tuple[float, float, float] = (4.0, 1.35, 0.0)  # in front of the table (y = 0.2-0.7)

    @property
    def scenario(self) -> Any:
        drinks = [
            SimpleNamespace(name=n, on="beverage_table", at=(x, 0.45)) for n, x in self.drinks
        ]
        return SimpleNamespace(arena=SimpleNamespace(furniture=[TABLE], drinks=drinks))

    def robot_xyth(self) -> tuple[float, float, float]:
        return self.xyth


def guest(pid: str, drink: str) -> Any:
    spec = SimpleNamespace(name=pid, drink=drink, role="guest")
    return SimpleNamespace(id=pid, spec=spec, present=True)


def test_sides_are_thirds_of_the_table_as_seen_facing_it() -> None:
    table = np.array(TABLE.polygon())
    front, back = (4.0, 1.35), (4.0, -0.5)
    assert true_side((4.35, 0.45), table, front) == "left"  # facing -y, +x is on the left
    assert true_side((3.65, 0.45), table, front) == "right"
    assert true_side((4.10, 0.45), table, front) == "centre"
    assert true_side((4.35, 0.45), table, back) == "right"  # from behind, sides swap


def test_the_right_side_earns_once_per_guest_a_wrong_side_nothing() -> None:
    judge = TellDrinkPosition(TellDrinkPosition.Params(), None)
    truth = Truth([("milk", 4.35), ("cola", 3.65)], [guest("g1", "milk"), guest("g2", "cola")])
    assert judge.on_robot_said(truth, "Your milk is on the right of the table.") is None
    assert judge.on_robot_said(truth, "Is your milk on the left?") is None  # a question
    assert judge.on_robot_said(truth, "Your milk is on the left of the table.") is not None
    assert judge.on_robot_said(truth, "Your milk is on the left of the table.") is None
    assert judge.on_robot_said(truth, "Your cola is on the right of the table.") is not None


def test_a_missing_drink_earns_only_when_said_to_be_missing() -> None:
    judge = TellDrinkPosition(TellDrinkPosition.Params(), None)
    truth = Truth([("water", 3.65)], [guest("g1", "milk")])
    assert judge.on_robot_said(truth, "Your milk is in the centre of the table.") is None
    assert judge.on_robot_said(truth, "Sorry, I do not see milk on the table.") is not None
    # a drink that is there is not earned by saying it is missing
    judge = TellDrinkPosition(TellDrinkPosition.Params(), None)
    truth = Truth([("milk", 4.35)], [guest("g1", "milk")])
    assert judge.on_robot_said(truth, "Sorry, I do not see milk on the table.") is None
