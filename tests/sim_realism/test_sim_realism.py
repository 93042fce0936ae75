"""The simulated laser against the real recordings: every statistic inside the real spread.

The simulated set (``realism.sim_set``: the default robot's scanner, people 1-5 m ahead,
standing and walking, seeded) and the real bags are measured by the same estimator; a
median must be within 25 % of the real one, a rate inside the real chunks' 10th-90th
percentile band (``realism.compare``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from executive.bags import read_laser_scans
from sim_adapters.sim.realism.compare import MEDIAN_TOLERANCE, band, compare
from sim_adapters.sim.realism.leg_stats import (
    LabelledScan,
    Measurements,
    Statistic,
    measure,
    statistics,
)
from sim_adapters.sim.realism.real_set import DEMO_BAG, DEMO_TOPIC
from sim_adapters.sim.realism.sim_set import SimSetConfig, sim_set
from sim_adapters.sim.scenario.schema import LaserSpec

NAMES = [s.name for s in statistics(Measurements())]


@pytest.mark.parametrize("name", NAMES)
def test_simulated_figure_inside_the_real_band(
    name: str, real_stats: dict[str, Statistic], sim_stats: dict[str, Statistic]
) -> None:
    real, sim = real_stats[name], sim_stats[name]
    lo, hi = band(real)
    assert np.isfinite(lo) and np.isfinite(hi) and lo < hi
    assert sim.samples >= 20, f"{name}: only {sim.samples} simulated samples"
    assert lo <= sim.value <= hi, f"{name}: simulated {sim.value:.4g} outside [{lo:.4g}, {hi:.4g}]"


def test_rows_and_the_median_rule(
    real_stats: dict[str, Statistic], sim_stats: dict[str, Statistic]
) -> None:
    rows = compare([real_stats[n] for n in NAMES], [sim_stats[n] for n in NAMES])
    assert [r.name for r in rows] == NAMES and all(r.inside for r in rows)
    widths = real_stats["leg cluster width (median)"]
    assert band(widths) == pytest.approx(
        (widths.value * (1 - MEDIAN_TOLERANCE), widths.value * (1 + MEDIAN_TOLERANCE))
    )


def test_the_simulated_set_is_seeded() -> None:
    a = sim_set(SimSetConfig(sequences=2, scans_per_sequence=3, seed=11))
    b = sim_set(SimSetConfig(sequences=2, scans_per_sequence=3, seed=11))
    c = sim_set(SimSetConfig(sequences=2, scans_per_sequence=3, seed=12))
    assert len(a) == 6 and [s.sequence for s in a] == ["sim_0"] * 3 + ["sim_1"] * 3
    assert all(np.array_equal(x.scan.ranges_m, y.scan.ranges_m) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0].scan.ranges_m, c[0].scan.ranges_m)
    # Labels: the person's two legs, 1-5.5 m from the scanner.
    for s in a:
        (legs,) = s.people
        assert legs.shape == (2, 2) and np.all(np.hypot(*legs.T) < 6.0)


def test_demo_scanner_profile_against_the_demo_bag(data_dir: Path) -> None:
    """The 512-beam profile (no labels in its bag): repeated neighbours, wall noise and the
    REP 117 encoding as the demo bag has them."""
    demo = [LabelledScan(s, (), "demo") for s in read_laser_scans(data_dir / DEMO_BAG, DEMO_TOPIC)]
    real = {s.name: s for s in statistics(measure(demo))}
    cfg = SimSetConfig(sequences=20, laser=LaserSpec(profile="hokuyo_512"))
    scans = sim_set(cfg)
    sim = {s.name: s for s in statistics(measure(scans))}
    for name in ("identical neighbouring ranges", "wall noise sigma at 1-5 m"):
        lo, hi = band(real[name])
        assert lo <= sim[name].value <= hi, (name, sim[name].value, lo, hi)
    r = np.concatenate([s.scan.ranges_m for s in scans])
    assert not np.any(r == 0.0) and np.isposinf(r).any()
    assert 0.001 < np.isnan(r).mean() < 0.02  # the bag: 0.7 % nan
