"""The simulated 2D laser scanner: a fan of beams cast in a horizontal plane.

The scanner sits ``mount_x_m`` ahead of the base centre, its scan plane ``height_m`` above
the floor, its field of view centred forward. Beams are cast against

- walls, as the outlines of their thick boxes (doorways cut out), and closed door leaves;
- furniture taller than the plane: a solid footprint (``legs: false``) or, for furniture on
  legs, one round leg of :data:`LEG_RADIUS_M` at each footprint corner, inset by
  :data:`LEG_INSET_M` (the table top is above the plane, so only the legs are seen);
- people's legs and walking aids where the plane cuts them (:func:`body.laser_scene`).

The robot's own body is not seen. The static targets (walls, furniture, doors) are built
once per door state; people's are added every scan, and all are cast together, each target
only against the beams in its angular sector. The ideal ranges then get a real scanner's faults
(:mod:`.laser_noise`): mixed pixels where a beam's footprint straddles a depth edge,
Gaussian range noise, quantisation, dropouts and the REP 117 range encoding. The scan holds
only what a driver gives: ranges, angles, limits, stamp and the sensor's pose.

Beam ``i`` points at ``angle_min + i * increment`` in the sensor frame, with ``increment``
the configured resolution, ``round(fov / resolution) + 1`` beams and ``angle_min = -angle_max``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from executive.port import LaserScan, Pose3D
from sim_adapters.sim.body import LaserScene, laser_scene
from sim_adapters.sim.doors import DOOR_LEAF_THICKNESS_M, DoorState
from sim_adapters.sim.scenario.laser_profiles import ARTEFACTS
from sim_adapters.sim.scenario.schema import ArenaSpec, LaserSpec
from sim_adapters.sim.sensors.laser_noise import (
    FaultDraws,
    LaserNoise,
    Straddles,
    apply_faults,
)

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld

LEG_RADIUS_M = 0.025
"""Radius of a furniture leg [m]."""
LEG_INSET_M = 0.03
"""How far a furniture leg's centre is inside both edges at its footprint corner [m]."""
EDGE_MIN_GAP_M = 0.05
"""Neighbouring beams on different objects whose ranges differ by more than this [m] see a
depth edge (where mixed pixels can happen)."""
MAX_FOOTPRINT_BEAMS = 16
"""A footprint is never taken to cover more than this many beams either side of an edge."""
CAST_MARGIN = 1.1
"""Beams are cast this factor beyond ``range_max`` so noise can push returns either way."""
BODY_REACH_M = 1.5
"""No part of a person (or their walking aid) is farther than this from their position [m];
people farther than the cast range plus this are not cut by the plane at all."""

DARK_GRAZING = 0.35
"""How much black clothing raises the incidence cosine below which a leg returns nothing."""
GRAZING_REF_M = 3.0
"""Range at which a leg's grazing threshold is the profile's ``grazing_cos`` [m]; it grows
with the square root of range (a weaker echo needs a steeper incidence)."""
GRAZING_MAX_COS = 0.9

_TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------- the beam fan


@dataclass(frozen=True, slots=True)
class BeamFan:
    """The beams' directions in the sensor frame (x forward, y left) [rad]."""

    count: int
    angle_min_rad: float
    increment_rad: float
    cos: np.ndarray
    sin: np.ndarray
    shifts: np.ndarray
    """Multiples of 2 pi a target's sector is shifted by to meet every beam it covers."""

    @staticmethod
    def from_spec(spec: LaserSpec, offset_beams: float = 0.0) -> BeamFan:
        count = int(round(spec.fov_deg / spec.resolution_deg)) + 1
        inc = math.radians(spec.resolution_deg)
        a0 = (-0.5 * (count - 1) + offset_beams) * inc
        angles = a0 + inc * np.arange(count)
        shifts = [0.0, -_TWO_PI] + ([_TWO_PI] if (count - 1) * inc >= _TWO_PI - 1e-9 else [])
        return BeamFan(count, a0, inc, np.cos(angles), np.sin(angles), np.array(shifts))

    def directions(self, heading_rad: float) -> tuple[np.ndarray, np.ndarray]:
        """Map-frame unit vectors (cos, sin) of the beams for a scanner facing ``heading_rad``."""
        c, s = math.cos(heading_rad), math.sin(heading_rad)
        return c * self.cos - s * self.sin, s * self.cos + c * self.sin

    @property
    def angle_max_rad(self) -> float:
        return self.angle_min_rad + (self.count - 1) * self.increment_rad


