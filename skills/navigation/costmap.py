"""A layered costmap (after Lu et al.'s layered costmaps, as seed 001 stacks them).

Layers, each a ``uint8`` array over one :class:`~skills.navigation.grid.GridSpec`:

- **static**: from the semantic map (prior knowledge): walls and furniture are
  :data:`LETHAL`, cells outside every room are :data:`UNKNOWN`; doorways are free (the
  map does not say whether a door is open; the laser does);
- **obstacle**: :data:`LETHAL` at every laser return of the latest scan(s) (no memory:
  each update starts clear, so a person walking away leaves no ghost);
- **inflation**: grows every lethal cell (static, obstacle, people's bodies) by the robot
  radius plus a 5 cm safety margin to :data:`INSCRIBED` (the robot's centre there would
  touch something), then decays as ``INFLATION_MAX * exp(-decay_per_m * (d - inscribed))``
  up to ``inflation_m`` further, so paths keep off walls where they can;
- **proxemic** (:mod:`skills.navigation.proxemics`): a Gaussian per person reaching 1.2 m,
  the target's own layer left out on request.

The **master** layer is the cell-wise maximum of the layers. Cost units follow ROS
``costmap_2d``: 0 free, 1..252 passable at a price, 253 inscribed, 254 lethal, 255 unknown;
a cell is traversable iff its master cost is below :data:`INSCRIBED`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from executive.port import LaserScan
from skills.navigation.grid import GridSpec, mark_disks, mark_polygon, mark_segments
from skills.navigation.proxemics import PersonState, ProxemicParams, proxemic_layer
from world_model.places import SemanticMap

FREE = 0
INFLATION_MAX = 252
"""Highest passable cost (just outside the inscribed radius)."""
INSCRIBED = 253
"""The robot's centre here would put its footprint on an obstacle: not traversable."""
LETHAL = 254
"""An obstacle."""
UNKNOWN = 255
"""Outside every room of the map: not traversable."""

SOCIAL_WEIGHT = 32.0
"""Planner factor per unit of proxemic cost at its top (252): 1 + 32 * 200 / 252 = 26 at a
person's centre, 20 at 0.45 m, 4.4 just inside 1.2 m with the default Gaussian (tuned on
dev scenes 5000-5039 of the benchmark generator, not on the benchmark's own)."""
INFLATION_WEIGHT = 2.0
"""Planner factor per unit of inflation cost: up to 3 beside the inscribed zone."""

PERSON_BODY_RADIUS_M = 0.27
"""A person's body as an obstacle [m]: 0.25 m (shoulders, arms) plus 2 cm; inflated like any
obstacle (robot radius and safety margin, 0.30 m), so the robot's centre keeps 0.57 m from a
person's: outside their intimate space (0.45 m) with room to spare."""


@dataclass(frozen=True, slots=True)
class InflationParams:
    """Robot radius and a safety margin [m] (together: the inscribed radius, up to which cells
    are :data:`INSCRIBED`) and the decaying band beyond it. The margin absorbs the grid's
    5 cm and the base's own, coarser obstacle check."""

    robot_radius_m: float = 0.25
    safety_m: float = 0.05
    inflation_m: float = 0.35
    decay_per_m: float = 8.0

    @property
    def inscribed_m(self) -> float:
        return self.robot_radius_m + self.safety_m


def map_bounds_m(places: SemanticMap, margin_m: float = 0.5) -> tuple[float, float, float, float]:
    """The box around every room, wall and piece of furniture, plus ``margin_m`` [m]."""
    xs: list[float] = []
    ys: list[float] = []
    for room in places.rooms.values():
        xs += [p[0] for p in room.polygon_m]
        ys += [p[1] for p in room.polygon_m]
    for wall in places.walls:
        xs += [wall.a_m[0], wall.b_m[0]]
        ys += [wall.a_m[1], wall.b_m[1]]
    for piece in places.furniture.values():
        xs += [p[0] for p in piece.footprint_m]
        ys += [p[1] for p in piece.footprint_m]
    if not xs:
        raise ValueError("the semantic map has no rooms, walls or furniture to make a costmap of")
    return (min(xs) - margin_m, min(ys) - margin_m, max(xs) + margin_m, max(ys) + margin_m)


