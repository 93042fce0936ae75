"""Grid path planning: A* over 8-connected cells, then line-of-sight shortcutting.

The planner works on an *inflated* occupancy grid (obstacles grown by the robot
radius), so the robot centre may go anywhere the grid is free. An optional
per-cell cost field makes paths keep away from walls.

Demo: ``python -m sim_adapters.sim.nav.planner`` plans across a toy two-room map.
"""

from __future__ import annotations

import functools
import heapq
import math
from array import array
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from sim_adapters.sim.nav.occupancy import OccupancyGrid

_SQRT2 = math.sqrt(2.0)
# A shortcut may cost this factor more than the path stretch it replaces (absorbs the
# sampling error of the cost estimate; keeps waypoints few without hugging walls).
_COST_SLACK = 1.02


@dataclass(frozen=True, slots=True)
class PlanResult:
    """Outcome of :func:`plan_path`.

    ``path_m`` is ``(P, 2)`` waypoints [m] from the start to the (possibly snapped)
    goal, empty when ``ok`` is False; ``length_m`` is its polyline length; ``reason``
    says why planning failed, or notes an escape/snap on success ("" otherwise).
    """

    ok: bool
    path_m: np.ndarray
    length_m: float
    reason: str


def obstacle_cost_field(
    grid_inflated: OccupancyGrid, weight: float = 4.0, clearance_m: float = 0.5
) -> np.ndarray:
    """Per-cell penalty ``weight * max(0, clearance_m - d)`` with d the distance to obstacles [m].

    Use as ``cost_field`` for :func:`plan_path`: a step of length L into a cell costs
    ``L * (1 + penalty)``, so paths prefer to stay ``clearance_m`` clear of the
    inflated obstacles.
    """
    if weight < 0.0 or clearance_m < 0.0:
        raise ValueError(f"weight and clearance_m must be >= 0, got {weight}, {clearance_m}")
    return weight * np.maximum(0.0, clearance_m - grid_inflated.distance_field_m())


def plan_path(
    grid_inflated: OccupancyGrid,
    start_xy: tuple[float, float] | np.ndarray,
    goal_xy: tuple[float, float] | np.ndarray,
    *,
    cost_field: np.ndarray | None = None,
    goal_tolerance_m: float = 0.0,
) -> PlanResult:
    """Plan a collision-free path for the robot centre from ``start_xy`` to ``goal_xy`` [m].

    - A start inside an obstacle (the robot grazing an inflated wall) escapes to the
      nearest free cell; the path then begins at the true start.
    - A goal inside an obstacle snaps to the nearest free cell centre within
      ``goal_tolerance_m``, else planning fails.
    - ``cost_field`` (grid-shaped, >= 0, e.g. :func:`obstacle_cost_field`) multiplies
      the length of each step into a cell by ``1 + cost``.
    """
    sx, sy = (float(v) for v in np.asarray(start_xy, dtype=np.float64).reshape(2))
    gx, gy = (float(v) for v in np.asarray(goal_xy, dtype=np.float64).reshape(2))
    if not all(math.isfinite(v) for v in (sx, sy, gx, gy)):
        raise ValueError(f"start {(sx, sy)} and goal {(gx, gy)} must be finite")
    if not goal_tolerance_m >= 0.0:
        raise ValueError(f"goal_tolerance_m must be >= 0, got {goal_tolerance_m}")
    occ = grid_inflated.occupied
    penalty = _check_cost_field(cost_field, occ.shape)
    free = ~occ
    free_rows, free_cols = np.nonzero(free)
    if free_rows.shape[0] == 0:
        return _fail("the map has no free space")
    notes: list[str] = []

    # Start: inside the grid; escape to the nearest free cell if blocked.
    s_cell = grid_inflated.world_to_cell(sx, sy)
    if not grid_inflated.in_bounds(*s_cell):
        return _fail(f"start {_fmt(sx, sy)} is outside the map")
    start_blocked = bool(occ[s_cell])
    if start_blocked:
        s_cell, escape_m = _nearest_free(grid_inflated, free_rows, free_cols, sx, sy)
        notes.append(f"start {_fmt(sx, sy)} escaped {escape_m:.2f} m from an obstacle")

    # Goal: snap to a free cell within tolerance if blocked.
    g_cell = grid_inflated.world_to_cell(gx, gy)
    goal_in_map = bool(grid_inflated.in_bounds(*g_cell))
    goal_blocked = not goal_in_map or bool(occ[g_cell])
    end_xy = (gx, gy)
    if goal_blocked:
        g_cell, snap_m = _nearest_free(grid_inflated, free_rows, free_cols, gx, gy)
        if snap_m > goal_tolerance_m:
            where = "is inside an obstacle" if goal_in_map else "is outside the map"
            return _fail(f"goal {_fmt(gx, gy)} {where}")
        end_xy = grid_inflated.cell_to_world(*g_cell)
        notes.append(f"goal {_fmt(gx, gy)} snapped {snap_m:.2f} m to free space")

    # Reachability first (fast, in C): diagonal moves never cut corners, so
    # 4-connected components are exactly the reachable sets.
    labels, _ = ndimage.label(free)
    if labels[s_cell] != labels[g_cell]:
        return _fail(f"no path from {_fmt(sx, sy)} to {_fmt(gx, gy)}")

    cells = _astar(free, penalty, s_cell, g_cell)
    if cells is None:  # cannot happen after the component check; kept as a guard
        return _fail(f"no path from {_fmt(sx, sy)} to {_fmt(gx, gy)}")

    rows = np.array([c[0] for c in cells], dtype=np.float64)
    cols = np.array([c[1] for c in cells], dtype=np.float64)
    xs, ys = grid_inflated.cell_to_world(rows, cols)
    centres = np.column_stack([np.atleast_1d(xs), np.atleast_1d(ys)])
    # Exact start (or the escape cell's centre) and exact end replace the end cells.
    first = centres[0] if start_blocked else np.array([sx, sy])
    pts = np.vstack([first, centres[1:-1], end_xy])
    path = _shortcut(grid_inflated, penalty, pts)
    if start_blocked:
        path = np.vstack([[sx, sy], path])
    path = _dedupe(path)
    return PlanResult(True, path, polyline_length_m(path), "; ".join(notes))


