"""Shirt and trouser regions from a person's box and face, for images without keypoints.

Without a pose model the regions come from body proportions (an adult is about 7.5 heads
tall; the chest spans roughly heads 1.5-3, the thighs heads 4-5.5 from the top of the head):

- with a face box (x, y, w, h): the shirt is a band from :data:`SHIRT_FACES` face heights
  below the face's top, :data:`SHIRT_HALF_WIDTH_FACES` face widths either side of its centre
  (below the chin and the neck, inside the shoulders); the trousers a band
  :data:`TROUSER_FACES` face heights below it, narrower (the legs);
- without a face, from the HOG box: OpenCV's people detector window is 64 x 128 px with the
  person about 96 px tall in its middle, so the regions are fixed fractions of the box
  (:data:`HOG_SHIRT`, :data:`HOG_TROUSERS`).

A region is reported only if at least :data:`MIN_INSIDE` of it (the shirt
:data:`MIN_INSIDE_SHIRT`) lies inside the image (a portrait shows no trousers) and it keeps
``min_pixels`` pixels. Regions are (x, y, w, h) boxes in pixels, clipped to the image.
"""

from __future__ import annotations

Box = tuple[int, int, int, int]

SHIRT_FACES = (1.5, 3.0)
"""The shirt band's top and bottom, in face heights below the face box's top (the box runs
from the brows to the chin: the shoulders are about 1.5 face heights below its top)."""
SHIRT_HALF_WIDTH_FACES = 1.0
TROUSER_FACES = (5.0, 6.5)
TROUSER_HALF_WIDTH_FACES = 0.6
HOG_SHIRT = (0.35, 0.26, 0.65, 0.45)
"""(x0, y0, x1, y1) of the shirt as fractions of a HOG box."""
HOG_TROUSERS = (0.38, 0.58, 0.62, 0.78)
MIN_INSIDE = 0.6
"""The trousers are reported only if this share of their region is inside the image..."""
MIN_INSIDE_SHIRT = 0.35
"""...the shirt with less (a portrait cut at the chest still shows it)."""
MIN_PIXELS = 25


def _region(
    x0: float,
    y0: float,
    x1: float,
    y1: float,
    shape_hw: tuple[int, int],
    min_pixels: int,
    min_inside: float = MIN_INSIDE,
) -> Box | None:
    h, w = shape_hw
    area = max(0.0, x1 - x0) * max(0.0, y1 - y0)
    cx0, cy0 = max(0, round(x0)), max(0, round(y0))
    cx1, cy1 = min(w, round(x1)), min(h, round(y1))
    inside = max(0, cx1 - cx0) * max(0, cy1 - cy0)
    if area <= 0 or inside < min_inside * area or inside < min_pixels:
        return None
    return cx0, cy0, cx1 - cx0, cy1 - cy0


def box_clothing_regions(
    box: Box, face: Box | None, shape_hw: tuple[int, int], min_pixels: int = MIN_PIXELS
) -> tuple[Box | None, Box | None]:
    """(shirt, trousers) regions (x, y, w, h) of a person with ``box`` and optional ``face``
    in an image of ``shape_hw``; None for a region out of the image or too small."""
    if face is not None:
        fx, fy, fw, fh = face
        cx = fx + fw / 2
        out = []
        for (top, bottom), half, inside in (
            (SHIRT_FACES, SHIRT_HALF_WIDTH_FACES, MIN_INSIDE_SHIRT),
            (TROUSER_FACES, TROUSER_HALF_WIDTH_FACES, MIN_INSIDE),
        ):
            x0, x1 = cx - half * fw, cx + half * fw
            y0, y1 = fy + top * fh, fy + bottom * fh
            out.append(_region(x0, y0, x1, y1, shape_hw, min_pixels, inside))
        return out[0], out[1]
    bx, by, bw, bh = box
    shirt, trousers = (
        _region(bx + a * bw, by + b * bh, bx + c * bw, by + d * bh, shape_hw, min_pixels, inside)
        for (a, b, c, d), inside in ((HOG_SHIRT, MIN_INSIDE_SHIRT), (HOG_TROUSERS, MIN_INSIDE))
    )
    return shirt, trousers
