"""Run one trial and query what happened: :func:`run_trial` and :class:`Trial`.

A :class:`Trial` is read from the trial's trace (``trace.jsonl``), the same file the report
is built from, so a test asserts on exactly what a team would see when opening the trial.
Robot positions are the simulator's ground truth (``truth`` events, every 0.5 s of sim time)
when the adapter gives them, else the robot's own pose estimate.
"""

from __future__ import annotations

import json
import math
import shlex
import shutil
import tempfile
import weakref
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from athome.testing.assertions import TrialAssertions
from athome.testing.scenarios import Scenario, write_scenario
from executive import events as ev
from executive.adapter import adapter_options, honour_trial
from executive.record import prepare_record_dir
from executive.registry import load_adapter, load_task, task_names
from executive.runner import RunConfig, Runner, TrialResult
from executive.task import TaskDefinition
from executive.trace_reader import Trace, TraceEvent, Track, load_trace
from world_model.places import point_in_polygon

SCENARIO_FILE = "scenario.yaml"
"""Where a trial run on a scenario object (not a file) writes it, in the record dir."""


@dataclass(frozen=True, slots=True)
class Line:
    """Something said or heard: time [s] since the trial start and the text."""

    t: float
    text: str


@dataclass(frozen=True, slots=True)
class NodeStatus:
    """A tree node's status change: time [s], node name, ``R``/``S``/``F``/``I``, reason."""

    t: float
    node: str
    status: str
    reason: str | None


