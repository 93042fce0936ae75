"""Simulated sensors: each produces, at its own rate, the raw data a real sensor gives.

A sensor is a small object with a ``period_s`` and a ``capture(world, t_s)`` that stores its
newest reading (``latest``). :class:`SensorSchedule` calls each sensor when its period has
elapsed on the world's clock, so readings are stamped on a fixed grid like a real driver's
(10 Hz: 0.1, 0.2, 0.3 s ...). Sensors read the world's ground truth and must only output what
the real sensor would measure (ranges, pixels, keypoints), never ids or labels.

Lazy sensors (``SensorSchedule(lazy_idle_s=...)``, used for trials): like a ROS driver that
only publishes while someone subscribes, a lazy sensor captures only while it is being read.
The first read of an idle sensor captures at once and wakes it; it then captures on its grid
until it has not been read for ``lazy_idle_s``. A task that never looks at the camera then
costs no rendering, and one that does gets frames at the full rate.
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
    """A sensor with its next due time, its newest reading and (if lazy) when it was read."""

    __slots__ = ("sensor", "next_s", "latest", "active", "last_read_s")

    def __init__(self, sensor: SimSensor[R], start_s: float = 0.0, active: bool = True) -> None:
        if not (sensor.period_s > 0 and math.isfinite(sensor.period_s)):
            raise ValueError(f"sensor period must be positive, got {sensor.period_s}")
        self.sensor = sensor
        self.next_s = start_s
        self.latest: R | None = None
        self.active = active
        self.last_read_s = -math.inf

    def read(self, world: SimWorld, t_s: float) -> R | None:
        """The newest reading, as the robot port hands it out (wakes a lazy sensor)."""
        self.last_read_s = t_s
        if not self.active:
            self.active = True
            self.latest = self.sensor.capture(world, t_s)
            period = self.sensor.period_s
            self.next_s = (math.floor(t_s / period + 1e-9) + 1) * period
        return self.latest


class SensorSchedule:
    """Runs every sensor that is due; called by the world after each physics step.

    ``lazy_idle_s``: ``None`` keeps every sensor always on; a number makes sensors lazy
    (see the module docstring), idling after that long without a read [s].
    """

    def __init__(self, lazy_idle_s: float | None = None) -> None:
        if lazy_idle_s is not None and not lazy_idle_s > 0:
            raise ValueError(f"lazy_idle_s must be positive, got {lazy_idle_s}")
        self.lazy_idle_s = lazy_idle_s
        self.entries: list[Scheduled[object]] = []

    def add(self, sensor: SimSensor[R]) -> Scheduled[R]:
        entry: Scheduled[R] = Scheduled(
            sensor, start_s=sensor.period_s, active=self.lazy_idle_s is None
        )
        self.entries.append(entry)  # type: ignore[arg-type]
        return entry

    def step(self, world: SimWorld, t_s: float) -> None:
        idle = self.lazy_idle_s
        for e in self.entries:
            if not e.active:
                continue
            if idle is not None and t_s - e.last_read_s > idle:
                e.active = False
                continue
            if t_s + 1e-9 >= e.next_s:
                e.latest = e.sensor.capture(world, t_s)
                e.next_s += e.sensor.period_s
                if e.next_s <= t_s:  # never fall behind by more than one period
                    e.next_s = t_s + e.sensor.period_s
