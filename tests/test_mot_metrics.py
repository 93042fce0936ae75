"""The tracking benchmark's scorers: known answers, and py-motmetrics against our own."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks._mot_metrics import score, score_motmetrics


def _random_sequence(rng: np.random.Generator) -> tuple[list, list]:
    n_gt, n_frames = int(rng.integers(1, 5)), int(rng.integers(5, 40))
    pos = rng.uniform(0, 4, (n_gt, 2))
    truth, hyp = [], []
    for _ in range(n_frames):
        pos += rng.normal(0, 0.15, pos.shape)
        truth.append([(100 + k, *pos[k]) for k in range(n_gt) if rng.random() < 0.9])
        frame, used = [], set()
        for k in range(n_gt):
            tid = k if rng.random() < 0.9 else int(rng.integers(0, 6))
            if rng.random() < 0.85 and tid not in used:
                used.add(tid)
                frame.append((tid, *(pos[k] + rng.normal(0, 0.25, 2))))
        if rng.random() < 0.2:
            frame.append((10 + len(frame), *rng.uniform(0, 4, 2)))
        hyp.append(frame)
    return truth, hyp


def test_known_answer_one_switch_and_one_miss() -> None:
    truth = [[(1, 0.0, 0.0)], [(1, 0.1, 0.0)], [(1, 0.2, 0.0)], [(1, 0.3, 0.0)]]
    hyp = [[(7, 0.0, 0.0)], [(7, 0.1, 0.1)], [(8, 0.2, 0.0)], []]
    for s in (score(truth, hyp), score_motmetrics(truth, hyp)):
        assert s.id_switches == 1 and s.misses == 1 and s.false_positives == 0
        assert s.mota == pytest.approx(1 - 2 / 4)
        assert s.idf1 == pytest.approx(2 * 2 / (4 + 3))  # track 7 owns person 1 for 2 frames


def test_a_hypothesis_beyond_the_threshold_is_a_miss_and_a_false_positive() -> None:
    s = score_motmetrics([[(1, 0.0, 0.0)]], [[(5, 0.6, 0.0)]], threshold_m=0.5)
    assert (s.misses, s.false_positives, s.idf1) == (1, 1, 0.0)


def test_our_scorer_agrees_with_py_motmetrics_on_random_sequences() -> None:
    rng = np.random.default_rng(7)
    for _ in range(60):
        truth, hyp = _random_sequence(rng)
        a, b = score(truth, hyp), score_motmetrics(truth, hyp)
        assert a.idf1 == pytest.approx(b.idf1, abs=1e-12)
        assert a.mota == pytest.approx(b.mota, abs=1e-12)
        assert (a.id_switches, a.misses, a.false_positives) == (
            b.id_switches, b.misses, b.false_positives,
        )  # fmt: skip
