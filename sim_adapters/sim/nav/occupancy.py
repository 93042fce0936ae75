"""A boolean occupancy grid rasterised from plain geometry, with inflation and distance fields.

Cell ``(row, col)`` covers ``x in [ox + col*res, ox + (col+1)*res)`` and
``y in [oy + row*res, oy + (row+1)*res)``, where ``(ox, oy)`` is the grid origin:
rows index y, columns index x. Everything outside the grid counts as occupied.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import ndimage

from sim_adapters.sim.nav.geometry import (
    as_points,
    as_polygon,
    point_in_polygon,
    point_segment_distance,
    polygon_edges,
)

# Overlaps of area shapes thinner than this [m] do not occupy a cell (avoids
# floating-point ties when a shape's face lies exactly on a cell border).
_TOUCH_M = 1e-9


class OccupancyGrid:
    """Occupied cells of a rectangular map; ``occupied[row, col]`` with row = y, col = x."""

    __slots__ = ("resolution_m", "origin_xy_m", "occupied", "_distance_m")

    def __init__(
        self, resolution_m: float, origin_xy_m: tuple[float, float], occupied: np.ndarray
    ) -> None:
        if not (resolution_m > 0.0 and math.isfinite(resolution_m)):
            raise ValueError(f"grid resolution_m must be positive, got {resolution_m}")
        occ = np.asarray(occupied)
        if occ.ndim != 2 or occ.shape[0] == 0 or occ.shape[1] == 0:
            raise ValueError(f"occupied must be a non-empty 2D array, got shape {occ.shape}")
        if occ.dtype != np.bool_:
            raise ValueError(f"occupied must be a bool array, got dtype {occ.dtype}")
        occ = occ.copy()
        occ.flags.writeable = False
        self.resolution_m = float(resolution_m)
        self.origin_xy_m = (float(origin_xy_m[0]), float(origin_xy_m[1]))
        self.occupied = occ
        self._distance_m: np.ndarray | None = None

    # ------------------------------------------------------------------ construction

    @classmethod
    def from_geometry(
        cls,
        bounds_m: tuple[float, float, float, float],
        segments_with_thickness: np.ndarray,
        polygons: Sequence[np.ndarray] = (),
        circles: np.ndarray | None = None,
        resolution_m: float = 0.05,
    ) -> OccupancyGrid:
        """Rasterise shapes into a grid covering ``bounds_m = (x_min, y_min, x_max, y_max)``.

        ``segments_with_thickness`` is ``(N, 5)``: ``[x1, y1, x2, y2, thickness_m]``;
        ``polygons`` are filled ``(K, 2)`` vertex arrays; ``circles`` is ``(C, 3)``:
        ``[x, y, radius_m]``. The grid is rounded up to whole cells; cells whose centre
        lies outside the bounds are occupied. A cell is occupied when its square overlaps
        a shape, so every point of every shape lies in an occupied cell and thin or
        diagonal walls leave no gaps. A zero-thickness segment occupies every cell it
        touches (both cells when it runs along a cell border); area shapes must overlap
        a cell by more than 1 nm.
        """
        x_min, y_min, x_max, y_max = (float(v) for v in bounds_m)
        if not (x_max > x_min and y_max > y_min):
            raise ValueError(f"bounds_m must be (x_min, y_min, x_max, y_max), got {bounds_m}")
        if not resolution_m > 0.0:
            raise ValueError(f"resolution_m must be positive, got {resolution_m}")
        res = float(resolution_m)
        n_cols = max(1, math.ceil((x_max - x_min) / res - 1e-9))
        n_rows = max(1, math.ceil((y_max - y_min) / res - 1e-9))
        occ = np.zeros((n_rows, n_cols), dtype=bool)
        half = 0.5 * res
        # Bounds that are not whole cells: the last cells' centres may lie outside them.
        occ[:, x_min + (np.arange(n_cols) + 0.5) * res > x_max] = True
        occ[y_min + (np.arange(n_rows) + 0.5) * res > y_max, :] = True

        segs = np.asarray(segments_with_thickness, dtype=np.float64)
        if segs.size == 0:
            segs = np.zeros((0, 5))
        if segs.ndim != 2 or segs.shape[1] != 5:
            raise ValueError(
                "segments_with_thickness must be an (N, 5) array of "
                f"[x1, y1, x2, y2, thickness_m], got {segs.shape}"
            )
        if np.any(segs[:, 4] < 0.0) or not np.all(np.isfinite(segs)):
            raise ValueError("segments_with_thickness has negative or non-finite values")
        for seg in segs:
            rho = 0.5 * seg[4]
            win = _window(occ.shape, x_min, y_min, res, seg[[0, 2]], seg[[1, 3]], rho + res)
            if win is None:
                continue
            rows, cols, centres = win
            hit = _squares_touch_segments(centres, half + _TOUCH_M, seg[None, :4])[:, 0]
            if rho > 0.0:
                hit |= _squares_near_segment(centres, half, seg[:4], rho)
            occ[rows, cols] |= hit.reshape(rows.stop - rows.start, cols.stop - cols.start)

        for i, poly in enumerate(polygons):
            p = as_polygon(poly, f"polygons[{i}]")
            win = _window(occ.shape, x_min, y_min, res, p[:, 0], p[:, 1], res)
            if win is None:
                continue
            rows, cols, centres = win
            hit = point_in_polygon(centres, p)
            edges = polygon_edges(p)
            hit |= _squares_touch_segments(centres, half - _TOUCH_M, edges).any(axis=1)
            occ[rows, cols] |= hit.reshape(rows.stop - rows.start, cols.stop - cols.start)

        circ = np.zeros((0, 3)) if circles is None else np.asarray(circles, dtype=np.float64)
        if circ.size == 0:
            circ = np.zeros((0, 3))
        if circ.ndim != 2 or circ.shape[1] != 3:
            raise ValueError(
                f"circles must be a (C, 3) array of [x, y, radius_m], got {circ.shape}"
            )
        if np.any(circ[:, 2] <= 0.0):
            raise ValueError("circles must have positive radii")
        for cx, cy, r in circ:
            win = _window(occ.shape, x_min, y_min, res, np.array([cx]), np.array([cy]), r + res)
            if win is None:
                continue
            rows, cols, centres = win
            hit = _point_box_distance(np.array([cx, cy]), centres, half) < r - _TOUCH_M
            occ[rows, cols] |= hit.reshape(rows.stop - rows.start, cols.stop - cols.start)
        return cls(res, (x_min, y_min), occ)

    # ------------------------------------------------------------------ geometry

    @property
    def shape(self) -> tuple[int, int]:
        """``(n_rows, n_cols)``."""
        rows, cols = self.occupied.shape
        return int(rows), int(cols)

    @property
    def bounds_m(self) -> tuple[float, float, float, float]:
        """``(x_min, y_min, x_max, y_max)`` covered by the grid [m]."""
        ox, oy = self.origin_xy_m
        rows, cols = self.occupied.shape
        return (ox, oy, ox + cols * self.resolution_m, oy + rows * self.resolution_m)

    def world_to_cell(self, x_m: np.ndarray | float, y_m: np.ndarray | float) -> tuple:
        """``(row, col)`` integer index of the cell containing each point (may lie outside)."""
        col = np.floor(
            (np.asarray(x_m, dtype=np.float64) - self.origin_xy_m[0]) / self.resolution_m
        )
        row = np.floor(
            (np.asarray(y_m, dtype=np.float64) - self.origin_xy_m[1]) / self.resolution_m
        )
        if col.ndim == 0:
            return int(row), int(col)
        return row.astype(np.intp), col.astype(np.intp)

    def cell_to_world(self, row: np.ndarray | int, col: np.ndarray | int) -> tuple:
        """Centre ``(x_m, y_m)`` of each cell."""
        x = self.origin_xy_m[0] + (np.asarray(col, dtype=np.float64) + 0.5) * self.resolution_m
        y = self.origin_xy_m[1] + (np.asarray(row, dtype=np.float64) + 0.5) * self.resolution_m
        if x.ndim == 0:
            return float(x), float(y)
        return x, y

    def in_bounds(self, row: np.ndarray | int, col: np.ndarray | int) -> np.ndarray | bool:
        """True where ``(row, col)`` is a cell of the grid."""
        rows, cols = self.occupied.shape
        ok = (np.asarray(row) >= 0) & (np.asarray(row) < rows)
        ok &= (np.asarray(col) >= 0) & (np.asarray(col) < cols)
        return bool(ok) if np.ndim(ok) == 0 else ok

    def is_free(self, x_m: float, y_m: float) -> bool:
        """True if the point lies in a free cell inside the grid."""
        row, col = self.world_to_cell(x_m, y_m)
        return bool(self.in_bounds(row, col) and not self.occupied[row, col])

    def free_at(self, points_m: np.ndarray) -> np.ndarray:
        """Vectorised :meth:`is_free` for ``(M, 2)`` points: ``(M,)`` bool."""
        p = as_points(points_m)
        row, col = self.world_to_cell(p[:, 0], p[:, 1])
        ok = self.in_bounds(row, col)
        out = np.zeros(p.shape[0], dtype=bool)
        out[ok] = ~self.occupied[row[ok], col[ok]]
        return out

    # ------------------------------------------------------------------ derived grids

    def distance_field_m(self) -> np.ndarray:
        """Distance from each cell centre to the nearest occupied cell centre [m] (0 if occupied).

        The area outside the grid counts as occupied. Computed once and cached (read-only).
        """
        if self._distance_m is None:
            padded = np.pad(self.occupied, 1, constant_values=True)
            dist = ndimage.distance_transform_edt(~padded)[1:-1, 1:-1] * self.resolution_m
            dist.flags.writeable = False
            self._distance_m = dist
        return self._distance_m

    def inflated(self, radius_m: float) -> OccupancyGrid:
        """A new grid where every cell whose centre lies within ``radius_m`` of an occupied
        cell's centre is occupied."""
        if not radius_m >= 0.0:
            raise ValueError(f"inflation radius_m must be >= 0, got {radius_m}")
        grown = self.distance_field_m() <= radius_m + _TOUCH_M  # ties count as inside
        return OccupancyGrid(self.resolution_m, self.origin_xy_m, grown)


