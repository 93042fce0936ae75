"""Background clearing of labelled scans, a training augmentation for the leg detectors.

The labelled recordings are "extracted" bags: around the walking person the scan was cleared
to no-returns, by different amounts per recording (valid beams: positive_1-3 84 %,
positive_4 79 %, positive_6 and 7 55 %), so a detector trained on positive_1-3 learns how
much background its legs usually have nearby. :func:`cleared_copy` makes a copy of a
labelled scan in which every beam within a random lateral half-width (uniform in
:data:`HALF_WIDTH_M`, at the person's range) of the person's bearing reads ``0`` (no return),
except the beams whose points lie within :data:`KEEP_M` of a labelled leg. The copy keeps
the labels, its sequence name gets ``+cleared``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sim_adapters.sim.realism.leg_stats import LabelledScan

HALF_WIDTH_M = (0.5, 2.0)
"""Lateral half-width of the cleared sector at the person's range [m], drawn uniformly."""
KEEP_M = 0.25
"""Beams whose points are this close to a labelled leg stay [m]."""


def cleared_copy(ls: LabelledScan, rng: np.random.Generator) -> LabelledScan:
    """``ls`` with the sector around its person cleared (module docstring); a scan without
    labelled legs is returned unchanged."""
    if not ls.people:
        return ls
    legs = np.concatenate(ls.people).reshape(-1, 2)
    if legs.shape[0] == 0:
        return ls
    sc = ls.scan
    a = sc.angles_rad()
    r = sc.ranges_m.astype(np.float64)
    xy = np.column_stack([r * np.cos(a), r * np.sin(a)])
    c = legs.mean(axis=0)
    rc = max(float(np.hypot(c[0], c[1])), 0.3)
    half = np.arctan(rng.uniform(*HALF_WIDTH_M) / rc)
    near = np.hypot(xy[:, None, 0] - legs[None, :, 0], xy[:, None, 1] - legs[None, :, 1])
    keep = near.min(axis=1) < KEEP_M
    off = np.abs(np.angle(np.exp(1j * (a - np.arctan2(c[1], c[0])))))
    ranges = sc.ranges_m.copy()
    ranges[(off < half) & ~keep] = 0.0
    return LabelledScan(dataclasses.replace(sc, ranges_m=ranges), ls.people,
                        f"{ls.sequence}+cleared", ls.still)  # fmt: skip
