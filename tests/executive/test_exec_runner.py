"""The runner: outcomes, the time limit, the no-progress rule, clean stop, the trace."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import py_trees
import pytest
from py_trees.common import Status

from executive.events import SAID, SCORE, STEP, Event
from executive.idioms import retry, sequence
from executive.runner import Outcome, Progress, RunConfig, Runner, failure_reason
from executive.task import TaskContext
from executive.trace import TRACE_FILE, TraceExists
from tests.executive.fakes import (
    AwardItem,
    Boom,
    Drive,
    FailNow,
    FakeReferee,
    FakeRobot,
    FakeSession,
    Idle,
    SucceedAfter,
    WaitForPerson,
    sheet,
    task,
)
from world_model.geometry import Pose2D


def records(record_dir: Path) -> list[dict[str, Any]]:
    return [json.loads(x) for x in (record_dir / TRACE_FILE).read_text().splitlines()]


class Trial:
    """A fake robot and session, a tree built by the test, and the runner."""

    def __init__(
        self,
        build,  # type: ignore[no-untyped-def]
        *,
        time_limit_s: float = 100.0,
        parts: tuple[str, ...] = ("base", "speech_out", "speech_in", "signals"),
        nav_time_s: float = 2.0,
        referee: bool = True,
        **config: Any,
    ) -> None:
        self.robot = FakeRobot(parts=parts, nav_time_s=nav_time_s)
        self.referee = FakeReferee(sheet(time_limit_s), self.robot.clock) if referee else None
        self.session = FakeSession(self.robot, self.referee)
        self.nodes: dict[str, py_trees.behaviour.Behaviour] = {}

        def build_tree(ctx: TaskContext) -> py_trees.behaviour.Behaviour:
            root = build(ctx, self)
            self.nodes = {n.name: n for n in root.iterate()}
            return root

        self.progress: list[Progress] = []
        self.runner = Runner(
            task(build_tree, time_limit_s), self.session, rules="2026", seed=4, scenario="s",
            config=RunConfig(**config), on_tick=self.progress.append,
        )  # fmt: skip

    def run(self):  # type: ignore[no-untyped-def]
        return self.runner.run()


def test_success_with_score_from_the_referee(tmp_path: Path) -> None:
    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return sequence("Go", Drive(ctx, Pose2D(2.0, 0.0)), AwardItem(ctx, trial.referee, "arrive"))

    trial = Trial(build, record_dir=tmp_path)
    result = trial.run()
    assert result.outcome is Outcome.SUCCESS and result.reason == ""
    assert result.summary.score == 100 and result.summary.max_score == 100
    assert 2.0 <= result.sim_time_s <= 2.2
    assert result.ticks == round(result.sim_time_s * 10) + 1
    assert trial.referee.finished == [(trial.robot.clock.now_s(), "SUCCESS")]
    assert trial.robot.base.stops == 1  # type: ignore[union-attr]
    assert result.trace_path == tmp_path / TRACE_FILE
    js = result.as_json()
    for key in ("task", "rules", "seed", "outcome", "score", "max_score", "items", "sim_time_s",
                "wall_time_s", "reason", "ticks"):  # fmt: skip
        assert key in js
    assert js["outcome"] == "SUCCESS" and js["score"] == 100 and js["seed"] == 4
    json.dumps(js)


def test_time_limit_gives_timeout_at_the_limit() -> None:
    trial = Trial(lambda ctx, t: Drive(ctx, Pose2D(50.0, 0.0), timeout_s=1e3),
                  time_limit_s=12.0, nav_time_s=100.0)  # fmt: skip
    result = trial.run()
    assert result.outcome is Outcome.TIMEOUT
    assert "time limit of 12 s" in result.reason
    assert 12.0 <= result.sim_time_s <= 12.1 + 1e-9
    assert trial.referee.finished[0][1] == "TIMEOUT"


def test_config_time_limit_overrides_the_sheet() -> None:
    trial = Trial(lambda ctx, t: Drive(ctx, Pose2D(50.0, 0.0), timeout_s=1e3),
                  nav_time_s=100.0, time_limit_s=5.0, tick_hz=4.0)  # fmt: skip
    trial.runner.config = RunConfig(time_limit_s=3.0, tick_hz=4.0)
    result = trial.run()
    assert result.outcome is Outcome.TIMEOUT and 3.0 <= result.sim_time_s <= 3.25 + 1e-9
    assert result.ticks == 12  # 4 Hz from t=0 to just before 3 s


def test_no_progress_fires_at_30_s() -> None:
    trial = Trial(lambda ctx, t: Idle(ctx, "Think"))
    result = trial.run()
    assert result.outcome is Outcome.FAILURE
    assert result.reason == "no progress for 30 s"
    assert 30.0 <= result.sim_time_s <= 30.1 + 1e-9
    think = trial.nodes["Think"]
    assert think.terminated[-1] is Status.INVALID and think.preempts == 1  # type: ignore[attr-defined]


def test_no_progress_does_not_count_waiting_for_people() -> None:
    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return sequence("S", WaitForPerson(ctx, until_s=50.0), Idle(ctx, "Then think"))

    trial = Trial(build)
    result = trial.run()
    # waiting until 50 s is progress; then 30 s of thinking is not
    assert result.outcome is Outcome.FAILURE and result.reason == "no progress for 30 s"
    assert 80.0 <= result.sim_time_s <= 80.1 + 1e-9
    assert trial.nodes["Wait for person"].terminated[0] is Status.SUCCESS  # type: ignore[attr-defined]


def test_moving_is_progress() -> None:
    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return Drive(ctx, Pose2D(10.0, 0.0), timeout_s=1e3)

    trial = Trial(build, nav_time_s=70.0)  # a slow drive of 70 s, moving all the time
    result = trial.run()
    assert result.outcome is Outcome.SUCCESS and result.sim_time_s >= 70.0


def test_stop_terminates_every_running_skill_and_stops_the_base() -> None:
    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return py_trees.composites.Parallel(
            "Both",
            policy=py_trees.common.ParallelPolicy.SuccessOnAll(),
            children=[Idle(ctx, "Watch"), Drive(ctx, Pose2D(9.0, 0.0), timeout_s=1e3)],
        )

    trial = Trial(build, time_limit_s=5.0, nav_time_s=60.0)
    result = trial.run()
    assert result.outcome is Outcome.TIMEOUT
    assert trial.nodes["Watch"].preempts == 1  # type: ignore[attr-defined]
    assert trial.nodes["Drive"].preempts == 1  # type: ignore[attr-defined]
    assert all(n.status is Status.INVALID for n in trial.nodes.values())
    base = trial.robot.base
    assert base is not None and base.cancels == 1 and base.stops == 1
    assert base.handles[0].message == "cancelled"


def test_failure_reason_is_the_deepest_failed_skill(tmp_path: Path) -> None:
    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return sequence("Task", SucceedAfter(ctx, 0.3), retry(FailNow(ctx, "gripper jammed"), 2))

    trial = Trial(build, record_dir=tmp_path)
    result = trial.run()
    assert result.outcome is Outcome.FAILURE and result.reason == "gripper jammed"
    assert trial.nodes["Fail"].starts == 2  # type: ignore[attr-defined]
    end = records(tmp_path)[-1]
    assert end["k"] == "end" and end["outcome"] == "FAILURE" and end["reason"] == "gripper jammed"


def test_failure_reason_falls_back_to_the_node_name() -> None:
    class Quiet(py_trees.behaviour.Behaviour):
        def update(self) -> Status:
            return Status.FAILURE

    root = sequence("Root", Quiet("Plain failure"))
    root.tick_once()
    assert failure_reason(root) == "Plain failure failed"


@pytest.mark.parametrize("exc", [ZeroDivisionError, KeyboardInterrupt])
def test_exception_in_a_skill_still_cleans_up(tmp_path: Path, exc: type[BaseException]) -> None:
    class Raise(Idle):
        def step(self) -> None:
            if self.elapsed_s >= 1.0:
                raise exc("boom in a skill")

    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return py_trees.composites.Parallel(
            "Both",
            policy=py_trees.common.ParallelPolicy.SuccessOnAll(),
            children=[Drive(ctx, Pose2D(9.0, 0.0), timeout_s=1e3), Raise(ctx, "Raiser")],
        )

    trial = Trial(build, record_dir=tmp_path, nav_time_s=60.0)
    with pytest.raises(exc, match="boom in a skill"):
        trial.run()
    base = trial.robot.base
    assert base is not None and base.cancels == 1 and base.stops == 1
    assert trial.nodes["Drive"].preempts == 1  # type: ignore[attr-defined]
    assert trial.referee.finished[0][1] == "FAILURE"
    end = records(tmp_path)[-1]
    assert end["k"] == "end" and end["outcome"] == "FAILURE"
    assert end["reason"] == f"aborted: {exc.__name__}: boom in a skill"
    assert trial.runner.result is not None and trial.runner.result.outcome is Outcome.FAILURE


def test_boom_before_any_progress() -> None:
    trial = Trial(lambda ctx, t: Boom(ctx, "Boom"), referee=False)
    with pytest.raises(ZeroDivisionError):
        trial.run()
    assert trial.robot.base.stops == 1  # type: ignore[union-attr]
    assert trial.runner.result is not None and trial.runner.result.summary.score == 0


def test_missing_capability_fails_the_trial_at_setup(tmp_path: Path) -> None:
    trial = Trial(
        lambda ctx, t: Drive(ctx, Pose2D(1.0, 0.0)), parts=("speech_out",), record_dir=tmp_path
    )
    result = trial.run()
    assert result.outcome is Outcome.FAILURE
    assert "lacks: base" in result.reason and result.ticks == 0
    assert trial.referee.finished[0][1] == "FAILURE"
    recs = records(tmp_path)
    assert [r["k"] for r in recs] == ["meta", "arena", "tree", "end"]
    assert "lacks: base" in recs[-1]["reason"]


def test_other_setup_errors_fail_with_the_reason() -> None:
    class BadSetup(Idle):
        def on_setup(self) -> None:
            raise ValueError("no such place 'kitchen'")

    result = Trial(lambda ctx, t: BadSetup(ctx, "Bad")).run()
    assert result.outcome is Outcome.FAILURE
    assert result.reason == "setup failed: no such place 'kitchen'"


def test_without_a_referee_the_score_is_zero() -> None:
    result = Trial(lambda ctx, t: SucceedAfter(ctx, 0.5), referee=False).run()
    assert result.outcome is Outcome.SUCCESS
    assert result.summary.score == 0 and result.summary.max_score == 100
    assert [i.id for i in result.summary.items] == ["arrive", "bump"]


def test_trace_status_records_hold_only_changes(tmp_path: Path) -> None:
    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return sequence("Root", SucceedAfter(ctx, 0.5, "A"), SucceedAfter(ctx, 0.5, "B"))

    trial = Trial(build, record_dir=tmp_path)
    result = trial.run()
    assert result.outcome is Outcome.SUCCESS and result.ticks == 11
    recs = records(tmp_path)
    tree = next(r for r in recs if r["k"] == "tree")
    assert tree["tick"] == 0 and tree["t"] == 0.0
    assert tree["nodes"] == [
        {"id": 0, "name": "Root", "type": "Sequence", "parent": None},
        {"id": 1, "name": "A", "type": "SucceedAfter", "parent": 0},
        {"id": 2, "name": "B", "type": "SucceedAfter", "parent": 0},
    ]
    statuses = [(r["tick"], r["t"], sorted(r["c"])) for r in recs if r["k"] == "status"]
    assert statuses == [
        (1, 0.0, [[0, "R"], [1, "R"]]),
        (6, 0.5, [[1, "S"], [2, "R"]]),
        (11, 1.0, [[0, "S"], [2, "S"]]),
    ]


def test_trace_end_record_and_events(tmp_path: Path) -> None:
    class Talk(Idle):
        def step(self) -> None:
            if self.elapsed_s >= 0.2 and not self.ctx.robot.speech.said:  # type: ignore[attr-defined]
                self.ctx.emit(SAID, {"text": "hello"})
                self.track(self.ctx.robot.speech_out.say("hello"))  # type: ignore[union-attr]

    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return sequence(
            "Root",
            Drive(ctx, Pose2D(1.0, 0.0)),
            AwardItem(ctx, trial.referee, "arrive"),
            AwardItem(ctx, trial.referee, "bump"),
            Talk(ctx, "Talk"),
        )

    trial = Trial(build, record_dir=tmp_path, time_limit_s=4.0)
    result = trial.run()
    assert result.outcome is Outcome.TIMEOUT
    recs = records(tmp_path)
    assert recs[0]["k"] == "meta" and recs[0]["task"] == "fake" and recs[0]["seed"] == 4
    assert recs[0]["time_limit_s"] == 4.0 and recs[0]["tick_hz"] == 10.0
    assert recs[1] == {"k": "arena", "t": 0.0, "name": "fake arena",
                       "bounds_m": [0.0, 0.0, 5.0, 4.0], "walls": [[0, 0, 5, 0]]}  # fmt: skip
    events = [r for r in recs if r["k"] == "event"]
    kinds = {r["e"] for r in events}
    assert {"said", "score", "step", "robot_pose"} <= kinds
    said = [r for r in events if r["e"] == SAID]
    assert said == [{"k": "event", "t": 2.2, "e": "said", "d": {"text": "hello"}}]
    assert [r["d"]["item"] for r in events if r["e"] == SCORE] == ["arrive", "bump"]
    steps = [r["d"]["step"] for r in events if r["e"] == STEP]
    assert steps == ["Drive", "Talk"]
    poses = [r for r in events if r["e"] == "robot_pose"]
    assert [p["t"] for p in poses[:3]] == [0.0, 0.5, 1.0]  # 2 Hz
    assert poses[2]["d"] == {"x_m": 0.5, "y_m": 0.0, "theta_rad": 0.0}
    end = recs[-1]
    assert end["k"] == "end" and end["outcome"] == "TIMEOUT"
    assert end["score"] == 80 and end["max_score"] == 100
    assert {i["id"]: i["points"] for i in end["items"]} == {"arrive": 100, "bump": -20}
    assert end["ticks"] == result.ticks and end["sim_time_s"] == pytest.approx(4.0, abs=0.11)
    # the runner stopped the running nodes: the last status record marks them invalid
    last_status = [r for r in recs if r["k"] == "status"][-1]
    assert sorted(last_status["c"]) == [[0, "I"], [4, "I"]]
    assert all(r["k"] != "status" or r["c"] for r in recs)


def test_refuses_to_overwrite_a_trace(tmp_path: Path) -> None:
    Trial(lambda ctx, t: SucceedAfter(ctx, 0.1), record_dir=tmp_path).run()
    before = (tmp_path / TRACE_FILE).read_text()
    trial = Trial(lambda ctx, t: SucceedAfter(ctx, 0.1), record_dir=tmp_path)
    with pytest.raises(TraceExists, match="a trace already exists"):
        trial.run()
    assert (tmp_path / TRACE_FILE).read_text() == before
    assert trial.robot.base.stops == 0  # type: ignore[union-attr]  # nothing was started
    again = Trial(lambda ctx, t: SucceedAfter(ctx, 0.1), record_dir=tmp_path, overwrite=True)
    assert again.run().outcome is Outcome.SUCCESS


def test_progress_callback_at_most_5_hz() -> None:
    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return sequence("Root", Drive(ctx, Pose2D(1.0, 0.0), name="First"),
                        Drive(ctx, Pose2D(2.0, 0.0), name="Second"))  # fmt: skip

    trial = Trial(build, tick_hz=50.0)
    result = trial.run()
    assert result.outcome is Outcome.SUCCESS
    p = trial.progress
    assert 19 <= len(p) <= 21  # 4 s of simulated time
    assert all(b.t_s - a.t_s >= 0.2 - 1e-9 for a, b in zip(p, p[1:], strict=False))
    assert p[0].step == "First" and p[-1].step == "Second"
    assert p[-1].max_score == 100 and p[0].tick == 1


def test_task_emitted_steps_show_in_progress() -> None:
    class Announce(Idle):
        def start(self) -> None:
            self.ctx.emit(STEP, {"step": "Phase 1: greet"})

        def step(self) -> None:
            return None

    def build(ctx: TaskContext, trial: Trial) -> py_trees.behaviour.Behaviour:
        return sequence("Root", Announce(ctx, "Announce"))

    trial = Trial(build, time_limit_s=1.0)
    trial.run()
    assert trial.progress[0].step == "Announce"  # the runner's step follows the tree's tip
    assert {p.step for p in trial.progress} <= {"Announce", "Phase 1: greet"}


def test_one_runner_runs_one_trial() -> None:
    trial = Trial(lambda ctx, t: SucceedAfter(ctx, 0.1))
    trial.run()
    with pytest.raises(RuntimeError, match="one trial"):
        trial.run()


def test_rules_and_config_are_checked() -> None:
    with pytest.raises(ValueError, match="supports rules 2026, not '1999'"):
        Runner(task(lambda ctx: Idle(ctx)), FakeSession(FakeRobot()), rules="1999", seed=0,
               scenario="s")  # fmt: skip
    for bad in (0.0, 1e-9, 0.99, 1000.5, math.inf, math.nan):
        with pytest.raises(ValueError, match=r"tick_hz must be between 1 and 1000 Hz, got"):
            RunConfig(tick_hz=bad)
    assert RunConfig(tick_hz=1.0).tick_hz == 1.0 and RunConfig(tick_hz=1000.0).tick_hz == 1000
    with pytest.raises(ValueError, match="time_limit_s must be > 0 or None"):
        RunConfig(time_limit_s=-1.0)


def test_events_reach_the_session_sink() -> None:
    trial = Trial(lambda ctx, t: SucceedAfter(ctx, 0.1))
    trial.run()
    (sink,) = trial.session.sinks
    sink.emit(Event(SAID, 0.0, {"text": "x"}))  # the fan-out stays usable after the trial
    assert trial.runner.steps.step == "Succeed later"


def test_a_robot_without_a_base(tmp_path: Path) -> None:
    trial = Trial(lambda ctx, t: SucceedAfter(ctx, 1.0), parts=("speech_out",),
                  record_dir=tmp_path)  # fmt: skip
    result = trial.run()
    assert result.outcome is Outcome.SUCCESS
    assert not [r for r in records(tmp_path) if r.get("e") == "robot_pose"]


def test_world_model_changes_are_recorded_as_perception_events(tmp_path: Path) -> None:
    from world_model.people import PersonObservation

    class SeePerson(Idle):
        def step(self):  # type: ignore[no-untyped-def]
            if self.elapsed_s >= 0.3 and not len(self.ctx.world.people):
                obs = PersonObservation(pose=Pose2D(1.0, 2.0, 0.0), source="camera")
                track = self.ctx.world.people.add(obs, self.ctx.now_s())
                self.ctx.world.people.identify(track.id, name="Sophie", t_s=self.ctx.now_s())
            return None

    Trial(lambda ctx, t: SeePerson(ctx, "See"), record_dir=tmp_path, time_limit_s=1.0).run()
    perception = [r for r in records(tmp_path) if r["k"] == "event" and r["e"] == "perception"]
    assert [r["d"]["what"] for r in perception] == ["person_added", "person_identified"]
    assert perception[1]["d"]["track_id"] == perception[0]["d"]["track_id"]
    assert "name" in perception[1]["d"]["fields"]
