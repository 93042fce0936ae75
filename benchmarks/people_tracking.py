"""people_tracking_idf1 (with MOTA and ID switches), people_reid_rank1 and
people_tracker_update_ms: the people tracker of ``world_model.people_tracker``.

Sequences: :mod:`benchmarks._people_sequences` (seeded synthetic observations with the
per-frame pipeline's noise; occlusions, crossings, two people in near-identical clothes, two
people leaving for 30-34 s and coming back). Scores: py-motmetrics (CLEAR MOT and IDF1, 0.5 m match
threshold on the floor, distances handed to its accumulator), checked per sequence against
:func:`benchmarks._mot_metrics.score`, an independent scipy implementation of the same
definitions. Baseline on the same sequences: the same tracker with
``appearance=False``, a pose-only (SORT-like) association without re-identification.

Rank-1: at the first observation of a returning person, the lost tracks (the gallery) are
ranked by the tracker's appearance-only re-identification cost; a hit when the best is a
track of that person (most of the track's observations so far came from them).
``tracker_gave_old_track`` is the same test on the track the tracker actually chose.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import replace
from functools import lru_cache

import numpy as np

from benchmarks._mot_metrics import MotScores, score, score_motmetrics
from benchmarks._people_sequences import FACE_DIM, Sequence, make_sequence
from benchmarks.common import Figure, median_of
from world_model import PeopleModel, PersonObservation, Pose2D
from world_model.appearance import FACE_MATCH_DISTANCE
from world_model.people_tracker import PeopleTracker, TrackerConfig
from world_model.person_kalman import PersonKalmanBank

SEEDS = (1, 2, 3, 4, 5, 6)
HELD_OUT_SEEDS = (11, 12, 13, 14, 15, 16)
"""The tracker's parameters were set by hand looking at SEEDS; these were not looked at."""
IDF1_GOAL = 0.90
RANK1_GOAL = 0.95
UPDATE_GOAL_MS = 1.0


@lru_cache(maxsize=4)
def _sequences(seeds: tuple[int, ...] = SEEDS, faces: str = "camera") -> tuple[Sequence, ...]:
    return tuple(make_sequence(s, faces) for s in seeds)


def _run(seq: Sequence, config: TrackerConfig) -> tuple[MotScores, list[bool], list[bool]]:
    model = PeopleModel()
    tracker = PeopleTracker(model, config)
    truth, hyp = [], []
    history: list[tuple[float, int, int]] = []  # (t, person, track)
    pending = {p: back for p, _, back in seq.returns}
    rank1: list[bool] = []
    assigned: list[bool] = []
    for f in seq.frames:
        checks = []
        for i, p in enumerate(f.observed):
            if p in pending and f.t_s >= pending[p]:
                del pending[p]
                tracker.step([], f.t_s)  # forget and predict to this time first
                gallery = [t.id for t in model.all() if f.t_s - t.last_seen_s > config.coast_s]
                if gallery and config.appearance:
                    cost = tracker.reid_costs([f.observations[i]], gallery)[0]
                    best = gallery[int(np.argmin(cost))]
                    rank1.append(_owner(history, best) == p)
                else:
                    rank1.append(False)
                checks.append((i, p))
        ids = tracker.step(f.observations, f.t_s)
        for i, p in checks:
            assigned.append(_owner(history, ids[i]) == p)
        truth.append(f.truth)
        frame_hyp = []
        for p, tid in zip(f.observed, ids, strict=True):
            if tid is None:
                continue
            pose = model.get(tid).pose
            frame_hyp.append((tid, pose.x_m, pose.y_m))
            history.append((f.t_s, p, tid))
        hyp.append(frame_hyp)
    scores = score_motmetrics(truth, hyp)
    own = score(truth, hyp)  # an independent implementation of the same definitions
    if not (abs(own.idf1 - scores.idf1) < 1e-9 and own.id_switches == scores.id_switches):
        raise AssertionError(f"py-motmetrics {scores} and benchmarks._mot_metrics {own} differ")
    return scores, rank1, assigned


