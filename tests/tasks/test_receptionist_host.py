"""The host among passive people: the robot asks the seated people their names."""

from __future__ import annotations

from typing import Any

from athome.testing import derive, load, run_trial, scenario_data


def _passive(pid: str, name: str, seat: str, at: tuple[float, float]) -> dict[str, Any]:
    return {
        "id": pid, "name": name, "role": "passive",
        "clothing": {"upper": {"colour": "grey", "type": "sweater"},
                     "lower": {"colour": "black", "type": "trousers"}, "shoes_colour": "black"},
        "height_m": 1.7, "age_range": [25, 60], "hair_colour": "brown",
        "start": [at[0], at[1], -1.570796], "script": [{"do": "sit", "seat": seat}],
    }  # fmt: skip


def test_the_host_beside_a_passive_person_is_found_by_the_names_they_say() -> None:
    base = load("apartment")  # Charlie on the sofa's middle seat
    people = [*scenario_data(base)["people"],
              _passive("passive_1", "Dana", "sofa_left", (5.85, 3.35))]  # fmt: skip
    scenario = derive(base, {"people": people}, name="apartment+passive")
    t = run_trial("receptionist", scenario, seed=1, rules="2024", params={"guests": 1},
                  as_written=True)  # fmt: skip
    # Dana, nearer the robot, is asked (looking past the guest who just sat down) and says
    # her name; the one left is the host, looked at while Angel is introduced to him
    t.assert_said("Excuse me, what is your name?")
    t.assert_heard("dana")
    hosts = t.events("perception", what="host")
    assert len(hosts) == 1
    t.assert_scored("introduce", times=1)
    t.assert_scored("look_at_introduced", times=1)
    assert t.items["wrong_info"] == 0
