"""Contacts between the round robot and the world's walls, furniture, doors and people.

A :class:`CollisionWorld` precomputes the static shapes once, so the simulator can
call :meth:`CollisionWorld.contacts` every physics step with a constant number of
numpy operations, independent of how many shapes there are.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from scipy import ndimage

from sim_adapters.sim.nav.geometry import as_points, as_polygon, as_segments
from sim_adapters.sim.nav.occupancy import OccupancyGrid

ContactKind = Literal["wall", "furniture", "person", "door"]
CONTACT_KINDS: frozenset[str] = frozenset(get_args(ContactKind))
PENETRATION_TOLERANCE_M = 0.01
"""A shape counts as touched when the robot penetrates it by more than this [m]."""
_CLEARANCE_RES_M = 0.05  # cell size of the conservative free-space shortcut [m]


@dataclass(frozen=True, slots=True)
class Contact:
    """The robot touching a named shape; ``(x_m, y_m)`` is the shape point nearest the robot."""

    kind: ContactKind
    name: str
    x_m: float
    y_m: float


class CollisionWorld:
    """Static segments (walls, doors; optionally thick) and filled polygons (furniture).

    ``seg_thickness_m`` (``(N,)``, default 0) makes a segment a slab of that width.
    Segments may share a name (a wall made of several pieces); enabling or disabling
    by name affects all of them.
    """

    def __init__(
        self,
        segments: np.ndarray,
        seg_names: Sequence[str],
        seg_kinds: Sequence[str],
        polygons: Sequence[np.ndarray],
        poly_names: Sequence[str],
        poly_kinds: Sequence[str],
        *,
        seg_thickness_m: np.ndarray | None = None,
    ) -> None:
        segs = as_segments(segments, "collision segments")
        n = segs.shape[0]
        if len(seg_names) != n or len(seg_kinds) != n:
            raise ValueError(
                f"got {n} segments but {len(seg_names)} names and {len(seg_kinds)} kinds"
            )
        if len(poly_names) != len(polygons) or len(poly_kinds) != len(polygons):
            raise ValueError(
                f"got {len(polygons)} polygons but {len(poly_names)} names "
                f"and {len(poly_kinds)} kinds"
            )
        for where, kinds in (("seg_kinds", seg_kinds), ("poly_kinds", poly_kinds)):
            bad = sorted({k for k in kinds if k not in CONTACT_KINDS})
            if bad:
                raise ValueError(f"{where} has unknown kinds {bad}; use {sorted(CONTACT_KINDS)}")
        half = np.zeros(n) if seg_thickness_m is None else 0.5 * np.asarray(seg_thickness_m, float)
        if half.shape != (n,) or np.any(half < 0.0):
            raise ValueError(f"seg_thickness_m must be ({n},) and >= 0, got shape {half.shape}")

        self._seg_a = segs[:, :2].copy()
        self._seg_ab = segs[:, 2:] - segs[:, :2]
        len2 = np.einsum("ij,ij->i", self._seg_ab, self._seg_ab)
        self._seg_inv_len2 = np.where(len2 > 0.0, 1.0 / np.where(len2 > 0.0, len2, 1.0), 0.0)
        self._seg_half_t = half
        self._seg_names = list(seg_names)
        self._seg_kinds = list(seg_kinds)
        self._seg_enabled = np.ones(n, dtype=bool)
        self._seg_by_name: dict[str, list[int]] = {}
        for i, name in enumerate(self._seg_names):
            self._seg_by_name.setdefault(name, []).append(i)

        polys = [
            as_polygon(p, f"collision polygon {poly_names[i]!r}") for i, p in enumerate(polygons)
        ]
        self._poly_names = list(poly_names)
        self._poly_kinds = list(poly_kinds)
        self._n_poly = len(polys)
        if polys:
            # Edges in a padded (n_poly, max_vertices) layout; padding edges are far away,
            # zero-length and never straddle, so they change neither distances nor crossings.
            width = max(p.shape[0] for p in polys)
            far = 1e12
            a = np.full((self._n_poly, width, 2), far)
            b = np.full((self._n_poly, width, 2), far)
            for k, poly in enumerate(polys):
                a[k, : poly.shape[0]] = poly
                b[k, : poly.shape[0]] = np.roll(poly, -1, axis=0)
            self._edge_a = a.reshape(-1, 2)
            self._edge_ab = (b - a).reshape(-1, 2)
            e_len2 = np.einsum("ij,ij->i", self._edge_ab, self._edge_ab)
            safe = np.where(e_len2 > 0.0, e_len2, 1.0)
            self._edge_inv_len2 = np.where(e_len2 > 0.0, 1.0 / safe, 0.0)
            dy = self._edge_ab[:, 1]
            self._edge_dy = dy
            self._edge_slope = np.where(
                dy != 0.0, self._edge_ab[:, 0] / np.where(dy != 0, dy, 1), 0
            )
            self._poly_width = width
        self._polys = polys
        self._segs = segs
        self._clearance: _ClearanceField | None = None  # built lazily, reset on door changes

    # ------------------------------------------------------------------ doors

    def set_segment_enabled(self, name: str, enabled: bool) -> None:
        """Enable or disable every segment called ``name`` (e.g. a door opening)."""
        idx = self._seg_by_name.get(name)
        if idx is None:
            raise KeyError(f"no collision segment named {name!r}")
        if np.any(self._seg_enabled[idx] != enabled):
            self._clearance = None  # rebuilt from the enabled segments on the next query
        self._seg_enabled[idx] = enabled

    def segment_enabled(self, name: str) -> bool:
        """True if any segment called ``name`` is enabled."""
        idx = self._seg_by_name.get(name)
        if idx is None:
            raise KeyError(f"no collision segment named {name!r}")
        return bool(self._seg_enabled[idx].any())

    # ------------------------------------------------------------------ queries

    def contacts(
        self,
        x_m: float,
        y_m: float,
        radius_m: float,
        people_xy: np.ndarray | None = None,
        people_r: np.ndarray | None = None,
        people_names: Sequence[str] = (),
    ) -> list[Contact]:
        """Every shape the robot circle penetrates by more than 1 cm.

        Away from the static shapes a precomputed clearance bound skips the exact test,
        so a step in free space costs a few microseconds.
        """
        if not radius_m > 0.0:
            raise ValueError(f"robot radius_m must be positive, got {radius_m}")
        if not (math.isfinite(x_m) and math.isfinite(y_m)):
            raise ValueError(f"robot position must be finite, got ({x_m}, {y_m})")
        out: list[Contact] = []
        if self._clearance is None:
            self._clearance = _ClearanceField(
                self._segs[self._seg_enabled],
                2.0 * self._seg_half_t[self._seg_enabled],
                self._polys,
            )
        if self._clearance.lower_bound_m(x_m, y_m) <= radius_m:
            self._static_contacts(x_m, y_m, radius_m - PENETRATION_TOLERANCE_M, out)
        if people_xy is not None:
            self._people_contacts(x_m, y_m, radius_m, people_xy, people_r, people_names, out)
        return out

    def _static_contacts(self, x_m: float, y_m: float, reach: float, out: list[Contact]) -> None:
        """Exact contacts with the enabled segments and the polygons, appended to ``out``."""
        p = np.array([x_m, y_m], dtype=np.float64)

        if self._seg_a.shape[0]:
            ap = p - self._seg_a
            t = np.clip(np.einsum("ij,ij->i", ap, self._seg_ab) * self._seg_inv_len2, 0.0, 1.0)
            closest = self._seg_a + t[:, None] * self._seg_ab
            diff = p - closest
            d = np.sqrt(np.einsum("ij,ij->i", diff, diff))
            hit = np.flatnonzero((d < reach + self._seg_half_t) & self._seg_enabled)
            for i in hit.tolist():
                out.append(
                    Contact(
                        self._seg_kinds[i],  # type: ignore[arg-type]
                        self._seg_names[i],
                        float(closest[i, 0]),
                        float(closest[i, 1]),
                    )
                )

        if self._n_poly:
            ap = p - self._edge_a
            t = np.clip(np.einsum("ij,ij->i", ap, self._edge_ab) * self._edge_inv_len2, 0.0, 1.0)
            closest = self._edge_a + t[:, None] * self._edge_ab
            diff = p - closest
            d = np.sqrt(np.einsum("ij,ij->i", diff, diff))
            # Even-odd crossing test of the robot centre against every edge at once.
            y1 = self._edge_a[:, 1]
            straddles = (y1 > y_m) != (y1 + self._edge_dy > y_m)
            x_cross = self._edge_a[:, 0] + (y_m - y1) * self._edge_slope
            crossing = straddles & (x_m < x_cross)
            inside = (crossing.reshape(self._n_poly, -1).sum(axis=1) % 2) == 1
            local = d.reshape(self._n_poly, -1).argmin(axis=1)
            best_edge = np.arange(self._n_poly) * self._poly_width + local
            min_d = d[best_edge]
            hit = np.flatnonzero(inside | (min_d < reach))
            for k in hit.tolist():
                e = int(best_edge[k])
                out.append(
                    Contact(
                        self._poly_kinds[k],  # type: ignore[arg-type]
                        self._poly_names[k],
                        float(closest[e, 0]),
                        float(closest[e, 1]),
                    )
                )

    @staticmethod
    def _people_contacts(
        x_m: float,
        y_m: float,
        radius_m: float,
        people_xy: np.ndarray,
        people_r: np.ndarray | None,
        people_names: Sequence[str],
        out: list[Contact],
    ) -> None:
        """Contacts with people (circles), appended to ``out``; contact point on their surface."""
        c = as_points(people_xy, "people_xy")
        r = np.asarray(people_r, dtype=np.float64).reshape(-1)
        if r.shape[0] != c.shape[0] or len(people_names) != c.shape[0]:
            raise ValueError(
                f"got {c.shape[0]} people but {r.shape[0]} radii and {len(people_names)} names"
            )
        reach = radius_m - PENETRATION_TOLERANCE_M
        for (px, py), pr, name in zip(c.tolist(), r.tolist(), people_names, strict=True):
            dx, dy = px - x_m, py - y_m
            d = math.hypot(dx, dy)
            if d < reach + pr:
                scale = 1.0 - pr / d if d > 0.0 else 0.0
                out.append(Contact("person", name, x_m + dx * scale, y_m + dy * scale))


class _ClearanceField:
    """A conservative lower bound on the distance to the static shapes, on a coarse grid.

    Shapes are rasterised so that every shape point lies in an occupied cell; then for
    a point p in cell A, any shape point q in occupied cell B satisfies
    ``|p - q| >= |cA - cB| - sqrt(2) * res``. Outside the grid the bound is 0 (unknown).
    """

    __slots__ = ("_x0", "_y0", "_inv_res", "_rows", "_cols", "_bound")

    def __init__(
        self, segs: np.ndarray, thickness_m: np.ndarray, polys: Sequence[np.ndarray]
    ) -> None:
        res = _CLEARANCE_RES_M
        pts = [segs[:, :2], segs[:, 2:]] + list(polys)
        allp = np.vstack(pts) if sum(len(q) for q in pts) else np.zeros((1, 2))
        x0, y0 = allp.min(axis=0) - 1.0
        x1, y1 = allp.max(axis=0) + 1.0
        seg5 = np.column_stack([segs, thickness_m]) if segs.shape[0] else np.zeros((0, 5))
        grid = OccupancyGrid.from_geometry((x0, y0, x1, y1), seg5, polys, None, res)
        if grid.occupied.any():
            dist = ndimage.distance_transform_edt(~grid.occupied) * res
        else:
            dist = np.full(grid.shape, np.inf)
        self._bound = (dist - math.sqrt(2.0) * res).tolist()
        self._x0, self._y0 = float(x0), float(y0)
        self._inv_res = 1.0 / res
        self._rows, self._cols = grid.shape

    def lower_bound_m(self, x_m: float, y_m: float) -> float:
        """A distance [m] no larger than the true distance from (x, y) to any shape."""
        col = int((x_m - self._x0) * self._inv_res)
        row = int((y_m - self._y0) * self._inv_res)
        if 0 <= row < self._rows and 0 <= col < self._cols and x_m >= self._x0 and y_m >= self._y0:
            return self._bound[row][col]
        return 0.0


def robot_contacts(
    x_m: float,
    y_m: float,
    radius_m: float,
    segments: np.ndarray,
    seg_names: Sequence[str],
    seg_kinds: Sequence[str],
    polygons: Sequence[np.ndarray],
    poly_names: Sequence[str],
    poly_kinds: Sequence[str],
    people_xy: np.ndarray | None = None,
    people_r: np.ndarray | None = None,
    people_names: Sequence[str] = (),
) -> list[Contact]:
    """One-off contact query; build a :class:`CollisionWorld` instead when querying often."""
    if not (radius_m > 0.0 and math.isfinite(radius_m)):
        raise ValueError(f"robot radius_m must be positive, got {radius_m}")
    world = CollisionWorld(segments, seg_names, seg_kinds, polygons, poly_names, poly_kinds)
    return world.contacts(x_m, y_m, radius_m, people_xy, people_r, people_names)
