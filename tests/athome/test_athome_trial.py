"""The public testing API (athome.testing): queries, assertions and their failure messages."""

from __future__ import annotations

from pathlib import Path

import pytest

import athome
import athome.testing as at
from athome.testing import (
    ScenarioError,
    Trial,
    TrialAssertionError,
    derive,
    event,
    heard,
    load,
    reached,
    run_trial,
    said,
    status,
)


@pytest.fixture(scope="module")
def trial(tmp_path_factory: pytest.TempPathFactory) -> Trial:
    return run_trial("inspection", seed=2, record=tmp_path_factory.mktemp("insp"))


def test_every_public_name_resolves() -> None:
    for module in (athome, at):
        for name in module.__all__:
            assert getattr(module, name) is not None, name
    assert athome.Say.__module__ == "skills.speech"


def test_queries(trial: Trial) -> None:
    assert trial.outcome == "SUCCESS" and trial.reason == ""
    assert trial.task == "inspection" and trial.seed == 2 and trial.rules == "2026"
    assert trial.items == {
        "enter_arena": 1, "stop_at_inspection_point": 1, "leave_arena": 1, "collision": 0
    }  # fmt: skip
    assert sum(trial.points.values()) == trial.score == 300
    assert any("my name is" in ln.text.lower() for ln in trial.said)
    assert all(ln.text for ln in trial.heard)
    names = [s.node for s in trial.status_changes]
    assert "Introduce myself" in names and trial.node_names[0] == "Robot Inspection"
    assert [s.status for s in trial.statuses_of("Introduce myself")] == ["R", "S"]
    assert trial.room_at(0.0) == "outside"
    assert trial.room_at(trial.assert_reached("inspection_point", tolerance_m=0.3)) == "hallway"
    t = trial.path.t
    assert len(t) > 10 and (t[1:] >= t[:-1]).all()
    dense = trial.dense_path(0.05)
    steps = ((dense[1:, 1:] - dense[:-1, 1:]) ** 2).sum(axis=1) ** 0.5
    assert steps.max() <= 0.0501


def test_failure_names_the_seed_and_the_rerun_command(trial: Trial) -> None:
    with pytest.raises(TrialAssertionError) as err:
        trial.assert_said("i am a toaster")
    msg = str(err.value)
    assert msg.startswith("inspection seed 2: expected the robot to say 'i am a toaster'")
    assert "athome run inspection --scenario apartment_inspection --seed 2" in msg
    assert "--record runs/inspection-seed2" in msg
    assert str(trial.trace.path) in msg


def test_in_order_reports_which_step_broke(trial: Trial) -> None:
    with pytest.raises(TrialAssertionError, match=r"step 2 of 2\); it happened only before"):
        trial.assert_in_order(heard("continue"), said("my name is"))
    with pytest.raises(TrialAssertionError, match="it never happened"):
        trial.assert_in_order(event("door", door="exit", open=False))
    found = trial.assert_in_order(said("my name is"), said("leaving"))
    assert found[0].t < found[1].t


def test_said_uses_the_robots_matcher(trial: Trial) -> None:
    trial.assert_said("MY NAME, is")  # case and punctuation ignored
    with pytest.raises(TrialAssertionError):
        trial.assert_said("my nam")  # whole words only
    with pytest.raises(TrialAssertionError, match="within 5 s of the start"):
        trial.assert_said("leaving", within_s=5.0)
    t = trial.assert_said("leaving", within_s=2.0, after=heard("continue"))
    with pytest.raises(TrialAssertionError, match="after the robot hears 'continue' \\("):
        trial.assert_said("my name is", after=heard("continue"))
    assert t >= trial.assert_heard("continue")
    trial.assert_never_said("goodbye")


@pytest.mark.parametrize("phrase", ["", "  ", "?!"])
def test_never_said_a_phrase_without_words_is_an_error(trial: Trial, phrase: str) -> None:
    """An empty phrase matches nothing, so ``assert_never_said("")`` passed whatever the
    robot said: a check that could not fail."""
    with pytest.raises(ValueError, match="has no words"):
        trial.assert_never_said(phrase)