def polyline_length_m(path_m: np.ndarray) -> float:
    """Length of a ``(P, 2)`` polyline [m]."""
    p = np.asarray(path_m, dtype=np.float64)
    if p.shape[0] < 2:
        return 0.0
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T)))


# --------------------------------------------------------------------------- internals


def _fmt(x: float, y: float) -> str:
    return f"({x:.2f}, {y:.2f})"


def _fail(reason: str) -> PlanResult:
    return PlanResult(False, np.zeros((0, 2)), 0.0, reason)


def _check_cost_field(cost_field: np.ndarray | None, shape: tuple[int, ...]) -> np.ndarray | None:
    if cost_field is None:
        return None
    cost = np.asarray(cost_field, dtype=np.float64)
    if cost.shape != shape:
        raise ValueError(f"cost_field shape {cost.shape} does not match the grid shape {shape}")
    if not np.all(np.isfinite(cost)) or np.any(cost < 0.0):
        raise ValueError("cost_field must be finite and >= 0")
    return cost


def _nearest_free(
    grid: OccupancyGrid, free_rows: np.ndarray, free_cols: np.ndarray, x: float, y: float
) -> tuple[tuple[int, int], float]:
    """The free cell whose centre is nearest to ``(x, y)`` and that distance [m]."""
    cx, cy = grid.cell_to_world(free_rows, free_cols)
    d2 = (cx - x) ** 2 + (cy - y) ** 2
    i = int(np.argmin(d2))
    return (int(free_rows[i]), int(free_cols[i])), math.sqrt(float(d2[i]))


@functools.lru_cache(maxsize=8)
def _move_table(width: int) -> tuple[tuple[tuple[int, float], ...], ...]:
    """For each 8-bit mask of possible moves, the (offset, base step cost) of those moves in
    the fixed order of :data:`_MOVES` (the order A* pushes neighbours in)."""
    moves = [(dr * width + dc, base) for dr, dc, base in _MOVES]
    return tuple(tuple(m for k, m in enumerate(moves) if mask >> k & 1) for mask in range(256))


_MOVES = (
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (1, 1, _SQRT2),
    (1, -1, _SQRT2),
    (-1, 1, _SQRT2),
    (-1, -1, _SQRT2),
)
"""(row step, column step, base cost) of the 8 moves, in the order A* tries them."""


