"""Jump-distance segmentation of a 2D laser scan (any beam count, angular step or range limits).

Valid beams are taken in scan order; a new segment starts where the ranges of two
neighbouring *valid* beams differ by more than ``jump_m`` (the GDIF paper's jump distance,
Weinrich et al. 2014, Sec. III-A) or, optionally, where their points lie more than ``gap_m``
apart. Invalid beams (no return ``0``, the old drivers' error codes of 6-15 mm, ``NaN``,
``inf``, anything outside ``[range_min, range_max]``) are skipped: they neither break a
segment nor become a point, so a leg holed or bordered by missing returns stays one segment.
The first beam of each segment is its origin point (where the GDIF baseline starts).

Jump distance: :data:`JUMP_M` = 0.1 m. The seed's value lost its digits ("= . m"); 0.1 m is
the usual leg-detector value, the one the realism estimator measures real legs with, and
smaller only adds origin points (the GDIF extraction area does not depend on it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

JUMP_M = 0.1
"""Neighbouring valid ranges differing by more than this start a new segment [m]."""
ERROR_CODE_MAX_M = 0.016
"""Readings at or below this are error codes (old SICK/Hokuyo drivers: 6-15 mm), never points."""


@dataclass(frozen=True, slots=True)
class Segments:
    """The segments of one scan, over its valid beams.

    ``beams``: indices of the valid beams in scan order ``(m,)``; ``start``: where (in
    ``beams``) each segment starts ``(s,)``, ascending, ``start[0] == 0``; ``xy``: the valid
    beams' points ``(m, 2)`` in the scanner frame [m]; ``ranges_m``: their ranges ``(m,)``.
    """

    beams: np.ndarray
    start: np.ndarray
    xy: np.ndarray
    ranges_m: np.ndarray

    @property
    def count(self) -> int:
        return int(self.start.shape[0])

    @property
    def stop(self) -> np.ndarray:
        """End (exclusive, in ``beams``) of each segment ``(s,)``."""
        return np.append(self.start[1:], self.beams.shape[0]).astype(np.int64)

    @property
    def sizes(self) -> np.ndarray:
        """Valid beams per segment ``(s,)``."""
        return self.stop - self.start

    @property
    def origin_beams(self) -> np.ndarray:
        """Scan index of each segment's first (origin) beam ``(s,)``."""
        return self.beams[self.start]

    @property
    def owner(self) -> np.ndarray:
        """Segment index of every valid beam ``(m,)``."""
        return np.repeat(np.arange(self.count), self.sizes)

    def centroids(self) -> np.ndarray:
        """Mean point of each segment ``(s, 2)`` [m]."""
        m = np.maximum(self.sizes, 1).astype(np.float64)
        own = self.owner
        return np.column_stack([np.bincount(own, weights=self.xy[:, 0], minlength=self.count),
                                np.bincount(own, weights=self.xy[:, 1], minlength=self.count)]
                               ) / m[:, None]  # fmt: skip

    def segment_beams(self, k: int) -> np.ndarray:
        """Scan indices of segment ``k``'s beams."""
        return self.beams[self.start[k] : self.stop[k]]


def valid_beams(ranges_m: np.ndarray, range_min_m: float, range_max_m: float) -> np.ndarray:
    """Beams holding a measured range ``(N,)`` bool: finite, above the error codes, within
    ``[range_min_m, range_max_m]``."""
    r = np.asarray(ranges_m, dtype=np.float64)
    lo = max(float(range_min_m), np.nextafter(ERROR_CODE_MAX_M, np.inf))
    with np.errstate(invalid="ignore"):
        return np.isfinite(r) & (r >= lo) & (r <= float(range_max_m))


def segment(
    ranges_m: np.ndarray,
    angles_rad: np.ndarray,
    valid: np.ndarray,
    jump_m: float = JUMP_M,
    gap_m: float | None = None,
) -> Segments:
    """Segment one scan (see the module docstring); ``valid`` from :func:`valid_beams`."""
    r_all = np.asarray(ranges_m, dtype=np.float64)
    a_all = np.asarray(angles_rad, dtype=np.float64)
    if r_all.shape != a_all.shape or r_all.shape != np.shape(valid):
        raise ValueError(
            f"ranges {r_all.shape}, angles {a_all.shape} and valid {np.shape(valid)} differ"
        )
    if not jump_m > 0:
        raise ValueError(f"jump_m must be > 0, got {jump_m}")
    beams = np.flatnonzero(valid)
    r = r_all[beams]
    a = a_all[beams]
    xy = np.column_stack([r * np.cos(a), r * np.sin(a)])
    if beams.shape[0] == 0:
        return Segments(beams, np.zeros(0, dtype=np.int64), xy, r)
    brk = np.abs(np.diff(r)) > jump_m
    if gap_m is not None:
        brk |= np.hypot(*np.diff(xy, axis=0).T) > gap_m
    start = np.concatenate([[0], np.flatnonzero(brk) + 1]).astype(np.int64)
    return Segments(beams, start, xy, r)