def _owner(history: list[tuple[float, int, int]], track: int | None) -> int:
    """The person most of a track's observations so far came from (-2: none)."""
    got = Counter(p for _, p, k in history if k == track)
    return got.most_common(1)[0][0] if got else -2


@lru_cache(maxsize=8)
def _evaluate(
    appearance: bool,
    seeds: tuple[int, ...] = SEEDS,
    faces: str = "camera",
    face_weight: float | None = None,
) -> tuple[list[MotScores], list[bool], list[bool]]:
    cfg = TrackerConfig(appearance=appearance)
    if face_weight is not None:
        cfg = replace(cfg, face_weight=face_weight)
    scores, rank1, assigned = [], [], []
    for seq in _sequences(seeds, faces):
        s, r, a = _run(seq, cfg)
        scores.append(s)
        rank1 += r
        assigned += a
    return scores, rank1, assigned


def _pooled(scores: list[MotScores]) -> dict[str, float]:
    n = sum(s.gt_detections for s in scores)
    return {
        "idf1": round(float(np.mean([s.idf1 for s in scores])), 4),
        "mota": round(1 - sum(s.misses + s.false_positives + s.id_switches for s in scores) / n, 4),
        "id_switches": sum(s.id_switches for s in scores),
        "misses": sum(s.misses for s in scores),
        "false_positives": sum(s.false_positives for s in scores),
        "gt_detections": n,
    }


def _face_rates(faces: str = "camera") -> dict[str, float]:
    """Measured same-person / stranger face-distance rates at the match threshold."""
    by_person: dict[int, list[np.ndarray]] = {}
    for f in _sequences(SEEDS, faces)[0].frames:
        for o, p in zip(f.observations, f.observed, strict=True):
            if o.face_embedding is not None and p >= 0:
                by_person.setdefault(p, []).append(o.face_embedding)
    same, diff = [], []
    people = sorted(by_person)
    for a in people:
        fa = np.array(by_person[a][:40])
        for b in people:
            fb = np.array(by_person[b][:40])
            d = np.linalg.norm(fa[:, None] - fb[None], axis=2)
            if a == b:
                same += list(d[np.triu_indices(len(fa), 1)])
            elif a < b:
                diff += list(d.ravel())
    return {
        "face_same_person_over_threshold": round(
            float(np.mean(np.array(same) >= FACE_MATCH_DISTANCE)), 3
        ),
        "face_strangers_under_threshold": round(
            float(np.mean(np.array(diff) < FACE_MATCH_DISTANCE)), 3
        ),
    }


def _motmetrics_version() -> str:
    import motmetrics

    return str(motmetrics.__version__)


def run_idf1(repeats: int) -> Figure:
    ours, _, _ = _evaluate(True)
    base, _, _ = _evaluate(False)
    held, held_rank1, _ = _evaluate(True, HELD_OUT_SEEDS)
    legacy, _, _ = _evaluate(True, SEEDS, "legacy")
    no_faces, _, _ = _evaluate(True, SEEDS, "camera", 0.0)
    o, b = _pooled(ours), _pooled(base)
    return Figure(
        "people_tracking_idf1",
        o["idf1"],
        f">= {IDF1_GOAL:g}",
        o["idf1"] >= IDF1_GOAL,
        "IDF1 (mean over sequences)",
        {
            "mota": o["mota"], "id_switches": o["id_switches"], "misses": o["misses"],
            "false_positives": o["false_positives"], "gt_detections": o["gt_detections"],
            "baseline_pose_only": b,
            "idf1_vs_baseline": round(o["idf1"] / b["idf1"], 3) if b["idf1"] else None,
            "held_out_seeds": list(HELD_OUT_SEEDS),
            "held_out": _pooled(held),
            "held_out_reid_rank1": round(float(np.mean(held_rank1)), 3),
            "per_sequence_idf1": [round(s.idf1, 3) for s in ours],
            "per_sequence_idf1_baseline": [round(s.idf1, 3) for s in base],
            "sequences": f"synthetic observations, seeds {list(SEEDS)}, 90 s at 10 Hz, 5 people",
            "scorer": f"py-motmetrics {_motmetrics_version()} (CLEAR MOT + IDF1, 0.5 m on the "
            "floor), checked equal per sequence to benchmarks._mot_metrics.score",
            "faces": "the simulated camera's face node (face_codes, dlib's LFW error rates)",
            "face_rates": _face_rates(),
            "without_face_term": _pooled(no_faces),
            "legacy_face_model": {**_pooled(legacy), **_face_rates("legacy")},
        },
    )  # fmt: skip


