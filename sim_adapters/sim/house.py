"""The arena as the world knows it: doors and their states, named places, seats, furniture,
and the geometry (grids, clearance, collisions) built from them."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from sim_adapters.sim.arena import ArenaGeometry
from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.people import LIE_BESIDE_M, PERSON_RADIUS_M, LyingPlace
from sim_adapters.sim.scenario.schema import ArenaSpec

LYING_SURFACE_M = {"sofa": 0.42, "bed": 0.50}
"""Height of the lying surface of a sofa or bed [m] (at most the piece's height)."""


class House:
    """Ground truth of the arena: door states (live), places, seats and furniture."""

    def __init__(
        self,
        arena: ArenaSpec,
        *,
        robot_radius_m: float,
        resolution_m: float,
        robot_margin_m: float,
    ) -> None:
        self.doors: dict[str, DoorState] = {
            d.name: DoorState(d.name, *d.from_, *d.to, d.open, d.rooms) for d in arena.doors
        }
        self.geometry = ArenaGeometry(
            arena,
            self.doors,
            robot_radius_m=robot_radius_m,
            person_radius_m=PERSON_RADIUS_M,
            resolution_m=resolution_m,
            robot_margin_m=robot_margin_m,
        )
        self._locations = {loc.name: loc.pose for loc in arena.locations}
        self._seats = {
            s.id: (s.at[0], s.at[1], s.facing_rad) for f in arena.furniture for s in f.seats
        }
        self._furniture = {f.name: f for f in arena.furniture}
        self.door_names = tuple(self.doors)

    def place_xyth(self, name: str) -> tuple[float, float, float]:
        try:
            return self._locations[name]
        except KeyError:
            known = ", ".join(sorted(self._locations)) or "none"
            raise KeyError(f"no location {name!r} (known: {known})") from None

    def seat_xyth(self, seat_id: str) -> tuple[float, float, float]:
        return self._seats[seat_id]

    def seat_ids(self) -> Sequence[str]:
        return tuple(self._seats)

    def door(self, name: str) -> DoorState:
        return self.doors[name]

    def closed_doors(self) -> list[str]:
        return self.geometry.closed_doors()

    def walkable(self, x_m: float, y_m: float) -> bool:
        """Whether a person may stand centred at (x, y) (walls, furniture, closed doors)."""
        return self.geometry.people_grid.is_free(x_m, y_m)

    def wall_push(self, x_m: float, y_m: float) -> tuple[float, float, float]:
        """``(clearance_m, away_x, away_y)`` from the nearest wall, furniture or closed door."""
        g = self.geometry
        h = g.resolution_m
        d = g.clearance_m(x_m, y_m)
        gx = g.clearance_m(x_m + h, y_m) - g.clearance_m(x_m - h, y_m)
        gy = g.clearance_m(x_m, y_m + h) - g.clearance_m(x_m, y_m - h)
        n = math.hypot(gx, gy)
        if n < 1e-12:
            return d, 0.0, 0.0
        return d, gx / n, gy / n

    def lying_place(self, furniture: str, near_xy: tuple[float, float]) -> LyingPlace:
        """Lie along the long axis of the piece's footprint, head toward the axis' + end."""
        f = self._furniture[furniture]
        if f.kind not in LYING_SURFACE_M:
            raise ValueError(f"cannot lie on {furniture!r}: a {f.kind} (only sofas and beds)")
        pts = np.asarray(f.polygon(), dtype=np.float64)
        centre = pts.mean(axis=0)
        cov = np.cov((pts - centre).T)
        _, vecs = np.linalg.eigh(cov)
        axis = vecs[:, 1]  # long axis
        side = np.array([-axis[1], axis[0]])
        half_depth = float(np.max(np.abs((pts - centre) @ side)))
        surface = min(LYING_SURFACE_M[f.kind], f.height_m)
        beside = [centre + s * (half_depth + LIE_BESIDE_M) * side for s in (1.0, -1.0)]
        free = [b for b in beside if self.walkable(float(b[0]), float(b[1]))] or beside
        near = np.asarray(near_xy, dtype=np.float64)
        best = min(free, key=lambda b: float(np.hypot(*(b - near))))
        return LyingPlace(
            float(centre[0]), float(centre[1]), math.atan2(axis[1], axis[0]), surface,
            (float(best[0]), float(best[1])),
        )  # fmt: skip
