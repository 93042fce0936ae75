"""Simulated sensors: each produces, at its own rate, the raw data a real sensor gives.

A sensor is a small object with a ``period_s`` and a ``capture(world, t_s)`` that stores its
newest reading (``latest``). :class:`SensorSchedule` calls each sensor when its period has
elapsed on the world's clock, so readings are stamped on a fixed grid like a real driver's
(10 Hz: 0.1, 0.2, 0.3 s ...). Sensors read the world's ground truth and must only output what
the real sensor would measure (ranges, pixels, keypoints), never ids or labels.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Generic, Protocol, TypeVar

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld

R = TypeVar("R", covariant=True)


class SimSensor(Protocol[R]):
    period_s: float

    def capture(self, world: SimWorld, t_s: float) -> R:
        """Measure the world at ``t_s`` and return the reading."""
        ...


class Scheduled(Generic[R]):
    """A sensor with its next due time and its newest reading."""

    __slots__ = ("sensor", "next_s", "latest")

    def __init__(self, sensor: SimSensor[R], start_s: float = 0.0) -> None:
        if not (sensor.period_s > 0 and math.isfinite(sensor.period_s)):
            raise ValueError(f"sensor period must be positive, got {sensor.period_s}")
        self.sensor = sensor
        self.next_s = start_s
        self.latest: R | None = None


class SensorSchedule:
    """Runs every sensor that is due; called by the world after each physics step."""

    def __init__(self) -> None:
        self.entries: list[Scheduled[object]] = []

    def add(self, sensor: SimSensor[R]) -> Scheduled[R]:
        entry: Scheduled[R] = Scheduled(sensor, start_s=sensor.period_s)
        self.entries.append(entry)  # type: ignore[arg-type]
        return entry

    def step(self, world: SimWorld, t_s: float) -> None:
        for e in self.entries:
            if t_s + 1e-9 >= e.next_s:
                e.latest = e.sensor.capture(world, t_s)
                e.next_s += e.sensor.period_s
                if e.next_s <= t_s:  # never fall behind by more than one period
                    e.next_s = t_s + e.sensor.period_s
