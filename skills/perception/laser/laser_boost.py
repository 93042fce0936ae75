"""Discrete AdaBoost over decision trees, trained with scikit-learn, run as plain numpy arrays.

:func:`fit_boosted_trees` trains scikit-learn's ``AdaBoostClassifier`` (SAMME, i.e. discrete
AdaBoost for two classes, weak learners ``DecisionTreeClassifier``) and copies its trees into
:class:`BoostedTrees`: padded node arrays evaluated for all samples and trees at once, one
step per tree level (no per-tree Python call). The score is the normalised weighted vote
``sum_t w_t s_t / sum_t w_t`` (half scikit-learn's two-class ``decision_function``), with
``s_t = +1`` where tree ``t`` says positive, else ``-1``.
Models are saved as ``.npz`` of plain arrays (loaded with ``allow_pickle=False``) plus a JSON
string of metadata (command, data split, seed, threshold).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np


class ModelError(ValueError):
    """A model file that is missing or unreadable (one line naming the file)."""


@dataclass(frozen=True, slots=True)
class BoostedTrees:
    """``feature``, ``threshold``, ``left``, ``right``, ``sign``: ``(T, M)`` per tree and node
    (a leaf points to itself and holds its vote ``sign`` +-1); ``weight`` ``(T,)``;
    ``depth``: the deepest leaf's level; ``threshold_score``: the decision threshold on
    :meth:`score` (chosen at max F-score); ``meta``: provenance."""

    feature: np.ndarray
    threshold: np.ndarray
    left: np.ndarray
    right: np.ndarray
    sign: np.ndarray
    weight: np.ndarray
    depth: int
    n_features: int
    threshold_score: float = 0.0
    meta: dict[str, Any] = field(default_factory=dict)
    _flat: tuple[np.ndarray, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # all trees' nodes in one array, children as indices into it (one gather per level)
        t, m = self.feature.shape
        base = (np.arange(t, dtype=np.int64) * m)[:, None]
        flat = (self.feature.ravel().astype(np.int64), self.threshold.ravel().astype(np.float64),
                (self.left + base).ravel(), (self.right + base).ravel(),
                self.sign.ravel().astype(np.float64), base.ravel())  # fmt: skip
        object.__setattr__(self, "_flat", flat)

    def score(self, x: np.ndarray) -> np.ndarray:
        """AdaBoost score in [-1, 1] of each row of ``x`` ``(N, F)`` -> ``(N,)``."""
        x = np.asarray(x, dtype=np.float64)
        if x.ndim != 2 or x.shape[1] != self.n_features:
            raise ValueError(f"expected (N, {self.n_features}) features, got {x.shape}")
        n, nf = x.shape
        feature, threshold, left, right, sign, base = self._flat
        t = base.shape[0]
        node = np.repeat(base, n)
        row = np.tile(np.arange(n, dtype=np.int64) * nf, t)
        xf = np.ascontiguousarray(x).ravel()
        for _ in range(self.depth):
            go_left = xf[row + feature[node]] <= threshold[node]
            node = np.where(go_left, left[node], right[node])
        votes = sign[node].reshape(t, n)
        return (self.weight @ votes) / self.weight.sum()

    def with_threshold(self, threshold: float, meta: dict[str, Any]) -> BoostedTrees:
        return BoostedTrees(self.feature, self.threshold, self.left, self.right, self.sign,
                            self.weight, self.depth, self.n_features, float(threshold),
                            {**self.meta, **meta})  # fmt: skip

    def save(self, path: str | Path) -> None:
        meta = {**self.meta, "threshold_score": self.threshold_score, "depth": self.depth,
                "n_features": self.n_features}  # fmt: skip
        with open(path, "wb") as fh:
            np.savez_compressed(
                fh, feature=self.feature.astype(np.int16), threshold=self.threshold,
                left=self.left.astype(np.int16), right=self.right.astype(np.int16),
                sign=self.sign.astype(np.int8), weight=self.weight,
                meta=np.array(json.dumps(meta, sort_keys=True)),
            )  # fmt: skip

    @staticmethod
    def load(path: str | Path) -> BoostedTrees:
        p = Path(path)
        try:
            with np.load(p, allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                return BoostedTrees(
                    z["feature"].astype(np.int64), z["threshold"].astype(np.float64),
                    z["left"].astype(np.int64), z["right"].astype(np.int64),
                    z["sign"].astype(np.float64), z["weight"].astype(np.float64),
                    int(meta["depth"]), int(meta["n_features"]),
                    float(meta["threshold_score"]), meta,
                )  # fmt: skip
        except FileNotFoundError as e:
            raise ModelError(f"{p}: no such model file") from e
        except Exception as e:  # zip, key or JSON errors
            raise ModelError(f"{p}: not a boosted-trees model ({type(e).__name__}: {e})") from e


def from_sklearn(model: Any) -> BoostedTrees:
    """Copy a fitted two-class SAMME ``AdaBoostClassifier`` of decision trees."""
    trees = [e.tree_ for e in model.estimators_]
    weights = np.asarray(model.estimator_weights_[: len(trees)], dtype=np.float64)
    keep = weights > 0
    trees = [t for t, k in zip(trees, keep, strict=True) if k]
    weights = weights[keep]
    m = max(t.node_count for t in trees)
    shape = (len(trees), m)
    feature = np.zeros(shape, dtype=np.int64)
    thr = np.zeros(shape)
    left = np.tile(np.arange(m), (len(trees), 1))
    right = left.copy()
    sign = np.ones(shape)
    depth = 0
    for k, t in enumerate(trees):
        c = t.node_count
        leaf = t.children_left[:c] < 0
        idx = np.arange(c)
        feature[k, :c] = np.where(leaf, 0, t.feature[:c])
        thr[k, :c] = np.where(leaf, 0.0, t.threshold[:c])
        left[k, :c] = np.where(leaf, idx, t.children_left[:c])
        right[k, :c] = np.where(leaf, idx, t.children_right[:c])
        sign[k, :c] = np.where(t.value[:c, 0, 1] > t.value[:c, 0, 0], 1.0, -1.0)
        depth = max(depth, int(t.max_depth))
    return BoostedTrees(feature, thr, left, right, sign, weights, depth, int(model.n_features_in_))


def fit_boosted_trees(
    x: np.ndarray, y: np.ndarray, *, n_estimators: int, max_depth: int, seed: int
) -> BoostedTrees:
    """Train discrete AdaBoost (SAMME) on ``x`` ``(N, F)``, labels ``y`` in {0, 1}."""
    from sklearn.ensemble import AdaBoostClassifier
    from sklearn.tree import DecisionTreeClassifier

    model = AdaBoostClassifier(
        estimator=DecisionTreeClassifier(max_depth=max_depth, random_state=seed),
        n_estimators=n_estimators,
        random_state=seed,
    )
    model.fit(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.int64))
    return from_sklearn(model)


def max_f1(scores: np.ndarray, positive: np.ndarray, n_positive: int | None = None
           ) -> tuple[float, float]:  # fmt: skip
    """Best F1 over thresholds and the threshold reaching it: ``scores`` of the detections,
    ``positive`` whether each is a true positive, ``n_positive`` the ground-truth count
    (default: the true positives among them)."""
    s = np.asarray(scores, dtype=np.float64)
    tp_flag = np.asarray(positive, dtype=bool)
    total = int(tp_flag.sum()) if n_positive is None else int(n_positive)
    if s.shape[0] == 0 or total == 0:
        return 0.0, float("inf")
    order = np.argsort(-s, kind="stable")
    s, tp_flag = s[order], tp_flag[order]
    tp = np.cumsum(tp_flag)
    k = np.arange(1, s.shape[0] + 1)
    last = np.r_[s[1:] != s[:-1], True]  # a threshold takes all tied scores
    f1 = np.where(last, 2.0 * tp / (k + total), 0.0)
    best = int(np.argmax(f1))
    return float(f1[best]), float(s[best])


def average_precision(scores: np.ndarray, positive: np.ndarray, n_positive: int) -> float:
    """Average precision (area under the precision-recall curve, precision taken at each true
    positive, non-interpolated) of detections ``scores`` with ``positive`` flags against
    ``n_positive`` ground-truth objects."""
    s = np.asarray(scores, dtype=np.float64)
    tp_flag = np.asarray(positive, dtype=bool)
    if s.shape[0] == 0 or n_positive <= 0:
        return 0.0
    tp_flag = tp_flag[np.argsort(-s, kind="stable")]
    tp = np.cumsum(tp_flag)
    precision = tp / np.arange(1, s.shape[0] + 1)
    return float(precision[tp_flag].sum() / n_positive)
