"""Faces on the camera's heads: eyes, brows, nose, mouth, hairline and glasses, per person.

The body model's head is a sphere (:mod:`sim_adapters.sim.body`); the renderer draws it in
skin colour. This module paints a face onto it after rendering. Each person has a face
texture (:func:`face_texture`, drawn once, four times supersampled and averaged down): the
front of the head sphere seen straight on, with the shading a face has under a ceiling
light (dark eye sockets, a bright nose bridge and cheeks, a shadow under the nose and the
lower lip), eyes, brows, mouth, hair above the hairline and glasses. Per frame every head
pixel's ray is intersected with the head sphere and the texture looked up where the ray
meets its front (a texture pyramid level matching the head's size in the image), lit like
the renderer lights capsules; so faces foreshorten as they turn, a profile shows one eye,
the back of the head shows none, and whatever is nearer than the head (depth buffer) keeps
its pixels. The neck just under the chin is darkened (the chin's shadow). OpenCV's Haar
frontal-face cascade finds these faces at 1-2 m on the image enlarged twice.

What varies per person (:class:`FaceStyle`, drawn deterministically from the person's
identity, never from the trial seed, so a person looks the same in every trial): eye
spacing, height and size, iris colour, brow height, thickness and slant, nose length, mouth
height, width and lip thickness, hairline height, hair style (short, fringe, side parting,
long: long hair adds capsules beside and behind the head) and a slight skin-tone variation
(±4 % per channel) around the scenario's skin colour; glasses come from the scenario. Skin
and hair colours are the scenario's.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass

import cv2
import numpy as np

from executive.port import CameraIntrinsics
from sim_adapters.sim.sensors.render import DISTANCE_SHADING_PER_M

SUPERSAMPLE = 4
"""Faces are drawn at this many times the image resolution and averaged down."""
_SHIFT = 4
_FIX = float(1 << _SHIFT)
MIN_RADIUS_PX = 6.0
"""Heads smaller than this in the image [px] get no face (beyond about 4 m the eyes are
under a pixel and no face detector finds a face that small)."""
HAIR_STYLES = ("short", "fringe", "side", "long")
IRIS_RGB = ((55, 35, 22), (95, 62, 35), (80, 110, 150), (90, 112, 78), (110, 115, 120))
SCLERA_RGB = (232, 228, 222)
GLASSES_RGB = (25, 25, 28)
CHIN_SHADOW = 0.6
"""The neck just under the chin keeps this share of its light."""


@dataclass(frozen=True, slots=True)
class FaceStyle:
    """A person's face, in head radii (heights up from the head centre, negative below)."""

    eye_dx: float
    eye_y: float
    eye_size: float
    iris_rgb: tuple[int, int, int]
    brow_y: float
    brow_thick: float
    brow_slant: float
    nose_y: float
    mouth_y: float
    mouth_w: float
    lip_thick: float
    hairline: float
    hair_style: str
    skin_tint: tuple[float, float, float]
    glasses: bool


def face_style(key: str, glasses: bool) -> FaceStyle:
    """The face of the person identified by ``key`` (deterministic)."""
    rng = np.random.default_rng(zlib.crc32(("face/" + key).encode()))
    u = rng.uniform
    eye_y = u(-0.3, -0.16)
    return FaceStyle(
        eye_dx=u(0.3, 0.39),
        eye_y=eye_y,
        eye_size=u(0.8, 1.25),
        iris_rgb=IRIS_RGB[int(rng.integers(len(IRIS_RGB)))],
        brow_y=eye_y + u(0.17, 0.28),
        brow_thick=u(0.035, 0.075),
        brow_slant=u(-12.0, 12.0),
        nose_y=eye_y - u(0.2, 0.3),
        mouth_y=eye_y - u(0.4, 0.5),
        mouth_w=u(0.15, 0.26),
        lip_thick=u(0.035, 0.065),
        hairline=u(0.3, 0.62),
        hair_style=HAIR_STYLES[int(rng.integers(len(HAIR_STYLES)))],
        skin_tint=(u(0.96, 1.04), u(0.96, 1.04), u(0.96, 1.04)),
        glasses=glasses,
    )


@dataclass(frozen=True, slots=True)
class Head:
    """A head to paint: centre (3,) and radius [m], unit ``forward`` (the face) and ``up``
    (3,) in the map frame, the skin and hair albedos (3,) 0..255, the face's style and the
    light."""

    centre_m: np.ndarray
    radius_m: float
    forward: np.ndarray
    up: np.ndarray
    skin_albedo: tuple[int, int, int]
    hair_albedo: tuple[int, int, int]
    style: FaceStyle
    gain: np.ndarray
    """The room light's RGB gain (3,) at the person."""


