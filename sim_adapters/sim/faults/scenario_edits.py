"""Faults that change the trial before it starts: the world is built from an edited scenario.

The robot's prior map comes from the original scenario (the session keeps it), so nothing
added here (a doorway's blocker, a visitor) is on the map the robot is given.

- ``speech_errors``: the recogniser's error rate becomes the plan's (up to 40 %).
- ``blocked_doorway``: every open doorway not next to a guest's arrival spot gets a hidden,
  open *blocker* (a door named ``<door>_blocked`` on the same line); the injector closes one
  while the robot nears it.
- ``seat_taken``: a passive visitor, not in the arena until the injector seats them.
"""

from __future__ import annotations

import math
from typing import Any

from sim_adapters.sim.faults.plan import FaultPlan
from sim_adapters.sim.scenario.schema import DoorSpec, PersonSpec, Scenario

BLOCKER_SUFFIX = "_blocked"
VISITOR_ID = "visitor"
ARRIVAL_CLEARANCE_M = 3.0
"""Doorways within this distance of a guest's arrival spot are never blocked [m] (the guest
could not come in)."""


def guests(scenario: Scenario) -> list[PersonSpec]:
    """The scenario's guests in scenario order (the order they arrive in the shipped ones)."""
    return [p for p in scenario.people if p.role == "guest"]


def host(scenario: Scenario) -> PersonSpec | None:
    return next((p for p in scenario.people if p.role == "host"), None)


def arrival_spots(scenario: Scenario) -> list[tuple[float, float]]:
    out = []
    for p in guests(scenario):
        for step in p.script:
            if step.do == "arrive":
                pose = scenario.location_pose(step.at)
                out.append((pose.x_m, pose.y_m))
    return out


def blockable_doors(scenario: Scenario) -> list[DoorSpec]:
    """Open doorways a blocker may be put in (none next to where guests arrive)."""
    spots = arrival_spots(scenario)
    out = []
    for d in scenario.arena.doors:
        mid = ((d.from_[0] + d.to[0]) / 2, (d.from_[1] + d.to[1]) / 2)
        if d.open and all(math.dist(mid, s) > ARRIVAL_CLEARANCE_M for s in spots):
            out.append(d)
    return out


def edit_scenario(scenario: Scenario, plan: FaultPlan) -> Scenario:
    """The scenario the world is built from under ``plan``."""
    update: dict[str, Any] = {}
    if plan.speech_error_rate is not None:
        rate = max(scenario.speech.error_rate, plan.speech_error_rate)
        update["speech"] = scenario.speech.model_copy(update={"error_rate": rate})
    if plan.blocked_doorway:
        blockers = [
            d.model_copy(update={"name": d.name + BLOCKER_SUFFIX})
            for d in blockable_doors(scenario)
        ]
        update["arena"] = scenario.arena.model_copy(
            update={"doors": (*scenario.arena.doors, *blockers)}
        )
    people = list(scenario.people)
    if plan.seat_taken_guest is not None:
        people.append(_visitor())
    if people != list(scenario.people):
        update["people"] = tuple(people)
    return scenario.model_copy(update=update) if update else scenario


_VISITOR: dict[str, Any] = {
    "id": VISITOR_ID,
    "name": "Sam",
    "role": "passive",
    "clothing": {
        "upper": {"colour": "grey", "type": "sweater"},
        "lower": {"colour": "black", "type": "trousers"},
        "shoes_colour": "black",
    },
    "height_m": 1.72,
    "age_range": [30, 40],
    "hair_colour": "brown",
    "start": None,
    "answers_questions": False,
}


def _visitor() -> PersonSpec:
    """A passive visitor, absent until the injector seats them (no script of their own)."""
    return PersonSpec.model_validate(_VISITOR)
