"""The Receptionist sheets are the rulebook's, item by item, for every year."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from tasks.receptionist_sheets import RULES, score_sheet, sheet_path

RULEBOOK = Path(__file__).resolve().parents[2].parent / "shared" / "rulebook" / "scoresheets.yaml"


def _rulebook() -> dict:
    if not RULEBOOK.is_file():  # a user's checkout without shared/; CI always has it
        pytest.skip(f"the rulebook facts are not beside this checkout ({RULEBOOK})")
    return yaml.safe_load(RULEBOOK.read_text(encoding="utf-8"))["receptionist"]


@pytest.mark.parametrize("year", RULES)
def test_sheet_matches_the_rulebook(year: str) -> None:
    facts = _rulebook()[year]
    sheet = score_sheet(year)
    assert sheet.task == "receptionist" and sheet.rules == year
    assert sheet.time_limit_s == facts["time_limit_s"]
    assert sheet.source and year in sheet.source
    ours = [(i.id, i.kind, i.points, i.times) for i in sheet.items]
    theirs = [(i["id"], i["kind"], i["points"], i["times"]) for i in facts["items"]]
    assert ours == theirs


def test_every_rulebook_year_has_a_sheet() -> None:
    assert sorted(_rulebook()) == sorted(RULES)


@pytest.mark.parametrize(
    ("year", "max_score"),
    [("2019", 1000), ("2023", 1000), ("2024", 950), ("2025", 1230), ("2026", 1450)],
)
def test_max_score_by_hand(year: str, max_score: int) -> None:
    # Sums of points x times over main and bonus items, added up by hand from the sheets.
    assert score_sheet(year).max_score == max_score


def test_unknown_year_is_refused() -> None:
    with pytest.raises(ValueError, match="not '2020'"):
        sheet_path("2020")
