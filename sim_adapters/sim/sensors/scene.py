"""The arena as the camera's renderer sees it, built once per scenario.

Walls become vertical faces (both sides and the ends of every wall piece, split where the
room beside them changes so each room keeps its wall colour), door leaves likewise (drawn
only while closed), and every room a floor and a ceiling colour. Furniture becomes extruded
footprints: tables a top slab and four legs, sofas, armchairs and chairs a seat and a
backrest (on the side opposite their seats' facing), plants a pot and foliage, anything else
a solid block. Pictures and TVs are flat rectangles (frame, background) with frontal figures
drawn on them; the figures' keypoints (:data:`.keypoints.FIGURE_KEYPOINTS`) let the pose
detector find them. Colours are albedos lit by the room's light (:mod:`.lighting`).
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from sim_adapters.sim.doors import DOOR_LEAF_THICKNESS_M
from sim_adapters.sim.nav.geometry import box_edges, point_in_polygon
from sim_adapters.sim.scenario.colours import HAIR_COLOURS, SKIN_COLOURS
from sim_adapters.sim.scenario.schema import ArenaSpec, DisplaySpec, FurnitureSpec
from sim_adapters.sim.sensors.keypoints import FIGURE_KEYPOINTS
from sim_adapters.sim.sensors.lighting import light_gain

CEILING_M = 2.5
"""Height of the ceiling and the walls [m]."""
ROOM_GRID_M = 0.1
"""Cell size of the top-view room grid used for floor and ceiling colours [m]."""
WALL_SPLIT_STEP_M = 0.1
"""Wall faces are probed for the room beside them at this spacing [m]."""

WALL_RGB: tuple[tuple[int, int, int], ...] = (
    (226, 221, 206),
    (204, 214, 224),
    (226, 210, 198),
    (208, 222, 204),
    (232, 232, 228),
    (216, 206, 222),
)
FLOOR_RGB: tuple[tuple[int, int, int], ...] = (
    (150, 112, 76),
    (176, 176, 170),
    (128, 94, 64),
    (192, 180, 158),
    (122, 122, 128),
)
CEILING_RGB = (236, 236, 234)
DOOR_RGB = (132, 92, 56)
VOID_RGB = (30, 30, 30)
"""What a ray meeting nothing shows."""
VENUE_FLOOR_RGB = (112, 112, 116)
VENUE_CEILING_RGB = (150, 150, 158)
"""Floor and ceiling beyond every room (the venue around the arena)."""
FURNITURE_RGB: dict[str, tuple[int, int, int]] = {
    "sofa": (72, 82, 112),
    "armchair": (122, 72, 52),
    "chair": (152, 112, 72),
    "table": (142, 102, 62),
    "coffee_table": (112, 82, 52),
    "shelf": (162, 132, 92),
    "cabinet": (222, 216, 202),
    "bed": (202, 202, 216),
    "tv_stand": (52, 52, 56),
    "counter": (190, 190, 184),
    "plant": (52, 122, 52),
    "other": (150, 150, 150),
}
POT_RGB = (172, 92, 60)
PICTURE_FRAME_RGB = (92, 62, 32)
PICTURE_BACK_RGB = (204, 192, 162)
TV_BEZEL_RGB = (22, 22, 24)
TV_SCREEN_RGB = (72, 112, 162)
FIGURE_SKIN_RGB = tuple(SKIN_COLOURS[k] for k in ("light", "medium", "brown", "pale"))
FIGURE_CLOTH_RGB = (
    (200, 40, 40),
    (40, 80, 180),
    (30, 30, 30),
    (230, 230, 230),
    (40, 140, 60),
    (230, 200, 40),
    (120, 60, 140),
)
FIGURE_HAIR_RGB = tuple(HAIR_COLOURS[k] for k in ("black", "brown", "blond", "grey"))

DARK_ALBEDO = 60
"""Surfaces whose brightest channel is below this (0..255) are black to a depth sensor."""
WB_ERROR_SIGMA = (0.035, 0.015, 0.035)
"""Standard deviation of the auto white balance's residual error per room, R, G, B."""