def _astar(
    free: np.ndarray,
    penalty: np.ndarray | None,
    start: tuple[int, int],
    goal: tuple[int, int],
) -> list[tuple[int, int]] | None:
    """A* on 8-connected cells (no corner cutting) with the octile heuristic.

    Costs are in cells: 1 per straight step, sqrt(2) per diagonal, each times
    ``1 + penalty`` of the entered cell. Returns the cell sequence start..goal.

    What does not change during the search is computed on arrays first: which of the 8
    moves each cell allows (a bit mask: the cell entered is free and, for a diagonal, both
    cells beside it, so corners are never cut) and every cell's heuristic; the loop then
    only looks up the moves a cell allows. The floating-point operations and the order of
    the heap's pushes are those of the plain per-neighbour loop it replaced, so the paths
    are the same bit for bit (tests/sim_nav/test_nav_astar.py checks against it).
    """
    n_rows, n_cols = free.shape
    width = n_cols + 2  # one blocked border cell on every side removes bounds checks
    flat = np.pad(free, 1, constant_values=False).ravel()
    n = flat.shape[0]
    # bit k of mask[cell]: move k of _MOVES is possible from cell (only ever read for free
    # cells, which are inside the border, so np.roll's wrap-around is never looked at)
    mask = np.zeros(n, dtype=np.uint8)
    for k, (dr, dc, _) in enumerate(_MOVES):
        ok = np.roll(flat, -(dr * width + dc))
        if dr and dc:
            ok = ok & np.roll(flat, -dr * width) & np.roll(flat, -dc)
        mask |= ok.astype(np.uint8) << k
    allowed = mask.tobytes()
    table = _move_table(width)
    s = (start[0] + 1) * width + start[1] + 1
    g_idx = (goal[0] + 1) * width + goal[1] + 1
    g_row, g_col = divmod(g_idx, width)
    # octile distance to the goal, the operations the loop did on Python ints: dr + dc,
    # plus (sqrt(2) - 2) * min(dr, dc)
    dr_a = np.abs(np.arange(n_rows + 2) - g_row)[:, None]
    dc_a = np.abs(np.arange(width) - g_col)[None, :]
    h_a = (dr_a + dc_a).astype(np.float64) + (_SQRT2 - 2.0) * np.minimum(dr_a, dc_a)
    heur = array("d", h_a.tobytes())  # array lookups beat a list's on random access
    g = array("d", [math.inf]) * n
    parent = array("q", [-1]) * n
    closed = bytearray(n)
    g[s] = 0.0
    heap: list[tuple[float, float, int]] = [(0.0, 0.0, s)]
    push, pop = heapq.heappush, heapq.heappop
    found = False
    if penalty is None:
        while heap:
            _, _, cur = pop(heap)
            if closed[cur]:
                continue
            if cur == g_idx:
                found = True
                break
            closed[cur] = 1
            g_cur = g[cur]
            for off, base in table[allowed[cur]]:
                nb = cur + off
                if closed[nb]:
                    continue
                g_new = g_cur + base
                if g_new < g[nb]:
                    g[nb] = g_new
                    parent[nb] = cur
                    h = heur[nb]
                    push(heap, (g_new + h, h, nb))
    else:
        pad_f = np.pad(penalty, 1, constant_values=0.0) + 1.0
        factor = array("d", pad_f.tobytes())
        while heap:
            _, _, cur = pop(heap)
            if closed[cur]:
                continue
            if cur == g_idx:
                found = True
                break
            closed[cur] = 1
            g_cur = g[cur]
            for off, base in table[allowed[cur]]:
                nb = cur + off
                if closed[nb]:
                    continue
                g_new = g_cur + base * factor[nb]
                if g_new < g[nb]:
                    g[nb] = g_new
                    parent[nb] = cur
                    h = heur[nb]
                    push(heap, (g_new + h, h, nb))
    if not found:
        return None
    out: list[tuple[int, int]] = []
    cur = g_idx
    while cur != -1:
        r, c = divmod(cur, width)
        out.append((r - 1, c - 1))
        cur = parent[cur]
    out.reverse()
    return out


