"""The shared realism estimator on hand-made scans whose answers are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from executive.port import LaserScan, Pose3D
from sim_adapters.sim.realism.compare import Row, band, compare
from sim_adapters.sim.realism.leg_stats import (
    LabelledScan,
    Statistic,
    circle_fit_radius_m,
    cluster_scan,
    measure,
    statistics,
)

INC = 2.0 * math.pi / 1024


def scan(ranges: list[float] | np.ndarray, a0: float = 0.0) -> LaserScan:
    r = np.asarray(ranges, dtype=np.float32)
    return LaserScan(0.0, Pose3D((0.0, 0.0, 0.0)), a0, a0 + INC * (r.shape[0] - 1), INC, 0.03,
                     11.0, r)  # fmt: skip


def test_clusters_skip_invalid_beams_and_break_at_jumps() -> None:
    cl = cluster_scan(scan([2.0, 2.0, 2.0, 0.0, 0.007, 2.0, 2.5, 2.5, 2.52]))
    assert [b.tolist() for b in cl.beams] == [[0, 1, 2, 5], [6, 7, 8]]
    # Far apart in angle (0.13 m) breaks too, even at equal ranges.
    r = np.zeros(40)
    r[0], r[39] = 1.0, 1.0  # 39 beams apart at 1 m: 0.24 m
    assert len(cluster_scan(scan(r)).beams) == 2


def test_circle_fit_recovers_an_arc() -> None:
    t = np.linspace(-1.0, 1.0, 15)
    xy = np.column_stack([2.0 - 0.09 * np.cos(t), 0.09 * np.sin(t)])
    assert circle_fit_radius_m(xy) == pytest.approx(0.09, rel=1e-6)
    assert math.isnan(circle_fit_radius_m(xy[:2]))


def _leg_scene(edge_right: list[float]) -> LabelledScan:
    """A 12-beam leg at 1 m (beams 20-31) in front of a wall at 3 m, labelled."""
    r = np.full(64, 3.0)
    r[20:32] = 1.0
    r[32 : 32 + len(edge_right)] = edge_right
    s = scan(r, a0=-32 * INC)
    a = s.angles_rad()[20:32].mean()
    return LabelledScan(s, (np.array([[math.cos(a), math.sin(a)]]),), "seq")


def test_leg_edges_gaps_and_mixed_points() -> None:
    m = measure([_leg_scene([0.0, 0.0, 0.009])])
    assert m.leg_points == [12] and m.edge_gap_beams == [0, 3] and m.edge_mixed == [False] * 2
    assert m.leg_range_m[0] == pytest.approx(1.0, abs=1e-3)
    assert m.leg_width_m[0] == pytest.approx(11 * INC, rel=1e-3)
    assert m.person_one_cluster == [True] and math.isnan(m.leg_distance_m[0])
    m = measure([_leg_scene([2.0])])  # one beam between the leg and the wall
    assert m.edge_gap_beams == [0, 0] and m.edge_mixed == [False, True]
    m = measure([_leg_scene([1.0, 0.0, 1.0])])  # a hole inside the leg
    assert m.leg_missing_inside == [True] and m.leg_points == [14]


def test_two_legs_distance_and_unmatched_labels() -> None:
    r = np.full(128, 4.0)
    r[40:50] = 2.0
    r[70:80] = 2.0
    s = scan(r, a0=-64 * INC)
    a = s.angles_rad()
    legs = np.array([[2 * math.cos(a[45]), 2 * math.sin(a[45])],
                     [2 * math.cos(a[75]), 2 * math.sin(a[75])], [9.0, 9.0]])  # fmt: skip
    m = measure([LabelledScan(s, (legs,), "seq")])
    assert m.person_one_cluster == [False]
    assert m.leg_distance_m[0] == pytest.approx(2 * 2.0 * math.sin(15 * INC), rel=1e-3)


def test_scan_shares_and_wall_noise() -> None:
    rng = np.random.default_rng(1)
    wall = np.full(700, 3.0)
    scans = []
    for _ in range(30):
        r = np.round((wall + 0.004 * rng.standard_normal(700)) * 1000) / 1000
        r[:70] = 0.0  # 10 % no return
        r[70:105] = 0.008  # 5 % error codes
        scans.append(LabelledScan(scan(r, a0=-1.0), (), "seq"))
    st = {s.name: s for s in statistics(measure(scans))}
    assert st["no return (0) share of beams"].value == pytest.approx(0.1)
    assert st["error-code share of beams"].value == pytest.approx(0.05)
    assert st["wall noise sigma at 1-5 m"].value == pytest.approx(4.0, rel=0.05)
    # Independent 4 mm noise quantised to 1 mm: P(equal neighbours) ~ 1 / (sqrt(4 pi) 4).
    ident = st["identical neighbouring ranges"].value
    assert ident == pytest.approx(1.0 / (math.sqrt(4 * math.pi) * 4.0), rel=0.15)
    # A scanner that moved gives no wall-noise samples.
    moving = [LabelledScan(s.scan, (), "seq", still=False) for s in scans]
    assert math.isnan({s.name: s for s in statistics(measure(moving))}[
        "wall noise sigma at 1-5 m"].value)  # fmt: skip


def test_bands() -> None:
    med = Statistic("m", "cm", "median", 10.0)
    assert band(med) == pytest.approx((7.5, 12.5))
    rate = Statistic("r", "", "rate", 0.3, tuple(np.linspace(0.0, 1.0, 11)))
    assert band(rate) == pytest.approx((0.1, 0.9))
    rows = compare([med, rate], [Statistic("m", "cm", "median", 13.0), rate])
    assert [r.inside for r in rows] == [False, True]
    assert not Row("x", "", 0.1, math.nan, 0.0, 1.0).inside
    with pytest.raises(ValueError, match="out of order"):
        compare([med], [rate])
