"""Sensor faults: wrappers around a simulated sensor that spoil what it captures.

Both sit inside the sensor schedule, so every reader (the robot's port and the base's
navigation, which reads the same laser) gets the same spoilt readings, as with a real driver.
"""

from __future__ import annotations

import dataclasses
from bisect import bisect_right
from typing import TYPE_CHECKING, Generic, TypeVar

import numpy as np

from executive.events import FAULT
from executive.port import LaserScan
from sim_adapters.sim.faults.plan import LaserBurst

if TYPE_CHECKING:
    from sim_adapters.sim.sensors import SimSensor
    from sim_adapters.sim.world import SimWorld

R = TypeVar("R")


def _window_at(starts: list[float], ends: list[float], t_s: float) -> int | None:
    i = bisect_right(starts, t_s) - 1
    return i if i >= 0 and t_s < ends[i] else None


class FrozenFrames(Generic[R]):
    """``camera_dropout``: inside a window the sensor delivers nothing new (its newest reading
    stays the last one before the window, or nothing if there was none)."""

    def __init__(self, inner: SimSensor[R], windows: tuple[tuple[float, float], ...]) -> None:
        self.inner = inner
        self.period_s = inner.period_s
        self._starts = [w[0] for w in windows]
        self._ends = [w[1] for w in windows]
        self._last: R | None = None

    def capture(self, world: SimWorld, t_s: float) -> R | None:
        if _window_at(self._starts, self._ends, t_s) is not None:
            return self._last
        self._last = self.inner.capture(world, t_s)
        return self._last


class BurstyLaser:
    """``laser_bursts``: inside a burst, one contiguous arc of each scan's beams reads NaN,
    0 or a mix of both (the arc is drawn per scan from the burst's entropy and the stamp, so
    it does not depend on how often the laser is read). The first spoilt scan of each burst
    is a ``fault`` event (``fault: laser_bursts``, the burst's index, how many beams read NaN
    and 0), so a test can see a burst really reached the laser."""

    def __init__(self, inner: SimSensor[LaserScan], bursts: tuple[LaserBurst, ...]) -> None:
        self.inner = inner
        self.period_s = inner.period_s
        self._bursts = bursts
        self._starts = [b.start_s for b in bursts]
        self._ends = [b.end_s for b in bursts]
        self._reported: set[int] = set()

    def capture(self, world: SimWorld, t_s: float) -> LaserScan:
        scan = self.inner.capture(world, t_s)
        i = _window_at(self._starts, self._ends, t_s)
        if i is None:
            return scan
        spoilt = spoil(scan, self._bursts[i], t_s)
        if i not in self._reported:
            self._reported.add(i)
            r = spoilt.ranges_m
            world.emit(
                FAULT,
                {"fault": "laser_bursts", "burst": i, "nan_beams": int(np.isnan(r).sum()),
                 "zero_beams": int((r == 0.0).sum())},
            )  # fmt: skip
        return spoilt


def spoil(scan: LaserScan, burst: LaserBurst, t_s: float) -> LaserScan:
    """``scan`` with ``burst.fraction`` of its beams (one arc, wrapping) NaN and/or 0."""
    n = scan.ranges_m.shape[0]
    rng = np.random.default_rng([burst.entropy, round(t_s * 1000)])
    count = max(1, round(burst.fraction * n))
    first = int(rng.integers(n))
    idx = (first + np.arange(count)) % n
    ranges = scan.ranges_m.copy()
    if burst.value == "nan":
        ranges[idx] = np.nan
    elif burst.value == "zero":
        ranges[idx] = 0.0
    else:
        ranges[idx] = np.where(rng.random(count) < 0.5, np.nan, 0.0)
    return dataclasses.replace(scan, ranges_m=ranges)