# --------------------------------------------------------------------------- targets


@dataclass(frozen=True, slots=True)
class LaserTargets:
    """What the scan plane cuts, in the map frame [m]: segments ``(S, 4)`` [x1, y1, x2, y2]
    and circles ``(C, 3)`` [x, y, r].

    ``one_sided`` (S,): the segment is an edge of a counter-clockwise closed outline, so only
    its outer side is seen (a beam reaches an outline's far side only through its near side);
    other segments (thin bars, wheels) are seen from both sides.
    """

    segments: np.ndarray
    one_sided: np.ndarray
    circles: np.ndarray
    grazing_cos: np.ndarray | None = None
    """Per target (segments, then circles): a beam meeting it at an incidence cosine below
    this returns nothing (people's clothing); ``None``: never."""

    @staticmethod
    def of(
        segments: np.ndarray,
        circles: np.ndarray,
        *,
        one_sided: bool,
        grazing_cos: np.ndarray | None = None,
    ) -> LaserTargets:
        seg = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
        circ = np.asarray(circles, dtype=np.float64).reshape(-1, 3)
        if not math.isfinite(float(seg.sum()) + float(circ.sum())):
            raise ValueError("laser targets contain non-finite coordinates")
        if circ.shape[0] and float(circ[:, 2].min()) <= 0.0:
            raise ValueError("laser target circles need positive radii")
        return LaserTargets(seg, np.full(seg.shape[0], one_sided), circ, grazing_cos)

    @property
    def size(self) -> int:
        return self.segments.shape[0] + self.circles.shape[0]

    def _grazing(self) -> np.ndarray:
        g = self.grazing_cos
        return np.zeros(self.size) if g is None else g

    def plus(self, other: LaserTargets) -> LaserTargets:
        """Both sets in one (this one's segments and circles first)."""
        if other.size == 0:
            return self
        if self.size == 0:
            return other
        grazing = None
        if self.grazing_cos is not None or other.grazing_cos is not None:
            ns, no = self.segments.shape[0], other.segments.shape[0]
            a, b = self._grazing(), other._grazing()
            grazing = np.concatenate([a[:ns], b[:no], a[ns:], b[no:]])
        return LaserTargets(
            np.concatenate([self.segments, other.segments]),
            np.concatenate([self.one_sided, other.one_sided]),
            np.concatenate([self.circles, other.circles]),
            grazing,
        )


def ccw_outline_edges(polygon: np.ndarray) -> np.ndarray:
    """The edges ``(K, 4)`` of a polygon ``(K, 2)`` [m], wound counter-clockwise."""
    p = np.asarray(polygon, dtype=np.float64)
    area2 = float(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))
    if area2 < 0.0:
        p = p[::-1]
    return np.hstack([p, np.roll(p, -1, axis=0)])


def box_outline(a: tuple[float, float], b: tuple[float, float], thickness_m: float) -> np.ndarray:
    """The rectangle ``(4, 2)`` a straight piece from ``a`` to ``b`` of this thickness fills."""
    ax, ay = a
    bx, by = b
    length = math.hypot(bx - ax, by - ay)
    nx, ny = -(by - ay) / length * 0.5 * thickness_m, (bx - ax) / length * 0.5 * thickness_m
    return np.array(
        [(ax - nx, ay - ny), (bx - nx, by - ny), (bx + nx, by + ny), (ax + nx, ay + ny)]
    )


def leg_centres(polygon: np.ndarray, inset_m: float) -> np.ndarray:
    """One leg centre ``(K, 2)`` per footprint corner, ``inset_m`` inside both adjacent edges."""
    edges = ccw_outline_edges(polygon)
    d = edges[:, 2:] - edges[:, :2]
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    inward = np.column_stack([-d[:, 1], d[:, 0]])  # left of a CCW edge
    n_in, n_out = np.roll(inward, 1, axis=0), inward  # edge ending at / starting from vertex
    denom = 1.0 + np.einsum("ij,ij->i", n_in, n_out)
    return edges[:, :2] + inset_m * (n_in + n_out) / denom[:, None]


