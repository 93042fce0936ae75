"""laser_detection: the shipped single-scan leg detectors (GDIF and Arras features, each with
the context features, AdaBoost of decision trees, ``athome laser-train``), leg pairing and the
laser tracker on issue 11's real test files (:mod:`sim_adapters.sim.realism.laser_eval`).

``laser_f1_leg_gdif`` / ``laser_f1_leg_arras``: max F1 over the score threshold per leg
cluster on single scans of positive_4, 6, 7 and negative_2's /rear_scan and /right_scan (never
trained on), at 0.3 m association; the detail holds AP at 0.3 / 0.5 m, F1 per range bin and
the same for the features alone. ``laser_f1_leg_cnn``: the same for the 1-D CNN on
cut-outs plus context. ``laser_f1_person_tracked``: max F1 per person with the
tracker (0.5 m; single scans and 0.3 m in the detail). ``laser_walking_aid_accuracy``: the
GDIF classifier tree on simulated walking-aid scans (confusion matrix in the detail).
``laser_gdif_ms_per_scan``: CPU time (one thread)
of segmentation, features and classification per 768-beam test scan, GDIF against Arras in
the same run (wall times in the detail; on a shared machine they include waiting).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

from benchmarks.common import Figure
from sim_adapters.sim.realism.laser_eval import aid_figure, evaluate, speed_figure
from sim_adapters.sim.realism.leg_samples import TEST_FILES, cluster_samples, read_files
from sim_adapters.sim.realism.real_set import find_data_dir

ABSENT = "real recordings absent: no shared/data/leg_tracker"
GOALS = {"laser_f1_leg_gdif": (">= 0.8", "max F1 per leg cluster"),
         "laser_f1_leg_arras": (">= 0.8", "max F1 per leg cluster"),
         "laser_f1_leg_cnn": (">= 0.8", "max F1 per leg cluster"),
         "laser_f1_person_tracked": (">= 0.9", "max F1 per person with tracking"),
         "laser_gdif_ms_per_scan": ("<= 1", "ms per scan"),
         "laser_walking_aid_accuracy": (">= 0.9", "share correct")}  # fmt: skip


@cache
def _scans() -> list | None:
    data = find_data_dir(Path(__file__).resolve().parents[1])
    return None if data is None else read_files(data, TEST_FILES)


@cache
def _figures(speed: bool) -> dict[str, dict[str, Any]]:
    scans = _scans()
    if scans is None:
        return {}
    if speed:
        return {"laser_gdif_ms_per_scan": speed_figure(scans)}
    return evaluate(scans, cluster_samples(scans), speed=False, aids=False)


def _aid(repeats: int = 1) -> Figure:
    f = dict(aid_figure())
    return Figure("laser_walking_aid_accuracy", f.pop("value"), f.pop("goal"), f.pop("ok"),
                  f.pop("unit"), f)  # fmt: skip


def _run(name: str, speed: bool = False) -> Figure:
    figs = _figures(speed)
    if name not in figs:
        goal, unit = GOALS[name]
        return Figure(name, 0.0, goal, False, unit, {"error": ABSENT})
    f = dict(figs[name])
    return Figure(name, f.pop("value"), f.pop("goal"), f.pop("ok"), f.pop("unit"), f)


BENCHMARKS = {
    "laser_f1_leg_gdif": lambda repeats=1: _run("laser_f1_leg_gdif"),
    "laser_f1_leg_arras": lambda repeats=1: _run("laser_f1_leg_arras"),
    "laser_f1_leg_cnn": lambda repeats=1: _run("laser_f1_leg_cnn"),
    "laser_f1_person_tracked": lambda repeats=1: _run("laser_f1_person_tracked"),
    "laser_gdif_ms_per_scan": lambda repeats=1: _run("laser_gdif_ms_per_scan", speed=True),
    "laser_walking_aid_accuracy": _aid,
}
