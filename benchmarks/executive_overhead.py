"""executive_overhead: per-tick cost of the Inspection tree under the runner versus the same
tree ticked by bare py_trees (``BehaviourTree.tick()``), over whole simulated trials.

Both loops run the same trial (same scenario and seed, so the same tree states tick by tick)
and time only the tick itself, not the simulator's stepping between ticks. The runner's tick
includes everything it adds per tick: status-change detection, the trace (recording to a
temporary directory), the no-progress rule, pose sampling and step tracking. A third loop,
``root.tick()`` iterated by hand (what py_trees' ``BehaviourTree.tick()`` does minus its
per-tick whole-tree bookkeeping), is reported too, for a stricter comparison.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import py_trees

from benchmarks.common import Figure, inspection_session, median_of, middle
from executive.events import NullSink
from executive.runner import RunConfig, Runner
from executive.task import TaskContext
from tasks.inspection import TASK
from world_model import WorldModel

GOAL = 1.15


def runner_tick_s(seed: int) -> tuple[float, int]:
    """Mean wall time of Runner.tick_once over a full trial [s], and the tick count."""
    session = inspection_session(seed)
    with tempfile.TemporaryDirectory() as tmp:
        config = RunConfig(record_dir=Path(tmp))
        runner = Runner(
            TASK, session, rules=TASK.default_rules, seed=seed,
            scenario=TASK.default_scenario, config=config,
        )  # fmt: skip
        runner.start()
        clock = session.robot.clock
        spent = 0.0
        ticks = 0
        while True:
            t = time.perf_counter()
            out = runner.tick_once()
            spent += time.perf_counter() - t
            ticks += 1
            if out is not None:
                break
            clock.sleep_until(runner.next_tick_s)
        runner.finish()
    session.close()
    return spent / ticks, ticks


def bare_tick_s(seed: int, raw: bool = False) -> tuple[float, int]:
    """Mean wall time of a bare py_trees tick over the same trial [s], and the tick count.

    ``raw``: iterate ``root.tick()`` instead of calling ``BehaviourTree.tick()``.
    """
    session = inspection_session(seed)
    robot = session.robot
    ctx = TaskContext(TASK.name, TASK.default_rules)
    root = TASK.build_tree(ctx)
    ctx.bind(robot, WorldModel.create(session.semantic_map()), NullSink())
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(timeout=30.0)
    clock = robot.clock
    t0 = clock.now_s()
    limit_s = TASK.score_sheet(TASK.default_rules).time_limit_s
    spent = 0.0
    ticks = 0
    done = (py_trees.common.Status.SUCCESS, py_trees.common.Status.FAILURE)
    while True:
        t = time.perf_counter()
        if raw:
            for _ in root.tick():
                pass
        else:
            tree.tick()
        spent += time.perf_counter() - t
        ticks += 1
        if root.status in done or clock.now_s() - t0 >= limit_s:
            break
        clock.sleep_until(t0 + ticks * 0.1)
    root.stop(py_trees.common.Status.INVALID)
    session.close()
    return spent / ticks, ticks


def run(repeats: int = 5) -> Figure:
    runner_us: list[float] = []
    bare_us: list[float] = []
    raw_us: list[float] = []
    ticks: dict[str, int] = {}

    def one(i: int) -> float:  # interleave the three so drift hits all alike
        seed = 1 + i
        b, ticks["bare"] = bare_tick_s(seed)
        r, ticks["runner"] = runner_tick_s(seed)
        w, ticks["raw"] = bare_tick_s(seed, raw=True)
        bare_us.append(b * 1e6)
        runner_us.append(r * 1e6)
        raw_us.append(w * 1e6)
        return r / b

    ratio, samples = median_of(repeats, one)
    raw_ratio = middle([r / w for r, w in zip(runner_us, raw_us, strict=True)])
    return Figure(
        "executive_overhead", ratio, f"<= {GOAL}", ratio <= GOAL, "x (runner tick / bare tick)",
        {
            "runner_tick_us": round(middle(runner_us), 2),
            "bare_tick_us": round(middle(bare_us), 2),
            "raw_root_tick_us": round(middle(raw_us), 2),
            "ratio_vs_raw_root_tick": round(raw_ratio, 3),
            "samples": [round(s, 3) for s in samples],
            "ticks_per_trial": ticks,
        },
    )  # fmt: skip


BENCHMARKS = {"executive_overhead": run}
