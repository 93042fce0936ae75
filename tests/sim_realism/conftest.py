"""The real recordings (skipped where absent) and the simulated set, each measured once per
test session."""

from __future__ import annotations

from pathlib import Path

import pytest

from sim_adapters.sim.realism.leg_stats import LabelledScan, Statistic, measure, statistics
from sim_adapters.sim.realism.real_set import find_data_dir, real_set
from sim_adapters.sim.realism.sim_set import sim_set

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def data_dir() -> Path:
    d = find_data_dir(REPO)
    if d is None:
        pytest.skip(f"real laser recordings absent: no shared/data/leg_tracker beside {REPO}")
    return d


@pytest.fixture(scope="session")
def real_scans(data_dir: Path) -> list[LabelledScan]:
    return real_set(data_dir)


@pytest.fixture(scope="session")
def real_stats(real_scans: list[LabelledScan]) -> dict[str, Statistic]:
    return {s.name: s for s in statistics(measure(real_scans))}


@pytest.fixture(scope="session")
def sim_stats() -> dict[str, Statistic]:
    """The seeded simulated set (default robot's scanner), measured (a few seconds)."""
    return {s.name: s for s in statistics(measure(sim_set()))}
