"""The real recordings through the bag reader and the estimator: what the data holds."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from executive.bags import BagError, read_laser_scans
from sim_adapters.sim.realism.leg_stats import LabelledScan, Statistic
from sim_adapters.sim.realism.real_set import DEMO_BAG, DEMO_TOPIC, labelled_bag


def test_labelled_scanner(real_scans: list[LabelledScan]) -> None:
    labelled = [s for s in real_scans if s.still]
    assert len(labelled) == 1204
    for s in real_scans:
        sc = s.scan
        assert sc.ranges_m.shape == (768,)
        assert sc.angle_increment_rad == pytest.approx(2 * math.pi / 1024, rel=1e-6)
        assert sc.angle_min_rad == pytest.approx(-384 * 2 * math.pi / 1024, abs=1e-6)
        assert (sc.range_min_m, sc.range_max_m) == pytest.approx((0.03, 11.0))
        assert sc.scan_time_s == pytest.approx(1 / 7.5, rel=1e-3)
    assert sum(p.shape[0] for s in labelled for p in s.people) == 602 + 2 * 560 + 3 * 38 + 4 * 4


def test_demo_scanner(data_dir: Path) -> None:
    scans = read_laser_scans(data_dir / DEMO_BAG, DEMO_TOPIC)
    assert len(scans) == 1265
    s = scans[0]
    assert s.ranges_m.shape == (512,) and s.scan_time_s == pytest.approx(0.1)
    assert s.angle_min_rad == pytest.approx(-math.pi / 2, abs=1e-6)
    assert (s.range_min_m, s.range_max_m) == pytest.approx((0.02, 5.6))


def test_wrong_topic_in_a_real_bag(data_dir: Path) -> None:
    with pytest.raises(BagError, match="no topic /training_scan"):
        labelled_bag(data_dir / DEMO_BAG)


# The issue's measurements of the same recordings; our estimator must reproduce them.
ISSUE: dict[str, tuple[float, float]] = {
    "points per leg at 1 m (median)": (22, 26),
    "points per leg at 2 m (median)": (10, 12),
    "points per leg at 3 m (median)": (6, 8),
    "points per leg at 5 m (median)": (4, 6),
    "leg cluster width (median)": (12, 15),
    "leg cluster width (90th pct)": (21, 34),
    "circle-fit radius of a leg (median)": (8, 10),
    "distance between a person's legs (median)": (27, 31),
    "no return (0) share of beams": (0.10, 0.41),
    "error-code share of beams": (0.04, 0.06),
    "wall noise sigma at 1-5 m": (3.0, 4.0),
    "leg with missing readings inside": (0.06, 0.16),
    "mixed point at a leg edge": (0.01, 0.055),
    "identical neighbouring ranges": (0.25, 0.27),
}


@pytest.mark.parametrize("name", sorted(ISSUE))
def test_real_figures_as_the_issue_measured(name: str, real_stats: dict[str, Statistic]) -> None:
    lo, hi = ISSUE[name]
    assert lo <= real_stats[name].value <= hi


def test_real_spread_is_a_band(real_stats: dict[str, Statistic]) -> None:
    for s in real_stats.values():
        if s.kind == "rate":
            assert len(s.chunks) >= 2, s.name
        assert s.samples > 50, s.name
