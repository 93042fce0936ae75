"""Person hypotheses from leg detections of one scan: legs paired into people.

Legs scoring at least the leg model's threshold are paired greedily, closest pair first,
when their centroids lie within :data:`PAIR_M` (a walking person's feet are at most a stride
apart; the labelled recordings' legs of one person: median 0.2 m, rarely over 0.6 m); the
person is at the pair's midpoint and scores the mean of the two legs' scores. A leg left
unpaired (the other hidden behind it, or both legs seen as one segment) is a person by
itself, at the leg. Each hypothesis gets a position covariance: the leg measurement noise
:data:`LEG_STD_M` plus, for a pair, half the spread between the legs along their line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

PAIR_M = 0.8
LEG_STD_M = 0.1


@dataclass(frozen=True, slots=True)
class People:
    """Hypotheses of one scan: ``xy_m`` ``(p, 2)``, ``scores`` ``(p,)``, ``cov`` ``(p, 2, 2)``
    and ``legs`` ``(p, 2)`` (the indices of each one's legs; -1 for a single leg's second)."""

    xy_m: np.ndarray
    scores: np.ndarray
    cov: np.ndarray
    legs: np.ndarray


def pair_legs(xy_m: np.ndarray, scores: np.ndarray, pair_m: float = PAIR_M) -> People:
    """People from legs ``xy_m`` ``(k, 2)`` [m] with ``scores`` ``(k,)`` (already the legs)."""
    xy = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    sc = np.asarray(scores, dtype=np.float64).reshape(-1)
    k = xy.shape[0]
    d = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
    iu, ju = np.triu_indices(k, 1)
    order = np.argsort(d[iu, ju], kind="stable")
    free = np.ones(k, dtype=bool)
    pairs: list[tuple[int, int]] = []
    for q in order:
        i, j = int(iu[q]), int(ju[q])
        if d[i, j] > pair_m:
            break
        if free[i] and free[j]:
            free[i] = free[j] = False
            pairs.append((i, j))
    legs = np.array(pairs + [(int(i), -1) for i in np.flatnonzero(free)], dtype=np.int64)
    legs = legs.reshape(-1, 2)
    a = legs[:, 0]
    b = np.where(legs[:, 1] >= 0, legs[:, 1], a)
    pos = 0.5 * (xy[a] + xy[b])
    cov = np.tile(LEG_STD_M**2 * np.eye(2), (legs.shape[0], 1, 1))
    half = 0.5 * (xy[b] - xy[a])
    cov += 0.5 * half[:, :, None] * half[:, None, :]
    return People(pos, 0.5 * (sc[a] + sc[b]), cov, legs)
