"""Receptionist (RoboCup@Home 2019, 2023-2026): welcome two guests, learn their names and
drinks, lead them to the living room, offer each a free seat and introduce them.

One tree per rulebook year (:mod:`tasks.receptionist.trees`), scored by that year's sheet
(:mod:`tasks.receptionist_sheets`). ``athome run receptionist --rules 2024``.
"""

from __future__ import annotations

from executive.adapter import TrialVocabulary
from executive.params import TaskParams
from executive.scoring import ScoreSheet
from executive.task import ScenarioNeeds, TaskDefinition
from tasks.receptionist.params import ReceptionistParams
from tasks.receptionist.trees import build
from tasks.receptionist.vocabulary import DRINKS, INTERESTS, NAMES
from tasks.receptionist_sheets import RULES
from tasks.receptionist_sheets import score_sheet as _sheet


def score_sheet(rules: str) -> ScoreSheet:
    return _sheet(rules)


def trial_vocabulary(rules: str) -> TrialVocabulary:
    """The year's lists randomised trials draw guests from; the host is announced to the
    robot through ``host_name``, ``host_drink`` and ``host_interest``."""
    return TrialVocabulary(
        names=NAMES[rules],
        drinks=DRINKS,
        interests=INTERESTS,
        host_params=(("name", "host_name"), ("drink", "host_drink"), ("interest", "host_interest")),
    )


def scenario_needs(rules: str, params: TaskParams | None) -> ScenarioNeeds:
    """A host, ``guests`` guests and the places the parameters name (2025: the beverage
    table too)."""
    p = params if isinstance(params, ReceptionistParams) else ReceptionistParams()
    places = [p.wait_spot, p.door_spot, p.living_room, p.exit_spot]
    if rules == "2025":
        places.append(p.beverage_spot)
    return ScenarioNeeds(
        roles=(("host", 1), ("guest", p.guests)),
        locations=tuple(dict.fromkeys(places)),
        rooms=(p.room,),
    )


TASK = TaskDefinition(
    name="receptionist",
    title="Receptionist",
    rules=RULES,
    default_scenario="apartment",
    build_tree=build,
    score_sheet=score_sheet,
    params=ReceptionistParams,
    vocabulary=trial_vocabulary,
    scenario_needs=scenario_needs,
)
