"""Run-time task parameters: parsing --param, validating against the task's model, the
scenario's trial.params under command-line values, the trace's meta."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from pydantic import Field

from executive.cli import main
from executive.params import ParamsError, TaskParams, parse_param_args, validate_params
from executive.runner import RunConfig, Runner
from executive.task import TaskContext
from tests.executive.fakes import FakeRobot, FakeSession, SucceedAfter, task


class Greeting(TaskParams):
    robot_name: str = "Athome"
    drinks: tuple[str, ...] = ()
    patience_s: float = Field(default=10.0, gt=0)


class NeedsGuest(TaskParams):
    guest: str


def _task(model: type[TaskParams] | None = Greeting):  # type: ignore[no-untyped-def]
    seen: list[TaskParams] = []

    def build(ctx: TaskContext) -> SucceedAfter:
        seen.append(ctx.params_of(model) if model is not None else ctx.params)  # type: ignore[arg-type]
        return SucceedAfter(ctx, 1)

    return replace(task(build), params=model), seen


def test_param_args_are_text_or_flow_yaml() -> None:
    assert parse_param_args(["robot_name=Tiago", "drinks=[cola, water]", "x= a=b "]) == {
        "robot_name": "Tiago", "drinks": ["cola", "water"], "x": " a=b ",
    }  # fmt: skip
    with pytest.raises(ParamsError, match="expected NAME=VALUE"):
        parse_param_args(["robot_name"])
    with pytest.raises(ParamsError, match="drinks: not a valid list"):
        parse_param_args(["drinks=[cola"])


def test_validation_names_the_parameter() -> None:
    t, _ = _task()
    got = validate_params(t, {"robot_name": "A", "patience_s": "3"}, {"robot_name": "B"})
    assert got == Greeting(robot_name="B", patience_s=3.0)
    with pytest.raises(ParamsError, match=r"parameter patience_s: .*greater than 0, got '-1'"):
        validate_params(t, {"patience_s": "-1"})
    with pytest.raises(ParamsError, match=r"parameter colour: unknown parameter \(known: robot"):
        validate_params(t, {"colour": "red"})
    need, _ = _task(NeedsGuest)
    with pytest.raises(ParamsError, match="parameter guest: missing required parameter"):
        validate_params(need, None, {})
    plain, _ = _task(None)
    assert validate_params(plain, {}, None) is None
    with pytest.raises(ParamsError, match="takes no parameters, got a, b"):
        validate_params(plain, {"b": 1}, {"a": 2})


def test_offline_context_uses_the_defaults() -> None:
    ctx = TaskContext("t", "2026")
    assert ctx.params_of(Greeting) == Greeting()
    with pytest.raises(ParamsError, match="needs parameters"):
        ctx.params_of(NeedsGuest)
    with pytest.raises(TypeError, match="parameters are Greeting, not NeedsGuest"):
        TaskContext("t", "2026", Greeting()).params_of(NeedsGuest)


class _ScenarioSession(FakeSession):
    def task_params(self) -> dict[str, object]:
        return {"robot_name": "FromScenario", "drinks": ["milk"]}


def test_runner_merges_scenario_and_caller_params_into_the_trace(tmp_path: Path) -> None:
    t, seen = _task()
    session = _ScenarioSession(FakeRobot())
    r = Runner(
        t, session, rules="2026", seed=0, scenario="s", params={"drinks": ["tea", "cola"]},
        config=RunConfig(record_dir=tmp_path),
    )  # fmt: skip
    r.run()
    assert seen == [Greeting(robot_name="FromScenario", drinks=("tea", "cola"))]
    meta = json.loads((tmp_path / "trace.jsonl").read_text().splitlines()[0])
    assert meta["params"] == {"robot_name": "FromScenario", "drinks": ["tea", "cola"],
                              "patience_s": 10.0}  # fmt: skip
    with pytest.raises(
        ParamsError, match=r"parameter patience_s: .*; from the caller's params \(--param\)$"
    ):
        Runner(t, session, rules="2026", seed=0, scenario="s", params={"patience_s": 0})


class _BadScenarioSession(FakeSession):
    def task_params(self) -> dict[str, object]:
        return {"robot_name": "FromScenario", "patience_s": -3}


def test_a_bad_scenario_param_names_the_scenario() -> None:
    t, _ = _task()
    with pytest.raises(ParamsError) as caught:
        Runner(t, _BadScenarioSession(FakeRobot()), rules="2026", seed=0, scenario="house.yaml")
    assert str(caught.value).startswith(f"task {t.name!r}: parameter patience_s: ")
    assert str(caught.value).endswith("; from scenario house.yaml's trial.params")
    # the caller's value wins, and then it is the caller's value that is blamed
    with pytest.raises(ParamsError, match=r"; from the caller's params \(--param\)$"):
        Runner(
            t, _BadScenarioSession(FakeRobot()), rules="2026", seed=0, scenario="house.yaml",
            params={"patience_s": -1},
        )  # fmt: skip


def test_cli_param_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "inspection", "--quiet", "--param", "colour=red"]) == 2
    err = capsys.readouterr().err
    assert err.strip() == (
        "athome: error: task 'inspection': parameter colour: unknown parameter (known: robot_name)"
        "; from the caller's params (--param)"
    )
    assert main(["run", "inspection", "--quiet", "--param", "oops"]) == 2
    assert "expected NAME=VALUE" in capsys.readouterr().err


def test_tree_of_a_task_with_required_params_exits_2(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    need, _ = _task(NeedsGuest)
    monkeypatch.setattr("executive.cli.load_task", lambda name: need)
    assert main(["tree", "fake"]) == 2
    assert "needs parameters (NeedsGuest)" in capsys.readouterr().err