def static_targets(arena: ArenaSpec, doors: Iterable[DoorState], height_m: float) -> LaserTargets:
    """Walls, closed door leaves and furniture cut by the plane at ``height_m`` [m]: their
    outlines as closed segments, furniture legs as circles."""
    outlines = [box_outline(a, b, t) for a, b, t in arena.wall_segments()]
    outlines += [
        box_outline((d.ax, d.ay), (d.bx, d.by), DOOR_LEAF_THICKNESS_M)
        for d in doors
        if not d.is_open
    ]
    legs: list[np.ndarray] = []
    for f in arena.furniture:
        if f.height_m <= height_m:
            continue  # entirely below the scan plane
        poly = np.asarray(f.polygon(), dtype=np.float64)
        if f.legs:
            legs.append(leg_centres(poly, LEG_INSET_M))
        else:
            outlines.append(poly)
    segs = np.vstack([ccw_outline_edges(p) for p in outlines]) if outlines else np.zeros((0, 4))
    centres = np.vstack(legs) if legs else np.zeros((0, 2))
    circles = np.column_stack([centres, np.full(centres.shape[0], LEG_RADIUS_M)])
    return LaserTargets.of(segs, circles, one_sided=True)


# --------------------------------------------------------------------------- casting


@dataclass(frozen=True, slots=True)
class FanHits:
    """Ideal ranges of one fan against one target set.

    ``range_m`` (N,) [m], ``inf`` where nothing was hit; ``target`` (N,) the index of the
    target hit (segments first, then circles), -1 for none; ``lo_rad``/``hi_rad`` (T,) each
    target's angular extent, counter-clockwise, measured from the fan's first beam [rad]
    (meaningful for the targets hit).
    """

    range_m: np.ndarray
    target: np.ndarray
    lo_rad: np.ndarray
    hi_rad: np.ndarray
    directions: tuple[np.ndarray, np.ndarray] | None = None
    """The beams' map-frame unit vectors (cos, sin) if they were computed."""


def _sector_beams(lo: np.ndarray, hi: np.ndarray, fan: BeamFan) -> tuple[np.ndarray, np.ndarray]:
    """(owner, beam) pairs: beam ``i`` is in sector ``k`` if ``i * inc`` is in ``[lo, hi]``
    (mod 2 pi); ``lo`` in [0, 2 pi), ``hi - lo`` in [0, 2 pi]."""
    inc, n = fan.increment_rad, fan.count
    shifts = fan.shifts[:, None]
    i0 = np.maximum(np.ceil((lo + shifts) / inc), 0.0).astype(np.int64).ravel()
    i1 = np.minimum(np.floor((hi + shifts) / inc), n - 1).astype(np.int64).ravel()
    counts = np.maximum(i1 - i0 + 1, 0)
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    owners = np.arange(counts.shape[0]) % lo.shape[0]
    pair_owner = np.repeat(owners, counts)
    pair_beam = np.arange(total) + np.repeat(i0 - (np.cumsum(counts) - counts), counts)
    return pair_owner, pair_beam