class Trial(TrialAssertions):
    """One finished trial, read back from its trace (see the module docstring).

    Attributes: ``trace`` (the parsed trace), ``record_dir``, ``seed``, ``task``, ``rules``,
    ``rerun_command`` (the ``athome run ... --record DIR`` line that reruns this trial alone).
    """

    def __init__(self, trace: Trace, record_dir: Path, rerun_command: str) -> None:
        self.trace = trace
        self.record_dir = Path(record_dir)
        self.rerun_command = rerun_command
        meta = trace.meta
        self.task: str = meta["task"]
        self.rules: str = meta["rules"]
        self.seed: int = int(meta.get("seed", 0))
        self.scenario: str = str(meta.get("scenario", ""))
        self.params: dict[str, Any] = dict(meta.get("params") or {})
        self._track: Track | None = None
        self._dense: dict[float, np.ndarray] = {}
        self.result: TrialResult | None = None
        """The runner's result (None for a trial read back with :meth:`from_record`)."""

    @classmethod
    def from_record(cls, record_dir: Path) -> Trial:
        """A trial recorded earlier (``athome run ... --record DIR``)."""
        trace = load_trace(record_dir)
        return cls(trace, Path(record_dir), _command_from_meta(trace.meta, Path(record_dir)))

    def __repr__(self) -> str:
        return f"<Trial {self.task} seed {self.seed}: {self.outcome} {self.score}/{self.max_score}>"

    # ------------------------------------------------------------------ outcome and score
    @property
    def _end(self) -> Mapping[str, Any]:
        if self.trace.end is None:
            raise AssertionError(f"{self.trace.path}: the trial has no end record (it crashed)")
        return self.trace.end

    @property
    def outcome(self) -> str:
        """``SUCCESS``, ``FAILURE`` or ``TIMEOUT``."""
        return str(self._end["outcome"])

    @property
    def reason(self) -> str:
        """Why the trial failed ("" on success)."""
        return self._end.get("reason") or ""

    @property
    def score(self) -> int:
        return int(self._end["score"])

    @property
    def max_score(self) -> int:
        return int(self._end["max_score"])

    @property
    def items(self) -> dict[str, int]:
        """Score sheet item id -> how often it was awarded (every item of the sheet)."""
        return {it["id"]: int(it["count"]) for it in self._end["items"]}

    @property
    def points(self) -> dict[str, int]:
        """Score sheet item id -> signed points it contributed."""
        return {it["id"]: int(it["points"]) for it in self._end["items"]}

    @property
    def duration_s(self) -> float:
        """Simulated (adapter clock) length of the trial [s]."""
        return float(self._end["sim_time_s"])

    # ------------------------------------------------------------------ events
    def events(self, kind: str | None = None, **where: Any) -> list[TraceEvent]:
        """Events in time order, of ``kind`` if given, whose data has every ``where`` value."""
        return [
            e
            for e in self.trace.events
            if (kind is None or e.kind == kind)
            and all(e.data.get(k) == v for k, v in where.items())
        ]

    def first(self, kind: str, **where: Any) -> TraceEvent | None:
        """The first event of ``kind`` matching ``where`` (see :meth:`events`), or None."""
        found = self.events(kind, **where)
        return found[0] if found else None

    @property
    def said(self) -> list[Line]:
        """What the robot said (each sentence when it started saying it)."""
        return [Line(e.t, str(e.data["text"])) for e in self.events(ev.SAID)]

    @property
    def heard(self) -> list[Line]:
        """What the robot's speech recogniser returned (listening windows with nothing heard
        are left out)."""
        return [Line(e.t, str(e.data["text"])) for e in self.events(ev.HEARD) if e.data["text"]]

    @property
    def collisions(self) -> list[TraceEvent]:
        return self.events(ev.COLLISION)

    # ------------------------------------------------------------------ the tree
    @property
    def status_changes(self) -> list[NodeStatus]:
        """Every status change of every tree node, in trace order."""
        return [
            NodeStatus(rec.t, c.name, c.status, c.reason)
            for rec in self.trace.statuses
            for c in rec.changes
        ]

    def statuses_of(self, node: str) -> list[NodeStatus]:
        """The status changes of the node(s) named ``node``."""
        return [s for s in self.status_changes if s.node == node]

    @property
    def node_names(self) -> list[str]:
        """Names of the nodes of the (last) tree, depth first."""
        return [n.name for n in self.trace.trees[-1].nodes] if self.trace.trees else []

    # ------------------------------------------------------------------ where the robot was
    @property
    def path(self) -> Track:
        """The robot's poses over time (``.t`` [s], ``.poses`` (N, 3) x, y [m], theta [rad])."""
        if self._track is None:
            self._track = self.trace.robot_track()
        return self._track

    def place(self, name: str) -> tuple[float, float]:
        """The position [m] of a named location of the arena."""
        for loc in (self.trace.arena or {}).get("locations", []):
            if loc["name"] == name:
                return float(loc["x"]), float(loc["y"])
        known = ", ".join(loc["name"] for loc in (self.trace.arena or {}).get("locations", []))
        raise KeyError(f"no location {name!r} in the arena (known: {known or 'none'})")

    def room_polygon(self, name: str) -> list[tuple[float, float]]:
        """The outline [m] of a room of the arena."""
        for room in (self.trace.arena or {}).get("rooms", []):
            if room["name"] == name:
                return [(float(x), float(y)) for x, y in room["polygon"]]
        known = ", ".join(r["name"] for r in (self.trace.arena or {}).get("rooms", []))
        raise KeyError(f"no room {name!r} in the arena (known: {known or 'none'})")

    def has_location(self, name: str) -> bool:
        return any(loc["name"] == name for loc in (self.trace.arena or {}).get("locations", []))

    def inside(self, place: str, tolerance_m: float = 0.5) -> np.ndarray:
        """For each point of :meth:`dense_path`: is the robot within ``tolerance_m`` of the
        named location ``place``, or else inside the room ``place``? (A name that is both is
        the location.) KeyError if it is neither."""
        dense = self.dense_path()
        if self.has_location(place):
            x, y = self.place(place)
            return np.hypot(dense[:, 1] - x, dense[:, 2] - y) <= tolerance_m
        arena = self.trace.arena or {}
        if not any(r["name"] == place for r in arena.get("rooms", [])):
            locs = ", ".join(loc["name"] for loc in arena.get("locations", [])) or "none"
            rooms = ", ".join(r["name"] for r in arena.get("rooms", [])) or "none"
            raise KeyError(f"no location or room {place!r} (locations: {locs}; rooms: {rooms})")
        return self.in_room(place)

    def in_room(self, room: str) -> np.ndarray:
        """For each point of :meth:`dense_path`: is the robot's centre inside room ``room``?"""
        poly = self.room_polygon(room)
        return np.array(
            [point_in_polygon(float(x), float(y), poly) for _, x, y in self.dense_path()], bool
        )

    def room_at(self, t: float) -> str | None:
        """The first arena room containing the robot at time ``t`` [s], or None."""
        pose = self.path.at(t)
        if pose is None:
            return None
        for room in (self.trace.arena or {}).get("rooms", []):
            if point_in_polygon(float(pose[0]), float(pose[1]), room["polygon"]):
                return str(room["name"])
        return None

    def distance_to(self, name: str) -> np.ndarray:
        """The robot's distance [m] to a named location at every sample of :attr:`path`."""
        x, y = self.place(name)
        poses = self.path.poses
        return np.hypot(poses[:, 0] - x, poses[:, 1] - y)

    def dense_path(self, step_m: float = 0.05) -> np.ndarray:
        """(M, 3) t [s], x, y [m]: :attr:`path` with points added every ``step_m`` along each
        segment, so a check between samples does not miss a room the robot cut through."""
        cached = self._dense.get(step_m)
        if cached is None:
            cached = self._dense[step_m] = self._densify(step_m)
        return cached

    def _densify(self, step_m: float) -> np.ndarray:
        trk = self.path.present()
        if len(trk) == 0:
            return np.zeros((0, 3))
        rows = [np.array([[trk.t[0], trk.poses[0, 0], trk.poses[0, 1]]])]
        for i in range(1, len(trk)):
            a, b = trk.poses[i - 1, :2], trk.poses[i, :2]
            n = max(1, math.ceil(float(np.hypot(*(b - a))) / step_m))

            f = np.arange(1, n + 1) / n
            rows.append(
                np.column_stack(
                    [
                        trk.t[i - 1] + f * (trk.t[i] - trk.t[i - 1]),
                        a[0] + f * (b[0] - a[0]),
                        a[1] + f * (b[1] - a[1]),
                    ]
                )
            )
        return np.concatenate(rows)


