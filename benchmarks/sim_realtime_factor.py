"""sim_realtime_factor: simulated seconds per wall second for a full Inspection trial.

The baseline is real time itself (1.0 = as fast as the clock on the wall); the trial runs
through the runner with the trace recorded, exactly as ``athome run inspection --record``
does, minus the report. The median over several seeds is reported. The robot declares a
laser and a camera, but trials run lazy sensors and Inspection reads neither, so they cost
nothing here; ``sim_realtime_factor_sensors`` measures a trial with both sensors working.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from benchmarks.common import Figure, inspection_session, median_of
from executive.runner import RunConfig, Runner
from tasks.inspection import TASK

GOAL = 50.0


def trial_rtf(seed: int) -> tuple[float, float, float]:
    """(real-time factor, sim time [s], wall time [s]) of one recorded trial."""
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        session = inspection_session(seed)
        result = Runner(TASK, session, rules=TASK.default_rules, seed=seed,
                        scenario=TASK.default_scenario,
                        config=RunConfig(record_dir=Path(tmp))).run()  # fmt: skip
        session.close()
        wall = time.perf_counter() - t
    return result.sim_time_s / wall, result.sim_time_s, wall


def run(repeats: int = 5) -> Figure:
    detail: dict[str, list[float]] = {"sim_s": [], "wall_s": []}

    def one(i: int) -> float:
        rtf, sim, wall = trial_rtf(1 + i)
        detail["sim_s"].append(round(sim, 2))
        detail["wall_s"].append(round(wall, 3))
        return rtf

    rtf, samples = median_of(repeats, one)
    return Figure(
        "sim_realtime_factor", rtf, f">= {GOAL:g}", rtf >= GOAL, "sim s / wall s",
        {"samples": [round(s, 1) for s in samples], **detail,
         "includes": "session construction (scenario load, grids), runner, trace writing"},
    )  # fmt: skip


BENCHMARKS = {"sim_realtime_factor": run}