def cast_fan(
    fan: BeamFan,
    origin_xy: tuple[float, float],
    heading_rad: float,
    targets: LaserTargets,
    max_range_m: float,
) -> FanHits:
    """Ideal range of every beam of ``fan`` from a scanner at ``origin_xy`` [m] facing
    ``heading_rad`` [rad] to the nearest target within ``max_range_m`` [m].

    Each target is intersected only with the beams inside the angular sector it covers
    (one-sided segments only when their outer side faces the scanner). A circle containing
    the scanner reads range 0.
    """
    n = fan.count
    seg, circ = targets.segments, targets.circles
    n_seg = seg.shape[0]
    n_all = n_seg + circ.shape[0]
    out = np.full(n, np.inf)
    owner = np.full(n, -1, dtype=np.int64)
    if n_all == 0:
        return FanHits(out, owner, np.zeros(0), np.zeros(0))
    o = np.array(origin_xy, dtype=np.float64)
    base = heading_rad + fan.angle_min_rad  # map-frame direction of beam 0
    max2 = max_range_m * max_range_m

    # Segments: the scanner sees one clockwise (from a to b, seen from the origin).
    rel = seg.reshape(-1, 2) - o
    x, y = rel[:, 0], rel[:, 1]
    ax, ay, bx, by = x[0::2], y[0::2], x[1::2], y[1::2]
    cross = ax * by - ay * bx  # = cross(a, b - a): the line's distance times its length
    flip = cross > 0.0
    ex, ey = bx - ax, by - ay
    keep_s = ~(flip & targets.one_sided)
    keep_s &= (cross != 0.0) & (cross * cross <= max2 * (ex * ex + ey * ey))
    phi = np.arctan2(y, x) - base
    phi_a, phi_b = phi[0::2], phi[1::2]
    seg_lo = np.where(flip, phi_a, phi_b)
    seg_span = np.mod(np.where(flip, phi_b - phi_a, phi_a - phi_b), _TWO_PI)

    # Circles: the sector of their silhouette.
    f = circ[:, :2] - o
    fx, fy, r = f[:, 0], f[:, 1], circ[:, 2]
    d2 = fx * fx + fy * fy
    r2 = r * r
    dist = np.sqrt(d2)
    keep_c = dist - r <= max_range_m
    half = np.where(d2 <= r2, math.pi, np.arcsin(np.minimum(r / np.maximum(dist, 1e-12), 1.0)))
    circ_lo = np.arctan2(fy, fx) - base - half

    lo = np.mod(np.concatenate([seg_lo, circ_lo]), _TWO_PI)
    hi = lo + np.concatenate([seg_span, 2.0 * half])
    # Targets not kept get an empty sector (below every beam, even shifted by 2 pi).
    hi_cast = np.where(np.concatenate([keep_s, keep_c]), hi, -10.0)
    pt, pb = _sector_beams(lo, hi_cast, fan)
    if pt.shape[0] == 0:
        return FanHits(out, owner, lo, hi)
    cos_b, sin_b = dirs = fan.directions(heading_rad)
    is_seg = pt < n_seg
    ps, bs = pt[is_seg], pb[is_seg]
    pc, bc = pt[~is_seg] - n_seg, pb[~is_seg]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = cross[ps] / (cos_b[bs] * ey[ps] - sin_b[bs] * ex[ps])
    along = cos_b[bc] * fx[pc] + sin_b[bc] * fy[pc]
    entry = along - np.sqrt(np.maximum(r2[pc] - d2[pc] + along * along, 0.0))
    rng = np.concatenate([u, np.maximum(entry, 0.0)])
    beams = np.concatenate([bs, bc])
    np.fmin.at(out, beams, rng)
    win = rng == out[beams]
    owner[beams[win]] = np.concatenate([ps, pc + n_seg])[win]
    far = out > max_range_m
    out[far] = np.inf
    owner[far] = -1
    return FanHits(out, owner, lo, hi, dirs)


# --------------------------------------------------------------------------- depth edges


def find_straddles(fan: BeamFan, hits: FanHits, noise: LaserNoise) -> Straddles:
    """Beams whose footprint covers both sides of a depth edge.

    An edge lies between neighbouring beams that hit different targets with ranges more
    than :data:`EDGE_MIN_GAP_M` apart; it is at the nearer target's silhouette boundary
    (its angular extent's end toward the farther beam). A beam straddles the edge if its
    footprint, ``footprint_half_angle_rad`` either side of its direction at the foreground
    range, contains the edge and its own range belongs to the side its centre is on.
    """
    r, tgt = hits.range_m, hits.target
    hit = tgt >= 0
    rh = np.where(hit, r, 0.0)
    left, right = rh[:-1], rh[1:]
    gap = np.abs(left - right)
    is_edge = hit[:-1] & hit[1:] & (tgt[:-1] != tgt[1:]) & (gap > EDGE_MIN_GAP_M)
    i = np.flatnonzero(is_edge)
    if i.shape[0] == 0:
        return Straddles.none()
    inc = fan.increment_rad
    fg_left = left[i] < right[i]
    fg_t = np.where(fg_left, tgt[i], tgt[i + 1])
    edge = np.where(fg_left, hits.hi_rad[fg_t], hits.lo_rad[fg_t])
    # Edge offset from beam i in beam units, within [0, 1].
    t = (np.mod(edge - i * inc + math.pi, _TWO_PI) - math.pi) / inc
    t = np.minimum(np.maximum(t, 0.0), 1.0)
    r_fg = np.minimum(left[i], right[i])
    r_bg = np.maximum(left[i], right[i])
    half = noise.footprint_half_angle_rad(r_fg) / inc  # beam units
    k_max = int(min(MAX_FOOTPRINT_BEAMS, math.ceil(float(half.max()))))
    if k_max == 0:
        return Straddles.none()
    k = np.arange(-k_max + 1, k_max + 1)
    j = i[:, None] + k[None, :]
    dj = k[None, :] - t[:, None]
    h = half[:, None]
    straddle = (np.abs(dj) < h) & (j >= 0) & (j < fan.count)
    jc = np.minimum(np.maximum(j, 0), fan.count - 1)
    fl = fg_left[:, None]
    on_fg = np.where(fl, dj < 0.0, dj > 0.0)
    expected = np.where(on_fg, r_fg[:, None], r_bg[:, None])
    consistent = np.abs(r[jc] - expected) <= 0.5 * gap[i][:, None]  # r[jc] may be inf
    sel = straddle & consistent
    beams, first = np.unique(j[sel], return_index=True)
    pick = np.flatnonzero(sel)[first]  # each beam's first (edge, offset) pair, row-major
    rows = pick // sel.shape[1]
    dp, hp, fp = dj.reshape(-1)[pick], half[rows], fg_left[rows]
    fg_fraction = np.where(fp, (hp - dp) / (2.0 * hp), (hp + dp) / (2.0 * hp))
    return Straddles(beams, r_fg[rows], r_bg[rows], fg_fraction, np.where(fp, 1, -1),
                     ~on_fg.reshape(-1)[pick])  # fmt: skip


