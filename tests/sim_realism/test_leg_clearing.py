"""Background clearing clears the person's surroundings, never the labelled legs."""

from __future__ import annotations

import numpy as np

from executive.port import LaserScan, Pose3D
from sim_adapters.sim.realism.leg_clearing import HALF_WIDTH_M, cleared_copy
from sim_adapters.sim.realism.leg_stats import LabelledScan

INC = 0.00614


def _scan() -> LaserScan:
    a = -2.356 + INC * np.arange(768)
    r = np.full(768, 3.0, dtype=np.float32)  # a wall 3 m away all round
    leg = np.abs(a) < 0.03  # a leg 1.5 m ahead
    r[leg] = 1.5
    return LaserScan(0.0, Pose3D((0.0, 0.0, 0.0)), -2.356, -2.356 + INC * 767, INC, 0.03,
                     11.0, r)  # fmt: skip


def test_cleared_copy_keeps_the_leg_and_clears_only_around_the_person() -> None:
    sc = _scan()
    ls = LabelledScan(sc, (np.array([[1.55, 0.0]]),), "p1")
    out = cleared_copy(ls, np.random.default_rng(0))
    a, r0, r1 = sc.angles_rad(), sc.ranges_m, out.scan.ranges_m
    assert out.people is ls.people and out.sequence == "p1+cleared"
    assert np.all(r1[np.abs(a) < 0.03] == 1.5)  # the leg stays
    gone = r1 == 0.0
    assert gone.any() and np.all(r0[gone] == 3.0)  # only wall beams cleared
    lo, hi = (np.arctan(w / 1.55) for w in HALF_WIDTH_M)
    off = np.abs(a[gone])
    assert off.max() <= hi + INC and np.all(r1[np.abs(a) > hi + INC] == 3.0)
    assert off.max() >= lo - INC
    assert np.all(sc.ranges_m == r0)  # the original is untouched


def test_scan_without_people_is_returned_unchanged() -> None:
    ls = LabelledScan(_scan(), (), "neg")
    assert cleared_copy(ls, np.random.default_rng(0)) is ls
