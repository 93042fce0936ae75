"""laser_detection: the shipped single-scan leg detectors (GDIF and Arras features, AdaBoost of
decision trees, ``athome laser-train``) on issue 11's real test files.

``laser_f1_leg_gdif`` / ``laser_f1_leg_arras``: max F1 over the score threshold per leg
cluster on single scans of positive_4, 6, 7 and negative_2's /rear_scan and /right_scan (never
trained on). Each cluster of the realism estimator (:mod:`sim_adapters.sim.realism.leg_samples`)
is a detection at its centroid; per scan, detections in descending score take the nearest
unclaimed labelled leg within 0.3 m; recall is over all labelled legs. The Arras figure is the
same-run baseline of the GDIF one. ``laser_gdif_ms_per_scan``: wall time of segmentation,
features and classification per 768-beam test scan, GDIF against Arras in the same run.
"""

from __future__ import annotations

import time
from functools import cache
from pathlib import Path

import numpy as np

from benchmarks.common import Figure, median_of, middle
from sim_adapters.sim.realism.leg_samples import (
    TEST_FILES,
    ClusterSamples,
    cluster_samples,
    detections_hit,
    read_files,
)  # fmt: skip
from sim_adapters.sim.realism.real_set import find_data_dir
from skills.perception.laser.laser_boost import max_f1
from skills.perception.laser.laser_legs import detect_legs, load_leg_model

GOAL_F1 = 0.8
GOAL_MS = 1.0
ASSOCIATION_M = 0.3
TIMED_SCANS = 300
ABSENT = "real recordings absent: no shared/data/leg_tracker"


def _data() -> Path | None:
    return find_data_dir(Path(__file__).resolve().parents[1])


@cache
def _test_samples(data: Path) -> ClusterSamples:
    return cluster_samples(read_files(data, TEST_FILES))


def _f1(kind: str, goal: float) -> Figure:
    name = f"laser_f1_leg_{kind}"
    data = _data()
    if data is None:
        return Figure(name, 0.0, f">= {goal:g}", False, "F1", {"error": ABSENT})
    te = _test_samples(data)
    model = load_leg_model(kind)
    s = model.score(getattr(te, kind))
    hit = detections_hit(te, s, ASSOCIATION_M)
    legs = int(te.legs_m.shape[0])
    f1, thr = max_f1(s, hit, legs)
    sel = s >= thr
    tp = int(np.count_nonzero(hit & sel))
    at_shipped = s >= model.threshold_score
    tp_s = int(np.count_nonzero(hit & at_shipped))
    f1_shipped = 2.0 * tp_s / max(int(at_shipped.sum()) + legs, 1)
    return Figure(name, f1, f">= {goal:g}", f1 >= goal, "max F1 per leg cluster",
                  {"precision": round(tp / max(int(sel.sum()), 1), 3),
                   "recall": round(tp / max(legs, 1), 3), "threshold": round(thr, 4),
                   "f1_at_shipped_threshold": round(f1_shipped, 3),
                   "clusters": int(s.shape[0]), "labelled_legs": legs,
                   "association_m": ASSOCIATION_M,
                   "test_files": [f"{b}:{t}" for b, t in TEST_FILES]})  # fmt: skip


def run_gdif(repeats: int = 1) -> Figure:
    return _f1("gdif", GOAL_F1)


def run_arras(repeats: int = 1) -> Figure:
    return _f1("arras", GOAL_F1)


def _per_scan_ms(kind: str, scans: list, angles: list) -> float:
    model = load_leg_model(kind)
    t0 = time.perf_counter()
    for sc, a in zip(scans, angles, strict=True):
        detect_legs(sc.ranges_m, a, sc.range_min_m, sc.range_max_m, model, kind)
    return 1e3 * (time.perf_counter() - t0) / len(scans)


def run_speed(repeats: int = 5) -> Figure:
    name = "laser_gdif_ms_per_scan"
    data = _data()
    if data is None:
        return Figure(name, 0.0, f"<= {GOAL_MS:g}", False, "ms per scan", {"error": ABSENT})
    scans = [ls.scan for ls in read_files(data, TEST_FILES)]
    step = max(1, len(scans) // TIMED_SCANS)
    scans = scans[::step][:TIMED_SCANS]
    angles = [s.angles_rad() for s in scans]
    arras: list[float] = []

    def one(i: int) -> float:
        arras.append(round(_per_scan_ms("arras", scans, angles), 4))
        return _per_scan_ms("gdif", scans, angles)

    value, samples = median_of(repeats, one)
    return Figure(name, value, f"<= {GOAL_MS:g}", value <= GOAL_MS, "ms per scan",
                  {"samples": [round(v, 4) for v in samples], "arras_ms_per_scan": arras,
                   "ratio_vs_arras": round(value / middle(arras), 2), "scans": len(scans),
                   "beams": int(scans[0].ranges_m.shape[0]),
                   "what": "segmentation + features + boosted trees, one core"})  # fmt: skip


BENCHMARKS = {
    "laser_f1_leg_gdif": run_gdif,
    "laser_f1_leg_arras": run_arras,
    "laser_gdif_ms_per_scan": run_speed,
}
