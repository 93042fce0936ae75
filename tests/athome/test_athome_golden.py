"""Golden traces and ``athome diff-trace``: the first divergence, in words."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest

from athome.testing import Trial, TrialAssertionError, run_trial
from athome.testing.golden import first_divergence, save_golden
from executive.cli import main


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Trial:
    return run_trial("inspection", seed=3, record=tmp_path_factory.mktemp("golden"))


def _edited(trial: Trial, out: Path, edit: Callable[[dict], dict | None]) -> Path:
    """A copy of the trial's trace with each record passed through ``edit`` (None drops it)."""
    lines = []
    for raw in trial.trace.path.read_text().splitlines():
        rec = edit(json.loads(raw))
        if rec is not None:
            lines.append(json.dumps(rec))
    out.write_text("\n".join(lines) + "\n")
    return out


def test_a_trace_matches_itself_apart_from_wall_clock_fields(
    recorded: Trial, tmp_path: Path
) -> None:
    def wall(rec: dict) -> dict:
        if rec["k"] == "meta":
            rec.update(started_at="1999-01-01T00:00:00+00:00", scenario="/elsewhere/x.yaml")
        if rec["k"] == "end":
            rec["wall_time_s"] = 123.0
        return rec

    assert first_divergence(recorded.trace, _edited(recorded, tmp_path / "t.jsonl", wall)) is None


def test_a_changed_sentence_is_named(recorded: Trial, tmp_path: Path) -> None:
    def reword(rec: dict) -> dict:
        if rec.get("e") == "said" and "name is" in rec["d"]["text"]:
            rec["d"]["text"] = "Hi, I am a robot."
        return rec

    div = first_divergence(recorded.trace, _edited(recorded, tmp_path / "t.jsonl", reword))
    assert div is not None
    text = str(div)
    assert text.startswith("first divergence at t=")
    assert "A: event: said “Hello, my name is Athome." in text
    assert "B: event: said “Hi, I am a robot.”" in text


def test_poses_within_tolerance_pass_and_beyond_fail(recorded: Trial, tmp_path: Path) -> None:
    def shift(dx: float) -> Callable[[dict], dict]:
        def edit(rec: dict) -> dict:
            if rec.get("e") == "truth" and rec["t"] > 10:
                rec["d"]["robot"][0] += dx
            return rec

        return edit

    assert first_divergence(recorded.trace, _edited(recorded, tmp_path / "a", shift(0.03))) is None
    div = first_divergence(recorded.trace, _edited(recorded, tmp_path / "b", shift(0.2)))
    assert div is not None and div.where.startswith("robot pose (0.200 m apart")


def test_a_missing_status_change_and_a_late_one(recorded: Trial, tmp_path: Path) -> None:
    def drop_failure_or_success(rec: dict) -> dict | None:
        if rec["k"] == "status" and rec["t"] > 5:
            rec["c"] = [c for c in rec["c"] if c[1] != "S"]
            return rec if rec["c"] else None
        return rec

    div = first_divergence(
        recorded.trace, _edited(recorded, tmp_path / "a", drop_failure_or_success)
    )
    assert div is not None and "-> SUCCESS" in div.a

    def late(rec: dict) -> dict:
        if rec["k"] in ("status", "event") and rec["t"] > 20:
            rec["t"] += 2.0
        return rec

    div = first_divergence(recorded.trace, _edited(recorded, tmp_path / "b", late))
    assert div is not None and "happens at another time" in div.where
    assert first_divergence(recorded.trace, tmp_path / "b", time_tol_s=None) is None


def test_assert_same_decisions_and_its_update_mode(recorded: Trial, tmp_path: Path) -> None:
    golden = tmp_path / "golden" / "inspection_seed3.jsonl"
    with pytest.raises(TrialAssertionError, match="no golden trace .*--athome-update-golden"):
        recorded.assert_same_decisions(golden)
    recorded.assert_same_decisions(golden, update=True)
    recorded.assert_same_decisions(golden)
    other = run_trial("inspection", seed=4, record=tmp_path / "seed4")
    with pytest.raises(TrialAssertionError, match=r"meta field 'seed'(.|\n)*athome diff-trace"):
        other.assert_same_decisions(golden)


def test_diff_trace_command(
    recorded: Trial, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    same = save_golden(recorded.record_dir, tmp_path / "same.jsonl")
    assert main(["diff-trace", str(recorded.record_dir), str(same)]) == 0
    assert "same decisions:" in capsys.readouterr().out

    def reseed(rec: dict) -> dict:
        if rec["k"] == "meta":
            rec["seed"] = 9
        if rec.get("e") == "score" and rec["d"]["item"] == "leave_arena":
            rec["d"]["points"] = 0
        return rec

    changed = _edited(recorded, tmp_path / "changed.jsonl", reseed)
    assert main(["diff-trace", str(recorded.record_dir), str(changed)]) == 1
    out = capsys.readouterr().out
    assert "note: meta field 'seed' differs: A 3, B 9" in out
    assert "A: event: score +100 leave_arena" in out and "B: event: score +0 leave_arena" in out
    assert "score field points: A 100, B 0:" in out
    assert main(["diff-trace", str(tmp_path / "nope"), str(same)]) == 2
    assert "cannot read trace" in capsys.readouterr().err
    assert main(["diff-trace", str(same), str(same), "--pose-tol-m", "-1"]) == 2


def test_no_collision_fails_naming_the_first(recorded: Trial, tmp_path: Path) -> None:
    recorded.assert_no_collision()

    def bump(rec: dict) -> dict:
        if rec.get("e") == "said":
            rec = {"k": "event", "t": rec["t"], "e": "collision",
                   "d": {"with": "wall", "x_m": 1.2, "y_m": 0.4}}  # fmt: skip
        return rec

    (tmp_path / "run").mkdir()
    hit = Trial.from_record(_edited(recorded, tmp_path / "run" / "trace.jsonl", bump))
    with pytest.raises(TrialAssertionError, match=r"2 collision\(s\), the first with wall at 9"):
        hit.assert_no_collision()


def test_diagnostic_events_are_skipped_unless_asked_for(recorded: Trial, tmp_path: Path) -> None:
    def replan(rec: dict) -> dict:
        if rec.get("e") == "nav_plan":
            rec["d"]["cost_m"] += 1.0
        return rec

    changed = _edited(recorded, tmp_path / "t.jsonl", replan)
    assert recorded.trace.events_of("nav_plan"), "the trial plans its paths"
    assert first_divergence(recorded.trace, changed) is None
    div = first_divergence(recorded.trace, changed, ignore_events=())
    assert div is not None and "nav_plan field cost_m" in div.where