SEAT_TOP_M = 0.45
"""Seat height of sofas and armchairs [m]."""
TABLE_TOP_M = 0.04
LEG_SIDE_M = 0.05
LEG_INSET_M = 0.05
POT_HEIGHT_M = 0.35
BACKREST_M = 0.2
DISPLAY_OFFSET_M = 0.01
"""Pictures hang this far in front of the point given in the scenario [m]."""


# --------------------------------------------------------------------------- small geometry


def _ccw(poly: np.ndarray) -> np.ndarray:
    x, y = poly[:, 0], poly[:, 1]
    area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    return poly if area > 0 else poly[::-1].copy()


def _is_convex(poly: np.ndarray) -> bool:
    d = np.roll(poly, -1, axis=0) - poly
    cross = d[:, 0] * np.roll(d[:, 1], -1) - d[:, 1] * np.roll(d[:, 0], -1)
    return bool(np.all(cross >= -1e-12) or np.all(cross <= 1e-12))


def white_balance_error(room: str) -> np.ndarray:
    """The camera's white-balance error in a room (3,) (mean 1): auto white balance settles
    on a slightly different, wrong neutral in every room (deterministic per room name)."""
    rng = np.random.default_rng(zlib.crc32(("wb/" + room).encode()))
    err = 1.0 + rng.standard_normal(3) * np.array(WB_ERROR_SIGMA)
    return (err / err.mean()).astype(np.float32)


def _stable_pick(name: str, palette: Sequence[tuple[int, int, int]]) -> tuple[int, int, int]:
    return palette[zlib.crc32(name.encode()) % len(palette)]


# --------------------------------------------------------------------------- rooms


