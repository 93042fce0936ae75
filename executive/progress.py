"""The rulebook's no-progress rule: a robot that makes no progress for 30 s is taken out.

Progress is any of: the base moved at least ``move_m`` or turned at least ``turn_rad`` since
the last pose that counted; the robot said or heard something; a navigation goal finished;
the referee awarded points; a skill finished with SUCCESS; a skill that waits on people (the
door, a command) is running. The monitor is an :class:`~executive.events.EventSink` so it can
sit next to the trace writer; all times are on the adapter's clock [s].
"""

from __future__ import annotations

import math

from executive.events import HEARD, NAV_RESULT, SAID, SCORE, Event
from world_model.geometry import Pose2D

_EVENT_KINDS = frozenset((SAID, HEARD, NAV_RESULT))


class ProgressMonitor:
    """Tracks the last time the robot made progress and says when it has stalled."""

    def __init__(
        self, no_progress_s: float = 30.0, move_m: float = 0.1, turn_rad: float = 0.3
    ) -> None:
        limits = {"no_progress_s": no_progress_s, "move_m": move_m, "turn_rad": turn_rad}
        for what, v in limits.items():
            if not v > 0:
                raise ValueError(f"ProgressMonitor: {what} must be > 0, got {v!r}")
        self.no_progress_s = float(no_progress_s)
        self.move_m = float(move_m)
        self.turn_rad = float(turn_rad)
        self._last_s: float | None = None
        self._anchor: Pose2D | None = None

    @property
    def last_progress_s(self) -> float | None:
        """When progress was last made [s] (``None`` before :meth:`reset` or any progress)."""
        return self._last_s

    def reset(self, t_s: float) -> None:
        """Start counting at ``t_s`` [s] (the start of the trial) and forget the last pose."""
        self._last_s = t_s
        self._anchor = None

    def _progress(self, t_s: float) -> None:
        if self._last_s is None or t_s > self._last_s:
            self._last_s = t_s

    def observe_pose(self, pose: Pose2D, t_s: float) -> None:
        """A base pose sample; the first one only sets the reference pose."""
        a = self._anchor
        if a is None:
            self._anchor = pose
            return
        turned = abs(math.remainder(pose.theta_rad - a.theta_rad, math.tau))
        if turned >= self.turn_rad or math.hypot(pose.x_m - a.x_m, pose.y_m - a.y_m) >= self.move_m:
            self._anchor = pose
            self._progress(t_s)

    def observe_event(self, event: Event) -> None:
        """SAID, HEARD and NAV_RESULT events count; SCORE events count when points > 0."""
        kind = event.kind
        if kind in _EVENT_KINDS or (kind == SCORE and event.data.get("points", 0) > 0):
            self._progress(event.t_s)

    def emit(self, event: Event) -> None:
        """EventSink: same as :meth:`observe_event`."""
        self.observe_event(event)

    def observe_completion(self, t_s: float) -> None:
        """A skill finished with SUCCESS at ``t_s``."""
        self._progress(t_s)

    def waiting(self, t_s: float) -> None:
        """A skill that waits on people is running at ``t_s``: waiting counts as progress."""
        self._progress(t_s)

    def stalled(self, t_s: float) -> bool:
        """True once ``no_progress_s`` have passed since the last progress.

        Before :meth:`reset` or any progress, the first call starts the count.
        """
        if self._last_s is None:
            self._last_s = t_s
            return False
        return t_s - self._last_s >= self.no_progress_s