# --------------------------------------------------------------------------- running


def run_trial(
    task: TaskDefinition | str,
    scenario: str | Path | Scenario | None = None,
    *,
    seed: int = 0,
    rules: str | None = None,
    params: Mapping[str, Any] | None = None,
    record: Path | None = None,
    tick_hz: float = 10.0,
    time_limit_s: float | None = None,
    adapter: str = "sim",
    as_written: bool = False,
    faults: tuple[str, ...] = (),
) -> Trial:
    """Run one trial of ``task`` and return it as a :class:`Trial`.

    ``task``: a :class:`TaskDefinition` or the name it is installed under (``athome.tasks``).
    ``scenario``: a shipped name, a file, a :class:`Scenario` object (e.g. from
    :func:`athome.testing.derive`; written to ``scenario.yaml`` in the record dir so the
    trial can be rerun), or None for the task's default. ``params`` override the scenario's
    task parameters. ``record``: the record dir (a new temporary one if None; refused with
    a ValueError, as ``athome run --record``, if it holds a trace or report already). The
    trial is always recorded: the trace is what a Trial reads. A temporary record dir is
    removed when the returned Trial is garbage-collected (or the trial raises); pass
    ``record`` to keep the files.
    ``as_written``: run the scenario exactly as written; otherwise a task with randomised
    trials (a vocabulary) draws the trial from ``seed``, as ``athome run --seed`` does.
    ``faults``: names from :data:`executive.adapter.FAULT_NAMES` the adapter injects.
    """
    definition = load_task(task) if isinstance(task, str) else task
    temporary = record is None
    record = (
        Path(tempfile.mkdtemp(prefix=f"athome-{definition.name}-"))
        if record is None
        else prepare_record_dir(record)  # as --record: no old trace or report beside a new one
    )
    try:
        trial = _run_recorded(
            definition, record, scenario, seed=seed, rules=rules, params=params,
            tick_hz=tick_hz, time_limit_s=time_limit_s, adapter=adapter,
            as_written=as_written, faults=tuple(faults),
        )  # fmt: skip
    except BaseException:
        if temporary:
            shutil.rmtree(record, ignore_errors=True)
        raise
    if temporary:  # the dir lives as long as the Trial that reads it
        weakref.finalize(trial, shutil.rmtree, str(record), ignore_errors=True)
    return trial