def _segment_cost(
    grid: OccupancyGrid, penalty: np.ndarray | None, a: np.ndarray, b: np.ndarray
) -> float:
    """Cost of the straight segment a-b [m]: its length times the mean ``1 + penalty``
    of cells sampled every quarter cell, or ``inf`` if any sample is not free."""
    length = float(math.hypot(b[0] - a[0], b[1] - a[1]))
    n = max(2, math.ceil(length / (0.25 * grid.resolution_m)) + 1)
    t = np.linspace(0.0, 1.0, n)[:, None]
    pts = a[None, :] * (1.0 - t) + b[None, :] * t
    rows, cols = grid.world_to_cell(pts[:, 0], pts[:, 1])
    if not np.all(grid.in_bounds(rows, cols)) or np.any(grid.occupied[rows, cols]):
        return math.inf
    if penalty is None:
        return length
    return length * (1.0 + float(penalty[rows, cols].mean()))


def _shortcut(grid: OccupancyGrid, penalty: np.ndarray | None, pts: np.ndarray) -> np.ndarray:
    """Greedy line-of-sight simplification of a cell path.

    From each kept waypoint, extend the straight segment along the path for as long
    as it stays free and (with a cost field) costs no more than the stretch of path
    it replaces, so shortcuts never pull the path toward walls.
    """
    n = pts.shape[0]
    if n <= 2:
        return pts.copy()
    step = np.hypot(*np.diff(pts, axis=0).T)
    if penalty is not None:
        # Cost of each path step, sampled like _segment_cost so the two compare fairly.
        t = np.linspace(0.0, 1.0, 7)[None, :, None]
        samples = pts[:-1, None, :] * (1.0 - t) + pts[1:, None, :] * t  # (P-1, 7, 2)
        rows, cols = grid.world_to_cell(samples[..., 0], samples[..., 1])
        rows = np.clip(rows, 0, grid.shape[0] - 1)
        cols = np.clip(cols, 0, grid.shape[1] - 1)
        step = step * (1.0 + penalty[rows, cols].mean(axis=1))
    cum = np.concatenate([[0.0], np.cumsum(step)])
    kept = [0]
    anchor = 0
    j = 1
    while j < n - 1:
        # Without a cost field any free shortcut is shorter than the path it replaces.
        budget = math.inf if penalty is None else float(cum[j + 1] - cum[anchor]) * _COST_SLACK
        cost = _segment_cost(grid, penalty, pts[anchor], pts[j + 1])
        if cost < math.inf and cost <= budget:
            j += 1
        else:
            kept.append(j)
            anchor = j
            j += 1
    kept.append(n - 1)
    return pts[kept]


def _dedupe(path: np.ndarray) -> np.ndarray:
    """Drop consecutive duplicate waypoints."""
    if path.shape[0] < 2:
        return path
    step = np.hypot(*np.diff(path, axis=0).T)
    keep = np.concatenate([[True], step > 1e-9])
    return path[keep]


if __name__ == "__main__":
    # Toy demo: two rooms joined by a doorway; plan from one to the other.
    import time

    walls = np.array(
        [
            [0.0, 0.0, 12.0, 0.0, 0.1],
            [12.0, 0.0, 12.0, 10.0, 0.1],
            [12.0, 10.0, 0.0, 10.0, 0.1],
            [0.0, 10.0, 0.0, 0.0, 0.1],
            [6.0, 0.0, 6.0, 4.0, 0.1],  # dividing wall with a 1 m doorway at y = 4..5
            [6.0, 5.0, 6.0, 10.0, 0.1],
        ]
    )
    table = np.array([[2.0, 6.0], [4.0, 6.0], [4.0, 7.0], [2.0, 7.0]])
    grid = OccupancyGrid.from_geometry((0.0, 0.0, 12.0, 10.0), walls, [table], None, 0.05)
    inflated = grid.inflated(0.3)
    t0 = time.perf_counter()
    result = plan_path(inflated, (1.0, 8.5), (11.0, 1.0), cost_field=obstacle_cost_field(inflated))
    elapsed_ms = (time.perf_counter() - t0) * 1e3
    print(f"ok={result.ok} length={result.length_m:.2f} m waypoints={len(result.path_m)}")
    print(f"planned in {elapsed_ms:.1f} ms: {np.round(result.path_m, 2).tolist()}")
