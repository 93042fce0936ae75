"""Least-cost paths on the master costmap: one 8-connected distance field from the robot.

The step cost between neighbouring cells a, b is ``L * (k(a) + k(b)) / 2`` with ``L`` the
step length [m] (``res`` or ``res * sqrt 2``) and ``k = 1 + social_weight * cost / 252``
the traversal factor (``inf`` at or above :data:`~skills.navigation.costmap.INSCRIBED`).
So a path's cost is in *metres of free floor*: one metre through free space costs 1.

The field is computed with scikit-image's :class:`~skimage.graph.MCP_Geometric` (a
Dijkstra in Cython) on a *window* around the start and the targets; a result inside the
window is certified exact when it is no more than the cheapest conceivable path leaving
the window (start to the window's outside to the target, in straight lines at cost 1 per
metre). Callers grow the window until what they need is certified
(:func:`distance_field` does, for its targets). :func:`reference_dijkstra` is a plain
heapq Dijkstra with the same step costs, kept to check and time the library against.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import numpy as np
from skimage.graph import MCP_Geometric

from skills.navigation.costmap import INFLATION_MAX, INSCRIBED
from skills.navigation.grid import GridSpec

DEFAULT_SOCIAL_WEIGHT = 4.0
"""Traversal factor at the highest passable cost is ``1 + 4 = 5``: a metre through the
middle of someone's personal space costs about as much as a 3-4 m detour."""
WAYPOINT_SPACING_M = 0.2


def traversal_factor(
    master: np.ndarray, social_weight: float = DEFAULT_SOCIAL_WEIGHT
) -> np.ndarray:
    """Per-cell factor ``1 + w * cost / 252`` (``inf`` where not traversable)."""
    k = 1.0 + social_weight * (master.astype(np.float64) / INFLATION_MAX)
    k[master >= INSCRIBED] = np.inf
    return k


