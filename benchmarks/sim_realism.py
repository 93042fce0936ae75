"""sim_realism: the share of the laser realism statistics whose simulated value lies inside
the real recordings' spread (goal: all).

The real bags (``../shared/data/leg_tracker``) and the seeded simulated set built like them
(``sim_adapters.sim.realism.sim_set``: the default robot's scanner, one person at a time 1-5 m
ahead, standing and walking) are measured with the same estimator
(``sim_adapters.sim.realism.leg_stats``) the tests in ``tests/sim_realism`` use; the table is
printed side by side. The same figure for three other seeds of the simulated set (not the
one the model was adjusted on) is in ``other_seeds``.
"""

from __future__ import annotations

import time
from pathlib import Path

from benchmarks.common import Figure
from sim_adapters.sim.realism.compare import compare, format_table
from sim_adapters.sim.realism.leg_stats import measure, statistics
from sim_adapters.sim.realism.real_set import find_data_dir, real_set
from sim_adapters.sim.realism.sim_set import SimSetConfig, sim_set

OTHER_SEEDS = (8, 9, 10)


def run(repeats: int = 1) -> Figure:
    data = find_data_dir(Path(__file__).resolve().parents[1])
    if data is None:
        return Figure("sim_realism", 0.0, "1.0 (all)", False, "share inside",
                      {"error": "real recordings absent: no shared/data/leg_tracker"})  # fmt: skip
    t0 = time.perf_counter()
    real = statistics(measure(real_set(data)))
    t1 = time.perf_counter()
    rows = compare(real, statistics(measure(sim_set())))
    t2 = time.perf_counter()
    print(format_table(rows))
    share = sum(r.inside for r in rows) / len(rows)
    others = {}
    for seed in OTHER_SEEDS:
        alt = compare(real, statistics(measure(sim_set(SimSetConfig(seed=seed)))))
        others[str(seed)] = round(sum(r.inside for r in alt) / len(alt), 3)
    return Figure(
        "sim_realism", share, "1.0 (all)", share == 1.0, "share inside",
        {"statistics": len(rows),
         "outside": [r.name for r in rows if not r.inside],
         "rows": [{"name": r.name, "real": round(r.real, 4), "band": [round(r.lo, 4),
                   round(r.hi, 4)], "sim": round(r.sim, 4)} for r in rows],
         "other_seeds": others, "real_s": round(t1 - t0, 2), "sim_s": round(t2 - t1, 2)},
    )  # fmt: skip


BENCHMARKS = {"sim_realism": run}
