"""The planner's A* against the plain per-neighbour loop it replaced (the oracle, kept here):
the same cell paths, bit for bit, with and without a cost field and with many equal-cost
ties (an open grid without costs has many shortest paths: the tie-breaking must match)."""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest
from scipy import ndimage

from sim_adapters.sim.nav.occupancy import OccupancyGrid
from sim_adapters.sim.nav.planner import _astar, obstacle_cost_field

_SQRT2 = math.sqrt(2.0)


def astar_oracle(free, penalty, start, goal):  # type: ignore[no-untyped-def]
    """A* on 8-connected cells, no corner cutting, octile heuristic, ties on (f, h, index)."""
    n_cols = free.shape[1]
    width = n_cols + 2
    passable = bytearray(np.pad(free, 1, constant_values=False).astype(np.uint8).tobytes())
    factor = None
    if penalty is not None:
        factor = (np.pad(penalty, 1, constant_values=0.0) + 1.0).ravel().tolist()
    n = len(passable)
    s = (start[0] + 1) * width + start[1] + 1
    g_idx = (goal[0] + 1) * width + goal[1] + 1
    g_row, g_col = divmod(g_idx, width)
    moves = (
        (1, 1.0, 1, 1),
        (-1, 1.0, -1, -1),
        (width, 1.0, width, width),
        (-width, 1.0, -width, -width),
        (width + 1, _SQRT2, width, 1),
        (width - 1, _SQRT2, width, -1),
        (-width + 1, _SQRT2, -width, 1),
        (-width - 1, _SQRT2, -width, -1),
    )
    g = [math.inf] * n
    parent = [-1] * n
    closed = bytearray(n)
    g[s] = 0.0
    heap = [(0.0, 0.0, s)]
    while heap:
        _, _, cur = heapq.heappop(heap)
        if closed[cur]:
            continue
        if cur == g_idx:
            break
        closed[cur] = 1
        for off, base, o1, o2 in moves:
            nb = cur + off
            if not passable[nb] or closed[nb] or not passable[cur + o1] or not passable[cur + o2]:
                continue
            g_new = g[cur] + (base if factor is None else base * factor[nb])
            if g_new < g[nb]:
                g[nb] = g_new
                parent[nb] = cur
                r, c = divmod(nb, width)
                dr, dc = abs(r - g_row), abs(c - g_col)
                h = dr + dc + (_SQRT2 - 2.0) * min(dr, dc)
                heapq.heappush(heap, (g_new + h, h, nb))
    else:
        return None
    out = []
    cur = g_idx
    while cur != -1:
        r, c = divmod(cur, width)
        out.append((r - 1, c - 1))
        cur = parent[cur]
    return out[::-1]


def _random_grid(rng: np.random.Generator, shape: tuple[int, int]) -> np.ndarray:
    """Free cells: blobs of obstacles (smoothed noise) on an open floor."""
    noise = ndimage.gaussian_filter(rng.uniform(size=shape), 2.0)
    return noise < np.quantile(noise, 0.75)


def _pairs(free: np.ndarray, k: int, rng: np.random.Generator):  # type: ignore[no-untyped-def]
    labels, _ = ndimage.label(free)
    biggest = int(np.argmax(np.bincount(labels.ravel())[1:])) + 1
    rows, cols = np.nonzero(labels == biggest)
    for _ in range(k):
        i, j = rng.integers(0, rows.size, 2)
        yield (int(rows[i]), int(cols[i])), (int(rows[j]), int(cols[j]))


@pytest.mark.parametrize("costs", ["none", "smooth", "few_values"])
def test_the_same_paths_as_the_plain_loop_on_random_grids(costs: str) -> None:
    rng = np.random.default_rng({"none": 1, "smooth": 2, "few_values": 3}[costs])
    for _ in range(4):
        free = _random_grid(rng, (int(rng.integers(30, 60)), int(rng.integers(30, 60))))
        penalty = None
        if costs == "smooth":
            penalty = obstacle_cost_field(OccupancyGrid(0.05, (0.0, 0.0), ~free))
        elif costs == "few_values":  # mostly 0, the rest 0.5: many equal-cost paths
            penalty = np.where(rng.uniform(size=free.shape) < 0.1, 0.5, 0.0)
        for start, goal in _pairs(free, 15, rng):
            got = _astar(free, penalty, start, goal)
            assert got is not None and got[0] == start and got[-1] == goal
            assert got == astar_oracle(free, penalty, start, goal)


def test_an_unreachable_goal_and_the_start_as_goal() -> None:
    free = np.ones((10, 12), dtype=bool)
    free[:, 6] = False
    assert _astar(free, None, (2, 2), (2, 9)) is None
    assert _astar(free, None, (2, 2), (2, 2)) == [(2, 2)]
    # a diagonal between two blocked cells is a corner cut: not taken
    free = np.ones((4, 4), dtype=bool)
    free[1, 2] = free[2, 1] = False
    path = _astar(free, None, (1, 1), (2, 2))
    assert path is not None and len(path) > 2
    assert path == astar_oracle(free, None, (1, 1), (2, 2))
