"""Known-answer tests of the gated optimal assignment shared by the people tracker, the
laser association and the laser tracker: the gate holds before the assignment."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from world_model.assignment import gated_assignment

inf = math.inf


def threshold_after(cost: np.ndarray, max_cost: float) -> list[tuple[int, int]]:
    """The former people-tracker rule: assign unconstrained, then drop pairs above the gate."""
    rows, cols = linear_sum_assignment(cost)
    return [(int(i), int(k)) for i, k in zip(rows, cols, strict=True) if cost[i, k] <= max_cost]


def brute_force(cost: np.ndarray, max_cost: float) -> tuple[int, float]:
    """(most possible pairs, least summed cost with that many) over every matching."""
    n_rows, n_cols = cost.shape
    best = (0, 0.0)
    for k in range(1, min(n_rows, n_cols) + 1):
        for rows in itertools.combinations(range(n_rows), k):
            for cols in itertools.permutations(range(n_cols), k):
                vals = cost[list(rows), list(cols)]
                if np.all(np.isfinite(vals) & (vals <= max_cost)):
                    s = float(vals.sum())
                    if k > best[0] or (k == best[0] and s < best[1]):
                        best = (k, s)
    return best


def test_gating_first_keeps_a_pair_that_thresholding_after_loses() -> None:
    cost = np.array([[0.0, 0.45], [0.45, 0.6]])
    # unconstrained, the diagonal (0.6) beats the anti-diagonal (0.9); 0.6 is then dropped
    assert threshold_after(cost, 0.5) == [(0, 0)]
    assert gated_assignment(cost, 0.5) == [(0, 1), (1, 0)]


def test_gating_first_chooses_the_cheaper_pair_that_thresholding_after_misses() -> None:
    cost = np.array([[0.1, 0.2], [0.3, inf]])
    # unconstrained, row 1 must take column 0 (0.3), which the threshold then drops
    assert threshold_after(np.where(np.isfinite(cost), cost, 1e6), 0.25) == [(0, 1)]
    assert gated_assignment(cost, 0.25) == [(0, 0)]


def test_optimal_not_greedy_and_gated_values() -> None:
    # greedy would take (0, 0) at 1.0 and leave row 1 without a column
    assert gated_assignment(np.array([[1.0, 2.0], [1.2, inf]])) == [(0, 1), (1, 0)]
    assert gated_assignment(np.array([[inf, math.nan]])) == []
    assert gated_assignment(np.array([[0.3, 0.9]]), 0.5) == [(0, 0)]
    assert gated_assignment(np.array([[0.6, 0.9]]), 0.5) == []
    assert gated_assignment(np.zeros((0, 3))) == []
    # the gate is inclusive
    assert gated_assignment(np.array([[0.5]]), 0.5) == [(0, 0)]
    # negative costs: the same optimum as shifted ones
    assert gated_assignment(np.array([[-5.0, -1.0], [-4.0, inf]])) == [(0, 1), (1, 0)]


def test_a_cost_that_is_not_a_matrix_is_an_error() -> None:
    with pytest.raises(ValueError, match="2-D"):
        gated_assignment(np.zeros(3))


def test_most_possible_pairs_then_least_cost_against_brute_force() -> None:
    rng = np.random.default_rng(7)
    differs = 0
    for _ in range(300):
        shape = (int(rng.integers(1, 5)), int(rng.integers(1, 5)))
        cost = rng.uniform(0.0, 1.0, shape)
        cost[rng.uniform(size=shape) < 0.2] = inf
        gate = float(rng.uniform(0.2, 1.0))
        pairs = gated_assignment(cost, gate)
        assert len({i for i, _ in pairs}) == len(pairs) == len({k for _, k in pairs})
        assert all(cost[i, k] <= gate for i, k in pairs)
        n, s = brute_force(cost, gate)
        assert len(pairs) == n
        assert sum(cost[i, k] for i, k in pairs) == pytest.approx(s)
        differs += threshold_after(np.where(np.isfinite(cost), cost, 1e6), gate) != pairs
    assert differs > 0  # the random cases include ones where the two rules disagree