class RoomGrid:
    """Top-view grid of room indices (first room containing the cell; ``n_rooms``: none)."""

    def __init__(self, polygons: Sequence[np.ndarray], resolution_m: float = ROOM_GRID_M) -> None:
        pts = np.vstack(polygons)
        self.x0, self.y0 = float(pts[:, 0].min()) - 1.0, float(pts[:, 1].min()) - 1.0
        x1, y1 = float(pts[:, 0].max()) + 1.0, float(pts[:, 1].max()) + 1.0
        self.res = resolution_m
        self.inv_res = 1.0 / resolution_m
        self.nx = int(math.ceil((x1 - self.x0) / resolution_m))
        self.ny = int(math.ceil((y1 - self.y0) / resolution_m))
        self.void = len(polygons)
        cx = self.x0 + (np.arange(self.nx) + 0.5) * resolution_m
        cy = self.y0 + (np.arange(self.ny) + 0.5) * resolution_m
        gx, gy = np.meshgrid(cx, cy)
        centres = np.column_stack([gx.ravel(), gy.ravel()])
        grid = np.full(centres.shape[0], self.void, dtype=np.intp)
        for i in range(len(polygons) - 1, -1, -1):  # first room wins
            grid[point_in_polygon(centres, polygons[i])] = i
        self.grid = grid  # flat, row-major (y, x)
        img_type = np.uint8 if self.void < 256 else np.uint16
        self._grid_img = grid.reshape(self.ny, self.nx).astype(img_type)
        self._grid_list = grid.tolist()

    def lookup(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Room index of each point (``void`` outside every room; the grid's rim is void)."""
        ix = np.clip(((x_m - self.x0) * self.inv_res).astype(np.intp), 0, self.nx - 1)
        iy = np.clip(((y_m - self.y0) * self.inv_res).astype(np.intp), 0, self.ny - 1)
        return np.take(self.grid, iy * self.nx + ix)

    def along_rays(self, origin_xy: np.ndarray, dirs: np.ndarray, r_m: np.ndarray) -> np.ndarray:
        """Room index at ``origin + r dir`` for every ray (N, 2) and distance (S,): (N * S,).

        One nearest-neighbour remap of the grid (as an image) in single precision; the
        half-cell shift makes its rounding the cell index's floor, and the border replicates
        the grid's void rim.
        """
        inv = self.inv_res
        ox = np.float32((float(origin_xy[0]) - self.x0) * inv - 0.5)
        oy = np.float32((float(origin_xy[1]) - self.y0) * inv - 0.5)
        r32 = r_m.astype(np.float32)
        gx = np.multiply.outer((dirs[:, 0] * inv).astype(np.float32), r32)
        gx += ox
        gy = np.multiply.outer((dirs[:, 1] * inv).astype(np.float32), r32)
        gy += oy
        room = cv2.remap(self._grid_img, gx, gy, cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)
        return room.reshape(-1).astype(np.intp)

    def at(self, x_m: float, y_m: float) -> int:
        """Room index of one point."""
        ix = min(max(int((x_m - self.x0) * self.inv_res), 0), self.nx - 1)
        iy = min(max(int((y_m - self.y0) * self.inv_res), 0), self.ny - 1)
        return int(self._grid_list[iy * self.nx + ix])


# --------------------------------------------------------------------------- faces


@dataclass(slots=True)
class _Face:
    verts: np.ndarray  # (K, 3) map frame, planar
    normal: np.ndarray  # (3,) outward
    rgb: tuple[int, int, int]
    room: int
    part: int
    convex: bool = True
    shiny: bool = False


def _prism_faces(
    poly: np.ndarray, z0: float, z1: float, rgb: tuple[int, int, int], room: int, part: int
) -> list[_Face]:
    """Side faces, top and (if raised) bottom of a footprint extruded from z0 to z1 [m]."""
    p = _ccw(np.asarray(poly, dtype=np.float64))
    faces: list[_Face] = []
    k = p.shape[0]
    for i in range(k):
        a, b = p[i], p[(i + 1) % k]
        d = b - a
        length = float(np.hypot(*d))
        if length < 1e-9:
            continue
        n = np.array([d[1] / length, -d[0] / length, 0.0])
        verts = np.array([[a[0], a[1], z0], [b[0], b[1], z0], [b[0], b[1], z1], [a[0], a[1], z1]])
        faces.append(_Face(verts, n, rgb, room, part))
    top = np.column_stack([p, np.full(k, z1)])
    convex = _is_convex(p)
    faces.append(_Face(top, np.array([0.0, 0.0, 1.0]), rgb, room, part, convex))
    if z0 > 0.02:
        bottom = np.column_stack([p[::-1], np.full(k, z0)])
        faces.append(_Face(bottom, np.array([0.0, 0.0, -1.0]), rgb, room, part, convex))
    return faces


def _square(x: float, y: float, side: float) -> np.ndarray:
    h = side / 2.0
    return np.array([[x - h, y - h], [x + h, y - h], [x + h, y + h], [x - h, y + h]])


def furniture_prisms(
    f: FurnitureSpec,
) -> list[tuple[np.ndarray, float, float, tuple[int, int, int]]]:
    """A piece of furniture as extruded footprints ``(polygon, z0, z1, rgb)`` [m].

    Tables and other legged pieces: a top slab and a leg near each corner. Sofas, armchairs
    and chairs with seats: a seat block (or a seat slab on legs) and a backrest on the side
    opposite the seats' facing. Plants: a pot and foliage. Everything else: solid.
    """
    poly = _ccw(np.asarray(f.polygon(), dtype=np.float64))
    rgb = FURNITURE_RGB[f.kind]
    h = f.height_m
    centre = poly.mean(axis=0)
    if f.kind == "plant":
        pot = centre + 0.6 * (poly - centre)
        return [(pot, 0.0, min(POT_HEIGHT_M, h), POT_RGB), (poly, min(POT_HEIGHT_M, h), h, rgb)]
    if f.seats and f.kind in ("sofa", "armchair", "chair") and h > SEAT_TOP_M + 0.05:
        fx = float(np.mean([math.cos(s.facing_rad) for s in f.seats]))
        fy = float(np.mean([math.sin(s.facing_rad) for s in f.seats]))
        norm = math.hypot(fx, fy)
        if norm > 1e-6:
            back = np.array([-fx / norm, -fy / norm])
            along = (poly - centre) @ back
            depth = float(along.max() - along.min())
            cut = float(along.max()) - min(BACKREST_M, 0.35 * depth)
            seat_poly = _clip_half_plane(poly, centre, back, cut, keep_below=True)
            back_poly = _clip_half_plane(poly, centre, back, cut, keep_below=False)
            seat_top = SEAT_TOP_M
            if f.legs:  # a chair: seat slab on four legs, backrest from the seat up
                slab = seat_top - TABLE_TOP_M
                out = [(back_poly, slab, h, rgb), (seat_poly, slab, seat_top, rgb)]
                whole = np.vstack([seat_poly, back_poly])
                out += [(leg, 0.0, slab, rgb) for leg in _legs(_ccw(_hull(whole)))]
                return out
            return [(back_poly, 0.0, h, rgb), (seat_poly, 0.0, seat_top, rgb)]
    if f.legs:
        out = [(poly, max(0.0, h - TABLE_TOP_M), h, rgb)]
        out += [(leg, 0.0, max(0.0, h - TABLE_TOP_M), rgb) for leg in _legs(poly)]
        return out
    return [(poly, 0.0, h, rgb)]


def _hull(pts: np.ndarray) -> np.ndarray:
    """Convex hull (K, 2) of points (monotone chain), counter-clockwise."""
    p = sorted({(round(float(x), 9), round(float(y), 9)) for x, y in pts})
    if len(p) < 3:
        return np.array(p)

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for q in p:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    upper: list[tuple[float, float]] = []
    for q in reversed(p):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return np.array(lower[:-1] + upper[:-1])


def _legs(poly: np.ndarray) -> list[np.ndarray]:
    centre = poly.mean(axis=0)
    out = []
    for v in poly:
        d = centre - v
        n = float(np.hypot(*d))
        p = v + d / max(n, 1e-9) * min(LEG_INSET_M * math.sqrt(2.0), 0.4 * n)
        out.append(_square(float(p[0]), float(p[1]), LEG_SIDE_M))
    return out


def _clip_half_plane(
    poly: np.ndarray, centre: np.ndarray, axis: np.ndarray, cut: float, *, keep_below: bool
) -> np.ndarray:
    """The part of a convex polygon with ``(p - centre) . axis`` below (or above) ``cut``."""
    sign = 1.0 if keep_below else -1.0
    val = sign * ((poly - centre) @ axis - cut)
    out: list[np.ndarray] = []
    n = poly.shape[0]
    for i in range(n):
        p, q = poly[i], poly[(i + 1) % n]
        vp, vq = val[i], val[(i + 1) % n]
        if vp <= 0:
            out.append(p)
        if (vp <= 0) != (vq <= 0):
            out.append(p + vp / (vp - vq) * (q - p))
    return np.array(out)


def _thick(p: tuple[float, float], q: tuple[float, float], half_w: float) -> np.ndarray:
    """A segment p-q (s, z) widened to a quad of half-width ``half_w``."""
    dx, dz = q[0] - p[0], q[1] - p[1]
    n = math.hypot(dx, dz)
    ox, oz = -dz / n * half_w, dx / n * half_w
    return np.array(
        [[p[0] + ox, p[1] + oz], [q[0] + ox, q[1] + oz], [q[0] - ox, q[1] - oz],
         [p[0] - ox, p[1] - oz]]
    )  # fmt: skip


def _ngon(cs: float, cz: float, r: float, n: int = 12, a0: float = 0.0, a1: float = 2 * math.pi):
    ang = np.linspace(a0, a1, n, endpoint=(a1 - a0) < 2 * math.pi - 1e-9)
    return np.column_stack([cs + r * np.cos(ang), cz + r * np.sin(ang)])


def figure_parts(
    name: str,
) -> list[tuple[np.ndarray, tuple[int, int, int]]]:
    """A frontal standing figure as convex polygons ``(K, 2)`` ``(s, z)`` in units of its
    height (``s`` to the viewer's right, ``z`` up from the soles), back to front, with
    colours picked from ``name``."""
    kp = FIGURE_KEYPOINTS
    skin = _stable_pick(name + "/skin", FIGURE_SKIN_RGB)
    shirt = _stable_pick(name + "/shirt", FIGURE_CLOTH_RGB)
    trousers = _stable_pick(name + "/trousers", FIGURE_CLOTH_RGB)
    hair = _stable_pick(name + "/hair", FIGURE_HAIR_RGB)
    t = lambda i: (float(kp[i, 0]), float(kp[i, 1]))  # noqa: E731
    parts: list[tuple[np.ndarray, tuple[int, int, int]]] = []
    for hip, knee, ank in ((8, 9, 10), (11, 12, 13)):
        parts.append((_thick(t(hip), t(knee), 0.04), trousers))
        parts.append((_thick(t(knee), t(ank), 0.033), trousers))
        s, z = t(ank)
        parts.append((np.array([[s - 0.03, 0.0], [s + 0.03, 0.0], [s + 0.03, z], [s - 0.03, z]]),
                      (30, 30, 30)))  # fmt: skip
    torso = np.array([[-0.12, 0.845], [0.12, 0.845], [0.095, 0.5], [-0.095, 0.5]])
    parts.append((torso, shirt))
    parts.append((np.array([[-0.022, 0.84], [0.022, 0.84], [0.022, 0.89], [-0.022, 0.89]]), skin))
    for sh, el, wr in ((2, 3, 4), (5, 6, 7)):
        parts.append((_thick(t(sh), t(el), 0.027), shirt))
        parts.append((_thick(t(el), t(wr), 0.022), skin))
    parts.append((_ngon(0.0, 0.93, 0.058), skin))
    parts.append((_ngon(0.0, 0.935, 0.062, n=9, a0=0.15, a1=math.pi - 0.15), hair))
    return parts


@dataclass(frozen=True, slots=True)
class DisplayFigure:
    """A person shown on a display: feet centre (3,) [m], display axes, height [m]."""

    origin_m: np.ndarray
    right: np.ndarray
    normal: np.ndarray
    height_m: float
    room: int


def _display_faces(d: DisplaySpec, room: int, part: int) -> tuple[list[_Face], list[DisplayFigure]]:
    """A picture or TV: frame, background and figures, all in one plane facing ``facing``."""
    n2 = np.array([math.cos(d.facing_rad), math.sin(d.facing_rad)])
    right2 = np.array([-n2[1], n2[0]])  # viewer's right when looking at the display
    origin = np.array([d.at[0], d.at[1]]) + DISPLAY_OFFSET_M * n2
    normal = np.array([n2[0], n2[1], 0.0])
    right = np.array([right2[0], right2[1], 0.0])

    def to3d(sz: np.ndarray) -> np.ndarray:
        xy = origin[None, :] + sz[:, 0:1] * right2[None, :]
        return np.column_stack([xy, d.bottom_m + sz[:, 1]])

    hw, hh = d.width_m / 2.0, d.height_m
    rect = lambda m: np.array([[-hw + m, m], [hw - m, m], [hw - m, hh - m], [-hw + m, hh - m]])  # noqa: E731
    tv = d.kind == "tv"
    border = min(0.03, 0.2 * min(d.width_m, d.height_m))
    faces = [
        _Face(to3d(rect(0.0)), normal, TV_BEZEL_RGB if tv else PICTURE_FRAME_RGB, room, part),
        _Face(
            to3d(rect(border)),
            normal,
            TV_SCREEN_RGB if tv else PICTURE_BACK_RGB,
            room,
            part,
            shiny=tv,
        ),
    ]
    if tv:  # the back of a TV standing in the room
        back = to3d(rect(0.0))[::-1] - 2.0 * DISPLAY_OFFSET_M * np.array([n2[0], n2[1], 0.0])
        faces.append(_Face(back, -normal, TV_BEZEL_RGB, room, part))
    figures: list[DisplayFigure] = []
    k = d.people_shown
    if k:
        inner_w, inner_h = d.width_m - 2 * border, d.height_m - 2 * border
        fig_h = min(0.85 * inner_h, inner_w / (k * 0.36))
        for i in range(k):
            s0 = -inner_w / 2.0 + (i + 0.5) * inner_w / k
            z0 = border + 0.04 * inner_h
            for poly, rgb in figure_parts(f"{d.name}/{i}"):
                sz = np.column_stack([s0 + fig_h * poly[:, 0], z0 + fig_h * poly[:, 1]])
                faces.append(_Face(to3d(sz), normal, rgb, room, part))
            feet = to3d(np.array([[s0, z0]]))[0]
            figures.append(DisplayFigure(feet, right, normal, fig_h, room))
    return faces, figures


# --------------------------------------------------------------------------- walls


def _outward(e: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Unit normal (2,) of edge ``e`` (4,) pointing away from ``centre`` (2,)."""
    d = e[2:] - e[:2]
    n = np.array([-d[1], d[0]]) / max(float(np.hypot(*d)), 1e-12)
    mid = 0.5 * (e[:2] + e[2:])
    return n if float(np.dot(n, mid - centre)) >= 0 else -n


def _split_by_room(e: np.ndarray, n: np.ndarray, rooms: RoomGrid) -> list[tuple[np.ndarray, int]]:
    """Pieces of a wall face ``e`` (4,) with the room in front of each (normal ``n``)."""
    a, b = e[:2], e[2:]
    length = float(np.hypot(*(b - a)))
    k = max(1, math.ceil(length / WALL_SPLIT_STEP_M))
    t = (np.arange(k) + 0.5) / k
    probe = a[None, :] + t[:, None] * (b - a)[None, :] + 0.03 * n[None, :]
    rm = rooms.lookup(probe[:, 0], probe[:, 1])
    cuts = [0, *(np.flatnonzero(rm[1:] != rm[:-1]) + 1).tolist(), k]
    out = []
    for i0, i1 in zip(cuts[:-1], cuts[1:], strict=True):
        p, q = a + (i0 / k) * (b - a), a + (i1 / k) * (b - a)
        out.append((np.array([p[0], p[1], q[0], q[1]]), int(rm[i0])))
    return out


# --------------------------------------------------------------------------- the scene


class Scene:
    """Everything static the renderer draws, as flat arrays indexed by surface id.

    Surface ids index the colour table (``lit`` albedo x room light, ``normal``, ``centre``,
    ``fixed`` shade or nan: shaded by angle); id 0 is the void. Floors and ceilings are
    ``floor_id0 + room`` and ``ceiling_id0 + room``. Wall faces are segments for the
    ray-caster (``wall_segs``, ``wall_ids``), door leaves likewise per door. Objects are
    planar polygons: vertices ``fverts`` (V, 3), per face ``fstart``/``fcount`` into them,
    ``fid`` surface id, ``fnormal``, ``fpoint`` (a vertex), ``fpart`` (painter's group, with
    its floor position ``part_xy``), ``fconvex``.
    """

    def __init__(
        self,
        arena: ArenaSpec,
        door_segments: dict[str, tuple[float, float, float, float]],
        *,
        white_balance: float = 0.6,
        auto_exposure: float = 0.5,
        ceiling_m: float = CEILING_M,
    ) -> None:
        self.ceiling_m = ceiling_m
        polys = [np.asarray(r.polygon, dtype=np.float64) for r in arena.rooms]
        self.rooms = RoomGrid(polys)
        n_rooms = len(polys)
        self.room_gain = np.ones((n_rooms + 1, 3), dtype=np.float32)
        self.room_brightness = np.ones(n_rooms + 1)
        for i, r in enumerate(arena.rooms):
            lt = r.lighting
            self.room_gain[i] = light_gain(
                lt.brightness,
                lt.colour_temperature_k,
                white_balance=white_balance,
                auto_exposure=auto_exposure,
            ) * white_balance_error(r.name)
            self.room_brightness[i] = lt.brightness
        self._shiny: list[bool] = [False]
        self._rgb: list[tuple[int, int, int]] = [VOID_RGB]
        self._room: list[int] = [n_rooms]
        self._normal: list[np.ndarray] = [np.zeros(3)]
        self._centre: list[np.ndarray] = [np.zeros(3)]
        self._fixed: list[float] = [1.0]

        names = [r.name for r in arena.rooms]
        self.floor_id0 = len(self._rgb)
        for i in range(n_rooms + 1):
            floor = _stable_pick(names[i], FLOOR_RGB) if i < n_rooms else VENUE_FLOOR_RGB
            self._add(floor, i, np.zeros(3), np.zeros(3), 0.95)
        self.ceiling_id0 = len(self._rgb)
        for i in range(n_rooms + 1):
            ceiling = CEILING_RGB if i < n_rooms else VENUE_CEILING_RGB
            self._add(ceiling, i, np.zeros(3), np.zeros(3), 0.8)

        segs: list[np.ndarray] = []
        ids: list[int] = []
        for a, b, thick in arena.wall_segments():
            s, i = self._wall_faces(a, b, thick, None)
            segs += s
            ids += i
        self.wall_segs = np.array(segs, dtype=np.float64).reshape(-1, 4)
        self.wall_ids = np.array(ids, dtype=np.int64)
        self.door_segs: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for name, (ax, ay, bx, by) in door_segments.items():
            s, i = self._wall_faces((ax, ay), (bx, by), DOOR_LEAF_THICKNESS_M, DOOR_RGB)
            self.door_segs[name] = (np.array(s).reshape(-1, 4), np.array(i, dtype=np.int64))

        faces: list[_Face] = []
        part_xy: list[np.ndarray] = []
        room_index = {r.name: i for i, r in enumerate(arena.rooms)}
        for f in arena.furniture:
            rm = room_index.get(f.room, n_rooms)
            for poly, z0, z1, c in furniture_prisms(f):
                faces += _prism_faces(poly, z0, z1, c, rm, len(part_xy))
                part_xy.append(np.asarray(poly).mean(axis=0))
        self.figures: list[DisplayFigure] = []
        for d in arena.displays:
            rm = self.rooms.at(d.at[0], d.at[1])
            fs, figs = _display_faces(d, rm, len(part_xy))
            faces += fs
            self.figures += figs
            part_xy.append(np.array(d.at, dtype=np.float64))
        self._set_faces(faces, part_xy)

        self.lit = np.array(self._rgb, dtype=np.float32) * self.room_gain[np.array(self._room)]
        self.normal = np.array(self._normal, dtype=np.float64)
        self.centre = np.array(self._centre, dtype=np.float64)
        fixed = np.array(self._fixed, dtype=np.float64)
        self.fixed = np.nan_to_num(fixed)
        self.by_angle = np.isnan(fixed)
        self.n_surfaces = len(self._rgb)
        albedo = np.array(self._rgb, dtype=np.float64)
        self.absorbs = (albedo.max(axis=1) < DARK_ALBEDO) | np.array(self._shiny)
        self.absorbs[0] = False  # the void: no reading anyway
        if self.n_surfaces > np.iinfo(np.uint16).max:
            raise ValueError(f"arena has too many surfaces to render ({self.n_surfaces})")

    def _add(self, rgb: tuple[int, int, int], room: int, n: np.ndarray, p: np.ndarray,
             fixed: float, shiny: bool = False) -> int:  # fmt: skip
        self._shiny.append(shiny)
        self._rgb.append(rgb)
        self._room.append(room)
        self._normal.append(n)
        self._centre.append(p)
        self._fixed.append(fixed)
        return len(self._rgb) - 1

    def _wall_faces(
        self,
        a: tuple[float, float],
        b: tuple[float, float],
        thickness_m: float,
        rgb: tuple[int, int, int] | None,
    ) -> tuple[list[np.ndarray], list[int]]:
        """The faces of a wall piece (or door leaf) as segments with surface ids."""
        centre = 0.5 * (np.asarray(a, dtype=np.float64) + np.asarray(b, dtype=np.float64))
        segs, ids = [], []
        for e in box_edges(a, b, thickness_m):
            n = _outward(e, centre)
            for piece, rm in _split_by_room(e, n, self.rooms):
                colour = rgb
                if colour is None:
                    colour = WALL_RGB[rm % len(WALL_RGB)] if rm != self.rooms.void else WALL_RGB[0]
                mid = 0.5 * (piece[:2] + piece[2:])
                point = np.array([mid[0], mid[1], self.ceiling_m / 2.0])
                segs.append(piece)
                ids.append(self._add(colour, rm, np.array([n[0], n[1], 0.0]), point, math.nan))
        return segs, ids

    def _set_faces(self, faces: list[_Face], part_xy: list[np.ndarray]) -> None:
        starts, counts, ids = [], [], []
        pos = 0
        for f in faces:
            ids.append(self._add(f.rgb, f.room, f.normal, f.verts.mean(axis=0), math.nan, f.shiny))
            starts.append(pos)
            counts.append(f.verts.shape[0])
            pos += f.verts.shape[0]
        self.fverts = np.vstack([f.verts for f in faces]) if faces else np.zeros((0, 3))
        self.fstart = np.array(starts, dtype=np.intp)
        self.fcount = np.array(counts, dtype=np.intp)
        self.fid = np.array(ids, dtype=np.intp)
        self.fnormal = np.array([f.normal for f in faces]).reshape(-1, 3)
        self.fpoint = np.array([f.verts[0] for f in faces]).reshape(-1, 3)
        self.fpart = np.array([f.part for f in faces], dtype=np.intp)
        self.fconvex = np.array([f.convex for f in faces], dtype=bool)
        self.part_xy = np.array(part_xy, dtype=np.float64).reshape(-1, 2)
