"""Attainable points follow the robot's declared capabilities; every campaign item has a rate."""

from __future__ import annotations

from pathlib import Path

from athome.campaign.summary import summarise
from executive.scoring import ScoreSheet, attainable_points, load_score_sheet

SHEETS = Path(__file__).resolve().parents[2] / "tasks" / "scoresheets"


def test_items_without_a_judge_yet_are_attainable_arm_and_survey_items_are_not() -> None:
    sheet = ScoreSheet.model_validate({
        "task": "t", "rules": "x", "time_limit_s": 60, "items": [
            {"id": "judged", "kind": "main", "points": 10, "times": 2, "what": "a",
             "judge": {"type": "said_contains", "any_of": ["hi"]}},
            {"id": "not_yet", "kind": "main", "points": 20, "what": "b"},
            {"id": "door", "kind": "bonus", "points": 50, "what": "c", "needs": ["arm"]},
            {"id": "survey", "kind": "main", "points": 30, "what": "d", "unjudgeable": "a survey"},
            {"id": "oops", "kind": "penalty", "points": 5, "what": "e"},
        ]})  # fmt: skip
    total, why = attainable_points(sheet, ())
    assert total == 40  # judged (20) and not judged yet (20)
    assert why == {"door": "needs arm", "survey": "no simulator can judge it: a survey"}
    assert attainable_points(sheet, ("arm",)) == (90, {"survey": why["survey"]})
    s2024 = load_score_sheet(SHEETS / "receptionist_2024.yaml")
    total, why = attainable_points(s2024, ("arm",))
    assert set(why) == {"social_performance"} and "survey" in why["social_performance"]
    assert total == s2024.max_score - s2024.item("social_performance").max_points


def test_every_item_has_attempts_and_a_success_rate_penalties_also_incurred() -> None:
    sheet = load_score_sheet(SHEETS / "receptionist_2025.yaml")
    records = [
        {"outcome": "SUCCESS", "seed": 0, "score": 200, "reason": None,
         "items": {"offer_seat": 2, "wrong_info": 3}, "attainable_points": 900,
         "unattainable": {"open_door": "needs arm"}},
        {"outcome": "SUCCESS", "seed": 1, "score": 100, "reason": None,
         "items": {"offer_seat": 1}, "attainable_points": 900,
         "unattainable": {"open_door": "needs arm"}},
    ]  # fmt: skip
    items = summarise(records, sheet)["items"]
    assert set(items) == {it.id for it in sheet.items}
    for v in items.values():
        assert v["attempts"] == 2 * v["times"] and 0.0 <= v["success_rate"] <= 1.0
    assert items["offer_seat"]["success_rate"] == 0.75  # 3 of 4 chances earned
    assert items["wrong_info"]["incurred_rate"] == 0.25  # 3 of 12 chances incurred
    assert items["wrong_info"]["success_rate"] == 0.75  # 9 of 12 avoided
    assert not items["open_door"]["attainable"] and items["shared_interest"]["attainable"]
