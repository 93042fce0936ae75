"""The simulated laser against the real recordings: every statistic inside the real spread.

The simulated set (``realism.sim_set``: the default robot's scanner, people 1-5 m ahead,
standing and walking, seeded) and the real bags are measured by the same estimator; a
median must be within 25 % of the real one, a rate inside the real chunks' 10th-90th
percentile band (``realism.compare``).
"""

from __future__ import annotations

import numpy as np
import pytest

from sim_adapters.sim.realism.compare import MEDIAN_TOLERANCE, band, compare
from sim_adapters.sim.realism.leg_stats import Measurements, Statistic, statistics
from sim_adapters.sim.realism.sim_set import SimSetConfig, sim_set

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
