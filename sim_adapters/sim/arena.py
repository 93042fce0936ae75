"""The arena's static geometry for the simulator: collision shapes, grids and ray targets.

Built once from a scenario's arena; :meth:`ArenaGeometry.update_doors` rebuilds what depends
on which doors are closed (closed doors are obstacles for planning, collisions and rays).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from executive.adapter import ScenarioError
from sim_adapters.sim.doors import DOOR_LEAF_THICKNESS_M, DoorState
from sim_adapters.sim.nav.collision import CollisionWorld
from sim_adapters.sim.nav.geometry import (
    box_edges,
    polygon_edges,
    ray_cast_circles,
    ray_cast_segments,
)
from sim_adapters.sim.nav.occupancy import OccupancyGrid
from sim_adapters.sim.nav.planner import obstacle_cost_field, plan_path
from sim_adapters.sim.scenario.schema import ArenaSpec
from sim_adapters.sim.scenario.shapes import cut_doors

GRID_PAD_M = 1.0
"""Free margin around the arena's outline in the grids [m]."""
PERSON_PLAN_MARGIN_M = 0.02
"""Extra inflation for people's walking grid beyond their radius [m]."""
MAX_GRID_CELLS = 5_000_000
"""Largest occupancy grid built (each grid and cost field is one array of this many cells)."""


