"""The robot's pointing gesture: it takes a while, then the referee and the people see it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from executive.port import ActionHandle

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld


@dataclass(slots=True)
class _Pointing:
    handle: ActionHandle[None]
    x_m: float
    y_m: float
    z_m: float
    done_s: float


class Gestures:
    """One pointing gesture at a time; a new one pre-empts the old."""

    def __init__(self, world: SimWorld, duration_s: float) -> None:
        self._world = world
        self._duration_s = duration_s
        self._pointing: _Pointing | None = None
        self._last_point: tuple[float, float, float] | None = None
        self.pointed: list[tuple[float, float, float, float]] = []
        """Every finished pointing gesture, ``(t_s, x_m, y_m, z_m)``."""

    def point_at(self, x_m: float, y_m: float, z_m: float) -> ActionHandle[None]:
        if self._pointing is not None:
            self._pointing.handle.fail("preempted by a new pointing gesture")
        # The hook runs only on cancel, after ``pointing`` below is bound (closures bind late).
        handle: ActionHandle[None] = ActionHandle(
            "point_at", on_cancel=lambda: self._cancel(pointing)
        )
        pointing = _Pointing(handle, x_m, y_m, z_m, self._world.t_s + self._duration_s)
        self._pointing = pointing
        return handle

    def last_point_at(self) -> tuple[float, float, float] | None:
        """``(t_s, x_m, y_m)`` of the last finished pointing gesture, if any."""
        return self._last_point

    def _cancel(self, pointing: _Pointing) -> None:
        if self._pointing is pointing:
            self._pointing = None

    def step(self) -> None:
        pt = self._pointing
        w = self._world
        if pt is None or w.t_s < pt.done_s - 1e-9:
            return
        self._pointing = None
        self._last_point = (w.t_s, pt.x_m, pt.y_m)
        self.pointed.append((w.t_s, pt.x_m, pt.y_m, pt.z_m))
        if w.referee is not None:
            w.referee.on_robot_pointed(w, pt.x_m, pt.y_m, pt.z_m)
        pt.handle.succeed()
