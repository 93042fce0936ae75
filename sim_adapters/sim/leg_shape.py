"""Legs as a laser sees them: cross-sections wider and flatter than a cylinder.

A leg cut by a horizontal plane is an ellipse in the body frame: ``half_width_m`` across
(left-right) and ``half_depth_m`` front-back, from the clothing over it (trousers hang wide
and flat; bare legs and tights are narrower and rounder; a long skirt is one wide shape around
both legs) scaled by the person's build (their shin radius and height) and a per-person
factor. Through the gait the section changes: a tilted shin is cut obliquely, so the ellipse
stretches by ``1 / cos(tilt)`` along the shin's lean. The stance width (the distance between
the feet of a standing person) varies per person and drifts slowly over time.

Per-person factors come from a stable hash of what the person looks like (height, build,
clothing colours; never their id), so every trial of a scenario gives a person the same legs,
and no random stream changes. The outlines are
closed counter-clockwise polygons of :data:`OUTLINE_VERTICES` vertices, for the laser's
one-sided segment targets.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

OUTLINE_VERTICES = 16
TROUSERS_HALF_WIDTH_M = 0.09
TROUSERS_FLATNESS = 0.72
"""Front-back / left-right half-axis ratio of a trouser leg's section."""
BARE_HALF_WIDTH_M = 0.068
BARE_FLATNESS = 0.78
LONG_SKIRT_FLATNESS = 0.55
PERSON_SPREAD = 0.12
"""Per-person size factor: uniform in 1 +- this."""
STANCE_M = (0.17, 0.32)
"""Range of a standing person's feet distance (centre to centre) [m]."""
STANCE_DRIFT_M = 0.035
STANCE_PERIOD_S = (9.0, 17.0)
BARE_WORDS = ("short", "skirt", "dress", "tights", "legging", "bare")
LONG_WORDS = ("long skirt", "maxi", "gown", "long dress", "robe")
DEFAULT_SHIN_RADIUS_M = 0.06
REFERENCE_HEIGHT_M = 1.72


def clothing_kind(lower_type: str) -> str:
    """``"long_skirt"``, ``"bare"`` (shorts, skirts and dresses end above the scan plane,
    tights and leggings hug the leg) or ``"trousers"`` (anything else) from a garment name."""
    t = lower_type.lower()
    if any(w in t for w in LONG_WORDS):
        return "long_skirt"
    if any(w in t for w in BARE_WORDS):
        return "bare"
    return "trousers"


def _unit_draws(person_key: str, k: int) -> list[float]:
    """``k`` stable numbers in [0, 1) from what a person looks like."""
    out = []
    for i in range(k):
        h = zlib.crc32(f"{person_key}/{i}".encode())
        out.append((h & 0xFFFFFF) / float(0x1000000))
    return out


@dataclass(frozen=True, slots=True)
class LegShape:
    """One person's legs at laser height."""

    kind: str
    half_width_m: float
    half_depth_m: float
    stance_m: float
    stance_phase_rad: float
    stance_period_s: float
    reflectivity: float
    """How well the clothing (or skin) returns the laser, 0-1 (dark fabric: low)."""

    def stance_at_m(self, t_s: float) -> float:
        """The standing feet distance at ``t_s`` [m]."""
        w = 2.0 * math.pi / self.stance_period_s
        return self.stance_m + STANCE_DRIFT_M * math.sin(w * t_s + self.stance_phase_rad)


@lru_cache(maxsize=1024)
def leg_shape(
    person_key: str,
    lower_type: str,
    lower_rgb: tuple[int, int, int],
    skin_rgb: tuple[int, int, int],
    shin_radius_m: float,
    height_m: float,
) -> LegShape:
    """A person's legs from their clothing, build and id."""
    kind = clothing_kind(lower_type)
    u = _unit_draws(person_key, 4)
    build = (shin_radius_m / DEFAULT_SHIN_RADIUS_M) * math.sqrt(height_m / REFERENCE_HEIGHT_M)
    size = build * (1.0 + PERSON_SPREAD * (2.0 * u[0] - 1.0))
    if kind == "trousers" or kind == "long_skirt":
        half_w, flat, rgb = TROUSERS_HALF_WIDTH_M * size, TROUSERS_FLATNESS, lower_rgb
    else:
        half_w, flat, rgb = BARE_HALF_WIDTH_M * size, BARE_FLATNESS, skin_rgb
    lo, hi = STANCE_M
    stance = (lo + (hi - lo) * u[1]) * math.sqrt(height_m / REFERENCE_HEIGHT_M)
    plo, phi = STANCE_PERIOD_S
    luminance = (0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]) / 255.0
    return LegShape(kind, half_w, half_w * flat, stance, 2.0 * math.pi * u[2],
                    plo + (phi - plo) * u[3], 0.15 + 0.85 * luminance)  # fmt: skip


_ANG = np.linspace(0.0, 2.0 * math.pi, OUTLINE_VERTICES, endpoint=False)
_COS, _SIN = np.cos(_ANG), np.sin(_ANG)
_NEXT = np.roll(np.arange(OUTLINE_VERTICES), -1)


def ellipse_edges(
    centres_xy: np.ndarray,
    facing_rad: np.ndarray,
    half_width_m: np.ndarray,
    half_depth_m: np.ndarray,
    lean_xy: np.ndarray,
) -> np.ndarray:
    """Edges ``(K * OUTLINE_VERTICES, 4)`` [x1, y1, x2, y2] of ``K`` counter-clockwise ellipse
    outlines in the map frame (all arguments per ellipse, ``(K,)`` or ``(K, 2)``): centred at
    ``centres_xy``, ``half_depth_m`` along the facing, ``half_width_m`` across it, stretched
    along ``lean_xy`` (the horizontal part of a leaning segment's unit axis, of length
    ``sin(tilt)``) by ``1 / cos(tilt)``."""
    centres = np.asarray(centres_xy, dtype=np.float64).reshape(-1, 2)
    facing = np.asarray(facing_rad, dtype=np.float64)[:, None]
    c, s = np.cos(facing), np.sin(facing)
    f = np.asarray(half_depth_m, dtype=np.float64)[:, None] * _COS
    lat = np.asarray(half_width_m, dtype=np.float64)[:, None] * _SIN
    x = c * f - s * lat
    y = s * f + c * lat
    lean = np.asarray(lean_xy, dtype=np.float64).reshape(-1, 2)
    sin2 = lean[:, 0] * lean[:, 0] + lean[:, 1] * lean[:, 1]
    stretch = np.where(sin2 > 1e-6, 1.0 / np.sqrt(np.maximum(1.0 - sin2, 0.04)) - 1.0, 0.0)
    u = lean / np.sqrt(np.maximum(sin2, 1e-12))[:, None]
    along = (x * u[:, :1] + y * u[:, 1:]) * stretch[:, None]
    px = x + along * u[:, :1] + centres[:, :1]
    py = y + along * u[:, 1:] + centres[:, 1:]
    out = np.empty((px.shape[0], OUTLINE_VERTICES, 4))
    out[:, :, 0], out[:, :, 1] = px, py
    out[:, :, 2], out[:, :, 3] = px[:, _NEXT], py[:, _NEXT]
    return out.reshape(-1, 4)
