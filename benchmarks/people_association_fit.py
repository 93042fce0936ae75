"""people_association_fit: the tracker's association weights fitted from labelled data, a
logistic model against gradient boosting (the seed suggests boosting).

Labelled pairs: the tracker (hand-set weights) runs over the development sequences of
:mod:`benchmarks.people_tracking`; at every update, each observation with a pose is paired
with every active track inside the pose gate, with the three terms apart
(:meth:`world_model.people_tracker.PeopleTracker.cost_terms`: pose, colour, face; colour and
face missing where a side has none) and the label "same person" (the observation's person is
the one most of the track's observations so far came from; spurious detections are never the
same). Both models are fitted on the development seeds and scored on the held-out seeds'
pairs (log loss, ROC AUC, and top-1: for each real person's observation whose own track is a
candidate, whether the model ranks it first). The logistic model is linear in the terms, so
its coefficients are weights the tracker's weighted sum can take: the tracker is rerun with
them (each weight the term's coefficient over the three's sum) and its IDF1 compared with
the hand-set weights' on both seed sets (the labels come from a run with the hand-set
weights, :data:`HAND_WEIGHTS`; ``TrackerConfig``'s defaults are this fit's weights).
Boosting has no such weights; it is compared on the pairs only.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import replace

import numpy as np
from sklearn.ensemble import HistGradientBoostingClassifier
from sklearn.linear_model import LogisticRegression
from sklearn.metrics import log_loss, roc_auc_score

from benchmarks._people_sequences import Sequence
from benchmarks.common import Figure
from benchmarks.people_tracking import HELD_OUT_SEEDS, SEEDS, _run, _sequences
from world_model import PeopleModel
from world_model.people_tracker import PeopleTracker, TrackerConfig


def pairs(seq: Sequence, config: TrackerConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(features (N, 3): pose, colour, face costs with nan where missing; labels (N,);
    observation group (N,), one per observation, for top-1) of one sequence."""
    model = PeopleModel()
    tracker = PeopleTracker(model, config)
    owners: dict[int, Counter[int]] = {}
    feats, labels, groups = [], [], []
    group = 0
    for f in seq.frames:
        obs = [o for o in f.observations if o.pose is not None]
        people = [p for o, p in zip(f.observations, f.observed, strict=True) if o.pose is not None]
        tracker.predict_to(f.t_s)
        active = [t.id for t in model.all() if f.t_s - t.last_seen_s <= config.coast_s]
        if obs and active:
            pose, colour, face, gated = tracker.cost_terms(obs, active)
            for i, p in enumerate(people):
                for k, tid in enumerate(active):
                    if gated[i, k] or tid not in owners:
                        continue
                    owner = owners[tid].most_common(1)[0][0]
                    feats.append((pose[i, k], colour[i, k], face[i, k]))
                    labels.append(int(p >= 0 and p == owner))
                    groups.append(group)
                group += 1
        ids = tracker.step(f.observations, f.t_s)
        for p, tid in zip(f.observed, ids, strict=True):
            if tid is not None:
                owners.setdefault(tid, Counter())[p] += 1
    return np.array(feats, dtype=np.float64).reshape(-1, 3), np.array(labels), np.array(groups)


def _dataset(seeds: tuple[int, ...], config: TrackerConfig) -> tuple[np.ndarray, ...]:
    xs, ys, gs = [], [], []
    offset = 0
    for seq in _sequences(seeds):
        x, y, g = pairs(seq, config)
        xs.append(x)
        ys.append(y)
        gs.append(g + offset)
        offset += int(g.max()) + 1 if g.size else 0
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(gs)


def linear_features(x: np.ndarray) -> np.ndarray:
    """The logistic model's inputs: each term (0 where missing) and whether it is there."""
    has = ~np.isnan(x)
    return np.concatenate([np.nan_to_num(x, nan=0.0), has[:, 1:].astype(np.float64)], axis=1)


