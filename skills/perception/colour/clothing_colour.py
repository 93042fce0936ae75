"""The dominant colour of a clothing region (seed 000, colour detection steps 1-5).

1. the region's pixels (after colour constancy, :mod:`.colour_constancy`) to HSV;
2. k-means (OpenCV) on the hue: each pixel's hue as a point on the colour circle, scaled by
   its saturation (so hue wraps around at red, and the hues of grey pixels, which are noise,
   sit near the centre in a cluster of their own);
3. the main (largest) cluster;
4. its circular mean hue, median saturation and median value;
5. named with the dark / light / grey / black / white thresholds (:mod:`.colour_names`);
   the trousers' main cluster, when it has the shirt's basic colour, gives way to a second
   cluster of another colour holding at least :data:`SECOND_SHARE` of the pixels.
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


SECOND_SHARE = 0.2
"""A region whose main hue cluster has the colour of the garment above it (the trousers
named like the shirt) is named by its second cluster when that holds at least this share of
its pixels and has another basic name: the band caught the shirt (a seated person's lap
under the hem, an arm across it)."""


def hue_clusters(
    pixels_rgb: np.ndarray, k: int = K_CLUSTERS
) -> list[tuple[float, tuple[float, float, float]]]:
    """The hue clusters of ``pixels_rgb`` (N, 3), largest first: (share of the pixels,
    (circular mean hue [deg], median saturation, median value)). Pixels as for
    :func:`dominant_hsv`."""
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
    feats = np.empty((hue.shape[0], 2), dtype=np.float32)
    np.multiply(s, np.cos(hue), out=feats[:, 0])
    np.multiply(s, np.sin(hue), out=feats[:, 1])
    k = min(k, feats.shape[0])
    if k > 1:
        cv2.setRNGSeed(0)  # deterministic clustering
        _, labels, _ = cv2.kmeans(feats, k, None, _CRITERIA, 1, cv2.KMEANS_PP_CENTERS)
        labels = labels.ravel()
    else:
        labels = np.zeros(feats.shape[0], dtype=np.int32)
    counts = np.bincount(labels, minlength=k)
    # Per cluster: the circular mean hue (the direction of the summed hue vectors) and the
    # median saturation and value (the middle of each cluster's run after sorting by label).
    sum_x = np.bincount(labels, weights=feats[:, 0], minlength=k)
    sum_y = np.bincount(labels, weights=feats[:, 1], minlength=k)
    s_sorted = s[np.lexsort((s, labels))]
    v_sorted = v[np.lexsort((v, labels))]
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    out = []
    n = feats.shape[0]
    for lab in np.argsort(-counts, kind="stable").tolist():
        c = int(counts[lab])
        if c == 0:
            continue
        h = math.degrees(math.atan2(float(sum_y[lab]), float(sum_x[lab]))) % 360.0
        lo, hi = int(starts[lab]) + (c - 1) // 2, int(starts[lab]) + c // 2
        sat = 0.5 * (s_sorted[lo] + s_sorted[hi])
        val = 0.5 * (v_sorted[lo] + v_sorted[hi])
        out.append((c / n, (h, float(sat), float(val))))
    return out


def dominant_hsv(pixels_rgb: np.ndarray, k: int = K_CLUSTERS) -> tuple[float, float, float]:
    """(h [deg], s, v) of the main hue cluster of ``pixels_rgb`` (N, 3): float RGB in [0, 1]
    (as :func:`~skills.perception.colour.colour_constancy.corrected` gives; values above 1 are
    kept) or uint8; N >= 1."""
    return hue_clusters(pixels_rgb, k)[0][1]


def region_colour(
    pixels_rgb: np.ndarray,
    th: NamingThresholds | None = None,
    unlike: ColourName | None = None,
) -> ColourName:
    """The :class:`ColourName` of a region's (colour-corrected) pixels (N, 3). With ``unlike``
    (the colour of the garment above, for the trousers), a main cluster of that basic colour
    gives way to a second cluster of another holding :data:`SECOND_SHARE` of the pixels."""
    clusters = hue_clusters(pixels_rgb)
    main = name_colour(*clusters[0][1], th)
    if unlike is not None and main.basic == unlike.basic and len(clusters) > 1:
        share, hsv = clusters[1]
        second = name_colour(*hsv, th)
        if share >= SECOND_SHARE and second.basic != main.basic:
            return second
    return main
