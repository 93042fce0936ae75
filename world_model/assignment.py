"""Gated optimal assignment: the one association step of the people and laser trackers.

Rows (e.g. observations) are paired with columns (e.g. tracks) so that the summed cost of
the pairs is least, each row and each column used at most once. A pair is *possible* when
its cost is finite and at most ``max_cost`` (the gate); the gate is applied **before** the
assignment: impossible pairs get a finite cost larger than any sum of possible ones, so
scipy's :func:`~scipy.optimize.linear_sum_assignment` first makes as many possible pairs as
it can and, among those, the ones of least summed cost; the impossible pairs it had to
fill in are then dropped.

Thresholding *after* an unconstrained assignment is not the same: the optimum may then use
a pair above the threshold that is dropped afterwards, and so lose a possible pair or choose
a worse one (``tests/world_model/test_wm_assignment.py`` has both cases).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import linear_sum_assignment


def gated_assignment(cost: np.ndarray, max_cost: float = math.inf) -> list[tuple[int, int]]:
    """(row, column) pairs, in row order, of the assignment of least summed cost among the
    pairs whose ``cost`` (rows x columns) is finite and ``<= max_cost``; no other pair is
    ever returned (``nan`` and ``inf`` count as outside the gate)."""
    c = np.asarray(cost, dtype=np.float64)
    if c.ndim != 2:
        raise ValueError(f"gated_assignment: cost must be 2-D, got shape {c.shape}")
    if c.size == 0:
        return []
    ok = np.isfinite(c) & (c <= max_cost)
    if not ok.any():
        return []
    inside = c[ok]
    # negative costs are shifted up to 0 (the same pairs are optimal: every assignment has
    # min(rows, columns) pairs)
    low = min(float(inside.min()), 0.0)
    # an assignment has n pairs, each possible one costing in [0, span] after the shift: a
    # gated pair costing more than n * span can never be preferred to one gated pair fewer
    n = min(c.shape)
    big = (n + 1) * (float(inside.max()) - low) + 1.0
    rows, cols = linear_sum_assignment(np.where(ok, c - low if low < 0 else c, big))
    return [(int(i), int(k)) for i, k in zip(rows, cols, strict=True) if ok[i, k]]