def test_place_assertions_fail_with_numbers(trial: Trial) -> None:
    with pytest.raises(TrialAssertionError, match="within 2 s; it got there at"):
        trial.assert_reached("inspection_point", within_s=2.0)
    with pytest.raises(TrialAssertionError, match=r"entered room 'hallway' at \d"):
        trial.assert_never_entered("hallway")
    with pytest.raises(KeyError, match="no room 'garage'"):
        trial.assert_never_entered("garage")
    with pytest.raises(TrialAssertionError, match="closest was"):
        trial.assert_reached("kitchen", tolerance_m=0.3)


def test_reached_places_and_rooms_in_order(trial: Trial) -> None:
    found = trial.assert_in_order(
        reached("outside"),
        reached("inspection_point", 0.3),
        said("my name is"),
        reached("exit", 0.4),
    )
    assert found[0].t == 0.0 and found[1].t < found[2].t < found[3].t
    assert trial.assert_reached("outside") == 0.0  # a room (the robot starts outside)
    with pytest.raises(TrialAssertionError, match="reaches 'kitchen'.*it never happened"):
        trial.assert_in_order(reached("kitchen"))  # a location (it is a room too)
    with pytest.raises(KeyError, match="no location or room 'garage'"):
        trial.assert_reached("garage")


def test_status_expectations_take_words_or_codes(trial: Trial) -> None:
    a = trial.assert_in_order(status("Introduce myself", "SUCCESS"))
    b = trial.assert_in_order(status("Introduce myself", "S"))
    assert a == b
    with pytest.raises(ValueError, match="status must be one of"):
        status("Introduce myself", "DONE")


def test_a_recorded_trial_reads_back(trial: Trial) -> None:
    again = Trial.from_record(trial.record_dir)
    assert again.items == trial.items and again.said == trial.said
    assert "--seed 2" in again.rerun_command


def test_overrides_are_validated_like_files() -> None:
    base = load("apartment_inspection")
    quiet = derive(base, {"speech": {"error_rate": 0.0}})
    assert quiet.speech.error_rate == 0.0 and base.speech.error_rate == 0.1
    assert quiet.arena == base.arena
    typed = derive(base, {"speech": base.speech.model_copy(update={"error_rate": 0.0})})
    assert typed.speech == quiet.speech
    with pytest.raises(ScenarioError, match=r"speech\.error_rate: .*less than or equal to 1"):
        derive(base, {"speech": {"error_rate": 2}})
    with pytest.raises(ScenarioError, match=r"robot\.wheels: unknown field"):
        derive(base, {"robot": {"wheels": 3}})
    with pytest.raises(ScenarioError, match="no door 'garage'"):
        at.door_stays_closed(base, "garage")
    with pytest.raises(ScenarioError, match="no person 'ghost'"):
        at.never_speaks(base, "ghost")


def test_written_scenarios_load_back_equal(tmp_path: Path) -> None:
    for name in ("apartment", "apartment_inspection_door_closed"):
        s = load(name)
        assert load(at.write_scenario(s, tmp_path / f"{name}.yaml")) == s
    closed = at.door_stays_closed(load("apartment_inspection"), "entrance")
    assert not next(d for d in closed.arena.doors if d.name == "entrance").open
    assert all(s.do != "open_door" for p in closed.people for s in p.script)
    assert [p.id for p in at.without_person(load("apartment"), "host").people] == [
        "guest_1", "guest_2",
    ]  # fmt: skip


@pytest.mark.parametrize("held", ["report.md", "trace.jsonl", "topview.png"])
def test_a_record_dir_holding_a_run_is_refused_untouched(tmp_path: Path, held: str) -> None:
    """As ``athome run --record``: run_trial recorded a new trace beside an old report.md."""
    (tmp_path / held).write_text("an earlier run\n")
    with pytest.raises(ValueError, match=f"already holds {held} of a recorded run"):
        run_trial("inspection", seed=1, record=tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == [held]
    assert (tmp_path / held).read_text() == "an earlier run\n"


def test_a_temporary_record_dir_goes_with_its_trial() -> None:
    import gc

    trial = at.run_trial("inspection", seed=3)
    record = trial.record_dir
    assert (record / "trace.jsonl").is_file() and trial.outcome is not None
    del trial
    gc.collect()
    assert not record.exists(), f"{record} was left behind"


def test_a_given_record_dir_is_kept(tmp_path: Path) -> None:
    import gc

    trial = at.run_trial("inspection", seed=3, record=tmp_path / "kept")
    del trial
    gc.collect()
    assert (tmp_path / "kept" / "trace.jsonl").is_file()
