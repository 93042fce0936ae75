"""The Receptionist score sheets of every supported rulebook year.

One file per year, ``tasks/scoresheets/receptionist_YEAR.yaml``, transcribed item by item from
the RoboCup@Home RuleBook (the tag is in each file's ``source``). Items carry no ``judge`` yet:
a referee awards only judged items, so until the task's judges land these sheets give the
maximum score and the item list, not automatic scoring.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from executive.scoring import ScoreSheet, load_score_sheet

RULES = ("2019", "2023", "2024", "2025", "2026")
"""Rulebook years with a Receptionist sheet, oldest first."""

SHEETS_DIR = Path(__file__).with_name("scoresheets")


def sheet_path(rules: str) -> Path:
    """The sheet file of one rulebook year (ValueError for a year without one)."""
    if rules not in RULES:
        raise ValueError(f"the Receptionist has sheets for {', '.join(RULES)}, not {rules!r}")
    return SHEETS_DIR / f"receptionist_{rules}.yaml"


@cache
def score_sheet(rules: str) -> ScoreSheet:
    """The validated Receptionist sheet of one rulebook year."""
    return load_score_sheet(sheet_path(rules))