def head_frame(centre_m: np.ndarray, neck_m: np.ndarray, forward: np.ndarray) -> tuple:
    """Unit ``forward``, ``up`` of a head from its centre, the neck keypoint and the face's
    direction (``forward`` made perpendicular to ``up``)."""
    cx, cy, cz = (float(v) for v in centre_m)
    nx, ny, nz = (float(v) for v in neck_m)
    ux, uy, uz = cx - nx, cy - ny, cz - nz
    n = math.sqrt(ux * ux + uy * uy + uz * uz) or 1e-9
    ux, uy, uz = ux / n, uy / n, uz / n
    fx, fy, fz = (float(v) for v in forward)
    d = fx * ux + fy * uy + fz * uz
    fx, fy, fz = fx - d * ux, fy - d * uy, fz - d * uz
    m = math.sqrt(fx * fx + fy * fy + fz * fz)
    up = np.array([ux, uy, uz])
    if m < 1e-6:
        return np.asarray(forward, dtype=np.float64), up
    return np.array([fx / m, fy / m, fz / m]), up


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` of two 3-vectors (np.cross costs more than the arithmetic for one pair)."""
    ax, ay, az = a.tolist()
    bx, by, bz = b.tolist()
    return np.array([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])


LONG_HAIR_CAPSULES = 3
"""Long hair: one capsule down each side of the head and one down the back."""


def long_hair_capsules(
    centre_m: np.ndarray, radius_m: float, forward: np.ndarray, up: np.ndarray
) -> np.ndarray:
    """Capsules ``(3, 7)`` ``[a xyz, b xyz, radius]`` of long hair: down both sides and the
    back of the head (plain floats: three 3-vectors cost more in numpy than in Python)."""
    r = radius_m
    c = centre_m.tolist()
    f = forward.tolist()
    u = up.tolist()
    lf = _cross(up, forward).tolist()
    rows = []
    for side in (-1.0, 1.0):
        ka, kb = side * 0.72, side * 0.8
        a = [c[i] + r * (-0.25 * f[i] + ka * lf[i] + 0.15 * u[i]) for i in range(3)]
        b = [c[i] + r * (-0.45 * f[i] + kb * lf[i] - 1.7 * u[i]) for i in range(3)]
        rows.append([*a, *b, 0.38 * r])
    a = [c[i] + r * (-0.55 * f[i] + 0.2 * u[i]) for i in range(3)]
    b = [c[i] + r * (-0.85 * f[i] - 1.9 * u[i]) for i in range(3)]
    rows.append([*a, *b, 0.55 * r])
    return np.array(rows)


TEXTURE_PX = 64
"""Side of a person's face texture [px] (the front of the head sphere, orthographic)."""


def face_texture(style: FaceStyle, skin: np.ndarray, hair: np.ndarray) -> np.ndarray:
    """A person's face as an albedo image ``(T, T, 3)`` float32 0..255: the front of the head
    sphere seen straight on (x: the person's right to left, y: top to bottom, the sphere's
    outline the inscribed circle). Drawn 4x larger and averaged down. ``skin`` and ``hair``
    are the scenario's albedos (3,) 0..255."""
    s = SUPERSAMPLE
    n = TEXTURE_PX * s
    skin = np.asarray(skin, dtype=np.float64) * np.array(style.skin_tint)
    img = np.empty((n, n, 3), dtype=np.float32)
    img[:] = skin

    def px(lat: float, hgt: float) -> tuple[int, int]:
        return (round((lat + 1.0) * 0.5 * n * _FIX), round((1.0 - hgt) * 0.5 * n * _FIX))

    def ax(a: float, b: float) -> tuple[int, int]:
        return (max(round(a * 0.5 * n * _FIX), 1), max(round(b * 0.5 * n * _FIX), 1))

    def col(c: np.ndarray | tuple[float, ...]) -> tuple[float, ...]:
        return tuple(float(v) for v in np.clip(np.asarray(c, dtype=np.float64), 0, 255))

    def ell(
        lat: float,
        hgt: float,
        a: float,
        b: float,
        c: np.ndarray | tuple[float, ...],
        ang: float = 0.0,
        thick: int = -1,
        arc: tuple[float, float] = (0.0, 360.0),
    ) -> None:
        cv2.ellipse(img, px(lat, hgt), ax(a, b), ang, arc[0], arc[1], col(c), thick,
                    cv2.LINE_AA, _SHIFT)  # fmt: skip

    st = style
    ex, ey, es = st.eye_dx, st.eye_y, st.eye_size
    lw = max(1, round(0.035 * n * 0.5))
    # Shading a face has under a ceiling light: dark sockets, a bright bridge, a shadow
    # under the nose and the lower lip, lighter forehead and cheeks.
    ell(0.0, st.brow_y + 0.25, 0.55, 0.22, skin * 1.06)
    for sign in (-1.0, 1.0):
        ell(sign * ex, ey + 0.02, 0.24 * es, 0.16 * es, skin * 0.58)
        ell(sign * (ex + 0.05), ey - 0.28, 0.2, 0.14, skin * 1.05)  # cheek
    ell(0.0, 0.5 * (ey + st.nose_y), 0.07, 0.5 * (ey - st.nose_y) + 0.05, skin * 1.1)
    for sign in (-1.0, 1.0):
        ell(sign * 0.1, st.nose_y + 0.07, 0.03, 0.08, skin * 0.85)  # beside the nose tip
    ell(0.0, st.nose_y - 0.04, 0.13, 0.05, skin * 0.6)
    ell(0.0, st.mouth_y - st.lip_thick - 0.06, 0.2, 0.05, skin * 0.85)  # under the lower lip
    # Eyes, brows, mouth.
    brow = np.minimum(np.asarray(hair, dtype=np.float64), skin) * 0.35
    for sign in (-1.0, 1.0):
        lat = sign * ex
        ell(lat, ey, 0.1 * es, 0.045 * es, np.array(SCLERA_RGB) * 0.75)
        ell(lat, ey, 0.055 * es, 0.055 * es, np.array(st.iris_rgb) * 0.6)
        ell(lat, ey, 0.12 * es, 0.06 * es, skin * 0.25, thick=lw, arc=(180.0, 360.0))
        ell(sign * (ex + 0.02), st.brow_y, 0.19, st.brow_thick, brow, ang=-sign * st.brow_slant)
    ell(0.0, st.mouth_y, st.mouth_w, st.lip_thick, skin * np.array([0.78, 0.52, 0.52]))
    ell(0.0, st.mouth_y, st.mouth_w * 0.9, 0.012, skin * 0.35)
    if st.glasses:
        for sign in (-1.0, 1.0):
            ell(sign * ex, ey, 0.25, 0.17, GLASSES_RGB, thick=lw)
        ell(0.0, ey + 0.05, 0.1, 0.02, GLASSES_RGB, thick=lw, arc=(180.0, 360.0))
    # Hair: above the hairline, at the temples, and down the sides for long hair.
    if np.abs(np.asarray(hair, dtype=np.float64) - skin / np.array(st.skin_tint)).max() > 1:
        line = {"fringe": st.brow_y + 0.16, "side": st.brow_y + 0.22}.get(
            st.hair_style, st.hairline
        )
        lat = np.linspace(-1.0, 1.0, 21)
        slant = 0.22 * lat if st.hair_style == "side" else 0.0
        edge = line + slant + 0.03 * np.cos(lat * 11.0)
        temple = ey + (0.05 if st.hair_style != "long" else -0.9)
        edge = np.where(np.abs(lat) > 0.78, np.minimum(edge, temple), edge)
        pts = [px(float(a), float(b)) for a, b in zip(lat, edge, strict=True)]
        pts += [px(1.0, 1.05), px(-1.0, 1.05)]
        cv2.fillPoly(img, [np.array(pts, dtype=np.int32)], col(hair), cv2.LINE_AA, _SHIFT)
    return cv2.resize(img, (TEXTURE_PX, TEXTURE_PX), interpolation=cv2.INTER_AREA)


class FacePainter:
    """Paints the faces of :class:`Head` s into a rendered frame (in place): each head
    pixel's ray meets the head sphere, whose front carries the person's face texture."""

    def __init__(self, intrinsics: CameraIntrinsics) -> None:
        self.k = k = intrinsics
        self._textures: dict[int, list[np.ndarray]] = {}
        xs = (np.arange(k.width_px, dtype=np.float32) - k.cx_px) / k.fx_px
        ys = (np.arange(k.height_px, dtype=np.float32) - k.cy_px) / k.fy_px
        dx, dy = np.meshgrid(xs, ys)
        inv = 1.0 / np.sqrt(dx * dx + dy * dy + 1.0)
        self._rays = (dx * inv, dy * inv, inv)
        """Unit ray of every pixel in the optical frame (x, y, z), each (H, W) float32."""

    def paint(
        self,
        rgb: np.ndarray,
        depth_m: np.ndarray,
        heads: list[Head],
        cam_m: np.ndarray,
        rotation: np.ndarray,
    ) -> int:
        """Paint every head that shows its face; returns how many were painted."""
        painted = 0
        for head in heads:
            painted += self._paint(rgb, depth_m, head, cam_m, rotation)
        return painted

    def _pyramid(self, head: Head) -> list[np.ndarray]:
        key = id(head.style)
        tex = self._textures.get(key)
        if tex is None:
            base = face_texture(head.style, head.skin_albedo, head.hair_albedo)
            tex = [base]
            while tex[-1].shape[0] > 8:
                tex.append(cv2.pyrDown(tex[-1]))
            self._textures[key] = tex
        return tex

    def _paint(
        self, rgb: np.ndarray, depth: np.ndarray, head: Head, cam: np.ndarray, rot: np.ndarray
    ) -> int:
        to_cam = cam - head.centre_m
        tx, ty, tz = to_cam.tolist()
        dist = math.sqrt(tx * tx + ty * ty + tz * tz)
        if float(np.dot(head.forward, to_cam)) < -0.2 * dist:
            return 0  # seen from behind: no face
        k = self.k
        pc = rot.T @ (head.centre_m - cam)
        if pc[2] < 0.2:
            return 0
        r_px = k.fx_px * head.radius_m / pc[2]
        if r_px < MIN_RADIUS_PX:
            return 0
        uc, vc = k.fx_px * pc[0] / pc[2] + k.cx_px, k.fy_px * pc[1] / pc[2] + k.cy_px
        h, w = depth.shape
        x0, y0 = max(int(uc - 1.1 * r_px), 0), max(int(vc - 1.1 * r_px), 0)
        x1, y1 = min(int(uc + 1.1 * r_px) + 2, w), min(int(vc + 1.5 * r_px) + 2, h)
        if x1 - x0 < 2 or y1 - y0 < 2:
            return 0
        # Rays of the patch's pixels (optical frame, unit) against the sphere.
        rx, ry, rz = (g[y0:y1, x0:x1] for g in self._rays)
        c = pc.astype(np.float32)
        r = head.radius_m
        b = rx * c[0] + ry * c[1] + rz * c[2]  # ray . centre
        disc = b * b - np.float32(float(c @ c) - r * r)
        # Rim pixels the rasteriser drew but the exact sphere just misses count as rim.
        near_rim = disc > -0.3 * r * r
        root = np.sqrt(np.maximum(disc, 0.0))
        t = b - root  # distance to the near surface
        z_hit = rz * t
        d = depth[y0:y1, x0:x1]
        # (the renderer's head relief is softer than the sphere's: allow for it near the rim)
        on_head = near_rim & (d > z_hit - 0.75 * r) & (d < z_hit + 0.2 * r)
        if not on_head.any():
            return 0
        # Surface point relative to the centre, in face coordinates (texture pixels).
        px_, py_, pz_ = rx * t - c[0], ry * t - c[1], rz * t - c[2]
        left = _cross(head.up, head.forward)
        tex_levels = self._pyramid(head)
        level = 0
        while level + 1 < len(tex_levels) and tex_levels[level].shape[0] > 4.0 * r_px:
            level += 1
        tex = tex_levels[level]
        half = 0.5 * tex.shape[0]
        f_o = (rot.T @ head.forward).astype(np.float32)
        l_o = (rot.T @ left * (half / r)).astype(np.float32)
        u_o = (rot.T @ head.up * (-half / r)).astype(np.float32)
        mine = on_head & (px_ * f_o[0] + py_ * f_o[1] + pz_ * f_o[2] > 0.0)
        map_x = px_ * l_o[0] + py_ * l_o[1] + pz_ * l_o[2] + np.float32(half - 0.5)
        map_y = px_ * u_o[0] + py_ * u_o[1] + pz_ * u_o[2] + np.float32(half - 0.5)
        # Under the chin the neck is in the head's shadow (a ceiling light), fading out
        # 0.4 radii below it (``below``: how far the ray passes from the centre).
        below = np.sqrt(np.maximum(np.float32(c @ c) - b * b, 0.0)) * np.float32(1.0 / r)
        chin = ~near_rim & (map_y > 1.5 * half) & (np.abs(d - c[2]) < 0.6 * r) & (below < 1.4)
        albedo = cv2.remap(tex, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        # Lit as the renderer lights capsules: 0.7 at the rim to 1 facing the camera (the
        # cosine to the ray is root / r), the room's light, darker with distance.
        shade = (0.7 + (0.3 / r) * root) / (1.0 + DISTANCE_SHADING_PER_M * z_hit)
        lit = albedo * head.gain.astype(np.float32) * shade[:, :, None]
        patch = rgb[y0:y1, x0:x1]
        if chin.any():
            gain = CHIN_SHADOW + (1.0 - CHIN_SHADOW) * np.clip((below - 1.0) / 0.4, 0.0, 1.0)
            np.copyto(lit, patch * gain[:, :, None], where=chin[:, :, None], casting="unsafe")
            mine |= chin
        np.clip(lit, 0.0, 255.0, out=lit)
        np.copyto(patch, lit, where=mine[:, :, None], casting="unsafe")
        return 1
