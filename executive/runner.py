"""The runner: one trial of a task on an adapter, ticked on the adapter's clock.

:meth:`Runner.run` builds the world model and the tree, sets the tree up, ticks it at
``tick_hz`` until the root finishes, the time limit passes or the no-progress rule fires, and
then stops cleanly in every case: running skills are stopped (their handles cancelled), the
base is stopped, the referee gives the final score and the trace gets its end record.

Per-tick work is kept O(visited nodes): :class:`~executive.ticker.TreeTicker` finds status
changes from the nodes py_trees visited this tick and the previous one, and nothing is
formatted or encoded unless something changed and a trace is being recorded.

The configuration and result types are in :mod:`executive.run_types`, the ticker and
:func:`failure_reason` in :mod:`executive.ticker`; all are re-exported here.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections.abc import Callable, Mapping
from typing import Any

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Duration, Status

from executive.adapter import AdapterSession
from executive.events import PERCEPTION, ROBOT_POSE, STEP, Event, EventSink, FanOut
from executive.params import params_json, validate_params
from executive.port import CapabilityMissing
from executive.progress import ProgressMonitor
from executive.run_types import (
    MAX_TICK_HZ,
    MIN_TICK_HZ,
    Outcome,
    Progress,
    RunConfig,
    TrialResult,
)
from executive.scoring import ScoreSheet, summarise
from executive.skill import SkillBehaviour
from executive.task import TaskContext, TaskDefinition
from executive.ticker import TreeTicker, failure_reason
from executive.trace import TraceWriter, trace_path
from world_model import WorldModel
from world_model.people import PeopleEvent

__all__ = [
    "MAX_TICK_HZ",
    "MIN_TICK_HZ",
    "PROGRESS_REPORT_PERIOD_S",
    "Outcome",
    "Progress",
    "RunConfig",
    "Runner",
    "StepTracker",
    "TreeTicker",
    "TrialResult",
    "failure_reason",
]

log = logging.getLogger(__name__)

_RUNNING = Status.RUNNING
_SUCCESS = Status.SUCCESS
_FAILURE = Status.FAILURE

PROGRESS_REPORT_PERIOD_S = 0.2
"""``on_tick`` is called at most once per this much simulated time [s]."""


class StepTracker:
    """EventSink remembering the last task step (STEP events)."""

    def __init__(self) -> None:
        self.step = ""

    def emit(self, event: Event) -> None:
        if event.kind == STEP:
            self.step = str(event.data.get("step", ""))


class Runner:
    """Runs one trial of ``task`` on ``session`` (see the module docstring).

    :meth:`run` is :meth:`start`, then :meth:`tick_once` and ``clock.sleep_until`` until an
    outcome, then :meth:`finish`; the three are public so a benchmark can time the per-tick
    path. ``on_tick`` gets a :class:`Progress` at most every 0.2 s of simulated time.
    ``adapter`` names the adapter in the trace (default: the session's class). ``params``
    override the scenario's task parameters (the session's optional ``task_params()``) by
    name; :class:`~executive.params.ParamsError` here if they do not fit the task's model.
    """

    def __init__(
        self,
        task: TaskDefinition,
        session: AdapterSession,
        *,
        rules: str,
        seed: int,
        scenario: str,
        config: RunConfig | None = None,
        on_tick: Callable[[Progress], None] | None = None,
        adapter: str | None = None,
        params: Mapping[str, Any] | None = None,
    ) -> None:
        if rules not in task.rules:
            raise ValueError(
                f"task {task.name!r} supports rules {', '.join(task.rules)}, not {rules!r}"
            )
        self.task = task
        self.session = session
        self.rules = rules
        self.seed = seed
        self.scenario = scenario
        self.config = config or RunConfig()
        self.on_tick = on_tick
        self.adapter = adapter or f"{type(session).__module__}.{type(session).__qualname__}"
        from_scenario = getattr(session, "task_params", None)
        self.params = validate_params(
            task,
            from_scenario() if callable(from_scenario) else None,
            params,
            sources=(f"scenario {scenario}'s trial.params", "the caller's params (--param)"),
        )
        self.ticks = 0
        self.tree: py_trees.trees.BehaviourTree | None = None
        self.ticker: TreeTicker | None = None
        self._ctx: TaskContext | None = None
        self.writer: TraceWriter | None = None
        self.progress = ProgressMonitor(self.config.no_progress_s)
        self.steps = StepTracker()
        self.result: TrialResult | None = None
        self._started = False
        self._outcome: Outcome | None = None
        self._reason = ""
        self._waiters: set[Behaviour] = set()
        self._step_name: str | None = None

    # ------------------------------------------------------------------ the whole trial
    def run(self) -> TrialResult:
        """Run the trial to its end and return the result (exceptions re-raised after cleanup)."""
        self.start()
        clock = self.session.robot.clock
        try:
            while self.tick_once() is None:
                clock.sleep_until(self.next_tick_s)
        except BaseException as exc:
            why = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
            self._set_outcome(Outcome.FAILURE, f"aborted: {why}")
            try:
                self.finish()
            except Exception:
                log.exception("cleanup after %s failed", type(exc).__name__)
            raise
        return self.finish()

    @property
    def outcome(self) -> Outcome | None:
        """The outcome once decided (None while the trial runs)."""
        return self._outcome

    # ------------------------------------------------------------------ phases
    def start(self) -> None:
        """Everything before the first tick: trace header, world model, tree and its setup.

        A setup error (e.g. a missing capability) decides the outcome as FAILURE with that
        reason; :meth:`finish` still has to be called. Errors before the trial exists (a
        trace already in the record dir, no score sheet) are raised.
        """
        if self._started:
            raise RuntimeError("a Runner runs one trial; make a new one")
        self._started = True
        cfg = self.config
        self._wall0 = time.perf_counter()
        self.sheet: ScoreSheet = self.task.score_sheet(self.rules)
        limit = cfg.time_limit_s
        self.time_limit_s = self.sheet.time_limit_s if limit is None else limit
        robot = self.session.robot
        self._clock = robot.clock
        if cfg.record_dir is not None:
            self.writer = TraceWriter(trace_path(cfg.record_dir), overwrite=cfg.overwrite)
        sinks: list[EventSink] = [self.progress, self.steps]
        if self.writer is not None:
            sinks.insert(0, self.writer)
        self.sink = FanOut(*sinks)
        try:
            t0 = self._t0 = self._clock.now_s()
            if self.writer is not None:
                self.writer.meta(
                    t0_s=t0, task=self.task.name, rules=self.rules, seed=self.seed,
                    scenario=self.scenario, adapter=self.adapter, tick_hz=cfg.tick_hz,
                    time_limit_s=self.time_limit_s, no_progress_s=cfg.no_progress_s,
                    score_sheet=self.sheet, params=params_json(self.params),
                )  # fmt: skip
                self.writer.arena(self.session.describe())
                self.writer.flush()  # a run killed from here on leaves a readable trace
            self.session.attach(self.sink)
            world = WorldModel.create(self.session.semantic_map())
            world.people.subscribe(self._on_people_event)
            self.progress.reset(t0)
            self._period_s = 1.0 / cfg.tick_hz
            self._k = 0
            self.next_tick_s = t0
            self._next_pose_s = t0
            self._pose_period_s = 1.0 / cfg.pose_sample_hz
            self._next_report_s = t0
            self._setup_tree(robot, world)
        except BaseException:
            if self.writer is not None:
                self.writer.close()
            raise

    def _setup_tree(self, robot: Any, world: WorldModel) -> None:
        ctx = TaskContext(self.task.name, self.rules, self.params)
        ctx.deadline_s = self._t0 + self.time_limit_s
        self._ctx = ctx
        try:
            root = self.task.build_tree(ctx)
            ctx.bind(robot, world, self.sink)
            self.tree = py_trees.trees.BehaviourTree(root)
            self.ticker = TreeTicker(self.tree)
            if self.writer is not None:
                self.writer.tree(0, self._t0, self.ticker.snapshot())
            limit = self.config.setup_timeout_s
            if limit is None or threading.current_thread() is not threading.main_thread():
                self.tree.setup(timeout=Duration.INFINITE)
            else:
                self.tree.setup(timeout=limit)
        except CapabilityMissing as exc:
            self._set_outcome(Outcome.FAILURE, str(exc))
        except Exception as exc:
            log.exception("setting up the %s tree failed", self.task.name)
            self._set_outcome(Outcome.FAILURE, f"setup failed: {exc}")

    def tick_once(self) -> Outcome | None:
        """One iteration at the clock's current time (does not sleep).

        Returns the outcome once decided, else None; :attr:`next_tick_s` is then when the
        next tick is due on the adapter's clock.
        """
        if self._outcome is not None:
            return self._outcome
        now = self._clock.now_s()
        extra_s = self._ctx.extra_time_s if self._ctx is not None else 0.0
        if now - self._t0 >= self.time_limit_s + extra_s:
            return self._set_outcome(
                Outcome.TIMEOUT, f"time limit of {self.time_limit_s + extra_s:g} s reached"
            )
        if self.progress.stalled(now):
            return self._set_outcome(
                Outcome.FAILURE, f"no progress for {self.config.no_progress_s:g} s"
            )
        ticker = self.ticker
        assert ticker is not None  # no outcome, so the tree is set up
        changed = ticker.tick()
        self.ticks += 1
        if changed:
            self._on_changes(ticker, changed, now)
        if self._waiters:
            self.progress.waiting(now)
        if now >= self._next_pose_s:
            self._sample_pose(now)
        if self.on_tick is not None and now >= self._next_report_s:
            self._report(now)
        st = ticker.root.status
        if st is _SUCCESS:
            return self._set_outcome(Outcome.SUCCESS, "")
        if st is _FAILURE:
            return self._set_outcome(Outcome.FAILURE, failure_reason(ticker.root))
        self._k += 1
        nxt = self._t0 + self._k * self._period_s
        if nxt <= now:  # the tick overran (on a robot): skip the missed ticks
            self._k = math.floor((now - self._t0) / self._period_s) + 1
            nxt = self._t0 + self._k * self._period_s
        self.next_tick_s = nxt
        return None

    def _on_changes(self, ticker: TreeTicker, changed: list[Behaviour], now: float) -> None:
        for n in changed:
            if isinstance(n, SkillBehaviour):
                st = n.status
                if st is _SUCCESS:
                    self.progress.observe_completion(now)
                if n.waits_for_people:
                    if st is _RUNNING:
                        self._waiters.add(n)
                    else:
                        self._waiters.discard(n)
        writer = self.writer
        if ticker.structure_changed:
            nodes = ticker.snapshot()
            if writer is not None:
                writer.tree(self.ticks, now, nodes)
        if writer is not None:
            writer.status(self.ticks, now, ticker.changes(changed))
        tip = ticker.root.tip()
        if tip is not None and tip.name != self._step_name:
            self._step_name = tip.name
            self.sink.emit(Event(STEP, now, {"step": tip.name}))

    def _on_people_event(self, e: PeopleEvent) -> None:
        """World-model changes become PERCEPTION events (recorded, and shown in the report)."""
        data = {"what": f"person_{e.kind}", "track_id": e.track_id, "fields": list(e.fields)}
        self.sink.emit(Event(PERCEPTION, e.t_s, data))

    def _sample_pose(self, now: float) -> None:
        base = self.session.robot.base
        if base is None:
            self._next_pose_s = math.inf
            return
        p = base.pose()
        pose = {"x_m": p.x_m, "y_m": p.y_m, "theta_rad": p.theta_rad}
        self.sink.emit(Event(ROBOT_POSE, now, pose))
        self.progress.observe_pose(p, now)
        self._next_pose_s += self._pose_period_s
        if self._next_pose_s <= now:
            self._next_pose_s = now + self._pose_period_s

    def _report(self, now: float) -> None:
        referee = self.session.referee
        score = referee.summary().score if referee is not None else 0
        assert self.on_tick is not None
        t = now - self._t0
        self.on_tick(Progress(t, self.ticks, self.steps.step, score, self.sheet.max_score))
        self._next_report_s = now + PROGRESS_REPORT_PERIOD_S

    def _set_outcome(self, outcome: Outcome, reason: str) -> Outcome:
        if self._outcome is None:
            self._outcome, self._reason = outcome, reason
        return self._outcome

    def finish(self) -> TrialResult:
        """Stop cleanly and return the result: stop the tree (running skills cancel their
        handles), stop the base, get the final score, write the end record, close the trace.

        Every step runs even if an earlier one raised; the first error is raised at the end.
        """
        if self.result is not None:
            return self.result
        if not self._started:
            raise RuntimeError("finish() before start()")
        if self._outcome is None:
            self._set_outcome(Outcome.FAILURE, "stopped before the trial ended")
        outcome = self._outcome
        assert outcome is not None
        errors: list[BaseException] = []
        clock = self.session.robot.clock
        now = clock.now_s()
        if self.ticker is not None:
            try:
                stopped = self.ticker.stop()
                if self.writer is not None:
                    self.writer.status(self.ticks, now, self.ticker.changes(stopped))
            except Exception as exc:
                errors.append(exc)
            self._waiters.clear()
        base = self.session.robot.base
        if base is not None:
            try:
                base.stop()
            except Exception as exc:
                errors.append(exc)
        summary = summarise(self.sheet, {})
        referee = self.session.referee
        if referee is not None:
            try:
                summary = referee.finish(now, outcome.value)
            except Exception as exc:
                errors.append(exc)
        if self.tree is not None:
            try:
                self.tree.shutdown()
            except Exception as exc:
                errors.append(exc)
        wall_s = time.perf_counter() - self._wall0
        path = None
        if self.writer is not None:
            path = self.writer.path
            try:
                self.writer.end(
                    t_s=now, outcome=outcome.value, reason=self._reason or None, summary=summary,
                    sim_time_s=now - self._t0, wall_time_s=wall_s, ticks=self.ticks,
                )  # fmt: skip
            except Exception as exc:
                errors.append(exc)
            finally:
                self.writer.close()
        self.result = TrialResult(
            task=self.task.name, rules=self.rules, seed=self.seed, scenario=self.scenario,
            outcome=outcome, reason=self._reason, summary=summary, sim_time_s=now - self._t0,
            wall_time_s=wall_s, ticks=self.ticks, trace_path=path,
            record_error=None if self.writer is None else self.writer.error,
        )  # fmt: skip
        if errors:
            raise errors[0]
        return self.result
