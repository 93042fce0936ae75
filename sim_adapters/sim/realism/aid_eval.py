"""Training samples and the walking-aid figure of the GDIF classifier tree (issue 11).

Samples: every origin point (first beam of a segment, :mod:`skills.perception.laser`'s
segmentation) of a scan gives one GDIF row. An origin within :data:`POSITIVE_M` of the
person's centre and at a lower beam angle than it (its baseline runs over the person) takes
the person's class; other origins within :data:`IGNORE_M` of it are left out (their
extraction area holds part of the person); all others are ``no person``.
Scans: the simulated walking-aid set (:mod:`.aid_set`) and the real training recordings
(a labelled person is ``legs`` at the mean of its legs; the empty rooms are all negatives).

Figure: on simulated test scans (another seed), the fused hypotheses of
:func:`skills.perception.laser.laser_aids.detect_people` are matched to the person (the
nearest hypothesis within :data:`MATCH_M`, the seed's 0.7 m); the confusion matrix counts
true class against the matched hypothesis' label (``missed`` when none), and every other
hypothesis as a ``no person`` row entry. Accuracy: correct labels among matched detections.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sim_adapters.sim.realism.aid_set import AidScan
from sim_adapters.sim.realism.leg_stats import LabelledScan
from skills.perception.laser.laser_aids import (
    CLASSES,
    NO_PERSON,
    SEGMENT_GAP_M,
    AidTree,
    detect_people,
)  # fmt: skip
from skills.perception.laser.laser_gdif import gdif_features
from skills.perception.laser.laser_segments import JUMP_M, segment, valid_beams

POSITIVE_M = 0.45
IGNORE_M = 0.9
MATCH_M = 0.7
GOAL_ACCURACY = 0.9
AID_TRAIN = (160, 10, 11)
"""Simulated training set: sequences, scans per sequence, seed."""
AID_TEST = (80, 10, 12)
"""Simulated test set (another seed, never trained on)."""


def _rows(scan: Any, centres: list[tuple[np.ndarray, int]]) -> tuple[np.ndarray, np.ndarray]:
    r, a = scan.ranges_m, scan.angles_rad()
    ok = valid_beams(r, scan.range_min_m, scan.range_max_m)
    seg = segment(r, a, ok, JUMP_M, SEGMENT_GAP_M)
    feats, _ = gdif_features(r, a, ok, seg.origin_beams)
    y = np.full(seg.count, NO_PERSON, dtype=np.int64)
    origin = seg.xy[seg.start] if seg.count else np.zeros((0, 2))
    for c, label in centres:
        d = np.hypot(*(origin - c).T)
        ahead = origin[:, 0] * c[1] - origin[:, 1] * c[0] >= 0.0  # the centre at a higher angle
        y[(d < IGNORE_M) & (y == NO_PERSON)] = -1
        y[(d < POSITIVE_M) & ahead] = label
    keep = y >= 0
    return feats[keep], y[keep]


def aid_samples(sim: list[AidScan], real: list[LabelledScan]) -> tuple[np.ndarray, np.ndarray]:
    """GDIF rows and class indices of every origin of ``sim`` and ``real`` scans."""
    xs, ys = [], []
    for s in sim:
        x, y = _rows(s.scan, [(s.centre_m, CLASSES.index(s.label))])
        xs.append(x)
        ys.append(y)
    for ls in real:
        x, y = _rows(ls.scan, [(p.mean(axis=0), 0) for p in ls.people if p.shape[0]])
        xs.append(x)
        ys.append(y)
    return np.concatenate(xs), np.concatenate(ys)


def walking_aid_figure(tree: AidTree, test: list[AidScan]) -> dict[str, Any]:
    """``laser_walking_aid_accuracy`` on simulated test scans (see the module docstring)."""
    k = len(CLASSES)
    confusion = np.zeros((k, k + 1), dtype=np.int64)  # rows true, cols predicted + missed
    for s in test:
        sc = s.scan
        h = detect_people(sc.ranges_m, sc.angles_rad(), sc.range_min_m, sc.range_max_m, tree)
        truth = CLASSES.index(s.label)
        d = np.hypot(*(h.xy_m - s.centre_m).T) if h.xy_m.shape[0] else np.zeros(0)
        m = int(np.argmin(d)) if d.shape[0] else -1
        if m >= 0 and d[m] <= MATCH_M:
            confusion[truth, h.label[m]] += 1
        else:
            confusion[truth, k] += 1
            m = -1
        for j in range(h.xy_m.shape[0]):
            if j != m:
                confusion[NO_PERSON, h.label[j]] += 1
    matched = confusion[:NO_PERSON, :NO_PERSON].sum()
    correct = int(np.trace(confusion[:NO_PERSON, :NO_PERSON]))
    acc = correct / max(int(matched), 1)
    tp = int(matched)
    fp = int(confusion[NO_PERSON, :NO_PERSON].sum())
    people = len(test)
    f1 = 2.0 * tp / max(tp + fp + people, 1)
    return {"value": round(acc, 4), "goal": f">= {GOAL_ACCURACY:g}", "ok": acc >= GOAL_ACCURACY,
            "unit": "share of matched detections with the right walking aid",
            "confusion_rows_true_cols_predicted": {
                CLASSES[i]: dict(zip([*CLASSES[:NO_PERSON], "missed"],
                                     [int(v) for v in np.r_[confusion[i, :NO_PERSON],
                                                            confusion[i, k]]],
                                     strict=True))
                for i in range(k)},
            "detection_f1": round(f1, 4), "test_scans": people, "match_m": MATCH_M}  # fmt: skip