def _run_recorded(
    definition: TaskDefinition,
    record: Path,
    scenario: str | Path | Scenario | None,
    *,
    seed: int,
    rules: str | None,
    params: Mapping[str, Any] | None,
    tick_hz: float,
    time_limit_s: float | None,
    adapter: str,
    as_written: bool,
    faults: tuple[str, ...],
) -> Trial:
    rules_given = rules is not None
    rules = rules or definition.default_rules
    scenario_arg: Path | None
    if isinstance(scenario, Scenario):
        scenario_arg = write_scenario(scenario, record / SCENARIO_FILE)
        label = str(scenario_arg)
    elif scenario is None:
        scenario_arg, label = None, definition.default_scenario
    else:
        scenario_arg, label = Path(scenario), str(scenario)
    factory = load_adapter(adapter)
    options = adapter_options(
        definition, rules, scenario_arg, seed, as_written=as_written, faults=tuple(faults)
    )
    session, rules, scenario_limit_s = honour_trial(  # the scenario's trial: {rules, time_limit_s}
        definition, factory, options, factory(options), rules_given=rules_given
    )
    limit_s = scenario_limit_s if time_limit_s is None else time_limit_s
    try:
        runner = Runner(
            definition, session, rules=rules, seed=seed, scenario=label, params=params,
            config=RunConfig(tick_hz=tick_hz, time_limit_s=limit_s, record_dir=record),
            adapter=None if adapter == "sim" else adapter,
        )  # fmt: skip
        result: TrialResult = runner.run()
    finally:
        session.close()
    trace = load_trace(record)
    command = rerun_command(
        definition.name, label, seed, rules, params, tick_hz=tick_hz, adapter=adapter,
        installed=definition.name in task_names(), time_limit_s=time_limit_s, faults=tuple(faults),
        as_written=as_written and definition.vocabulary is not None,
    )  # fmt: skip
    trial = Trial(trace, record, command)
    trial.result = result
    return trial


def _param_text(value: Any) -> str:
    return value if isinstance(value, str) else json.dumps(value)


def rerun_command(
    task: str,
    scenario: str,
    seed: int,
    rules: str,
    params: Mapping[str, Any] | None = None,
    *,
    tick_hz: float = 10.0,
    adapter: str = "sim",
    installed: bool = True,
    time_limit_s: float | None = None,
    record: str | None = None,
    as_written: bool = False,
    faults: tuple[str, ...] = (),
) -> str:
    """The ``athome run`` command line that reruns one trial alone, recording its report."""
    out = f"runs/{task}-seed{seed}" if record is None else record
    parts = ["athome", "run", task, "--scenario", scenario, "--seed", str(seed), "--rules", rules]
    for name, value in (params or {}).items():
        parts += ["--param", f"{name}={_param_text(value)}"]
    if tick_hz != 10.0:
        parts += ["--tick-hz", f"{tick_hz:g}"]
    if adapter != "sim":
        parts += ["--adapter", adapter]
    if as_written:
        parts.append("--as-written")
    if faults:
        parts += ["--faults", ",".join(faults)]
    parts += ["--record", out]
    text = shlex.join(parts)
    notes = []
    if not installed:
        notes.append(f"task {task!r} must be installed under the athome.tasks entry points")
    if time_limit_s is not None:
        notes.append(f"the test set a time limit of {time_limit_s:g} s, the CLI uses the sheet's")
    return text + (f"  # {'; '.join(notes)}" if notes else "")


def _command_from_meta(meta: Mapping[str, Any], record_dir: Path) -> str:
    return rerun_command(
        str(meta["task"]), str(meta.get("scenario", "")), int(meta.get("seed", 0)),
        str(meta["rules"]), meta.get("params") or None, tick_hz=float(meta.get("tick_hz", 10.0)),
        record=str(record_dir.with_name(record_dir.name + "-rerun")),
    )  # fmt: skip
