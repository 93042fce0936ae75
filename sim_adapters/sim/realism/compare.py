"""Each simulated figure against the real data's spread, and the table printed side by side.

A median (the table gives one: points per leg, widths, radius, leg distance) passes within
:data:`MEDIAN_TOLERANCE` of the real value; a rate (shares, noise) passes inside the 10th-90th
percentile band of the real data's chunks (:data:`~.leg_stats.CHUNK_SCANS` scans each).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_adapters.sim.realism.leg_stats import Statistic

MEDIAN_TOLERANCE = 0.25
BAND_PERCENTILES = (10.0, 90.0)


@dataclass(frozen=True, slots=True)
class Row:
    """One statistic, real against simulated, with the band the simulated value must hit."""

    name: str
    unit: str
    real: float
    sim: float
    lo: float
    hi: float

    @property
    def inside(self) -> bool:
        return math.isfinite(self.sim) and self.lo <= self.sim <= self.hi


def band(real: Statistic) -> tuple[float, float]:
    """Where a simulated value of this statistic must lie."""
    if real.kind == "median":
        return (1.0 - MEDIAN_TOLERANCE) * real.value, (1.0 + MEDIAN_TOLERANCE) * real.value
    if not real.chunks:
        return math.nan, math.nan
    lo, hi = np.percentile(np.asarray(real.chunks), BAND_PERCENTILES)
    return float(lo), float(hi)


def compare(real: list[Statistic], sim: list[Statistic]) -> list[Row]:
    """Rows in the table's order (both lists come from :func:`.leg_stats.statistics`)."""
    rows = []
    for r, s in zip(real, sim, strict=True):
        if r.name != s.name:
            raise ValueError(f"statistics out of order: {r.name!r} vs {s.name!r}")
        lo, hi = band(r)
        rows.append(Row(r.name, r.unit, r.value, s.value, lo, hi))
    return rows


def _fmt(v: float, unit: str) -> str:
    if not math.isfinite(v):
        return "-"
    if unit == "":
        return f"{100 * v:.1f} %"
    return f"{v:.1f}" if unit == "points" else f"{v:.1f} {unit}"


def format_table(rows: list[Row]) -> str:
    """The comparison as a plain-text table (real, band, simulated, inside)."""
    lines = [f"{'statistic':48s} {'real':>9s} {'band':>19s} {'sim':>9s}  ok"]
    for r in rows:
        b = f"{_fmt(r.lo, r.unit)} - {_fmt(r.hi, r.unit)}"
        ok = "yes" if r.inside else "NO"
        lines.append(f"{r.name:48s} {_fmt(r.real, r.unit):>9s} {b:>19s} "
                     f"{_fmt(r.sim, r.unit):>9s}  {ok}")  # fmt: skip
    return "\n".join(lines)