@dataclass(frozen=True, slots=True)
class StaticLayer:
    """The prior map rasterised: ``cost`` (uint8) plus the wall cells alone (for
    line-of-sight checks: furniture does not hide a person, a wall does)."""

    cost: np.ndarray
    walls: np.ndarray


def static_layer(spec: GridSpec, places: SemanticMap) -> StaticLayer:
    """Walls and furniture :data:`LETHAL`, outside every room :data:`UNKNOWN`, else free."""
    in_room = np.zeros(spec.shape, dtype=bool)
    for room in places.rooms.values():
        mark_polygon(spec, room.polygon_m, in_room)
    walls = np.zeros(spec.shape, dtype=bool)
    if places.walls:
        segs = np.array(
            [[w.a_m[0], w.a_m[1], w.b_m[0], w.b_m[1], w.thickness_m] for w in places.walls]
        )
        mark_segments(spec, segs, walls)
    furniture = np.zeros(spec.shape, dtype=bool)
    for piece in places.furniture.values():
        mark_polygon(spec, piece.footprint_m, furniture, grow_m=0.5 * spec.resolution_m)
    cost = np.where(in_room, FREE, UNKNOWN).astype(np.uint8)
    cost[walls | furniture] = LETHAL
    walls.setflags(write=False)
    cost.setflags(write=False)
    return StaticLayer(cost, walls)


def scan_points_m(scan: LaserScan) -> np.ndarray:
    """The scan's valid returns in the map frame [m], shape (N, 2) (inf, -inf, NaN and
    readings outside [range_min, range_max) dropped)."""
    r = np.asarray(scan.ranges_m, dtype=np.float64)
    ok = np.isfinite(r) & (r >= scan.range_min_m) & (r < scan.range_max_m)
    a = scan.angles_rad()[ok]
    local = np.stack([r[ok] * np.cos(a), r[ok] * np.sin(a), np.zeros(a.shape), np.ones(a.shape)])
    world = scan.sensor_pose.matrix() @ local
    return world[:2].T


def obstacle_layer(spec: GridSpec, scans: Iterable[LaserScan]) -> np.ndarray:
    """:data:`LETHAL` at the cell of every valid return of ``scans``, else free."""
    out = np.zeros(spec.shape, dtype=np.uint8)
    for scan in scans:
        pts = scan_points_m(scan)
        rows, cols = spec.to_cell(pts[:, 0], pts[:, 1])
        inside = spec.contains(rows, cols)
        out[rows[inside], cols[inside]] = LETHAL
    return out


def inflation_layer(spec: GridSpec, lethal: np.ndarray, params: InflationParams) -> np.ndarray:
    """Costs from the distance to the nearest ``lethal`` cell (see the module docstring)."""
    if not lethal.any():
        return np.zeros(spec.shape, dtype=np.uint8)
    dist_m = ndimage.distance_transform_edt(~lethal) * spec.resolution_m
    out = np.zeros(spec.shape, dtype=np.uint8)
    beyond = dist_m - params.inscribed_m - 1e-9  # a cell exactly at the radius is inscribed
    band = (beyond > 0.0) & (beyond <= params.inflation_m)
    out[band] = np.round(INFLATION_MAX * np.exp(-params.decay_per_m * beyond[band])).astype(
        np.uint8
    )
    out[beyond <= 0.0] = INSCRIBED
    out[lethal] = LETHAL
    return out


