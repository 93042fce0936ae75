"""A scenario's ``trial: {rules, time_limit_s}`` is honoured, and its rules are validated."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from executive.adapter import AdapterOptions, ScenarioError, honour_trial
from sim_adapters.sim.adapter import create_session
from sim_adapters.sim.scenario import SCENARIO_DIR
from tasks.inspection import TASK

ROOT = Path(__file__).resolve().parents[2]


def _scenario(tmp_path: Path, trial: str) -> Path:
    path = tmp_path / "trial.yaml"
    base = SCENARIO_DIR / "apartment_inspection.yaml"
    path.write_text(f"extends: {base}\nname: with_trial\ntrial: {trial}\n", encoding="utf-8")
    return path


def _open(path: Path, rules_given: bool = False, rules: str = "2026"):  # type: ignore[no-untyped-def]
    options = AdapterOptions(
        task=TASK.name, rules=rules, score_sheet=TASK.score_sheet(rules), scenario=path,
        default_scenario=TASK.default_scenario, seed=1,
    )  # fmt: skip
    return honour_trial(TASK, create_session, options, create_session(options),
                        rules_given=rules_given)  # fmt: skip


def test_the_scenarios_rules_and_time_limit_are_used(tmp_path: Path) -> None:
    session, rules, limit = _open(_scenario(tmp_path, '{rules: "2025", time_limit_s: 20}'))
    assert (rules, limit) == ("2025", 20.0)
    assert session.referee.sheet.rules == "2025"  # the referee scores by that rulebook


def test_rules_given_on_the_command_line_win(tmp_path: Path) -> None:
    session, rules, limit = _open(_scenario(tmp_path, "{rules: 2025}"), rules_given=True)
    assert (rules, limit) == ("2026", None)
    assert session.referee.sheet.rules == "2026"


def test_no_trial_changes_nothing() -> None:
    session, rules, limit = _open(SCENARIO_DIR / "apartment_inspection.yaml")
    assert (rules, limit) == ("2026", None)


@pytest.mark.parametrize("rules_given", [False, True])
def test_rules_the_task_does_not_have_are_refused(tmp_path: Path, rules_given: bool) -> None:
    path = _scenario(tmp_path, "{rules: '1999'}")
    with pytest.raises(ScenarioError) as info:
        _open(path, rules_given=rules_given)
    assert str(info.value) == (
        f"{path}: trial.rules: task 'inspection' does not support rules '1999' "
        "(supported: 2019, 2023, 2024, 2025, 2026)"
    )


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "executive.cli", "run", "inspection", "--quiet", *args],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip


def test_the_command_line_honours_the_trial(tmp_path: Path) -> None:
    path = _scenario(tmp_path, '{rules: "2025", time_limit_s: 20}')
    out = _run("--scenario", str(path), "--json")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result["rules"] == "2025"
    assert result["outcome"] == "TIMEOUT"  # the trial takes about 47 s
    assert 19.9 <= result["sim_time_s"] <= 21.0
    bad = _run("--scenario", str(_scenario(tmp_path, "{rules: '1999'}")))
    assert bad.returncode == 2
    assert bad.stderr.strip().splitlines() == [
        f"athome: error: {path}: trial.rules: task 'inspection' does not support rules "
        "'1999' (supported: 2019, 2023, 2024, 2025, 2026)"
    ]


def test_run_trial_honours_the_trial_too(tmp_path: Path) -> None:
    from athome.testing import run_trial

    path = _scenario(tmp_path, '{rules: "2025", time_limit_s: 15}')
    trial = run_trial("inspection", path, seed=1, record=tmp_path / "run")
    assert trial.rules == "2025"
    assert trial.trace.meta["time_limit_s"] == 15.0
