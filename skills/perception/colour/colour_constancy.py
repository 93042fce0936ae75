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

The people in the frame can be left out of the estimate (``exclude_px``, boxes from
:func:`people_boxes_px`): the room's walls, floor and furniture are what the assumption is
about, and a person close to the camera fills much of the frame with the colours of their
clothes (a blue shirt filling a third of the picture turned the estimate blue, and a light
pink garment light orange after the correction). The pipeline does not use it yet: the colour
names' thresholds were set under the whole-frame estimate, and with the better estimate alone
the worst room fell on the benchmark's seed (docs/perception.md).
"""

from __future__ import annotations

import math

import numpy as np

DEFAULT_P = 4.0
"""Minkowski norm of the illuminant estimate over the whole frame (between grey-world and
white-patch)."""
ROOM_P = 2.0
"""Minkowski norm of the estimate with the people left out (the lower error of p = 1, 2, 4, 8
on seeds 7301 and 4301: rms log error of the B/G gain 0.007, 0.005, 0.007, 0.013)."""
DEFAULT_TARGET = 0.62
"""Level [0, 1] the estimated illuminant is mapped to."""
SCENE_REFLECTANCE = (1.045, 1.0, 0.930)
"""Relative (R, G, B) the whole frame's shades-of-grey estimate reads for a neutral light in a
furnished room (the room's mean reflectance colour, green = 1): measured as the mean log ratio
of estimate to true light over 99 simulator frames (seed 7301, 10 lights; rms log error of the
B/G gain 0.085 -> 0.043, of R/G 0.052 -> 0.028)."""
ROOM_REFLECTANCE = (1.031, 1.0, 0.934)
"""The same for the estimate with the people left out (:data:`ROOM_P`): over 600 simulator
frames (seeds 7301 and 4301, 20 lights; no benchmark uses them). The rms log error of the B/G
gain about the bias: 0.031 over the whole frame (p = 4), 0.004 with the people left out; of
R/G 0.030 -> 0.015."""
PERSON_PAD = 0.25
"""A person's box is their keypoints' box widened by this share of its height on each side
and at the top (hair, hands, a shoulder whose keypoint was missed), and by half of it below
(feet, a seated person's legs)."""
SATURATED = 250
"""A channel at or above this level (of 255) is taken as saturated by the sensor."""
_STRIDE = 4
"""Every fourth row and column is enough for the estimate (a sixteenth of the pixels)."""


def people_boxes_px(keypoints: np.ndarray) -> np.ndarray:
    """Boxes ``(P, 4)`` (x0, y0, x1, y1) [px] around the detections ``(P, 18, 3)`` (u, v,
    confidence; confidence 0 = not seen), padded by :data:`PERSON_PAD`; a detection without
    any keypoint gets an empty box."""
    kp = np.asarray(keypoints, dtype=np.float64).reshape(-1, 18, 3)
    seen = kp[:, :, 2] > 0
    big = np.where(seen, 0.0, np.inf)
    u0, u1 = np.min(kp[:, :, 0] + big, axis=1), np.max(kp[:, :, 0] - big, axis=1)
    v0, v1 = np.min(kp[:, :, 1] + big, axis=1), np.max(kp[:, :, 1] - big, axis=1)
    pad = PERSON_PAD * np.maximum(v1 - v0, 20.0)
    boxes = np.stack([u0 - pad, v0 - pad, u1 + pad, v1 + 2.0 * pad], axis=1)
    boxes[~seen.any(axis=1)] = 0.0
    return boxes


def illuminant(
    rgb: np.ndarray, p: float = DEFAULT_P, exclude_px: np.ndarray | None = None
) -> np.ndarray:
    """The estimated illuminant colour (3,) in [0, 1] of an (H, W, 3) uint8 RGB image,
    leaving out the boxes ``exclude_px`` ``(N, 4)`` (x0, y0, x1, y1) [px] (the people,
    :func:`people_boxes_px`) unless they cover nearly all of it."""
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.size == 0:
        raise ValueError(f"image must be a non-empty (H, W, 3) array, got shape {rgb.shape}")
    grid = rgb[::_STRIDE, ::_STRIDE]
    sub = grid.reshape(-1, 3)
    if exclude_px is not None and len(exclude_px):
        keep_px = np.ones(grid.shape[:2], dtype=bool)
        for x0, y0, x1, y1 in np.asarray(exclude_px, dtype=np.float64).tolist():
            c0, r0 = max(0, math.ceil(x0 / _STRIDE)), max(0, math.ceil(y0 / _STRIDE))
            c1, r1 = math.floor(x1 / _STRIDE) + 1, math.floor(y1 / _STRIDE) + 1
            if c1 > c0 and r1 > r0:
                keep_px[r0:r1, c0:c1] = False
        if np.count_nonzero(keep_px) >= 0.1 * keep_px.size:
            sub = grid[keep_px]
    r, g, b = sub[:, 0], sub[:, 1], sub[:, 2]
    total = r.astype(np.int16) + g + b
    keep = (_channel_max(sub) < 254) & (total > 30)
    px = sub[keep].astype(np.float32) * np.float32(1.0 / 255.0)
    if px.shape[0] < 16:
        return np.full(3, 0.5, dtype=np.float32)
    if p == 2.0:  # the room estimate's: a squaring is much faster than a general power
        est = np.sqrt(np.mean(px * px, axis=0))
    elif p == 4.0:  # the whole frame's default
        sq = px * px
        est = np.sqrt(np.sqrt(np.mean(sq * sq, axis=0)))
    else:
        est = np.power(np.mean(np.power(px, p), axis=0), 1.0 / p)
    return np.maximum(est, 1e-3).astype(np.float32)


def correction_gain(
    rgb: np.ndarray,
    p: float | None = None,
    target: float = DEFAULT_TARGET,
    exclude_px: np.ndarray | None = None,
) -> np.ndarray:
    """Per-channel gains (3,) that map the frame's estimated illuminant to grey ``target``:
    over the whole frame (``p`` default :data:`DEFAULT_P`, prior :data:`SCENE_REFLECTANCE`),
    or without the boxes ``exclude_px`` (the people, :func:`people_boxes_px`; ``p`` default
    :data:`ROOM_P`, prior :data:`ROOM_REFLECTANCE`)."""
    room = exclude_px is not None
    if p is None:
        p = ROOM_P if room else DEFAULT_P
    prior = np.asarray(ROOM_REFLECTANCE if room else SCENE_REFLECTANCE, dtype=np.float32)
    return (target / (illuminant(rgb, p, exclude_px) / prior)).astype(np.float32)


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
