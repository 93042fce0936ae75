"""The 2025 beverage-table judge: the robot told the guest whether their favourite drink is on
the table and where it stands, scored from the arena's true drinks.

Where a drink stands is judged as a person facing the table from where the robot is when it
speaks would say it: the table's extent across that line of sight in thirds (left, centre,
right). A sentence names the guest's true drink and either a side ("on the left", "in the
centre", "middle", "on the right") or that it is not there ("not", "no", "cannot see"); it
earns the item once per guest when the side (or the absence) is right.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from pydantic import Field

from sim_adapters.sim.referee import Judge, JudgeContext, JudgeParams, TruthView, referee_heard

SIDES = {"left": ("left",), "centre": ("centre", "center", "middle"), "right": ("right",)}
ABSENT = ("not", "no", "cannot see", "can't see", "do not see", "don't see")


def true_side(xy: tuple[float, float], table: np.ndarray, viewer: tuple[float, float]) -> str:
    """Left, centre or right third of ``table`` (K, 2) for someone at ``viewer`` facing it."""
    centre = table.mean(axis=0)
    fx, fy = centre[0] - viewer[0], centre[1] - viewer[1]
    n = math.hypot(fx, fy) or 1.0
    lx, ly = -fy / n, fx / n
    extent = max((v[0] - centre[0]) * lx + (v[1] - centre[1]) * ly for v in table)
    s = (xy[0] - centre[0]) * lx + (xy[1] - centre[1]) * ly
    return "left" if s > extent / 3 else "right" if s < -extent / 3 else "centre"


class TellDrinkPosition(Judge):
    """See the module docstring."""

    class Params(JudgeParams):
        table: str = Field(default="beverage_table", min_length=1)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        self._done: set[str] = set()

    def on_robot_said(self, truth: TruthView, text: str) -> str | None:
        if "?" in text:
            return None
        scenario: Any = getattr(truth, "scenario", None)
        if scenario is None:
            return None
        arena = scenario.arena
        table = next((f for f in arena.furniture if f.name == self.p.table), None)
        if table is None:
            return None
        rx, ry, _ = truth.robot_xyth()
        for person in getattr(truth, "people", ()):
            spec = person.spec
            if not person.present or spec.role != "guest" or person.id in self._done:
                continue
            drink = spec.drink
            if drink is None or not referee_heard(text, str(drink)):
                continue
            on = [d for d in arena.drinks if d.on == table.name and d.name == drink]
            said = [s for s, words in SIDES.items() if any(referee_heard(text, w) for w in words)]
            absent = any(referee_heard(text, w) for w in ABSENT)
            poly = np.asarray(table.polygon(), dtype=np.float64)
            if on:
                right = said == [true_side(tuple(on[0].at), poly, (rx, ry))] and not absent
            else:
                right = absent and not said
            if right:
                self._done.add(person.id)
                where = said[0] if said else "not on the table"
                return f"told {person.id} their {drink} is {where}"
        return None


JUDGES = {"tell_drink_position": TellDrinkPosition}
