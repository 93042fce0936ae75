"""Scripted trial replays of greet_visitor, written only against athome's public API.

The task is found by name through the ``athome.tasks`` entry point this package declares, and
the ``athome_trial`` fixture and ``athome_seed`` sweep come from athome's pytest plugin.
"""

from __future__ import annotations

import datetime as dt

import pytest
from greeter.task import TASK, time_of_day

from athome import ParamsError
from athome.testing import derive, heard, load, never_speaks, run_trial, said, step

TASK_NAME = "greet_visitor"


@pytest.mark.athome_seeds("1-3")
def test_welcomes_then_tells_the_time(athome_trial, athome_seed) -> None:  # type: ignore[no-untyped-def]
    trial = athome_trial(TASK_NAME)
    trial.assert_succeeded()
    trial.assert_score(200)
    hello, welcome, time = trial.assert_in_order(
        heard("hello"), said("welcome"), said("the time is")
    )
    assert welcome.t - hello.t < 5.0, "the robot answers the visitor at once"
    trial.assert_said("my name is athome", within_s=3.0, after=heard("hello"))
    # the scenario's clock_at_start is 18:30 and the visitor arrives a few seconds later
    assert any(ln.text.startswith("The time is 18:30") for ln in trial.said), trial.said
    trial.assert_never_entered("living_room")
    trial.assert_no_collision()
    assert trial.params["clock_at_start"] == "18:30:00"


def test_parameters_come_from_the_caller_over_the_scenario(athome_trial) -> None:  # type: ignore[no-untyped-def]
    trial = athome_trial(TASK_NAME, params={"clock_at_start": "09:15", "robot_name": "Robbie"})
    trial.assert_said("the time is 09 15")
    trial.assert_said("my name is robbie")
    assert "--param clock_at_start=09:15" in trial.rerun_command


def test_waiting_elsewhere_is_a_parameter_too(athome_trial) -> None:  # type: ignore[no-untyped-def]
    trial = athome_trial(TASK_NAME, params={"wait_at": "living_room"})
    trial.assert_reached("living_room", tolerance_m=0.3)
    trial.assert_in_order(step("Go to the door"), step("Wait for a visitor"))


def test_bad_parameters_are_refused_before_the_trial() -> None:
    with pytest.raises(ParamsError, match="parameter clock_at_start"):
        run_trial(TASK_NAME, params={"clock_at_start": "25:00"})
    with pytest.raises(ParamsError, match="parameter favourite_colour: unknown parameter"):
        run_trial(TASK, params={"favourite_colour": "red"})


def test_a_visitor_who_never_speaks_is_not_greeted(athome_trial) -> None:  # type: ignore[no-untyped-def]
    mute = never_speaks(load(TASK.default_scenario), "visitor")
    trial = athome_trial(TASK, mute, params={"patience_s": 20})
    trial.assert_outcome("FAILURE")
    assert "timed out after 20 s" in trial.reason
    trial.assert_said("is someone at the door")
    trial.assert_never_said("welcome")
    trial.assert_score(0)


def test_a_perfect_recogniser_hears_the_first_hello(athome_trial) -> None:  # type: ignore[no-untyped-def]
    clear = derive(load(TASK.default_scenario), {"speech": {"error_rate": 0.0}})
    trial = athome_trial(TASK, clear)
    assert [ln.text for ln in trial.heard] == ["Hello? Is anybody home?"]


def test_time_of_day_wraps_at_midnight() -> None:
    assert time_of_day(dt.time(23, 59), 90.0) == dt.time(0, 0, 30)
    assert time_of_day(dt.time(18, 30), 0.0) == dt.time(18, 30)