def _window(
    shape: tuple[int, int],
    x_min: float,
    y_min: float,
    res: float,
    xs: np.ndarray,
    ys: np.ndarray,
    reach_m: float,
) -> tuple[slice, slice, np.ndarray] | None:
    """Cells whose centres lie in the bounding box of ``xs, ys`` grown by ``reach_m``.

    Returns row and column slices plus the ``(R*C, 2)`` cell centres in row-major order,
    or None if the box misses the grid.
    """
    c0 = max(0, math.floor((float(np.min(xs)) - reach_m - x_min) / res))
    c1 = min(shape[1], math.ceil((float(np.max(xs)) + reach_m - x_min) / res) + 1)
    r0 = max(0, math.floor((float(np.min(ys)) - reach_m - y_min) / res))
    r1 = min(shape[0], math.ceil((float(np.max(ys)) + reach_m - y_min) / res) + 1)
    if c0 >= c1 or r0 >= r1:
        return None
    cx = x_min + (np.arange(c0, c1) + 0.5) * res
    cy = y_min + (np.arange(r0, r1) + 0.5) * res
    gx, gy = np.meshgrid(cx, cy)
    return slice(r0, r1), slice(c0, c1), np.column_stack([gx.ravel(), gy.ravel()])


def _squares_touch_segments(centres: np.ndarray, half_m: float, segs: np.ndarray) -> np.ndarray:
    """Separating-axis test of axis-aligned squares against segments: ``(M, N)`` bool.

    Squares have centres ``(M, 2)`` and half side ``half_m``; touching counts.
    """
    cx, cy = centres[:, 0:1], centres[:, 1:2]
    x1, y1, x2, y2 = segs[:, 0], segs[:, 1], segs[:, 2], segs[:, 3]
    hit = (np.maximum(x1, x2) >= cx - half_m) & (np.minimum(x1, x2) <= cx + half_m)
    hit &= (np.maximum(y1, y2) >= cy - half_m) & (np.minimum(y1, y2) <= cy + half_m)
    nx, ny = y1 - y2, x2 - x1  # segment normal (unnormalised)
    hit &= np.abs(nx * (cx - x1) + ny * (cy - y1)) <= half_m * (np.abs(nx) + np.abs(ny))
    return hit


def _point_box_distance(point: np.ndarray, centres: np.ndarray, half_m: float) -> np.ndarray:
    """Distance from one point to each axis-aligned square: ``(M,)`` [m] (0 inside)."""
    gap = np.maximum(np.abs(centres - point) - half_m, 0.0)
    return np.hypot(gap[:, 0], gap[:, 1])


def _squares_near_segment(
    centres: np.ndarray, half_m: float, seg: np.ndarray, rho_m: float
) -> np.ndarray:
    """True where a square comes closer than ``rho_m`` to the segment (disjoint case).

    The distance between two disjoint convex polygons is attained at a vertex of one
    of them, so checking the square's corners against the segment and the segment's
    end points against the square is exact.
    """
    limit = rho_m - _TOUCH_M
    corners = np.concatenate(
        [centres + (sx * half_m, sy * half_m) for sx in (-1, 1) for sy in (-1, 1)]
    )
    d_corner = point_segment_distance(corners, seg[None, :])[:, 0].reshape(4, -1).min(axis=0)
    near = d_corner < limit
    near |= _point_box_distance(seg[:2], centres, half_m) < limit
    near |= _point_box_distance(seg[2:], centres, half_m) < limit
    return near