# --------------------------------------------------------------------------- the sensor


def self_mask(fan: BeamFan, sectors_deg: tuple[tuple[float, float], ...]) -> np.ndarray | None:
    """Beams ``(N,)`` inside any of these sensor-frame sectors [deg] (the robot's body), or
    None without sectors."""
    if not sectors_deg:
        return None
    a = np.degrees(fan.angle_min_rad + fan.increment_rad * np.arange(fan.count))
    out = np.zeros(fan.count, dtype=bool)
    for lo, hi in sectors_deg:
        out |= (a >= lo) & (a <= hi)
    return out


def people_targets(scene: LaserScene, grazing_cos: float = 0.0) -> LaserTargets:
    """People's legs and walking aids as laser targets (aids' bars seen from both sides, legs'
    outlines from outside). Legs lose beams meeting them at an incidence cosine below
    ``grazing_cos`` at :data:`GRAZING_REF_M` (the threshold grows with sqrt(range), as the
    echo weakens), raised on dark clothing (divided by ``1 - DARK_GRAZING (1 - reflectivity)``)."""
    aids = (
        LaserTargets.of(scene.segments, scene.circles, one_sided=False)
        if scene.segments.shape[0] or scene.circles.shape[0]
        else _NO_TARGETS
    )
    if scene.outlines.shape[0] == 0:
        return aids
    thr = grazing_cos / (1.0 - DARK_GRAZING * (1.0 - scene.outline_reflectivity))
    legs = LaserTargets.of(scene.outlines, _NO_CIRCLES, one_sided=True, grazing_cos=thr)
    return legs.plus(aids)


_NO_CIRCLES = np.zeros((0, 3))
_NO_TARGETS = LaserTargets.of(np.zeros((0, 4)), _NO_CIRCLES, one_sided=False)


def incidence_cos(
    fan: BeamFan, hits: FanHits, targets: LaserTargets, origin_xy: tuple[float, float],
    heading_rad: float, beams: np.ndarray,
) -> np.ndarray:  # fmt: skip
    """``|cos|`` of the angle between each of these beams (all hitting a target) and the
    surface normal where it hits [0-1]."""
    cos_b, sin_b = hits.directions or fan.directions(heading_rad)
    dx, dy = cos_b[beams], sin_b[beams]
    t = hits.target[beams]
    n_seg = targets.segments.shape[0]
    nx, ny = np.zeros(beams.shape[0]), np.zeros(beams.shape[0])
    s = t < n_seg
    seg = targets.segments[t[s]]
    ex, ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
    ln = np.maximum(np.hypot(ex, ey), 1e-12)
    nx[s], ny[s] = -ey / ln, ex / ln
    c = ~s
    circ = targets.circles[t[c] - n_seg]
    r = hits.range_m[beams[c]]
    px = origin_xy[0] + r * dx[c] - circ[:, 0]
    py = origin_xy[1] + r * dy[c] - circ[:, 1]
    ln = np.maximum(np.hypot(px, py), 1e-12)
    nx[c], ny[c] = px / ln, py / ln
    return np.abs(dx * nx + dy * ny)


