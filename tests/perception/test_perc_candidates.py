"""Seed 001's certainty Gamma and the selection of the N best candidates."""

from __future__ import annotations

import numpy as np
import pytest

from skills.perception.camera.candidates import certainty, select_candidates


def detection(confidences: list[float]) -> np.ndarray:
    det = np.zeros((18, 3))
    det[: len(confidences), 2] = confidences
    det[: len(confidences), :2] = 100.0
    return det


def test_certainty_is_the_mean_of_the_detected_parts() -> None:
    assert certainty(detection([0.9, 0.7, 0.8])) == pytest.approx(0.8)
    assert certainty(detection([])) == 0.0
    both = np.stack([detection([0.9, 0.7]), detection([0.2, 0.4, 0.3])])
    assert certainty(both) == pytest.approx([0.8, 0.3])


def test_selection_drops_weak_candidates_and_keeps_the_best_first() -> None:
    dets = np.stack([detection([0.6] * 10), detection([0.3] * 5), detection([0.9] * 12),
                     detection([0.5] * 8), detection([0.7] * 14)])  # fmt: skip
    assert select_candidates(dets).tolist() == [2, 4, 0, 3]  # 0.5 itself is kept
    assert select_candidates(dets, max_people=2).tolist() == [2, 4]
    assert select_candidates(dets, min_certainty=0.65).tolist() == [2, 4]
    assert select_candidates(np.zeros((0, 18, 3))).tolist() == []


def test_selection_rejects_a_malformed_array() -> None:
    with pytest.raises(ValueError, match=r"\(P, 18, 3\)"):
        select_candidates(np.zeros((2, 17, 3)))
    with pytest.raises(ValueError, match="max_people"):
        select_candidates(np.zeros((1, 18, 3)), max_people=-1)