@dataclass
class LayeredCostmap:
    """The layers over one grid and their master. Build with :meth:`from_map`, then feed
    scans and people with :meth:`update`; :meth:`master` combines them."""

    spec: GridSpec
    static: StaticLayer
    inflation_params: InflationParams = field(default_factory=InflationParams)
    proxemic_params: ProxemicParams = field(default_factory=ProxemicParams)
    obstacle: np.ndarray = field(init=False)
    inflation: np.ndarray = field(init=False)
    people: tuple[PersonState, ...] = ()
    obstacle_grow_m: float = 0.0
    """Laser obstacles are grown by this before inflation [m] (a driver keeping further off
    what the laser sees, e.g. when the base's own, coarser check refuses a path)."""

    def __post_init__(self) -> None:
        self.obstacle = np.zeros(self.spec.shape, dtype=np.uint8)
        self.inflation = inflation_layer(
            self.spec, self.static.cost == LETHAL, self.inflation_params
        )

    @classmethod
    def from_map(
        cls,
        places: SemanticMap,
        resolution_m: float = 0.05,
        inflation: InflationParams | None = None,
        proxemics: ProxemicParams | None = None,
        bounds_m: tuple[float, float, float, float] | None = None,
    ) -> LayeredCostmap:
        spec = GridSpec.covering(bounds_m or map_bounds_m(places), resolution_m)
        return cls(
            spec,
            static_layer(spec, places),
            inflation or InflationParams(),
            proxemics or ProxemicParams(),
        )

    def update(self, scans: Sequence[LaserScan] = (), people: Sequence[PersonState] = ()) -> None:
        """Replace the obstacle layer by ``scans`` and the people by ``people``; re-inflate."""
        self.obstacle = obstacle_layer(self.spec, scans)
        self.people = tuple(people)
        seen = self.obstacle == LETHAL
        if self.obstacle_grow_m > 0 and seen.any():
            seen = ndimage.distance_transform_edt(~seen) * self.spec.resolution_m <= (
                self.obstacle_grow_m
            )
        lethal = (self.static.cost == LETHAL) | seen
        if self.people:
            bodies = np.zeros(self.spec.shape, dtype=bool)
            mark_disks(
                self.spec,
                np.array([[p.x_m, p.y_m] for p in self.people]),
                PERSON_BODY_RADIUS_M,
                bodies,
            )
            lethal |= bodies
        self.inflation = inflation_layer(self.spec, lethal, self.inflation_params)

    def proxemic(self, exclude_ids: Iterable[int] = ()) -> np.ndarray:
        """The proxemic layer of every person but those in ``exclude_ids``."""
        skip = set(exclude_ids)
        return proxemic_layer(
            self.spec, [p for p in self.people if p.id not in skip], self.proxemic_params
        )

    def traversal(
        self,
        exclude_ids: Iterable[int] = (),
        social_weight: float = SOCIAL_WEIGHT,
        inflation_weight: float = INFLATION_WEIGHT,
    ) -> np.ndarray:
        """The planner's factor field (see :func:`traversal_from_layers`) without the
        proxemic layers of ``exclude_ids``."""
        prox = self.proxemic(exclude_ids)
        return traversal_from_layers(
            self.master(proxemic=prox), self.inflation, prox, social_weight, inflation_weight
        )

    def master(
        self, exclude_ids: Iterable[int] = (), proxemic: np.ndarray | None = None
    ) -> np.ndarray:
        """Cell-wise maximum of static, obstacle, inflation and proxemic (without the people
        in ``exclude_ids``: the person being approached; or the given proxemic layer)."""
        out = np.maximum(self.static.cost, self.obstacle)
        np.maximum(out, self.inflation, out=out)
        np.maximum(out, self.proxemic(exclude_ids) if proxemic is None else proxemic, out=out)
        return out


def traversal_from_layers(
    master: np.ndarray, inflation: np.ndarray, proxemic: np.ndarray,
    social_weight: float, inflation_weight: float,
) -> np.ndarray:  # fmt: skip
    """The planner's per-cell factor ``1 + w_i * inflation / 252 + w_s * proxemic / 252``
    (``inf`` where the master is not traversable): near walls and inside people's space cost
    extra, at separate rates."""
    band = np.where(inflation < INSCRIBED, inflation, 0).astype(np.float64)
    k = 1.0 + (inflation_weight / INFLATION_MAX) * band
    k += (social_weight / INFLATION_MAX) * proxemic
    k[master >= INSCRIBED] = np.inf
    return k


def traversable(master: np.ndarray) -> np.ndarray:
    """Cells the robot's centre may occupy."""
    return master < INSCRIBED