class SimLaser:
    """A 2D laser scanner on the robot's base, as a :class:`SimSensor` of :class:`LaserScan`.

    ``doors`` are the world's live door states (read at every scan); ``rng`` is the laser's
    own random stream.
    """

    def __init__(
        self,
        spec: LaserSpec,
        arena: ArenaSpec,
        doors: Mapping[str, DoorState],
        rng: np.random.Generator,
    ) -> None:
        self.spec = spec
        self.period_s = 1.0 / spec.rate_hz
        self.artefacts = ARTEFACTS[spec.profile]
        self.fan = BeamFan.from_spec(spec, self.artefacts.angle_offset_beams)
        self.noise = LaserNoise.from_spec(spec)
        self._masked = self_mask(self.fan, self.artefacts.self_mask_deg)
        self._arena = arena
        self._doors = doors
        self._rng = rng
        self._cast_max_m = spec.range_max_m * CAST_MARGIN
        self._static: dict[tuple[bool, ...], LaserTargets] = {}

    # ------------------------------------------------------------------ scene
    def static_targets(self) -> LaserTargets:
        """Walls, furniture and the currently closed doors (built once per door state)."""
        key = tuple(d.is_open for d in self._doors.values())
        cached = self._static.get(key)
        if cached is None:
            cached = static_targets(self._arena, self._doors.values(), self.spec.height_m)
            self._static[key] = cached
        return cached

    def scanner_pose(self, robot_xyth: tuple[float, float, float]) -> tuple[float, float, float]:
        """The scanner's ``(x, y, heading)`` in the map frame for a base pose."""
        x, y, th = robot_xyth
        m = self.spec.mount_x_m
        return (x + m * math.cos(th), y + m * math.sin(th), th)

    def ideal_hits(self, robot_xyth: tuple[float, float, float], people: LaserScene) -> FanHits:
        """Noise-free ranges of one scan from the base pose ``robot_xyth``."""
        return self._cast(robot_xyth, people)[0]

    def _cast(
        self, robot_xyth: tuple[float, float, float], people: LaserScene
    ) -> tuple[FanHits, np.ndarray | None]:
        """The ideal hits and the beams lost to grazing incidence on people (or None)."""
        sx, sy, sth = self.scanner_pose(robot_xyth)
        targets = self.static_targets().plus(people_targets(people, self.artefacts.grazing_cos))
        hits = cast_fan(self.fan, (sx, sy), sth, targets, self._cast_max_m)
        if targets.grazing_cos is None:
            return hits, None
        thr = np.where(hits.target >= 0, targets.grazing_cos[np.maximum(hits.target, 0)], 0.0)
        with np.errstate(invalid="ignore"):
            thr = np.minimum(thr * hits.range_m / GRAZING_REF_M, GRAZING_MAX_COS)
        beams = np.flatnonzero(thr > 0.0)
        grazing = np.zeros(self.fan.count, dtype=bool)
        if beams.shape[0]:
            cos = incidence_cos(self.fan, hits, targets, (sx, sy), sth, beams)
            grazing[beams] = cos < thr[beams]
        return hits, grazing

    # ------------------------------------------------------------------ scans
    def scan(
        self, robot_xyth: tuple[float, float, float], people: LaserScene, t_s: float
    ) -> LaserScan:
        """One scan at time ``t_s`` [s] from the base pose ``robot_xyth`` with these people."""
        spec, fan = self.spec, self.fan
        hits, grazing = self._cast(robot_xyth, people)
        draws = FaultDraws.draw(self._rng, fan.count)
        straddles = (
            find_straddles(fan, hits, self.noise)
            if self.noise.mixed_pixel_prob > 0.0
            else Straddles.none()
        )
        ranges = apply_faults(
            self.noise, hits.range_m, straddles, draws, spec.range_min_m, spec.range_max_m,
            self.artefacts, grazing, self._masked,
        )  # fmt: skip
        sx, sy, sth = self.scanner_pose(robot_xyth)
        c, s = math.cos(sth), math.sin(sth)
        pose = Pose3D((sx, sy, spec.height_m), ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))
        return LaserScan(
            stamp_s=t_s,
            sensor_pose=pose,
            angle_min_rad=fan.angle_min_rad,
            angle_max_rad=fan.angle_max_rad,
            angle_increment_rad=fan.increment_rad,
            range_min_m=spec.range_min_m,
            range_max_m=spec.range_max_m,
            ranges_m=ranges,
            intensities=None,
            scan_time_s=self.period_s,
        )

    def capture(self, world: SimWorld, t_s: float) -> LaserScan:
        robot = world.robot_xyth()
        sx, sy, _ = self.scanner_pose(robot)
        reach = self._cast_max_m + BODY_REACH_M
        near = [b for b in world.bodies() if math.hypot(b.state.x_m - sx, b.state.y_m - sy) < reach]
        return self.scan(robot, laser_scene(near, self.spec.height_m), t_s)
