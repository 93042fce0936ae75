"""People for the camera's renderer: body capsules drawn far-to-near, z-tested per pixel.

Each capsule is rasterised by OpenCV (a disc, a thick line or a tapered hull) into an id
image; every pixel then gets the capsule's surface depth (round across: the relief of a
capsule :data:`BULGE_SOFTNESS` times wider, so the two torso capsules make one rounded
chest), is kept where it is nearer than the scene, and is shaded:

- **across** the capsule by the surface's angle to the camera (0.7 at the rim to 1 facing
  it), brighter on the image's left side (a light beside the camera);
- **down** the body: lower parts a little darker (a ceiling light), 0.9 at the floor;
- **folds**: clothing capsules get creases, two slanted wave trains along the capsule
  (wavelengths about 11-19 cm and 2.2 times that, phases per capsule) whose sum darkens the
  troughs by up to 70 % of ``fold`` and lights the ridges by up to 30 % of it (0.3 for
  garments, 0.08 for shoes, 0 for skin and hair; about neutral on average), so a garment's
  brightness varies across it irregularly, like real cloth.

The shade is quantised to :data:`SHADE_LEVELS` steps of a per-capsule colour table.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from executive.port import CameraIntrinsics

NEAR_M = 0.05
"""Near clipping distance [m]."""
SHADE_LEVELS = 24
SHADE_MIN, SHADE_MAX = 0.42, 1.15
"""People are shaded in SHADE_LEVELS steps from SHADE_MIN to SHADE_MAX of their lit colour."""
BULGE_SOFTNESS = 1.4
"""A capsule's relief across is that of a cylinder this much wider than it is drawn, so
side-by-side capsules (the torso) make a gently rounded surface, not two tubes."""
SIDE_LIGHT = 0.12
"""Brightness gained on the image-left side of a capsule (and lost on the right)."""
FLOOR_SHADE = 0.9
"""Brightness at the floor relative to head height (a ceiling light)."""
FOLD_WAVELENGTH_M = 0.15
"""Typical distance between a garment's creases along a limb or the torso [m]."""
_FIXED = 16.0
_SHIFT = 4


@dataclass(frozen=True, slots=True)
class Capsules:
    """People's body segments: ends ``a_m``/``b_m`` (N, 3) [m], ``radius_m`` (N,), lit
    colour ``rgb`` (N, 3) in 0..255 (albedo x room light); ``fold`` (N,) the depth of the
    cloth's creases (0: smooth), ``phase`` (N,) their phase [rad]; ``absorbs`` (N,) bool:
    black material that a depth sensor's infrared pattern does not come back from."""

    a_m: np.ndarray
    b_m: np.ndarray
    radius_m: np.ndarray
    rgb: np.ndarray
    fold: np.ndarray | None = None
    phase: np.ndarray | None = None
    absorbs: np.ndarray | None = None

    @staticmethod
    def empty() -> Capsules:
        z3 = np.zeros((0, 3))
        return Capsules(z3, z3, np.zeros(0), z3.astype(np.float32))


@dataclass(frozen=True, slots=True)
class PeoplePixels:
    """What the people layer drew: visible pixels (flat indices), their packed RGBA colour
    (before distance shading) and their capsule index."""

    flat: np.ndarray
    colour: np.ndarray
    capsule: np.ndarray


