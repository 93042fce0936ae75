"""Training samples and the walking-aid figure of the GDIF classifier tree (issue 11).

Samples: every origin point (first beam of a segment, :mod:`skills.perception.laser`'s
segmentation) of a scan gives one GDIF row. An origin whose baseline centre ``C`` (where its
hypothesis would stand, :mod:`skills.perception.laser.laser_hypotheses`) lies within
:data:`POSITIVE_M` of the person's centre takes the person's class; other origins with ``C``
within :data:`IGNORE_M` are left out (their extraction area holds part of the person); all
others are ``no person``. (Labelling by the origin point itself, within 0.45 m of the centre
and at a lower beam angle, gave 78.0 % against 79.9 % on the validation set and trains
origins whose hypotheses stand up to 0.9 m from the person.)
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

POSITIVE_M = 0.5
IGNORE_M = 0.8
MATCH_M = 0.7
GOAL_ACCURACY = 0.9
AID_TRAIN = (800, 4, 11)
"""Simulated training set: sequences, scans per sequence, seed (many people with few scans
each; the choice against 160 x 10 and 2400 x 2 is in docs/laser.md)."""
AID_TEST = (80, 10, 12)
"""Simulated test set (another seed, never trained on, looked at once per choice)."""
AID_VALIDATION = (120, 5, 13)
"""Simulated validation set (a third seed): every training choice was made on it."""


def _rows(scan: Any, centres: list[tuple[np.ndarray, int]]) -> tuple[np.ndarray, np.ndarray]:
    r, a = scan.ranges_m, scan.angles_rad()
    ok = valid_beams(r, scan.range_min_m, scan.range_max_m)
    seg = segment(r, a, ok, JUMP_M, SEGMENT_GAP_M)
    feats, base = gdif_features(r, a, ok, seg.origin_beams)
    y = np.full(seg.count, NO_PERSON, dtype=np.int64)
    for c, label in centres:
        d = np.hypot(*(base - c).T)  # where the origin's hypothesis would stand
        y[(d < IGNORE_M) & (y == NO_PERSON)] = -1
        y[d < POSITIVE_M] = label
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


RANGE_BINS_M = ((0.5, 2.0), (2.0, 4.0), (4.0, 8.0))
"""The issue's range bins for distance invariance [m] (by the person's centre; the first bin
takes any centre nearer, the last any farther)."""


def walking_aid_figure(tree: AidTree, test: list[AidScan]) -> dict[str, Any]:
    """``laser_walking_aid_accuracy`` on simulated test scans (see the module docstring), with
    the same figure per range bin (:data:`RANGE_BINS_M`, by the person's centre)."""
    fig = _figure(tree, test)
    r = np.array([float(np.hypot(*s.centre_m)) for s in test])
    per_bin = {}
    for i, (lo, hi) in enumerate(RANGE_BINS_M):
        last = i == len(RANGE_BINS_M) - 1
        inside = ((r >= lo) | (i == 0)) & ((r < hi) | last)
        sub = _figure(tree, [s for s, k in zip(test, inside, strict=True) if k])
        per_bin[f"{lo:g}-{hi:g}"] = {k: sub[k] for k in ("value", "detection_f1", "test_scans")}
    fig["per_range_m"] = per_bin
    return fig


def _figure(tree: AidTree, test: list[AidScan]) -> dict[str, Any]:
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
