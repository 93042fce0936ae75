"""The dominant colour of a clothing region (seed 000, colour detection steps 1-5).

1. the region's pixels (after colour constancy, :mod:`.colour_constancy`) to HSV;
2. k-means (OpenCV) on the hue: each pixel's hue as a point on the colour circle, scaled by
   its saturation (so hue wraps around at red, and the hues of grey pixels, which are noise,
   sit near the centre in a cluster of their own);
3. the main (largest) cluster;
4. its circular mean hue, median saturation and median value;
5. named with the dark / light / grey / black / white thresholds (:mod:`.colour_names`).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from skills.perception.colour.colour_names import ColourName, NamingThresholds, name_colour

K_CLUSTERS = 3
_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 10, 1e-3)
MAX_PIXELS = 200
"""Regions larger than this are subsampled evenly (the dominant colour does not change)."""


def dominant_hsv(pixels_rgb: np.ndarray, k: int = K_CLUSTERS) -> tuple[float, float, float]:
    """(h [deg], s, v) of the main hue cluster of ``pixels_rgb`` (N, 3): float RGB in [0, 1]
    (as :func:`~skills.perception.colour.colour_constancy.corrected` gives; values above 1 are
    kept) or uint8; N >= 1."""
    if pixels_rgb.ndim != 2 or pixels_rgb.shape[1] != 3 or pixels_rgb.shape[0] == 0:
        raise ValueError(f"pixels must be a non-empty (N, 3) array, got {pixels_rgb.shape}")
    px = pixels_rgb
    if px.shape[0] > MAX_PIXELS:
        px = px[:: math.ceil(px.shape[0] / MAX_PIXELS)]
    if px.dtype == np.uint8:
        px = px.astype(np.float32) / 255.0
    hsv = cv2.cvtColor(np.ascontiguousarray(px, dtype=np.float32)[:, None, :], cv2.COLOR_RGB2HSV)
    hue = np.radians(hsv[:, 0, 0])
    s, v = hsv[:, 0, 1], hsv[:, 0, 2]
    feats = np.stack([s * np.cos(hue), s * np.sin(hue)], axis=1).astype(np.float32)
    k = min(k, feats.shape[0])
    if k > 1:
        cv2.setRNGSeed(0)  # deterministic clustering
        _, labels, _ = cv2.kmeans(feats, k, None, _CRITERIA, 1, cv2.KMEANS_PP_CENTERS)
        labels = labels.ravel()
        main = int(np.argmax(np.bincount(labels, minlength=k)))
        sel = labels == main
    else:
        sel = np.ones(feats.shape[0], dtype=bool)
    mean = feats[sel].mean(axis=0)
    h = math.degrees(math.atan2(float(mean[1]), float(mean[0]))) % 360.0
    sv = np.median(np.stack([s[sel], v[sel]]), axis=1)
    return h, float(sv[0]), float(sv[1])


def region_colour(pixels_rgb: np.ndarray, th: NamingThresholds | None = None) -> ColourName:
    """The :class:`ColourName` of a region's (colour-corrected) pixels (N, 3) uint8."""
    h, s, v = dominant_hsv(pixels_rgb)
    return name_colour(h, s, v, th)
