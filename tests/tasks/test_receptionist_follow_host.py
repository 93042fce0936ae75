"""2026: after the introductions the robot asks the host to show the way to the bag drop area
(it has no arm to take the bag) and follows them there, scored by ``followed_host``; a host
who does not lead (and a scenario without a drop area) ends the step with a reason and the
trial still ends cleanly."""

from __future__ import annotations

from functools import partial

from athome.testing import derive, load, run_trial, scenario_data

scripted = partial(run_trial, as_written=True)


def test_2026_follows_the_host_to_the_bag_drop_area() -> None:
    t = scripted("receptionist", "apartment", seed=0, rules="2026")
    t.assert_succeeded()
    t.assert_said("I cannot take the bag myself, because I have no arm")
    t.assert_said("show me the way to the bag drop area")
    t.assert_scored("follow_host", times=1)
    follow = [s for s in t.statuses_of("Follow the host") if s.status in ("S", "F")]
    assert [s.status for s in follow] == ["S"], follow
    t.assert_reached("exit")  # and leaves the arena afterwards, within the time limit
    assert t.items["bag_handover"] == 0 and t.items["drop_bag"] == 0  # no arm


def _host_stays_seated_no_drop_area() -> object:
    base = load("apartment")
    data = scenario_data(base)
    people = []
    for p in data["people"]:
        if p["role"] == "host":
            p = {**p, "script": [s for s in p["script"] if s["do"] != "lead_robot"]}
        people.append(p)
    locations = [loc for loc in data["arena"]["locations"] if loc["name"] != "bag_drop"]
    return derive(
        base,
        {"people": people, "arena": {**data["arena"], "locations": locations}},
        name="apartment_no_drop_area",
    )


def test_2026_a_host_who_does_not_lead_fails_the_step_with_a_reason_and_the_trial_ends() -> None:
    t = scripted("receptionist", _host_stays_seated_no_drop_area(), seed=0, rules="2026")
    t.assert_succeeded()
    t.assert_said("show me the way to the bag drop area")
    failed = [s for s in t.statuses_of("Follow the host") if s.status == "F"]
    assert len(failed) == 1 and "did not set off" in (failed[0].reason or ""), failed
    assert t.items["follow_host"] == 0
    t.assert_reached("exit")
