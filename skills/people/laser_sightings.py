"""Laser scans into the people model: the second modality beside the camera.

Each new scan's people (:mod:`.laser_feed`: leg detection, pairing, into the map frame with
the believed scanner pose) go to
:meth:`~world_model.people_tracker.PeopleTracker.step_laser` of the tracker the camera
skills feed (:func:`~skills.people.sightings.tracker_of`), which only corrects and refreshes
tracks the camera started (no laser-only people in the model).

Opting in: :func:`fuse_laser` switches it on for a people model, after which every camera
skill of this package (:class:`~skills.people.sightings.PerceivingSkill`) also feeds the
newest laser scan each time it looks; :class:`TrackPeopleByLaser` feeds scans on its own
(in a ``Parallel`` beside a skill that turns the camera away, e.g. while guiding a guest).
"""

from __future__ import annotations

import math
from typing import ClassVar

from executive.port import Capability
from executive.skill import ExecutionResult, SkillBehaviour
from executive.task import TaskContext
from skills.people.sightings import eyes_of
from world_model.people import PeopleModel


def fuse_laser(people: PeopleModel, enabled: bool = True) -> None:
    """Let the camera skills of this package feed laser scans into ``people`` too (on a
    robot without a laser they go on with the camera alone)."""
    eyes_of(people).laser = enabled


class TrackPeopleByLaser(SkillBehaviour):
    """Feed every new laser scan into the people model for ``duration_s`` (success), keeping
    the camera's tracks alive and placed while the camera looks elsewhere. Shares the
    model's laser feed with the camera skills, so a scan is fed once when both run.

    Fails when no new scan came for ``max_scan_gap_s`` (a stalled driver), or at
    ``timeout_s``.
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.LASER,)

    def __init__(
        self,
        ctx: TaskContext,
        duration_s: float = math.inf,
        *,
        name: str = "Track people by laser",
        timeout_s: float = math.inf,
        max_scan_gap_s: float = 2.0,
    ) -> None:
        super().__init__(name, ctx, timeout_s)
        if not duration_s > 0:
            raise ValueError(f"duration_s must be > 0, got {duration_s!r}")
        if not max_scan_gap_s > 0:
            raise ValueError(f"max_scan_gap_s must be > 0, got {max_scan_gap_s!r}")
        self.duration_s = float(duration_s)
        self.max_scan_gap_s = float(max_scan_gap_s)
        self.scans = 0
        """Scans fed in this run."""
        self.associated = 0
        """Laser positions that corrected a track in this run."""
        self._last_new_s = 0.0

    def start(self) -> None:
        self.scans = self.associated = 0
        self._last_new_s = self.ctx.now_s()

    def _report(self) -> str:
        return f"{self.scans} scans, {self.associated} positions on tracks"

    def step(self) -> ExecutionResult | None:
        now = self.ctx.now_s()
        eyes = eyes_of(self.ctx.world.people)
        feed = eyes.laser_feed
        before = feed.associated
        try:
            new = feed.feed(eyes.tracker, self.parts.laser.latest_scan(), self.ctx.world.places)
        except ValueError as exc:
            return ExecutionResult.failure(f"bad laser scan: {exc}")
        if new:
            self.scans += 1
            self.associated += feed.associated - before
            self.feedback(self._report())
        # a scan a camera skill fed first counts as fresh too (stamps are on the robot's clock)
        gap_s = now - max(self._last_new_s, feed.last_stamp_s)
        if gap_s > self.max_scan_gap_s:
            return ExecutionResult.failure(
                f"no new laser scan for {gap_s:.1f} s (after {self._report()})"
            )
        if self.elapsed_s >= self.duration_s:
            return ExecutionResult.success(self._report())
        return None