class ArenaGeometry:
    """Walls, furniture and doors as collision shapes, occupancy grids and ray targets."""

    def __init__(
        self,
        arena: ArenaSpec,
        doors: Mapping[str, DoorState],
        *,
        robot_radius_m: float,
        person_radius_m: float,
        resolution_m: float = 0.05,
        robot_margin_m: float = 0.05,
    ) -> None:
        self.doors = doors
        self.robot_radius_m = robot_radius_m
        self.person_radius_m = person_radius_m
        self.robot_inflation_m = robot_radius_m + robot_margin_m
        gaps = [(d.from_, d.to) for d in arena.doors]

        # Walls with the doorways cut out, named after the scenario's wall index.
        wall_rows: list[list[float]] = []
        wall_names: list[str] = []
        for i, wall in enumerate(arena.walls):
            for a, b in cut_doors(wall.from_, wall.to, wall.thickness_m, gaps):
                wall_rows.append([a[0], a[1], b[0], b[1], wall.thickness_m])
                wall_names.append(f"wall_{i}")
        walls = np.array(wall_rows, dtype=np.float64).reshape(-1, 5)
        door_rows = np.array(
            [[d.ax, d.ay, d.bx, d.by, DOOR_LEAF_THICKNESS_M] for d in doors.values()],
            dtype=np.float64,
        ).reshape(-1, 5)
        polygons = [np.asarray(f.polygon(), dtype=np.float64) for f in arena.furniture]
        names = [f.name for f in arena.furniture]

        # Collisions: walls and door leaves as thick segments, furniture as polygons.
        segs = np.vstack([walls, door_rows])
        self.collision = CollisionWorld(
            segs[:, :4],
            wall_names + list(doors),
            ["wall"] * len(wall_names) + ["door"] * len(doors),
            polygons,
            names,
            ["furniture"] * len(names),
            seg_thickness_m=segs[:, 4],
        )

        # Grid bounds: everything the arena draws, padded.
        xs = [c for r in wall_rows for c in (r[0], r[2])]
        ys = [c for r in wall_rows for c in (r[1], r[3])]
        for room in arena.rooms:
            xs += [p[0] for p in room.polygon]
            ys += [p[1] for p in room.polygon]
        self.bounds_m = (
            min(xs) - GRID_PAD_M,
            min(ys) - GRID_PAD_M,
            max(xs) + GRID_PAD_M,
            max(ys) + GRID_PAD_M,
        )
        self.resolution_m = resolution_m
        cols = math.ceil((self.bounds_m[2] - self.bounds_m[0]) / resolution_m)
        rows = math.ceil((self.bounds_m[3] - self.bounds_m[1]) / resolution_m)
        if cols * rows > MAX_GRID_CELLS:
            raise ScenarioError(
                f"arena: its grid at {resolution_m:g} m would be {cols:,} x {rows:,} cells, "
                f"over {MAX_GRID_CELLS:,}; use a smaller arena or a coarser grid"
            )
        static = OccupancyGrid.from_geometry(self.bounds_m, walls, polygons, None, resolution_m)
        self.static_grid = static
        """Walls and furniture only, every doorway free: the prior map a robot is given."""
        self._static = static.occupied
        self._origin = static.origin_xy_m
        self._door_masks = {
            name: OccupancyGrid.from_geometry(
                self.bounds_m, door_rows[i : i + 1], (), None, resolution_m
            ).occupied
            for i, name in enumerate(doors)
        }

        # Rays: wall pieces as rectangles, furniture outlines; door leaves added when closed.
        edges = [box_edges((r[0], r[1]), (r[2], r[3]), r[4]) for r in wall_rows]
        edges += [polygon_edges(p) for p in polygons]
        self._static_ray_segments = np.vstack(edges) if edges else np.zeros((0, 4))
        self._door_segments = {
            name: np.array([[d.ax, d.ay, d.bx, d.by]], dtype=np.float64)
            for name, d in doors.items()
        }
        self.update_doors()

    # ------------------------------------------------------------------ doors
    def closed_doors(self) -> list[str]:
        return [name for name, d in self.doors.items() if not d.is_open]

    def update_doors(self) -> None:
        """Rebuild everything that depends on the doors' state."""
        closed = self.closed_doors()
        for name, d in self.doors.items():
            self.collision.set_segment_enabled(name, not d.is_open)
        occ = self._static.copy()
        for name in closed:
            occ |= self._door_masks[name]
        self._occupied = occ
        raw = OccupancyGrid(self.resolution_m, self._origin, occ)
        self.distance_m = raw.distance_field_m()
        self.people_grid = raw.inflated(self.person_radius_m + PERSON_PLAN_MARGIN_M)
        self.people_cost = obstacle_cost_field(self.people_grid)
        self.ray_segments = np.vstack(
            [self._static_ray_segments, *(self._door_segments[n] for n in closed)]
        )

    # ------------------------------------------------------------------ queries
    def clearance_m(self, x_m: float, y_m: float) -> float:
        """Approximate distance to the nearest static obstacle or closed door [m] (0 outside)."""
        res = self.resolution_m
        col = int((x_m - self._origin[0]) // res)
        row = int((y_m - self._origin[1]) // res)
        dist = self.distance_m
        if 0 <= row < dist.shape[0] and 0 <= col < dist.shape[1]:
            return float(dist[row, col])
        return 0.0

    def plan_person(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        tolerance_m: float = 0.6,
        obstacles: np.ndarray | None = None,
    ) -> np.ndarray | None:
        """A walking path for a person, or None if the goal cannot be reached.

        ``obstacles`` ``(K, 3)`` ``[x, y, r]`` are extra round obstacles (the robot).
        """
        if obstacles is None or obstacles.shape[0] == 0:
            grid, cost = self.people_grid, self.people_cost
        else:
            grid = self._with_circles(obstacles).inflated(
                self.person_radius_m + PERSON_PLAN_MARGIN_M
            )
            cost = obstacle_cost_field(grid)
        result = plan_path(grid, start_xy, goal_xy, cost_field=cost, goal_tolerance_m=tolerance_m)
        return result.path_m if result.ok else None

    def _with_circles(self, circles: np.ndarray) -> OccupancyGrid:
        """The raw grid (static shapes, closed doors) plus round obstacles ``[x, y, r]``."""
        extra = OccupancyGrid.from_geometry(
            self.bounds_m, np.zeros((0, 5)), (), circles, self.resolution_m
        ).occupied
        return OccupancyGrid(self.resolution_m, self._origin, self._occupied | extra)

    def ray_range_m(
        self,
        x_m: float,
        y_m: float,
        angle_rad: float,
        max_range_m: float,
        people_xy: np.ndarray | None = None,
        people_r: np.ndarray | None = None,
    ) -> float:
        """Range along one ray to walls, furniture, closed doors and people [m] (inf if none)."""
        origin = np.array([x_m, y_m])
        angles = np.array([angle_rad])
        r = float(ray_cast_segments(origin, angles, self.ray_segments, max_range_m)[0])
        if people_xy is not None and people_xy.shape[0]:
            rp = float(ray_cast_circles(origin, angles, people_xy, people_r, max_range_m)[0])
            r = min(r, rp)
        return r if r <= max_range_m else math.inf
