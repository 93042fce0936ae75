"""The robot's true motion: the base controller's command through the differential drive,
stopped by contacts with walls, furniture, doors and people (each onset is a collision)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from executive.events import COLLISION
from sim_adapters.sim.base_control import BaseController
from sim_adapters.sim.crowd import footprints
from sim_adapters.sim.nav.collision import Contact
from sim_adapters.sim.nav.diff_drive import DiffDriveLimits, DiffDriveState
from sim_adapters.sim.nav.diff_drive import step as drive_step
from sim_adapters.sim.people import PERSON_RADIUS_M

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld


class RobotMotion:
    """The base's true state [m, rad, m/s, rad/s] and its contacts with the world."""

    def __init__(
        self,
        world: SimWorld,
        start: tuple[float, float, float],
        radius_m: float,
        limits: DiffDriveLimits,
        release_m: float,
    ) -> None:
        self._world = world
        self.state = DiffDriveState(*start)
        self.radius_m = radius_m
        self.limits = limits
        self.base = BaseController(limits)
        self._release_m = release_m
        self._touching: set[tuple[str, str]] = set()
        self.collisions: list[tuple[float, str]] = []
        """Every contact onset so far as ``(t_s, "kind:name")``."""

    def step(self, dt_s: float) -> None:
        """Move over one physics step; a translation into something is refused."""
        s = self.state
        v_cmd, w_cmd = self.base.command(self._world.nav)
        if v_cmd == 0.0 and w_cmd == 0.0 and s.v_mps == 0.0 and s.w_radps == 0.0:
            if self._touching:
                self._release_contacts(s.x_m, s.y_m)
            return
        new = drive_step(s, v_cmd, w_cmd, dt_s, self.limits)
        if new.x_m != s.x_m or new.y_m != s.y_m:
            contacts = self.contacts_at(new.x_m, new.y_m, self.radius_m)
            if contacts:
                # Refuse the translation that would penetrate; the turn is harmless (round robot).
                new = DiffDriveState(s.x_m, s.y_m, new.theta_rad, 0.0, new.w_radps)
                self._touch(contacts)
            elif self._touching:
                self._release_contacts(new.x_m, new.y_m)
        self.state = new

    def contacts_at(self, x_m: float, y_m: float, radius_m: float) -> list[Contact]:
        """Shapes a robot circle at (x, y) penetrates; cheap when nothing is near."""
        w = self._world
        geometry = w.house.geometry
        near_static = geometry.clearance_m(x_m, y_m) <= radius_m + 2.0 * geometry.resolution_m
        near = w.crowd.near(x_m, y_m, radius_m + PERSON_RADIUS_M + 0.05)
        if not near_static and not near:
            return []
        if near:
            xy, radii = footprints(near)
            return geometry.collision.contacts(x_m, y_m, radius_m, xy, radii, [p.id for p in near])
        return geometry.collision.contacts(x_m, y_m, radius_m)

    def _touch(self, contacts: list[Contact]) -> None:
        w = self._world
        for c in contacts:
            key = (c.kind, c.name)
            if key in self._touching:
                continue
            self._touching.add(key)
            what = f"{c.kind}:{c.name}"
            self.collisions.append((w.t_s, what))
            w.emit(COLLISION, {"with": what, "kind": c.kind, "name": c.name,
                               "x_m": round(c.x_m, 3), "y_m": round(c.y_m, 3)})  # fmt: skip
            if w.referee is not None:
                w.referee.on_collision(w, what)

    def _release_contacts(self, x_m: float, y_m: float) -> None:
        """Forget contacts the robot has moved clear of (by the release margin)."""
        still = self.contacts_at(x_m, y_m, self.radius_m + self._release_m)
        keys = {(c.kind, c.name) for c in still}
        self._touching &= keys
