"""A 2.5D renderer for the simulated RGB-D camera: RGB and aligned depth of arena and people.

A frame is made in three layers, each vectorised over pixels (cv2 only fills polygons):

1. **Background** (walls, closed doors, floor, ceiling): a column ray-caster. Every pixel's
   ray has a horizontal bearing; pixels are binned by bearing (one bin per pixel column at
   zero tilt) and one floor-plane ray per bin finds the nearest wall face. A pixel shows
   that wall if its ray meets the wall between floor and ceiling, else the floor or the
   ceiling (of the room under that point, sampled along the bin's ray). Walls reach the
   ceiling; doorways are open to it.
2. **Objects** (furniture, pictures, TVs; see :mod:`.scene`): planar polygons drawn
   far-to-near (painter's algorithm, by group) into an id image. A pixel's depth comes from
   its polygon's plane, and an object replaces the background only where it is nearer.
3. **People** (:mod:`.render_people`): body capsules drawn far-to-near; each pixel's depth
   is the capsule's surface (round across, so bodies have relief), z-tested per pixel
   against the scene, so a person behind a table, a wall or another person is cut where
   they should be; cloth is shaded with folds.

Colour = albedo x the room's light x shading by the surface's angle (a ceiling light and a
light at the camera) and distance. Depth is the optical-frame z [m], capped at
:data:`FAR_M` where nothing is hit. Everything here is noise-free; the camera adds the
sensor's faults.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from executive.port import CameraIntrinsics
from sim_adapters.sim.scenario.schema import ArenaSpec
from sim_adapters.sim.sensors.keypoints import Subject, figure_subject
from sim_adapters.sim.sensors.lighting import keypoint_light_factor
from sim_adapters.sim.sensors.render_people import NEAR_M, Capsules, PeopleDrawer
from sim_adapters.sim.sensors.scene import CEILING_M, Scene

__all__ = ["Capsules", "Rendered", "Renderer", "View", "optical_rotation"]

FAR_M = 1.0e3
"""Depth reported where a ray meets nothing [m]."""
DISTANCE_SHADING_PER_M = 0.015
"""Surfaces darken as 1 / (1 + k z) with optical depth z [m]."""
_FIXED = 16.0
"""cv2 sub-pixel drawing: coordinates in 1/16 px (shift = 4)."""
_SHIFT = 4
_LIM = 1 << 22
ARENA_SCALE = 2
"""The arena (walls, floor, furniture) is rendered at 1 / ARENA_SCALE of the image's
resolution and interpolated up (people are drawn at full resolution on top): it costs a
quarter, and after the lens blur a flat wall or a table edge looks much the same."""
_SAMPLE_R0_M = 0.2
_SAMPLE_STEP = 0.06
_N_SAMPLES = 90
SAMPLE_R_M = _SAMPLE_R0_M * (1.0 + _SAMPLE_STEP) ** np.arange(_N_SAMPLES)
"""Horizontal distances at which floor/ceiling rooms are sampled along each bearing [m]."""


@dataclass(frozen=True, slots=True)
class View:
    """The camera: optical centre [m] and rotation optical->map, with its yaw and tilt [rad]."""

    position_m: np.ndarray
    rotation: np.ndarray
    yaw_rad: float
    tilt_rad: float


def optical_rotation(yaw_rad: float, tilt_rad: float) -> np.ndarray:
    """Optical frame (x right, y down, z forward) -> map, for a camera without roll
    looking along ``yaw_rad`` and tilted up by ``tilt_rad``: columns are the axes."""
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    ct, st = math.cos(tilt_rad), math.sin(tilt_rad)
    x = (sy, -cy, 0.0)
    z = (ct * cy, ct * sy, st)
    y = (st * cy, st * sy, -ct)
    return np.array([x, y, z], dtype=np.float64).T


@dataclass(frozen=True, slots=True)
class Rendered:
    """A noise-free frame: ``rgb`` (H, W, 3) uint8, ``depth_m`` (H, W) float32 optical z
    (:data:`FAR_M` where nothing is hit), ``person`` (H, W) bool (pixel shows a body),
    ``absorbs`` (H, W) uint8 255 where the surface is black or shiny (a structured-light
    sensor's pattern does not come back from it)."""

    rgb: np.ndarray
    depth_m: np.ndarray
    person: np.ndarray
    absorbs: np.ndarray


def cast_rays(
    origin_xy: np.ndarray, dirs: np.ndarray, segs: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Nearest hit of each ray ``origin + r dir`` (dirs (N, 2) unit) on segments (M, 4):
    ranges (N,) [m] (inf if none) and the segment index (N,) (-1 if none)."""
    n = dirs.shape[0]
    keep = _in_wedge(origin_xy, dirs[0], dirs[-1], segs) if n > 1 else np.ones(len(segs), bool)
    kept = np.flatnonzero(keep)
    if kept.shape[0] == 0:
        return np.full(n, np.inf), np.full(n, -1, dtype=np.int64)
    segs = segs[kept]
    p = segs[:, :2]
    e = segs[:, 2:] - p
    q = p - origin_xy[None, :]
    dx, dy = dirs[:, 0:1], dirs[:, 1:2]
    denom = dx * e[None, :, 1] - dy * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / denom
        r = (q[:, 0] * e[:, 1] - q[:, 1] * e[:, 0])[None, :] * inv
        s = (q[None, :, 0] * dy - q[None, :, 1] * dx) * inv
    r[~((r > 1e-6) & (s >= 0.0) & (s <= 1.0))] = np.inf
    idx = np.argmin(r, axis=1)
    best = r[np.arange(n), idx]
    return best, np.where(np.isfinite(best), kept[idx], -1)


def _in_wedge(origin: np.ndarray, d_first: np.ndarray, d_last: np.ndarray, segs: np.ndarray):
    """Segments (M, 4) not wholly on the outer side of either edge ray of a wedge (< pi)."""
    rel_a = segs[:, :2] - origin[None, :]
    rel_b = segs[:, 2:] - origin[None, :]
    if d_first[0] * d_last[1] - d_first[1] * d_last[0] < 0:  # make the wedge counter-clockwise
        d_first, d_last = d_last, d_first

    def side(d: np.ndarray, rel: np.ndarray) -> np.ndarray:
        return d[0] * rel[:, 1] - d[1] * rel[:, 0]

    right_of_first = (side(d_first, rel_a) < 0) & (side(d_first, rel_b) < 0)
    left_of_last = (side(d_last, rel_a) > 0) & (side(d_last, rel_b) > 0)
    return ~(right_of_first | left_of_last)


def _clip_near(pts: list[list[float]], near: float) -> list[list[float]]:
    """Sutherland-Hodgman clip of a polygon (K, 3) in the optical frame to z >= near."""
    out: list[list[float]] = []
    n = len(pts)
    for i in range(n):
        p, q = pts[i], pts[(i + 1) % n]
        p_in, q_in = p[2] >= near, q[2] >= near
        if p_in:
            out.append(p)
        if p_in != q_in:
            t = (near - p[2]) / (q[2] - p[2])
            out.append([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), near])
    return out


class PixelRays:
    """Per-pixel ray geometry for one tilt and camera height (cached by the renderer).

    For the ray of pixel (a, b) (normalised image coordinates) tilted up by ``t``: forward
    ``cos t + b sin t``, left ``-a``, up ``sin t - b cos t``; its bearing bin, its rise per
    metre of horizontal travel (``slope``), optical depth per horizontal metre
    (``inv_hn``), the depth at which it meets the floor or ceiling, and where along its bin
    that point lies (``sample_idx`` into the bin x distance room table).
    """

    def __init__(
        self,
        a: np.ndarray,
        b: np.ndarray,
        fx_px: float,
        tilt_rad: float,
        height_m: float,
        ceiling_m: float,
        floor_id0: int,
        ceiling_id0: int,
    ) -> None:
        self.tilt_rad = tilt_rad
        self.height_m = height_m
        ct, st = math.cos(tilt_rad), math.sin(tilt_rad)
        fwd = ct + b * st
        left = -a
        up = st - b * ct
        if float(fwd.min()) < 0.05:
            raise ValueError(
                f"camera tilt {tilt_rad:.2f} rad plus the vertical field of view reaches "
                "straight up or down; the 2.5D renderer cannot draw that"
            )
        hn = np.hypot(fwd, left)
        w = left / fwd  # tan of the bearing relative to the camera's yaw (left positive)
        w0 = float(w.min())
        n_bins = int(math.ceil((float(w.max()) - w0) * fx_px)) + 1
        self.bin = np.rint((w - w0) * fx_px).astype(np.intp)
        # Level camera: bins are exactly the columns, right to left (gathers become copies).
        cols = a.shape[1]
        self.columns = n_bins == cols and bool(np.all(self.bin == (cols - 1 - np.arange(cols))))
        self.bin_angle = np.arctan(w0 + np.arange(n_bins) / fx_px)
        self.slope = (up / hn).astype(np.float32)
        self.inv_hn = (1.0 / hn).astype(np.float32)
        with np.errstate(divide="ignore"):
            r_fc = np.where(
                self.slope < 0,
                -height_m / self.slope,
                np.where(self.slope > 0, (ceiling_m - height_m) / self.slope, np.inf),
            )
        self.fc_depth = np.minimum(r_fc / hn, FAR_M).astype(np.float32)
        k = np.log(np.maximum(np.minimum(r_fc, 1e6), _SAMPLE_R0_M) / _SAMPLE_R0_M)
        k = np.clip(np.rint(k / math.log1p(_SAMPLE_STEP)), 0, _N_SAMPLES - 1).astype(np.intp)
        k_lo, k_hi = int(k.min()), int(k.max())
        self.sample_r = SAMPLE_R_M[k_lo : k_hi + 1]
        n_s = k_hi - k_lo + 1
        self.sample_idx = self.bin * n_s + (k - k_lo)
        self.fc_id0 = np.where(self.slope < 0, floor_id0, ceiling_id0).astype(np.intp)


class _Buffers:
    """Per-frame work arrays, allocated once (fresh large arrays cost page faults)."""

    def __init__(self, h: int, w: int) -> None:
        self.ids = np.zeros((h, w), dtype=np.intp)  # the arena's surfaces (people: not here)
        self.static_depth = np.zeros((h, w), dtype=np.float32)
        self.i1 = np.zeros((h, w), dtype=np.intp)
        self.depth = np.zeros((h, w), dtype=np.float32)
        self.f1 = np.zeros((h, w), dtype=np.float32)
        self.f2 = np.zeros((h, w), dtype=np.float32)
        self.m1 = np.zeros((h, w), dtype=bool)
        self.m2 = np.zeros((h, w), dtype=bool)
        self.person = np.zeros((h, w), dtype=bool)
        self.rgba32 = np.zeros((h, w), dtype=np.uint32)
        self.rgba = self.rgba32.view(np.uint8).reshape(h, w, 4)
        self.atten = np.zeros((h, w), dtype=np.uint8)
        self.atten4 = np.zeros((h, w, 4), dtype=np.uint8)
        self.rgb = np.zeros((h, w, 3), dtype=np.uint8)
        self.static_rgba32 = np.zeros((h, w), dtype=np.uint32)  # the arena, distance-shaded
        self.static_rgba = self.static_rgba32.view(np.uint8).reshape(h, w, 4)
        self.absorbs = np.zeros((h, w), dtype=np.uint8)
        self.static_absorbs = np.zeros((h, w), dtype=np.uint8)


class Renderer:
    """Renders a scenario's arena (built once) and people from any camera view."""

    def __init__(
        self,
        arena: ArenaSpec,
        door_segments: dict[str, tuple[float, float, float, float]],
        intrinsics: CameraIntrinsics,
        *,
        white_balance: float = 0.6,
        auto_exposure: float = 0.5,
        ceiling_m: float = CEILING_M,
    ) -> None:
        self.k = intrinsics
        self.scene = sc = Scene(
            arena,
            door_segments,
            white_balance=white_balance,
            auto_exposure=auto_exposure,
            ceiling_m=ceiling_m,
        )
        self.ceiling_m = ceiling_m
        # Per surface: inverse-depth plane 1/z = p0 a + p1 b + p2 (objects; 0 elsewhere).
        self._inv_plane = np.zeros((3, sc.n_surfaces), dtype=np.float32)
        self._closed: tuple[str, ...] | None = None
        self._segs, self._seg_ids = sc.wall_segs, sc.wall_ids
        w, h = intrinsics.width_px, intrinsics.height_px
        # The arena at a coarser resolution (see ARENA_SCALE); its pixel i covers the full
        # image's pixels ARENA_SCALE * i ... ARENA_SCALE * i + ARENA_SCALE - 1.
        f = ARENA_SCALE if w % ARENA_SCALE == 0 and h % ARENA_SCALE == 0 else 1
        half = 0.5 * (f - 1)
        self._sk = sk = CameraIntrinsics(
            w // f, h // f, intrinsics.fx_px / f, intrinsics.fy_px / f,
            (intrinsics.cx_px - half) / f, (intrinsics.cy_px - half) / f,
        )  # fmt: skip
        u = (np.arange(sk.width_px, dtype=np.float64) - sk.cx_px) / sk.fx_px
        v = (np.arange(sk.height_px, dtype=np.float64) - sk.cy_px) / sk.fy_px
        self._a, self._b = np.meshgrid(u, v)
        self._a32, self._b32 = self._a.astype(np.float32), self._b.astype(np.float32)
        self._rays: PixelRays | None = None
        self._obj = np.zeros((sk.height_px, sk.width_px), dtype=np.uint16)
        self._drawer = PeopleDrawer(intrinsics)
        self._absorbs_lut = np.where(self.scene.absorbs, 255, 0).astype(np.uint8)
        self._buf = _Buffers(h, w)
        self._sbuf = self._buf if f == 1 else _Buffers(sk.height_px, sk.width_px)
        self._static_key: tuple[bytes, bytes, tuple[str, ...]] | None = None

    # ------------------------------------------------------------------ lights, pictures
    def light_at(self, x_m: float, y_m: float) -> tuple[np.ndarray, float]:
        """The RGB gain and the pose detector's light factor at a floor point."""
        sc = self.scene
        rm = sc.rooms.at(x_m, y_m)
        return sc.room_gain[rm], keypoint_light_factor(float(sc.room_brightness[rm]))

    def brightness_at(self, x_m: float, y_m: float) -> float:
        sc = self.scene
        return float(sc.room_brightness[sc.rooms.at(x_m, y_m)])

    def display_subjects(self, factor: float) -> list[Subject]:
        """The people shown on pictures and TVs, as pose-detector subjects."""
        sc = self.scene
        out = []
        for fig in sc.figures:
            light = keypoint_light_factor(float(sc.room_brightness[fig.room]))
            out.append(
                figure_subject(fig.origin_m, fig.right, fig.normal, fig.height_m, light, factor)
            )
        return out

    # ------------------------------------------------------------------ per frame
    def _pixel_rays(self, tilt_rad: float, height_m: float) -> PixelRays:
        r = self._rays
        if r is None or r.tilt_rad != tilt_rad or r.height_m != height_m:
            sc = self.scene
            r = PixelRays(self._a, self._b, self._sk.fx_px, tilt_rad, height_m, self.ceiling_m,
                          sc.floor_id0, sc.ceiling_id0)  # fmt: skip
            self._rays = r
        return r

    def _set_doors(self, closed: tuple[str, ...]) -> None:
        if closed == self._closed:
            return
        sc = self.scene
        self._segs = np.vstack([sc.wall_segs] + [sc.door_segs[n][0] for n in closed])
        self._seg_ids = np.concatenate([sc.wall_ids] + [sc.door_segs[n][1] for n in closed])
        self._closed = closed

    def render(self, view: View, closed_doors: Sequence[str], people: Capsules) -> Rendered:
        """One noise-free frame from ``view`` with the named doors closed.

        The returned arrays are the renderer's own buffers: the next call overwrites them.
        """
        closed = tuple(sorted(closed_doors))
        b = self._buf
        key = (view.position_m.tobytes(), view.rotation.tobytes(), closed)
        if key != self._static_key:  # the arena looks the same from the same view
            self._set_doors(closed)
            rays = self._pixel_rays(view.tilt_rad, float(view.position_m[2]))
            self._background(view, rays)
            self._objects(view)
            st = self._sbuf
            np.take(self._absorbs_lut, st.ids, out=st.static_absorbs, mode="clip")
            # The arena's colours, shaded by distance: kept for the frames from this view.
            np.take(self._frame_colours(view), st.ids, out=st.static_rgba32, mode="clip")
            self._shade_by_distance(st.static_rgba, st.depth, st.atten, st.atten4, st.f1)
            if st is b:
                np.copyto(b.static_depth, b.depth)
            else:  # up to the full image: depth and colour interpolated, the rest nearest
                size = (self.k.width_px, self.k.height_px)
                cv2.resize(st.depth, size, dst=b.static_depth, interpolation=cv2.INTER_NEAREST)
                cv2.resize(st.static_rgba, size, dst=b.static_rgba,
                           interpolation=cv2.INTER_LINEAR)  # fmt: skip
                cv2.resize(st.static_absorbs, size, dst=b.static_absorbs,
                           interpolation=cv2.INTER_NEAREST)  # fmt: skip
                np.copyto(b.depth, b.static_depth)
            self._static_key = key
        else:
            np.copyto(b.depth, b.static_depth)
        px = self._drawer.draw(view.position_m, view.rotation, people, b.depth, b.person)
        np.copyto(b.rgba32, b.static_rgba32)
        np.copyto(b.absorbs, b.static_absorbs)
        if px is not None and px.flat.shape[0]:
            # The people's pixels only: packed RGBA shaded by their own depth, as above.
            n = px.flat.shape[0]
            rgba = px.colour.view(np.uint8).reshape(n, 1, 4)
            depth = np.take(b.depth.reshape(-1), px.flat).reshape(n, 1)
            atten = np.empty((n, 1), dtype=np.uint8)
            self._shade_by_distance(rgba, depth, atten, np.empty((n, 1, 4), np.uint8), depth)
            b.rgba32.reshape(-1)[px.flat] = px.colour
            if people.absorbs is not None:
                lut = np.where(people.absorbs, 255, 0).astype(np.uint8)
                b.absorbs.reshape(-1)[px.flat] = np.take(lut, px.capsule)
        cv2.cvtColor(b.rgba, cv2.COLOR_RGBA2RGB, dst=b.rgb)
        return Rendered(b.rgb, b.depth, b.person, b.absorbs)

    @staticmethod
    def _shade_by_distance(
        rgba: np.ndarray, depth: np.ndarray, atten: np.ndarray, atten4: np.ndarray,
        work: np.ndarray,
    ) -> None:  # fmt: skip
        """``rgba`` (..., 4) uint8 darkened in place as ``1 / (1 + k z)`` of ``depth``
        (``atten``/``atten4``: uint8 work arrays of depth's shape, ``work``: float32, may be
        ``depth`` itself)."""
        np.multiply(depth, DISTANCE_SHADING_PER_M, out=work)
        work += 1.0
        np.divide(255.0, work, out=work)
        np.copyto(atten, work, casting="unsafe")
        cv2.cvtColor(atten, cv2.COLOR_GRAY2RGBA, dst=atten4)
        cv2.multiply(rgba, atten4, dst=rgba, scale=1.0 / 255.0)

    def _background(self, view: View, rays: PixelRays) -> None:
        """Surface ids and depth of walls, floor and ceiling into ``ids`` and ``depth`` (of
        the arena's coarser buffers)."""
        b = self._sbuf
        c = view.position_m
        ang = view.yaw_rad + rays.bin_angle
        dirs = np.column_stack([np.cos(ang), np.sin(ang)])
        r_bin, seg = cast_rays(c[:2], dirs, self._segs)
        face_bin = np.where(seg >= 0, self._seg_ids[np.maximum(seg, 0)], 0).astype(np.intp)
        r_bin = np.minimum(r_bin, FAR_M).astype(np.float32)
        room = self.scene.rooms.along_rays(c[:2], dirs, rays.sample_r)
        r_cols = r_bin[None, ::-1]  # level camera: horizontal range to the wall per column
        if rays.columns:
            np.multiply(r_cols, rays.slope, out=b.f2)  # the ray's height there, above the camera
        else:
            np.take(r_bin, rays.bin, out=b.f1, mode="clip")
            np.multiply(b.f1, rays.slope, out=b.f2)
        np.greater_equal(b.f2, -float(c[2]), out=b.m1)
        np.less_equal(b.f2, self.ceiling_m - float(c[2]), out=b.m2)
        np.logical_and(b.m1, b.m2, out=b.m1)
        # Floor and ceiling: the room under each pixel's point (one room in view: no lookup).
        seen = room.reshape(r_bin.shape[0], -1)[rays.sample_r[None, :] <= r_bin[:, None] + 0.5]
        if seen.size and int(seen.min()) == int(seen.max()):
            np.add(rays.fc_id0, int(seen[0]), out=b.ids)
        else:
            np.take(room, rays.sample_idx, out=b.ids, mode="clip")
            b.ids += rays.fc_id0
        if rays.columns:
            np.copyto(b.ids, face_bin[None, ::-1], where=b.m1)
            np.multiply(r_cols, rays.inv_hn, out=b.f1)
        else:
            np.take(face_bin, rays.bin, out=b.i1, mode="clip")
            np.copyto(b.ids, b.i1, where=b.m1)
            np.multiply(b.f1, rays.inv_hn, out=b.f1)
        np.copyto(b.depth, rays.fc_depth)
        np.copyto(b.depth, b.f1, where=b.m1)

    def _objects(self, view: View) -> None:
        """Draw furniture and displays far-to-near into ``ids``/``depth`` where nearer."""
        sc, k, b = self.scene, self._sk, self._sbuf
        if sc.fid.shape[0] == 0:
            return
        c, rot = view.position_m, view.rotation
        vc = (sc.fverts - c[None, :]) @ rot
        zs = np.maximum(vc[:, 2], NEAR_M)
        uvz = np.column_stack(
            [k.fx_px * vc[:, 0] / zs + k.cx_px, k.fy_px * vc[:, 1] / zs + k.cy_px, vc[:, 2]]
        )
        lo = np.minimum.reduceat(uvz, sc.fstart, axis=0)
        hi = np.maximum.reduceat(uvz, sc.fstart, axis=0)
        w, h = k.width_px, k.height_px
        facing = np.einsum("ij,ij->i", c[None, :] - sc.fpoint, sc.fnormal) > 0
        behind = lo[:, 2] <= NEAR_M
        in_img = (hi[:, 0] >= -1) & (lo[:, 0] <= w) & (hi[:, 1] >= -1) & (lo[:, 1] <= h)
        cand = facing & (hi[:, 2] > NEAR_M) & (in_img | behind)
        idx = np.flatnonzero(cand)
        if idx.shape[0] == 0:
            return
        part_d = np.hypot(sc.part_xy[:, 0] - c[0], sc.part_xy[:, 1] - c[1])
        order = idx[np.lexsort((idx, -part_d[sc.fpart[idx]]))]
        fixed = np.clip(np.rint(uvz[:, :2] * _FIXED), -_LIM, _LIM).astype(np.int32)
        obj = self._obj
        obj.fill(0)
        rows = zip(
            sc.fstart[order].tolist(),
            sc.fcount[order].tolist(),
            sc.fid[order].tolist(),
            sc.fconvex[order].tolist(),
            behind[order].tolist(),
            strict=True,
        )
        front = idx[~behind[idx]]
        x0, y0 = (int(v) for v in lo[front, :2].min(axis=0)) if front.size else (w, h)
        x1, y1 = (int(v) + 2 for v in hi[front, :2].max(axis=0)) if front.size else (0, 0)
        fx, fy, cx, cy, lim = k.fx_px, k.fy_px, k.cx_px, k.cy_px, _LIM / _FIXED
        for s, n, fid, convex, clip in rows:
            if clip:
                cl = _clip_near(vc[s : s + n].tolist(), NEAR_M)
                if len(cl) < 3:
                    continue
                us = [min(max(fx * x / z + cx, -lim), lim) for x, _, z in cl]
                vs = [min(max(fy * y / z + cy, -lim), lim) for _, y, z in cl]
                x0, y0 = min(x0, int(min(us))), min(y0, int(min(vs)))
                x1, y1 = max(x1, int(max(us)) + 2), max(y1, int(max(vs)) + 2)
                pts = np.rint(np.array([us, vs]).T * _FIXED).astype(np.int32)
            else:
                pts = fixed[s : s + n]
            if convex:
                cv2.fillConvexPoly(obj, pts, fid, cv2.LINE_8, _SHIFT)
            else:
                cv2.fillPoly(obj, [pts], fid, cv2.LINE_8, _SHIFT)
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
        if x1 <= x0 or y1 <= y0:
            return
        # Inverse depth of each drawn face: n . (a, b, 1) / (n . (p - c)) in the optical frame.
        used = sc.fid[idx]
        e = np.einsum("ij,ij->i", sc.fpoint[idx] - c[None, :], sc.fnormal[idx])
        coef = (sc.fnormal[idx] @ rot) / np.where(np.abs(e) > 1e-9, e, 1e-9)[:, None]
        pl = self._inv_plane
        pl[:, used] = coef.T
        # Work on the objects' bounding box, in contiguous slices of the flat buffers.
        sh, sw = y1 - y0, x1 - x0
        sub = b.i1.reshape(-1)[: sh * sw].reshape(sh, sw)
        np.copyto(sub, obj[y0:y1, x0:x1])
        inv = b.f1.reshape(-1)[: sh * sw].reshape(sh, sw)
        tmp = b.f2.reshape(-1)[: sh * sw].reshape(sh, sw)
        np.take(pl[0], sub, out=inv, mode="clip")
        inv *= self._a32[y0:y1, x0:x1]
        np.take(pl[1], sub, out=tmp, mode="clip")
        tmp *= self._b32[y0:y1, x0:x1]
        inv += tmp
        np.take(pl[2], sub, out=tmp, mode="clip")
        inv += tmp
        pl[:, used] = 0.0
        # Nearer than the background (by 1 cm: pictures hang on walls) and in front.
        d_sub = b.depth[y0:y1, x0:x1]
        m = b.m1.reshape(-1)[: sh * sw].reshape(sh, sw)
        m2 = b.m2.reshape(-1)[: sh * sw].reshape(sh, sw)
        np.greater(inv, 0.0, out=m)
        with np.errstate(divide="ignore"):
            np.divide(1.0, inv, out=inv)
        np.add(d_sub, 0.01, out=tmp)
        np.less(inv, tmp, out=m2)
        m &= m2
        np.copyto(d_sub, inv, where=m)
        np.copyto(b.ids[y0:y1, x0:x1], sub, where=m)

    def _frame_colours(self, view: View) -> np.ndarray:
        """Colour table (N,) of packed RGBA uint32 for this view: lit albedo x shading."""
        sc = self.scene
        to_cam = view.position_m[None, :] - sc.centre
        to_cam /= np.maximum(np.linalg.norm(to_cam, axis=1, keepdims=True), 1e-9)
        n = sc.normal
        facing = np.abs(np.einsum("ij,ij->i", n, to_cam))
        shade = np.minimum(0.6 + 0.25 * np.maximum(n[:, 2], 0.0) + 0.25 * facing, 1.0)
        shade = np.where(sc.by_angle, shade, sc.fixed)
        rgba = np.zeros((sc.n_surfaces, 4), dtype=np.uint8)
        rgba[:, :3] = np.clip(sc.lit * shade[:, None], 0.0, 255.0)
        return rgba.view(np.uint32).reshape(-1)