class PeopleDrawer:
    """Draws :class:`Capsules` into a renderer's depth buffer (owns its id image)."""

    def __init__(self, intrinsics: CameraIntrinsics) -> None:
        self.k = intrinsics
        w, h = intrinsics.width_px, intrinsics.height_px
        self._pid = np.zeros((h, w), dtype=np.uint16)
        self._mask = np.zeros((h, w), dtype=bool)
        self._levels = np.linspace(SHADE_MIN, SHADE_MAX, SHADE_LEVELS, dtype=np.float32)

    def draw(
        self,
        c: np.ndarray,
        rot: np.ndarray,
        caps: Capsules,
        depth: np.ndarray,
        person: np.ndarray,
    ) -> PeoplePixels | None:
        """Draw capsules far-to-near seen from ``c`` (3,) with rotation optical->map ``rot``
        and z-test them per pixel against ``depth`` (updated, with ``person``)."""
        h, w = depth.shape
        person.fill(False)
        if caps.radius_m.shape[0] == 0:
            return None
        k = self.k
        pa = (caps.a_m - c[None, :]) @ rot
        pb = (caps.b_m - c[None, :]) @ rot
        za, zb = pa[:, 2], pb[:, 2]
        keep = np.maximum(za, zb) > NEAR_M
        if float(min(za.min(), zb.min())) < NEAR_M:  # clip ends behind the near plane
            with np.errstate(divide="ignore", invalid="ignore"):
                ta = np.clip((NEAR_M - za) / (zb - za), 0.0, 1.0)[:, None]
                tb = np.clip((NEAR_M - zb) / (za - zb), 0.0, 1.0)[:, None]
            pa, pb = (
                np.where((za < NEAR_M)[:, None], pa + ta * (pb - pa), pa),
                np.where((zb < NEAR_M)[:, None], pb + tb * (pa - pb), pb),
            )
        za, zb = np.maximum(pa[:, 2], NEAR_M), np.maximum(pb[:, 2], NEAR_M)
        uax, uay = k.fx_px * pa[:, 0] / za + k.cx_px, k.fy_px * pa[:, 1] / za + k.cy_px
        ubx, uby = k.fx_px * pb[:, 0] / zb + k.cx_px, k.fy_px * pb[:, 1] / zb + k.cy_px
        ra, rb = k.fx_px * caps.radius_m / za, k.fx_px * caps.radius_m / zb
        lox, loy = np.minimum(uax - ra, ubx - rb), np.minimum(uay - ra, uby - rb)
        hix, hiy = np.maximum(uax + ra, ubx + rb), np.maximum(uay + ra, uby + rb)
        keep &= (hix >= 0) & (lox < w) & (hiy >= 0) & (loy < h)
        keep &= np.maximum(ra, rb) < 4.0 * max(w, h)
        idx = np.flatnonzero(keep)
        if idx.shape[0] == 0:
            return None
        pid = self._pid
        pid.fill(0)
        # Per capsule, drawn far-to-near: a disc (sphere), a thick line (even radius) or a
        # tapered hull (quad + two end discs), all in 1/16 px.
        seg_px = np.hypot(ubx - uax, uby - uay)
        inv_seg = 1.0 / np.maximum(seg_px, 1e-9)
        rmax = np.maximum(ra, rb)
        kind = np.where(seg_px < 0.5, 0, np.where(np.abs(ra - rb) < 0.15 * rmax, 1, 2))
        quads = None
        if (kind[idx] == 2).any():
            nx, ny = -(uby - uay) * inv_seg, (ubx - uax) * inv_seg  # unit normal in the image
            quads = np.rint(
                np.stack(
                    [
                        np.stack([uax + nx * ra, uay + ny * ra], axis=1),
                        np.stack([ubx + nx * rb, uby + ny * rb], axis=1),
                        np.stack([ubx - nx * rb, uby - ny * rb], axis=1),
                        np.stack([uax - nx * ra, uay - ny * ra], axis=1),
                    ],
                    axis=1,
                )
                * _FIXED
            ).astype(np.int32)
        order = idx[np.argsort(-(za[idx] + zb[idx]), kind="stable")]
        ends = np.rint(np.stack([uax, uay, ubx, uby], axis=1)[order] * _FIXED).astype(np.int64)
        fa, fb = ends[:, 0:2].tolist(), ends[:, 2:4].tolist()
        thick = np.maximum(1, np.rint(ra + rb)).astype(np.int64)[order].tolist()
        r16 = np.maximum(1, np.rint(np.stack([ra, rb, rmax], axis=1) * _FIXED)).astype(np.int64)
        rows = zip(order.tolist(), kind[order].tolist(), fa, fb, thick, r16[order].tolist(),
                   strict=True)  # fmt: skip
        for i, kd, a0, a1, th, (r0, r1, rm) in rows:
            if kd == 0:
                cv2.circle(pid, a0, rm, i + 1, -1, cv2.LINE_8, _SHIFT)
            elif kd == 1:
                cv2.line(pid, a0, a1, i + 1, th, cv2.LINE_8, _SHIFT)
            else:
                assert quads is not None
                cv2.fillConvexPoly(pid, quads[i], i + 1, cv2.LINE_8, _SHIFT)
                cv2.circle(pid, a0, r0, i + 1, -1, cv2.LINE_8, _SHIFT)
                cv2.circle(pid, a1, r1, i + 1, -1, cv2.LINE_8, _SHIFT)
        np.not_equal(pid, 0, out=self._mask)  # (a bool mask is much faster to scan than uint16)
        flat = np.flatnonzero(self._mask)
        if flat.shape[0] == 0:
            return None
        # Pixels grouped by capsule (a radix sort of small ints), so that every per-capsule
        # value reaches its pixels by np.repeat (contiguous, far cheaper than a gather).
        ids = np.take(pid.reshape(-1), flat)
        by_capsule = np.argsort(ids, kind="stable")
        flat = np.take(flat, by_capsule)
        n_caps = caps.radius_m.shape[0]
        counts = np.bincount(np.take(ids, by_capsule), minlength=n_caps + 1)[1:]
        ci = np.repeat(np.arange(n_caps, dtype=np.intp), counts)
        f32 = np.float32
        flat_f = flat.astype(f32)  # exact: fewer than 2**24 pixels
        ys = np.floor((flat_f + f32(0.5)) * f32(1.0 / w))
        xs = flat_f - ys * f32(w)
        # Surface depth: nearest point of the capsule's axis in the image, minus the bulge.
        fold = caps.fold if caps.fold is not None else np.zeros(n_caps)
        phase = caps.phase if caps.phase is not None else np.zeros(n_caps)
        length_m = np.linalg.norm(caps.b_m - caps.a_m, axis=1)
        waves = length_m * (2.0 * np.pi / FOLD_WAVELENGTH_M) * (0.75 + 0.5 * ((phase * 7.3) % 1.0))
        geometry = np.stack(
            [uax, uay, ubx - uax, uby - uay, inv_seg * inv_seg, za, zb - za, caps.radius_m]
        ).astype(f32)
        pax, pay, dx, dy, inv_len2, z0, dz, r_m = (np.repeat(g, counts) for g in geometry)
        qx, qy = xs - pax, ys - pay
        tt = (qx * dx + qy * dy) * inv_len2
        np.clip(tt, 0.0, 1.0, out=tt)
        ex, ey = qx - tt * dx, qy - tt * dy
        z_ax = z0 + tt * dz
        r_px = f32(k.fx_px * BULGE_SOFTNESS) * r_m / z_ax
        q2 = (ex * ex + ey * ey) / (r_px * r_px)
        np.minimum(q2, 1.0, out=q2)
        bulge = np.sqrt(1.0 - q2)
        zp = z_ax - r_m * bulge
        d_flat = depth.reshape(-1)
        vis = zp < np.take(d_flat, flat)
        np.copyto(person, self._mask)
        hidden = not bool(vis.all())
        if hidden:  # shaded below with the rest (elementwise), then left out
            person.reshape(-1)[flat[~vis]] = False
            keep_px = np.flatnonzero(vis)
            d_flat[flat[keep_px]] = zp[keep_px]
        else:
            d_flat[flat] = zp
        # Shade: round across, lit from the image's left, creased cloth (and, per capsule in
        # the colour table, darker lower down).
        cloth = np.stack(
            [fold, waves, phase, 1.0 / np.maximum(rmax, 0.5), (ubx - uax) * inv_seg,
             (uby - uay) * inv_seg]
        ).astype(f32)  # fmt: skip
        fold_c, waves_c, ph, inv_r, dxs, dys = (np.repeat(g, counts) for g in cloth)
        ex *= inv_r  # -1..1 across the capsule in the image (x part)
        shade = (0.7 + 0.3 * bulge) * (1.0 - SIDE_LIGHT * ex)
        # Two slanted wave trains (different lengths and slants) make irregular creases.
        tt *= waves_c
        tt += ph
        side = ey * inv_r * dxs - ex * dys  # signed offset across the axis, -1..1
        crease = np.sin(tt + f32(1.3) * side)
        crease += np.sin(f32(0.45) * tt - f32(1.9) * side + ph)
        crease += f32(2.0)
        crease *= f32(0.25)  # 0..1
        crease *= crease
        np.subtract(f32(0.3), crease, out=crease)
        crease *= fold_c
        crease += f32(1.0)
        shade *= crease  # ridges lit, troughs dark
        mid_z = 0.5 * (caps.a_m[:, 2] + caps.b_m[:, 2])
        height = FLOOR_SHADE + (1.0 - FLOOR_SHADE) * np.minimum(mid_z * 0.6, 1.0)
        lit = caps.rgb[:, None, :] * (height[:, None, None] * self._levels[None, :, None])
        packed = np.zeros((n_caps, SHADE_LEVELS, 4), dtype=np.uint8)
        packed[:, :, :3] = np.clip(lit, 0.0, 255.0)
        table32 = packed.view(np.uint32).reshape(-1)
        shade -= f32(SHADE_MIN)
        shade *= f32((SHADE_LEVELS - 1) / (SHADE_MAX - SHADE_MIN))
        shade += f32(0.5)
        level = shade.astype(np.intp)
        np.clip(level, 0, SHADE_LEVELS - 1, out=level)
        level += ci * SHADE_LEVELS
        colour = np.take(table32, level)
        if hidden:
            return PeoplePixels(flat[keep_px], colour[keep_px], ci[keep_px])
        return PeoplePixels(flat, colour, ci)
