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

from sim_adapters.sim.nav.geometry import as_points, as_polygon, as_segments

ContactKind = Literal["wall", "furniture", "person", "door"]
CONTACT_KINDS: frozenset[str] = frozenset(get_args(ContactKind))
PENETRATION_TOLERANCE_M = 0.01
"""A shape counts as touched when the robot penetrates it by more than this [m]."""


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

    # ------------------------------------------------------------------ doors

    def set_segment_enabled(self, name: str, enabled: bool) -> None:
        """Enable or disable every segment called ``name`` (e.g. a door opening)."""
        idx = self._seg_by_name.get(name)
        if idx is None:
            raise KeyError(f"no collision segment named {name!r}")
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
        """Every shape the robot circle penetrates by more than 1 cm."""
        if not radius_m > 0.0:
            raise ValueError(f"robot radius_m must be positive, got {radius_m}")
        out: list[Contact] = []
        p = np.array([x_m, y_m], dtype=np.float64)
        reach = radius_m - PENETRATION_TOLERANCE_M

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

        if people_xy is not None:
            c = as_points(people_xy, "people_xy")
            r = np.asarray(people_r, dtype=np.float64).reshape(-1)
            if r.shape[0] != c.shape[0] or len(people_names) != c.shape[0]:
                raise ValueError(
                    f"got {c.shape[0]} people but {r.shape[0]} radii and {len(people_names)} names"
                )
            if c.shape[0]:
                diff = c - p
                d = np.sqrt(np.einsum("ij,ij->i", diff, diff))
                for i in np.flatnonzero(d < reach + r).tolist():
                    scale = 1.0 - r[i] / d[i] if d[i] > 0.0 else 0.0
                    out.append(
                        Contact(
                            "person",
                            people_names[i],
                            float(p[0] + diff[i, 0] * scale),
                            float(p[1] + diff[i, 1] * scale),
                        )
                    )
        return out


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
