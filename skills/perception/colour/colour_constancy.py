"""Colour constancy: undoing the room light's colour cast and level before naming colours.

The rooms of an arena are lit differently (a 2700 K bedroom is orange, a dim hallway dark,
and a camera's white balance removes only part of it). The illuminant is estimated from the
whole frame by the *shades of grey* family (Finlayson & Trezzi 2004): the per-channel
Minkowski ``p``-mean of the pixels, ``p = 1`` being grey-world (Buchsbaum 1980) and large ``p``
tending to white-patch (max-RGB). Very dark and clipped pixels are left out. The correction
(a von Kries diagonal gain) maps that estimate to a neutral grey of level ``target``, so the
cast and the exposure are both undone.

Grey-world's assumption, that the scene averages to grey, is biased in rooms: floors, walls
and furniture average warmer than grey, so the estimate is too red and not blue enough and a
white shirt came out light blue after the correction (in every warm room). The estimate is
divided by :data:`SCENE_REFLECTANCE`, the mean log bias of the estimate against the true light
measured on simulator frames of a seed no benchmark uses (a known-bias grey-world).
"""

from __future__ import annotations

import math

import numpy as np

DEFAULT_P = 4.0
"""Minkowski norm of the illuminant estimate (between grey-world and white-patch)."""
DEFAULT_TARGET = 0.62
"""Level [0, 1] the estimated illuminant is mapped to."""
SCENE_REFLECTANCE = (1.045, 1.0, 0.930)
"""Relative (R, G, B) the shades-of-grey estimate reads for a neutral light in a furnished room
(the room's mean reflectance colour, green = 1): measured as the mean log ratio of estimate to
true light over 99 simulator frames (seed 7301, 10 lights; rms log error of the B/G gain
0.085 -> 0.043, of R/G 0.052 -> 0.028)."""
SATURATED = 250
"""A channel at or above this level (of 255) is taken as saturated by the sensor."""
_STRIDE = 4
"""Every fourth row and column is enough for the estimate (a sixteenth of the pixels)."""


def illuminant(rgb: np.ndarray, p: float = DEFAULT_P) -> np.ndarray:
    """The estimated illuminant colour (3,) in [0, 1] of an (H, W, 3) uint8 RGB image."""
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.size == 0:
        raise ValueError(f"image must be a non-empty (H, W, 3) array, got shape {rgb.shape}")
    sub = rgb[::_STRIDE, ::_STRIDE].reshape(-1, 3)
    r, g, b = sub[:, 0], sub[:, 1], sub[:, 2]
    total = r.astype(np.int16) + g + b
    keep = (_channel_max(sub) < 254) & (total > 30)
    px = sub[keep].astype(np.float32) * np.float32(1.0 / 255.0)
    if px.shape[0] < 16:
        return np.full(3, 0.5, dtype=np.float32)
    if p == 4.0:  # the default: two squarings are much faster than a general power
        sq = px * px
        est = np.sqrt(np.sqrt(np.mean(sq * sq, axis=0)))
    else:
        est = np.power(np.mean(np.power(px, p), axis=0), 1.0 / p)
    return np.maximum(est, 1e-3).astype(np.float32)


def correction_gain(
    rgb: np.ndarray, p: float = DEFAULT_P, target: float = DEFAULT_TARGET
) -> np.ndarray:
    """Per-channel gains (3,) that map the frame's estimated illuminant to grey ``target``."""
    prior = np.asarray(SCENE_REFLECTANCE, dtype=np.float32)
    return (target / (illuminant(rgb, p) / prior)).astype(np.float32)


CLIPPED_LEVEL = 230
"""A channel whose 10th percentile over a region is at or above this (of 255) was clipped all
over it: the sensor (or the pipeline before the noise) cut it at its top, and what is left is
its top level blurred and noisy, so the per-pixel test (:data:`SATURATED`) misses it."""
DARK_SHARE = 0.25
"""With a channel clipped all over the region, its darkest quarter (by the other channels) is
named: the least clipped pixels, whose hue is the nearest to the true one."""


def unsaturated(pixels_rgb: np.ndarray, min_share: float = 0.25) -> np.ndarray:
    """The pixels (N, 3) uint8 of a region whose hue the sensor's clipping spoils least.

    A saturated channel's true value is unknown, so its hue is wrong: a bright orange with
    its red clipped reads as yellow (its green still follows the shading, its red does not),
    a white shirt under warm light turns blue once the cast is removed.

    - A channel clipped all over the region (10th percentile >= :data:`CLIPPED_LEVEL`) while
      another is not: the :data:`DARK_SHARE` of the pixels darkest in the unclipped channels
      (at least 10), where the clipped channel's true value is the least above its cut, so
      the hue is the least biased toward the clipped channel.
    - Else the pixels none of whose channels reach :data:`SATURATED`, if they are at least
      ``min_share`` of them; else all of them (a white shirt in a bright room is saturated
      everywhere, all three channels alike)."""
    n_px = pixels_rgb.shape[0]
    if n_px >= 10:
        # The 10th percentile (linear, between order statistics floor(i) and ceil(i), i =
        # 0.1 (N - 1)) reaches CLIPPED_LEVEL only in a channel with at most ceil(i) pixels
        # below it (one more allowed for rounding): counting first spares the percentile on
        # almost every region.
        below = np.count_nonzero(pixels_rgb < CLIPPED_LEVEL, axis=0)
        clipped = below <= math.ceil(0.1 * (n_px - 1)) + 1
        if clipped.any():
            clipped = np.percentile(pixels_rgb, 10, axis=0) >= CLIPPED_LEVEL
        if clipped.any() and not clipped.all():
            rest = pixels_rgb[:, ~clipped].sum(axis=1, dtype=np.int32)
            dark = pixels_rgb[rest <= np.percentile(rest, 100.0 * DARK_SHARE)]
            if dark.shape[0] >= 10:
                return dark
    ok = _channel_max(pixels_rgb) < SATURATED
    n = int(np.count_nonzero(ok))
    if n == n_px:
        return pixels_rgb
    return pixels_rgb[ok] if n >= max(1, min_share * n_px) else pixels_rgb


def _channel_max(pixels_rgb: np.ndarray) -> np.ndarray:
    """The brightest channel (N,) of pixels (N, 3): ``max(axis=-1)`` without numpy's slow
    reduction over a length-3 axis."""
    return np.maximum(np.maximum(pixels_rgb[:, 0], pixels_rgb[:, 1]), pixels_rgb[:, 2])


def corrected(pixels_rgb: np.ndarray, gain: np.ndarray) -> np.ndarray:
    """``pixels_rgb`` (..., 3) uint8 times ``gain``, as float32 RGB in [0, 1] and beyond (not
    clipped again). A channel the sensor saturated (at or above :data:`SATURATED`) was at
    least that bright: after the gain it is raised to the pixel's brightest corrected channel,
    so that a white shirt saturated under a warm light does not turn blue when the cast is
    removed (its saturated red and green would otherwise be scaled down below its blue)."""
    px = pixels_rgb.astype(np.float32)
    out = px * (gain / 255.0)
    sat = px >= SATURATED
    if sat.any():
        out = np.where(sat, np.maximum(out, out.max(axis=-1, keepdims=True)), out)
    return out