def run_rank1(repeats: int) -> Figure:
    _, rank1, assigned = _evaluate(True)
    _, _, base_assigned = _evaluate(False)
    value = float(np.mean(rank1)) if rank1 else 0.0
    return Figure(
        "people_reid_rank1",
        value,
        f">= {RANK1_GOAL:g}",
        value >= RANK1_GOAL,
        "rank-1 after 30-34 s away",
        {
            "returns": len(rank1),
            "tracker_gave_old_track": round(float(np.mean(assigned)), 3),
            "baseline_pose_only_gave_old_track": round(float(np.mean(base_assigned)), 3),
        },
    )


def run_update_ms(repeats: int) -> Figure:
    rng = np.random.default_rng(0)
    n = 20
    xy = np.array([(1.0 * (k % 5), 1.2 * (k // 5)) for k in range(n)])
    labs = rng.uniform(0, 80, (n, 2, 3))
    faces = rng.normal(0, 0.05, (n, FACE_DIM))

    def frame(k: int) -> list[PersonObservation]:
        out = []
        for p in range(n):
            x, y = xy[p] + 0.05 * k * np.array([1.0, 0.0]) + rng.normal(0, 0.05, 2)
            out.append(
                PersonObservation(
                    pose=Pose2D(float(x), float(y)),
                    upper_lab=tuple(labs[p, 0]),
                    lower_lab=tuple(labs[p, 1]),
                    face_embedding=faces[p] + rng.normal(0, 0.02, FACE_DIM) if k % 2 else None,
                )  # fmt: skip
            )
        return out

    frames = [frame(k) for k in range(60)]

    def timed(reference: bool) -> float:
        kalman = PersonKalmanBank() if reference else None
        tracker = PeopleTracker(PeopleModel(), kalman=kalman)
        for k in range(10):  # 10 frames in: 20 tracks with face sets
            tracker.step(frames[k], 0.1 * k)
        t = time.process_time()
        for k in range(10, 60):
            tracker.step(frames[k], 0.1 * k)
        assert len(tracker.model) == n
        return 1e3 * (time.process_time() - t) / 50

    ms, samples = median_of(repeats, lambda i: timed(False))
    ref_ms, ref_samples = median_of(repeats, lambda i: timed(True))
    return Figure(
        "people_tracker_update_ms",
        ms,
        f"<= {UPDATE_GOAL_MS:g}",
        ms <= UPDATE_GOAL_MS,
        "CPU ms per step, 20 tracks x 20 observations",
        {
            "samples": [round(s, 3) for s in samples],
            "baseline_filterpy_per_track_ms": round(ref_ms, 3),
            "baseline_samples": [round(s, 3) for s in ref_samples],
            "ratio_to_baseline": round(ms / ref_ms, 3) if ref_ms else None,
            "baseline": "the same tracker with one filterpy KalmanFilter per track "
            "(PersonKalmanBank), measured in the same run",
        },
    )


BENCHMARKS = {
    "people_tracking_idf1": run_idf1,
    "people_reid_rank1": run_rank1,
    "people_tracker_update_ms": run_update_ms,
}