def top1(p_same: np.ndarray, y: np.ndarray, groups: np.ndarray) -> float:
    """Share of the observations with their own track among the candidates whose most
    probable candidate is that track."""
    hits = total = 0
    for g in np.unique(groups):
        sel = groups == g
        if y[sel].any():
            total += 1
            hits += bool(y[sel][int(np.argmax(p_same[sel]))])
    return hits / max(total, 1)


def _idf1(config: TrackerConfig, seeds: tuple[int, ...]) -> float:
    return float(np.mean([_run(seq, config)[0].idf1 for seq in _sequences(seeds)]))


HAND_WEIGHTS = (0.4, 0.35, 0.4)
"""The weights (pose, colour, face) set by hand before this fit; the labelled pairs come from
a run with them, so the fit does not depend on the tracker's current defaults."""


def run(repeats: int) -> Figure:
    pw, cw, fw = HAND_WEIGHTS
    hand = replace(TrackerConfig(), pose_weight=pw, colour_weight=cw, face_weight=fw)
    x_dev, y_dev, _ = _dataset(SEEDS, hand)
    x_held, y_held, g_held = _dataset(HELD_OUT_SEEDS, hand)
    logistic = LogisticRegression(C=10.0, max_iter=2000).fit(linear_features(x_dev), y_dev)
    boost = HistGradientBoostingClassifier(max_iter=200, learning_rate=0.1, random_state=0)
    boost.fit(x_dev, y_dev)
    scores = {}
    for name, p in (
        ("logistic", logistic.predict_proba(linear_features(x_held))[:, 1]),
        ("boosting", boost.predict_proba(x_held)[:, 1]),
    ):
        scores[name] = {
            "log_loss": round(float(log_loss(y_held, p)), 4),
            "roc_auc": round(float(roc_auc_score(y_held, p)), 4),
            "top1": round(top1(p, y_held, g_held), 4),
        }
    coef = -logistic.coef_[0][:3]  # a higher cost, a lower chance of the same person
    positive = np.maximum(coef, 1e-3)
    w = positive / positive.sum()
    fitted = replace(
        hand, pose_weight=float(w[0]), colour_weight=float(w[1]), face_weight=float(w[2])
    )
    hand_sum = hand.pose_weight + hand.colour_weight + hand.face_weight
    current = TrackerConfig()
    idf1 = {
        "defaults": {
            "weights": [current.pose_weight, current.colour_weight, current.face_weight],
            "dev": round(_idf1(current, SEEDS), 4),
            "held_out": round(_idf1(current, HELD_OUT_SEEDS), 4),
        },
        "hand_weights": {
            "weights": [
                round(v / hand_sum, 3)
                for v in (hand.pose_weight, hand.colour_weight, hand.face_weight)
            ],
            "dev": round(_idf1(hand, SEEDS), 4),
            "held_out": round(_idf1(hand, HELD_OUT_SEEDS), 4),
        },
        "logistic_weights": {
            "weights": [round(float(v), 3) for v in w],
            "dev": round(_idf1(fitted, SEEDS), 4),
            "held_out": round(_idf1(fitted, HELD_OUT_SEEDS), 4),
        },
    }
    better = (
        "logistic"
        if scores["logistic"]["log_loss"] <= scores["boosting"]["log_loss"]
        else "boosting"
    )
    return Figure(
        "people_association_fit",
        idf1["logistic_weights"]["held_out"],
        "compare",
        not math.isnan(idf1["logistic_weights"]["held_out"]),
        "held-out IDF1 with the logistic weights",
        {
            "pairs_dev": int(y_dev.size),
            "pairs_held_out": int(y_held.size),
            "same_share_dev": round(float(y_dev.mean()), 4),
            "pair_scores_held_out": scores,
            "better_on_pairs": better,
            "logistic_coefficients": [round(float(v), 3) for v in logistic.coef_[0]],
            "idf1": idf1,
        },
    )


BENCHMARKS = {"people_association_fit": run}
