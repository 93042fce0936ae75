"""Receptionist (RoboCup@Home 2019, 2023-2026): welcome two guests, learn their names and
drinks, lead them to the living room, offer each a free seat and introduce them.

One tree per rulebook year (:mod:`tasks.receptionist.trees`), scored by that year's sheet
(:mod:`tasks.receptionist_sheets`). ``athome run receptionist --rules 2024``.
"""

from __future__ import annotations

from executive.scoring import ScoreSheet
from executive.task import TaskDefinition
from tasks.receptionist.params import ReceptionistParams
from tasks.receptionist.trees import build
from tasks.receptionist_sheets import RULES
from tasks.receptionist_sheets import score_sheet as _sheet


def score_sheet(rules: str) -> ScoreSheet:
    return _sheet(rules)


TASK = TaskDefinition(
    name="receptionist",
    title="Receptionist",
    rules=RULES,
    default_scenario="apartment",
    build_tree=build,
    score_sheet=score_sheet,
    params=ReceptionistParams,
)
