"""CLEAR-MOT MOTA / ID switches and IDF1 on the ground plane, computed with scipy.

Two implementations of the standard definitions: :func:`score_motmetrics` by py-motmetrics
(the evaluator the benchmark reports) and :func:`score`, written here with scipy, which the
benchmark and tests/test_mot_metrics.py check it against:

- per frame, ground truth and hypotheses closer than ``threshold_m`` may match; last frame's
  matches are kept while still within the threshold, the rest are matched by the optimal
  assignment on distance (Bernardin & Stiefelhagen 2008, CLEAR MOT);
- an ID switch is a ground-truth person matched to another hypothesis than its last match;
- MOTA = 1 - (misses + false positives + ID switches) / ground-truth detections;
- IDF1 = 2 IDTP / (ground-truth detections + hypothesis detections), IDTP from the optimal
  one-to-one mapping of ground-truth ids to hypothesis ids over the whole sequence, a frame
  counting for a pair when both are present and within the threshold (Ristani et al. 2016).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

Detections = Sequence[tuple[int, float, float]]


@dataclass(frozen=True, slots=True)
class MotScores:
    idf1: float
    mota: float
    id_switches: int
    misses: int
    false_positives: int
    gt_detections: int


def score(
    truth: Sequence[Detections], hyp: Sequence[Detections], threshold_m: float = 0.5
) -> MotScores:
    """Scores of per-frame hypotheses ``(track, x, y)`` against ``(person, x, y)`` truth."""
    last: dict[int, int] = {}
    pair_frames: dict[tuple[int, int], int] = defaultdict(int)
    misses = fps = switches = n_gt = n_hyp = 0
    for gt, hy in zip(truth, hyp, strict=True):
        n_gt += len(gt)
        n_hyp += len(hy)
        if not gt or not hy:
            misses += len(gt)
            fps += len(hy)
            continue
        g = np.array([(x, y) for _, x, y in gt])
        h = np.array([(x, y) for _, x, y in hy])
        d = np.linalg.norm(g[:, None] - h[None], axis=2)
        close = d <= threshold_m
        for gi, gj in zip(*np.nonzero(close), strict=True):
            pair_frames[(gt[gi][0], hy[gj][0])] += 1
        hid = {hy[j][0]: j for j in range(len(hy))}
        matched: dict[int, int] = {}
        for i, (pid, _, _) in enumerate(gt):  # keep last frame's matches
            j = hid.get(last.get(pid, -1))
            if j is not None and close[i, j] and j not in matched.values():
                matched[i] = j
        rest_g = [i for i in range(len(gt)) if i not in matched]
        rest_h = [j for j in range(len(hy)) if j not in matched.values()]
        if rest_g and rest_h:
            sub = np.where(close[np.ix_(rest_g, rest_h)], d[np.ix_(rest_g, rest_h)], 1e6)
            for r, c in zip(*linear_sum_assignment(sub), strict=True):
                if sub[r, c] < 1e6:
                    matched[rest_g[r]] = rest_h[c]
        for i, j in matched.items():
            pid, tid = gt[i][0], hy[j][0]
            if pid in last and last[pid] != tid:
                switches += 1
            last[pid] = tid
        misses += len(gt) - len(matched)
        fps += len(hy) - len(matched)
    gids = sorted({p for p, _ in pair_frames})
    hids = sorted({t for _, t in pair_frames})
    idtp = 0
    if gids and hids:
        m = np.zeros((len(gids), len(hids)))
        gi = {g: i for i, g in enumerate(gids)}
        hi = {h: i for i, h in enumerate(hids)}
        for (g, h), n in pair_frames.items():
            m[gi[g], hi[h]] = n
        r, c = linear_sum_assignment(-m)
        idtp = int(m[r, c].sum())
    total = n_gt + n_hyp
    return MotScores(
        idf1=2 * idtp / total if total else 1.0,
        mota=1 - (misses + fps + switches) / n_gt if n_gt else 1.0,
        id_switches=switches, misses=misses, false_positives=fps, gt_detections=n_gt,
    )  # fmt: skip


def score_motmetrics(
    truth: Sequence[Detections], hyp: Sequence[Detections], threshold_m: float = 0.5
) -> MotScores:
    """The same scores computed by py-motmetrics (the standard evaluator the issue names).

    Distances are given to its accumulator directly (pairs over ``threshold_m`` as NaN), so
    its ``distances`` helpers, which call numpy's removed ``asfarray``, are never used.
    """
    import motmetrics as mm

    acc = mm.MOTAccumulator(auto_id=True)
    for gt, hy in zip(truth, hyp, strict=True):
        g = np.array([(x, y) for _, x, y in gt], dtype=float).reshape(-1, 2)
        h = np.array([(x, y) for _, x, y in hy], dtype=float).reshape(-1, 2)
        d = np.linalg.norm(g[:, None] - h[None], axis=2)
        d[d > threshold_m] = np.nan
        acc.update([p for p, _, _ in gt], [t for t, _, _ in hy], d)
    names = ["idf1", "mota", "num_switches", "num_misses", "num_false_positives", "num_objects"]
    row = mm.metrics.create().compute(acc, metrics=names, return_dataframe=False)
    return MotScores(
        idf1=float(row["idf1"]), mota=float(row["mota"]), id_switches=int(row["num_switches"]),
        misses=int(row["num_misses"]), false_positives=int(row["num_false_positives"]),
        gt_detections=int(row["num_objects"]),
    )  # fmt: skip
