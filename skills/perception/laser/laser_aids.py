"""The seed's decision tree of three binary AdaBoost classifiers on GDIF (Weinrich et al.
2014, Sec. III-C, Fig. 2): ``c1`` legs + walker against wheelchair + no person, then ``c2``
legs against walker, or ``c3`` wheelchair against no person. Each is discrete AdaBoost of
decision trees (:mod:`.laser_boost`) with its threshold at its max F-score on the training
samples. :func:`detect_people` runs it on one scan: segmentation, GDIF of every origin,
classification, and hypotheses fused by covariance intersection (:mod:`.laser_hypotheses`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from skills.perception.laser.laser_boost import BoostedTrees, fit_boosted_trees
from skills.perception.laser.laser_gdif import gdif_features
from skills.perception.laser.laser_hypotheses import Hypotheses, baseline_covariances, fuse
from skills.perception.laser.laser_segments import JUMP_M, segment, valid_beams

CLASSES = ("legs", "walker", "wheelchair", "no person")
LEGS, WALKER, WHEELCHAIR, NO_PERSON = range(4)
SEGMENT_GAP_M = 0.13
"""Neighbouring points farther apart start a new segment (as the leg detectors) [m]."""


def _f1_threshold(score: np.ndarray, positive: np.ndarray) -> float:
    order = np.argsort(-score, kind="stable")
    s, p = score[order], positive[order]
    tp = np.cumsum(p)
    k = np.arange(1, s.shape[0] + 1)
    last = np.r_[s[1:] != s[:-1], True]
    f1 = np.where(last, 2.0 * tp / (k + max(int(p.sum()), 1)), 0.0)
    return float(s[int(np.argmax(f1))])


@dataclass(frozen=True, slots=True)
class AidTree:
    """The three classifiers, each with its own threshold."""

    c1: BoostedTrees
    c2: BoostedTrees
    c3: BoostedTrees

    def classify(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Class index (:data:`CLASSES`) of each row of GDIF ``x`` ``(N, 3n)`` and a person
        score (``c1``'s margin over its threshold for legs / walker, ``c3``'s for wheelchair)."""
        s1 = self.c1.score(x) - self.c1.threshold_score
        s2 = self.c2.score(x) - self.c2.threshold_score
        s3 = self.c3.score(x) - self.c3.threshold_score
        up = s1 >= 0
        label = np.where(up, np.where(s2 >= 0, LEGS, WALKER),
                         np.where(s3 >= 0, WHEELCHAIR, NO_PERSON))  # fmt: skip
        return label.astype(np.int64), np.where(up, s1, s3)

    def save(self, model_dir: Path, meta: dict) -> None:
        for name in ("c1", "c2", "c3"):
            m: BoostedTrees = getattr(self, name)
            m.with_threshold(m.threshold_score, meta).save(model_dir / f"laser_aid_{name}.npz")

    @staticmethod
    def load(model_dir: Path) -> AidTree:
        return AidTree(*(BoostedTrees.load(model_dir / f"laser_aid_{n}.npz")
                         for n in ("c1", "c2", "c3")))  # fmt: skip


def fit_aid_tree(x: np.ndarray, y: np.ndarray, *, n_estimators: int, max_depth: int,
                 seed: int) -> AidTree:  # fmt: skip
    """Train the three classifiers on GDIF rows ``x`` with class indices ``y``."""
    y = np.asarray(y, dtype=np.int64)
    models = []
    for pos, use in (((LEGS, WALKER), None), ((LEGS,), (LEGS, WALKER)),
                     ((WHEELCHAIR,), (WHEELCHAIR, NO_PERSON))):  # fmt: skip
        keep = np.ones(y.shape[0], dtype=bool) if use is None else np.isin(y, use)
        target = np.isin(y[keep], pos)
        m = fit_boosted_trees(x[keep], target, n_estimators=n_estimators, max_depth=max_depth,
                              seed=seed)  # fmt: skip
        models.append(m.with_threshold(_f1_threshold(m.score(x[keep]), target), {}))
    return AidTree(*models)


def detect_people(ranges_m: np.ndarray, angles_rad: np.ndarray, range_min_m: float,
                  range_max_m: float, tree: AidTree) -> Hypotheses:  # fmt: skip
    """Fused person hypotheses (with walking-aid labels) of one scan."""
    ok = valid_beams(ranges_m, range_min_m, range_max_m)
    seg = segment(ranges_m, angles_rad, ok, JUMP_M, SEGMENT_GAP_M)
    feats, centres = gdif_features(ranges_m, angles_rad, ok, seg.origin_beams)
    if seg.count == 0:
        return fuse(np.zeros((0, 2)), np.zeros((0, 2, 2)), np.zeros(0), np.zeros(0), 3)
    label, score = tree.classify(feats)
    person = label != NO_PERSON
    return fuse(centres[person], baseline_covariances(centres[person]), label[person],
                score[person], len(CLASSES) - 1)  # fmt: skip