def coarsen(factor: np.ndarray, spec: GridSpec, k: int) -> tuple[np.ndarray, GridSpec]:
    """The factor field on cells ``k`` times larger: each coarse cell as cheap as its cheapest
    fine cell (optimistic: a coarse path may clip a fine cell of an inflation band, which the
    costmap's safety margin absorbs). Edges are padded with untraversable cells."""
    if k == 1:
        return factor, spec
    rows, cols = -(-factor.shape[0] // k), -(-factor.shape[1] // k)
    padded = np.full((rows * k, cols * k), np.inf)
    padded[: factor.shape[0], : factor.shape[1]] = factor
    coarse = padded[0::k, 0::k].copy()
    for dr in range(k):
        for dc in range(k):
            if dr or dc:
                np.minimum(coarse, padded[dr::k, dc::k], out=coarse)
    return coarse, GridSpec(spec.origin_xy_m, spec.resolution_m * k, (rows, cols))


@dataclass(frozen=True, slots=True)
class DistanceField:
    """Least costs from one start cell over a window of the grid.

    ``cost_m[r, c]`` is the least path cost (metres of free floor) to the cell at window
    index ``(r, c)``, ``inf`` if unreached; ``length_m`` the geometric length [m] of that
    least-cost path (computed on first use: a caller that needs only costs skips it).
    ``rows``/``cols`` place the window in the grid; ``full`` says the window is the whole
    grid (every value exact).
    """

    spec: GridSpec
    rows: slice
    cols: slice
    start: tuple[int, int]
    cost_m: np.ndarray
    step_m: np.ndarray  # flat: length [m] of each cell's step from its predecessor
    parent: np.ndarray  # flat window index of each cell's predecessor (itself at the start)
    _length: list[np.ndarray] = field(default_factory=list, repr=False, compare=False)

    @property
    def length_m(self) -> np.ndarray:
        if not self._length:
            length = _accumulate_along_tree(self.step_m, self.parent)
            ok = np.isfinite(self.cost_m.ravel())
            self._length.append(np.where(ok, length, np.inf).reshape(self.cost_m.shape))
        return self._length[0]

    @property
    def full(self) -> bool:
        return (
            self.rows.start == 0
            and self.cols.start == 0
            and self.rows.stop == self.spec.shape[0]
            and self.cols.stop == self.spec.shape[1]
        )

    def _local(self, row: np.ndarray, col: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r = np.asarray(row) - self.rows.start
        c = np.asarray(col) - self.cols.start
        inside = (r >= 0) & (r < self.cost_m.shape[0]) & (c >= 0) & (c < self.cost_m.shape[1])
        return np.where(inside, r, 0), np.where(inside, c, 0), inside

    def cost_at(self, row: np.ndarray, col: np.ndarray) -> np.ndarray:
        """Least cost to grid cells (``inf`` outside the window or unreached)."""
        r, c, inside = self._local(row, col)
        return np.where(inside, self.cost_m[r, c], np.inf)

    def length_at(self, row: np.ndarray, col: np.ndarray) -> np.ndarray:
        """Geometric length [m] of the least-cost path to grid cells (``inf`` if unknown)."""
        r, c, inside = self._local(row, col)
        return np.where(inside, self.length_m[r, c], np.inf)

    def lower_bound_outside_m(self, row: np.ndarray, col: np.ndarray) -> np.ndarray:
        """For grid cells in the window, the least cost any path from the start that leaves
        the window could have (``inf`` when the window is the whole grid)."""
        res = self.spec.resolution_m
        sr, sc = self.start
        r = np.asarray(row, dtype=np.float64)
        c = np.asarray(col, dtype=np.float64)
        best = np.full(r.shape, np.inf)
        # The centre lines of the first cells outside each side, in cell units.
        sides = []
        if self.rows.start > 0:
            sides.append((0, self.rows.start - 1.0, self.cols.start - 1.0, self.cols.stop + 0.0))
        if self.rows.stop < self.spec.shape[0]:
            sides.append((0, self.rows.stop + 0.0, self.cols.start - 1.0, self.cols.stop + 0.0))
        if self.cols.start > 0:
            sides.append((1, self.cols.start - 1.0, self.rows.start - 1.0, self.rows.stop + 0.0))
        if self.cols.stop < self.spec.shape[1]:
            sides.append((1, self.cols.stop + 0.0, self.rows.start - 1.0, self.rows.stop + 0.0))
        for axis, line, lo, hi in sides:
            # Minimise |s - b| + |b - q| over b on the line: reflect q across it, clamp.
            if axis == 0:  # a row line: b = (line, t)
                a_s, t_s, a_q, t_q = sr, sc, r, c
            else:  # a column line: b = (t, line)
                a_s, t_s, a_q, t_q = sc, sr, c, r
            ds, dq = abs(line - a_s), np.abs(line - a_q)
            frac = ds / np.maximum(ds + dq, 1e-12)
            t = np.clip(t_s + (t_q - t_s) * frac, lo, hi)
            total = np.hypot(line - a_s, t - t_s) + np.hypot(line - a_q, t - t_q)
            best = np.minimum(best, total)
        return best * res

    def path_to(self, row: int, col: int) -> np.ndarray:
        """The least-cost path from the start to a grid cell as (P, 2) cell centres [m]
        (empty if unreached)."""
        r, c, inside = self._local(np.array(row), np.array(col))
        if not bool(inside) or not np.isfinite(self.cost_m[int(r), int(c)]):
            return np.zeros((0, 2))
        width = self.cost_m.shape[1]
        idx = int(r) * width + int(c)
        chain = [idx]
        while self.parent[idx] != idx:
            idx = int(self.parent[idx])
            chain.append(idx)
        chain.reverse()
        flat = np.array(chain)
        x, y = self.spec.to_world(flat // width + self.rows.start, flat % width + self.cols.start)
        return np.stack([x, y], axis=1)


def field_in_window(
    factor: np.ndarray, spec: GridSpec, start: tuple[int, int], rows: slice, cols: slice
) -> DistanceField:
    """The distance field from ``start`` (a grid cell) inside the given window."""
    sub = factor[rows, cols]
    local = (start[0] - rows.start, start[1] - cols.start)
    mcp = MCP_Geometric(sub, fully_connected=True)
    cum, trace = mcp.find_costs([local])
    offsets = np.asarray(mcp.offsets, dtype=np.int64)
    h, w = sub.shape
    # Per offset index: the flat step back to the predecessor and its length [m]; the extra
    # last entry serves traceback -1 (unreached, and the start).
    step_tab = np.append(offsets @ np.array([w, 1]), 0)
    len_tab = np.append(np.hypot(offsets[:, 0], offsets[:, 1]) * spec.resolution_m, 0.0)
    tr = trace.ravel()
    tr = np.where(tr < 0, len(offsets), tr)
    parent = np.arange(h * w) - step_tab[tr]
    parent[local[0] * w + local[1]] = local[0] * w + local[1]
    return DistanceField(spec, rows, cols, start, cum * spec.resolution_m, len_tab[tr], parent)


def _accumulate_along_tree(step_m: np.ndarray, parent: np.ndarray) -> np.ndarray:
    """Sum of ``step_m`` from every node up to its root (pointer jumping, O(n log depth))."""
    acc = step_m.copy()
    p = parent.copy()
    while True:
        pp = p[p]
        if (pp == p).all():
            return acc
        acc += acc[p]
        p = pp


def window_around(spec: GridSpec, cells: np.ndarray, margin_cells: int) -> tuple[slice, slice]:
    """The window holding every (row, col) in ``cells`` plus ``margin_cells`` around them."""
    rows = slice(max(0, int(cells[:, 0].min()) - margin_cells),
                 min(spec.shape[0], int(cells[:, 0].max()) + margin_cells + 1))  # fmt: skip
    cols = slice(max(0, int(cells[:, 1].min()) - margin_cells),
                 min(spec.shape[1], int(cells[:, 1].max()) + margin_cells + 1))  # fmt: skip
    return rows, cols


def distance_field(
    factor: np.ndarray,
    spec: GridSpec,
    start: tuple[int, int],
    targets: np.ndarray,
    margin_m: float = 2.0,
) -> DistanceField:
    """A field from ``start`` whose values at ``targets`` ((T, 2) grid cells) are exact: the
    window grows (doubling its margin) until each target's cost is certified or the window
    is the whole grid."""
    margin = max(1, int(round(margin_m / spec.resolution_m)))
    cells = np.vstack([np.asarray(targets, dtype=np.int64).reshape(-1, 2), [start]])
    while True:
        rows, cols = window_around(spec, cells, margin)
        f = field_in_window(factor, spec, start, rows, cols)
        if f.full:
            return f
        tr, tc = cells[:-1, 0], cells[:-1, 1]
        if np.all(f.cost_at(tr, tc) <= f.lower_bound_outside_m(tr, tc)):
            return f
        margin *= 2


@dataclass(frozen=True, slots=True)
class Plan:
    """A path from the start to a goal cell: ``path_m`` (P, 2) [m], its length [m] and cost
    (metres of free floor); empty with a reason when there is none."""

    path_m: np.ndarray
    length_m: float
    cost_m: float
    reason: str = ""

    @property
    def ok(self) -> bool:
        return len(self.path_m) > 0


def nearest_traversable(
    factor: np.ndarray, spec: GridSpec, x_m: float, y_m: float, within_m: float = 0.5
) -> tuple[int, int] | None:
    """The traversable cell nearest to the point within ``within_m`` (the robot's own cell
    can read as inscribed when it stands close to a wall or person)."""
    row, col = (int(v) for v in spec.to_cell(x_m, y_m))
    if bool(spec.contains(row, col)) and np.isfinite(factor[row, col]):
        return row, col
    reach = int(math.ceil(within_m / spec.resolution_m))
    r0, r1 = max(0, row - reach), min(spec.shape[0], row + reach + 1)
    c0, c1 = max(0, col - reach), min(spec.shape[1], col + reach + 1)
    if r0 >= r1 or c0 >= c1:
        return None
    sub = np.isfinite(factor[r0:r1, c0:c1])
    if not sub.any():
        return None
    rr, cc = np.nonzero(sub)
    d2 = (rr + r0 - row) ** 2 + (cc + c0 - col) ** 2
    i = int(np.argmin(d2))
    if d2[i] * spec.resolution_m**2 > within_m**2:
        return None
    return int(rr[i] + r0), int(cc[i] + c0)


def plan_path(
    factor: np.ndarray, spec: GridSpec, start_xy_m: tuple[float, float],
    goal_xy_m: tuple[float, float],
) -> Plan:  # fmt: skip
    """The least-cost path between two points (each snapped to the centre of the nearest
    traversable cell within 0.5 m when its own cell is not traversable)."""
    start = nearest_traversable(factor, spec, *start_xy_m)
    if start is None:
        return Plan(np.zeros((0, 2)), math.inf, math.inf, "the start is inside an obstacle")
    goal = nearest_traversable(factor, spec, *goal_xy_m)
    if goal is None:
        return Plan(np.zeros((0, 2)), math.inf, math.inf, "the goal is inside an obstacle")
    f = distance_field(factor, spec, start, np.array([goal]))
    cost = float(f.cost_at(np.array(goal[0]), np.array(goal[1])))
    if not math.isfinite(cost):
        return Plan(np.zeros((0, 2)), math.inf, math.inf, "no path to the goal")
    path = f.path_to(*goal)
    # The exact points replace their cells' centres, unless they were snapped to another cell.
    if start == tuple(int(v) for v in spec.to_cell(*start_xy_m)):
        path[0] = start_xy_m
    if goal == tuple(int(v) for v in spec.to_cell(*goal_xy_m)):
        path[-1] = goal_xy_m
    return Plan(path, polyline_length_m(path), cost)


def polyline_length_m(path_m: np.ndarray) -> float:
    """Length of a (P, 2) polyline [m]."""
    if len(path_m) < 2:
        return 0.0
    return float(np.hypot(*np.diff(path_m, axis=0).T).sum())


def thin_waypoints(path_m: np.ndarray, spacing_m: float = WAYPOINT_SPACING_M) -> np.ndarray:
    """Every cell-by-cell path point at least ``spacing_m`` from the previous kept one, plus
    the last point."""
    if len(path_m) <= 2:
        return path_m
    keep = [0]
    last = path_m[0]
    for i in range(1, len(path_m) - 1):
        if math.hypot(*(path_m[i] - last)) >= spacing_m - 1e-9:
            keep.append(i)
            last = path_m[i]
    keep.append(len(path_m) - 1)
    return path_m[keep]


def reference_dijkstra(factor: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Plain heapq Dijkstra over the whole grid with the same step costs (in cell units,
    multiply by the resolution for metres). Slow; for checking and timing only."""
    h, w = factor.shape
    dist = np.full((h, w), np.inf)
    dist[start] = 0.0
    heap = [(0.0, start[0], start[1])]
    steps = [(dr, dc, math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]
    k = factor
    while heap:
        d, r, c = heapq.heappop(heap)
        if d > dist[r, c]:
            continue
        kr = k[r, c]
        for dr, dc, length in steps:
            nr, nc = r + dr, c + dc
            if 0 <= nr < h and 0 <= nc < w:
                kn = k[nr, nc]
                if kn == np.inf:
                    continue
                nd = d + length * 0.5 * (kr + kn)
                if nd < dist[nr, nc]:
                    dist[nr, nc] = nd
                    heapq.heappush(heap, (nd, nr, nc))
    return dist
