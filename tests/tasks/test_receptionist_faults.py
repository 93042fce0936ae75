"""Scripted Receptionist trials under each injected fault (``--faults``).

Every trial must end on its own (no crash, never stopped by the 30 s no-progress rule) and
still score what the fault leaves possible; each test also checks that the fault really
happened (the simulator's ``fault`` events, which the robot never sees). The scenario runs
as written, so the fault is the only thing that differs from the fault-free trial tests.
"""

from __future__ import annotations

from athome.testing import run_trial
from athome.testing.trial import Trial


def faulty(fault: str, rules: str, seed: int = 1, scenario: str = "apartment") -> Trial:
    t = run_trial(
        "receptionist", scenario, seed=seed, rules=rules, faults=(fault,), as_written=True
    )
    assert t.outcome == "SUCCESS", (t.outcome, t.reason)  # ends itself: no crash, no stall
    assert "no progress" not in t.reason
    return t


def happened(t: Trial, fault: str) -> int:
    return len(t.events("fault", fault=fault))


def test_speech_errors_up_to_40_percent_both_guests_still_seated_and_introduced() -> None:
    t = faulty("speech_errors", "2025")
    assert 0.3 <= t.trace.arena["faults"]["speech_error_rate"] <= 0.4
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("introduce_both", times=1)
    assert t.items["wrong_info"] == 0


def test_a_silent_guest_is_asked_again_then_helped_and_still_seated() -> None:
    t = faulty("silent_guest", "2025")
    assert happened(t, "silent_guest") >= 2
    t.assert_said("Could you tell me")
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("introduce_both", times=1)


def test_a_guest_who_walks_away_mid_conversation_is_asked_again_when_back() -> None:
    t = faulty("guest_walks_away", "2024")
    assert happened(t, "guest_walks_away") == 1
    t.assert_said("Could you tell me your favourite drink again")
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("introduce", times=2)
    assert t.items["wrong_info"] == 0


def test_aborted_navigation_goals_are_retried() -> None:
    t = faulty("nav_failures", "2026", seed=2)
    assert happened(t, "nav_failures") >= 2
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("say_name_and_drink", times=4)


def test_camera_dropouts_do_not_stop_the_task() -> None:
    t = faulty("camera_dropout", "2023", seed=2)
    assert t.trace.arena["faults"]["camera_dropouts"] >= 10
    t.assert_scored("introduce_and_seat", times=2)


def test_laser_bursts_of_nan_and_zero_ranges_do_not_stop_the_task() -> None:
    t = faulty("laser_bursts", "2024", seed=2)
    bursts = t.events("fault", fault="laser_bursts")
    assert len(bursts) >= 1  # a burst really spoilt scans the robot read
    assert all(e.data["nan_beams"] + e.data["zero_beams"] > 0 for e in bursts)
    t.assert_scored("guide_to_group", times=2)
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("introduce", times=2)


def test_swapped_seats_both_guests_still_introduced_looking_at_them() -> None:
    t = faulty("swapped_seats", "2024")
    assert happened(t, "swapped_seats") == 1
    t.assert_scored("introduce", times=2)
    t.assert_scored("look_at_introduced", times=2)


def test_a_seat_taken_after_the_robot_chose_it_the_robot_offers_another() -> None:
    t = faulty("seat_taken", "2025")
    assert happened(t, "seat_taken") == 1
    assert len(t.events("point_at")) >= 3  # two guests, one seat offered again
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("introduce_both", times=1)


def test_a_blocked_doorway_the_robot_waits_asks_for_the_way_and_goes_on_when_it_clears() -> None:
    t = faulty("blocked_doorway", "2025")
    closed = t.events("fault", fault="blocked_doorway", closed=True)
    assert len(closed) == 1
    t.assert_said("my way is blocked")
    waiting = t.events("nav_feedback", state="waiting")
    assert waiting and waiting[0].t >= closed[0].t
    t.assert_scored("offer_seat", times=2)
    t.assert_scored("show_around", times=2)
    t.assert_scored("introduce_both", times=1)
