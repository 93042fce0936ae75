"""Follow a person who leads the way, through the robot's own perception.

The person is a people-model track (its id given when the skill starts). Every new camera
frame goes through the shared tracker (:class:`skills.people.sightings.PerceivingSkill`),
with the laser fed to it too (:mod:`skills.people.laser_feed`) so the track stays placed
while the person walks out of the camera's view but within the laser's. The robot drives
with the base's ``navigate_to`` to the spot ``gap_m`` behind the person along their trail
(:mod:`skills.navigation.following`), keeps the head on them, and turns to face them when
close. It succeeds once the person, having set off, has stood still for ``still_for_s``
with the robot near; it fails with a reason when the person does not set off, when they
stay lost after a search (driving to where they were last seen, looking there), or on
timeout.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import ClassVar

from executive.port import ActionHandle, Capability, GoalStatus, Point3D, Pose2D, Twist2D
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.gaze import HEAD_HEIGHT_STANDING_M, head_point
from skills.navigation.following import FollowParams, Trail, WalkWatch, spot_behind
from skills.people.sightings import PerceivingSkill, eyes_of
from world_model.people import PersonTrack, Posture, Role, UnknownTrack

TURN_GAIN = 1.5
"""Turn rate per radian of bearing error when facing the person [1/s]."""
MAX_TURN_RADPS = 0.8
FACE_WITHIN_RAD = 0.35
"""Close to the person, the base turns to them when they are more than this off its heading."""
GOAL_TOLERANCE_M = 0.3
REACQUIRE_SITTING_M = 0.8
REACQUIRE_MIN_M = 1.0
REACQUIRE_MAX_M = 3.0
REACQUIRE_WALK_MPS = 0.5
"""How far from where the followed person was last seen a new track may be theirs (see
:meth:`FollowPerson._reacquire`) [m, m/s]."""
LEADER_WITHIN_M = 4.0
"""How near where the followed person started a person who walks off may be to be taken for
them (see :meth:`FollowPerson._leader`) [m]."""
RELOOK_RAD = 0.03
"""A new head goal is sent when the person, seen from the base, moved this much [rad]."""


class FollowPerson(PerceivingSkill):
    """Follow the person of track ``target()`` (resolved when the skill starts)."""

    requires: ClassVar[tuple[Capability, ...]] = (
        Capability.BASE, Capability.CAMERA, Capability.HEAD,
    )  # fmt: skip
    waits_for_people: ClassVar[bool] = True

    def __init__(
        self,
        ctx: TaskContext,
        target: Callable[[], int | None],
        *,
        name: str = "Follow the person",
        params: FollowParams | None = None,
        laser: bool = True,
        on_retarget: Callable[[int], None] | None = None,
        adopt_leader: bool = True,
    ) -> None:
        p = params or FollowParams()
        super().__init__(name, ctx, p.timeout_s)
        self.target = target
        self.params = p
        self.laser = laser
        self.on_retarget = on_retarget
        self.adopt_leader = adopt_leader
        """Before the followed person sets off, follow whoever gets up and walks off near
        them instead (see :meth:`_leader`)."""
        self._origins: dict[int, tuple[float, float]] = {}
        """Told the new track id when the followed person is re-acquired as another track."""
        self.track_id: int | None = None
        self._xy: tuple[float, float] | None = None
        self._name: str | None = None
        self.watch = WalkWatch(p)
        self.trail = Trail(p.trail_step_m)
        self.walked_m = 0.0
        self._nav: ActionHandle[None] | None = None
        self._goal: tuple[float, float] | None = None
        self._goal_s = -math.inf
        self._head: ActionHandle[None] | None = None
        self._aim: tuple[float, float] | None = None
        self._last_seen_s = -math.inf
        self._lost_since: float | None = None
        self._near_since: float | None = None
        self._laser_was = False
        self._turning = False

    # ------------------------------------------------------------------ lifecycle
    def start(self) -> None:
        super().start()
        p = self.params
        self.track_id = self.target()
        track = self._track()
        self._xy = None if track is None else (track.pose.x_m, track.pose.y_m)
        self._name = None if track is None else track.name
        self.watch = WalkWatch(p)
        self.trail = Trail(p.trail_step_m)
        self.walked_m = 0.0
        self._origins = {}
        self._nav, self._goal, self._goal_s = None, None, -math.inf
        self._head, self._aim = None, None
        self._last_seen_s = -math.inf
        self._lost_since = None
        self._near_since = None
        self._turning = False
        eyes = eyes_of(self.ctx.world.people)
        self._laser_was = eyes.laser
        if self.laser:
            eyes.laser = True

    def terminate(self, new_status: object) -> None:
        if self._nav is not None and self._nav.status is GoalStatus.ACTIVE:
            self._nav.cancel()
        if self._head is not None and self._head.status is GoalStatus.ACTIVE:
            self._head.cancel()
        if self.ctx.robot.base is not None and self.status is not None:
            self.ctx.robot.base.stop()
        eyes_of(self.ctx.world.people).laser = self._laser_was
        super().terminate(new_status)  # type: ignore[arg-type]

    # ------------------------------------------------------------------ one tick
    def _track(self) -> PersonTrack | None:
        if self.track_id is None:
            return None
        try:
            return self.ctx.world.people.get(self.track_id)
        except UnknownTrack:
            return None

    def step(self) -> ExecutionResult | None:
        p = self.params
        if self.track_id is None and self._xy is None:
            return ExecutionResult.failure("no track of the person to follow")
        seen = self.look()
        now = self.ctx.now_s()
        track = self._track()
        if track is not None and track.last_seen_s > self._last_seen_s:  # a fresh update
            self._see(track.last_seen_s, track.pose.x_m, track.pose.y_m)
        if now - max(self._last_seen_s, self._started_s) > p.lost_after_s and seen is not None:
            found = self._reacquire(track, [s.track for s in seen[1]], now)
            if found is not None:
                track = found
                self._see(found.last_seen_s, found.pose.x_m, found.pose.y_m)
        if not self.watch.set_off and seen is not None and self.adopt_leader:
            leader = self._leader([s.track for s in seen[1]])
            if leader is not None:
                track = self._retarget(track, leader, now, "got up and walks off")
                ox, oy = self._origins[leader.id]
                self.watch, self.trail = WalkWatch(p), Trail(p.trail_step_m)
                self._xy, self.walked_m = None, 0.0
                self._see(min(now, leader.last_seen_s) - 1e-3, ox, oy)
                self._see(leader.last_seen_s, leader.pose.x_m, leader.pose.y_m)
        assert self._xy is not None
        px, py = self._xy
        who = self.label
        base = self.parts.base
        pose = base.pose()
        robot_xy = (pose.x_m, pose.y_m)
        unseen_s = now - max(self._last_seen_s, self._started_s)
        if unseen_s > p.lost_after_s:
            return self._search(robot_xy, now, unseen_s)
        self._lost_since = None
        if track is not None:
            self._look_at(head_point(track, 0.2))
        dist_m = math.hypot(px - pose.x_m, py - pose.y_m)
        if not self.watch.set_off:
            if self.elapsed_s > p.start_timeout_s:
                return ExecutionResult.failure(
                    f"{who} did not set off within {p.start_timeout_s:g} s"
                )
        elif self._arrived(now, dist_m):
            return ExecutionResult.success(
                f"{who} stopped at ({px:.1f}, {py:.1f}) after walking {self.walked_m:.1f} m; "
                f"robot {dist_m:.1f} m behind"
            )
        if dist_m > p.gap_m + p.slack_m:
            self._turning = False
            self._drive(spot_behind(self.trail.xy_m((px, py)), robot_xy, p.gap_m), now)
            self.feedback(f"following {who}, {dist_m:.1f} m ahead")
        else:
            self._stop_driving()
            self._face(pose, px, py)
            self.feedback(f"behind {who}, {dist_m:.1f} m")
        return None

    def _arrived(self, now: float, dist_m: float) -> bool:
        """The person has stood still for ``still_for_s`` with the robot near all that time
        (a leader waiting for the robot to catch up has not arrived: they walk on once it
        is near)."""
        p = self.params
        if dist_m > p.arrive_within_m:
            self._near_since = None
            return False
        if self._near_since is None:
            self._near_since = now
        still = self.watch.still_since_s()
        if not self.watch.set_off or still is None:
            return False
        return now - max(still, self._near_since) >= p.still_for_s - 1e-9

    @property
    def label(self) -> str:
        return self._name or f"person {self.track_id}"

    def _see(self, t_s: float, x_m: float, y_m: float) -> None:
        """The followed person seen at (x, y) at ``t_s``."""
        if self._xy is not None:
            self.walked_m += math.hypot(x_m - self._xy[0], y_m - self._xy[1])
        self._xy, self._last_seen_s = (x_m, y_m), t_s
        self.watch.update(t_s, x_m, y_m)
        self.trail.add(x_m, y_m)

    # ------------------------------------------------------------------ helpers
    def _search(
        self, robot_xy: tuple[float, float], now: float, unseen_s: float
    ) -> ExecutionResult | None:
        """Drive to where the person was last seen, looking there, until seen again."""
        p = self.params
        if self._lost_since is None:
            self._lost_since = now
        if now - self._lost_since > p.search_s:
            return ExecutionResult.failure(
                f"lost {self.label}: not seen for {unseen_s:.0f} s, "
                f"searched {now - self._lost_since:.0f} s"
            )
        assert self._xy is not None
        px, py = self._xy
        self._look_at(Point3D(px, py, HEAD_HEIGHT_STANDING_M))
        if math.hypot(px - robot_xy[0], py - robot_xy[1]) > p.gap_m:
            self._drive(spot_behind(self.trail.xy_m((px, py)), robot_xy, p.gap_m), now)
        self.feedback(f"looking for {self.label}, unseen for {unseen_s:.1f} s")
        return None

    def _reacquire(
        self, track: PersonTrack | None, candidates: list[PersonTrack], now: float
    ) -> PersonTrack | None:
        """The track the camera now sees where the unseen followed person must be, if any.

        While the followed track goes unseen, the tracker may have started a new track for
        the same person (its appearance was not known well enough to re-identify them, e.g.
        a track that was only ever seated). A track seen now, other than a named one, is taken
        for the person when it lies within reach of where they were last seen: within
        :data:`REACQUIRE_SITTING_M` for a seated track (someone sitting has not walked off),
        else within the distance they could have walked since (:data:`REACQUIRE_WALK_MPS`,
        between :data:`REACQUIRE_MIN_M` and :data:`REACQUIRE_MAX_M`). The nearest wins; it
        takes over the name and role of the followed track (which is removed)."""
        assert self._xy is not None
        since = max(self._last_seen_s, self._started_s)
        reach = min(REACQUIRE_MAX_M, REACQUIRE_MIN_M + REACQUIRE_WALK_MPS * (now - since))
        best, best_d = None, math.inf
        for cand in candidates:
            if cand.id == self.track_id or cand.name is not None:
                continue
            d = math.hypot(cand.pose.x_m - self._xy[0], cand.pose.y_m - self._xy[1])
            limit = REACQUIRE_SITTING_M if cand.posture is Posture.SITTING else reach
            if d <= limit and d < best_d:
                best, best_d = cand, d
        if best is None:
            return None
        return self._retarget(track, best, now, f"seen again {best_d:.1f} m away")

    def _leader(self, candidates: list[PersonTrack]) -> PersonTrack | None:
        """Before the followed person sets off: an unnamed standing person seen within
        :data:`LEADER_WITHIN_M` of where the followed person started who has walked
        ``min_travel_m`` from where this skill first saw them (asked to lead the way, the
        person who gets up and goes is the one to follow, when the robot's track of them
        was on someone else)."""
        start = self.watch.origin
        if start is None:
            return None
        best, best_m = None, 0.0
        for cand in candidates:
            if cand.id == self.track_id or cand.name is not None:
                continue
            if cand.posture is Posture.SITTING:
                continue
            here = (cand.pose.x_m, cand.pose.y_m)
            origin = self._origins.setdefault(cand.id, here)
            if math.dist(origin, start) > LEADER_WITHIN_M:
                continue
            moved = math.dist(origin, here)
            if moved >= self.params.min_travel_m and moved > best_m:
                best, best_m = cand, moved
        return best

    def _retarget(
        self, track: PersonTrack | None, new: PersonTrack, now: float, why: str
    ) -> PersonTrack:
        """Follow ``new`` from now on; it takes over the name and role of ``track`` (which is
        removed from the people model)."""
        people = self.ctx.world.people
        if track is not None and track.id in people:
            name, role = track.name, track.role
            drink, interest = track.favourite_drink, track.interest
            people.remove(track.id, now)
            if name is not None or role is not Role.UNKNOWN:
                people.identify(new.id, name=name, role=role, favourite_drink=drink,
                                interest=interest, t_s=now)  # fmt: skip
        self.feedback(f"{self.label}: following track {new.id} ({why})")
        self.track_id = new.id
        if self.on_retarget is not None:
            self.on_retarget(new.id)
        return people.get(new.id)

    def _drive(self, spot: tuple[float, float, float], now: float) -> None:
        p = self.params
        x, y, th = spot
        nav = self._nav
        active = nav is not None and nav.status is GoalStatus.ACTIVE
        if active and self._goal is not None:
            moved = math.hypot(x - self._goal[0], y - self._goal[1])
            if moved < p.regoal_m or now - self._goal_s < p.regoal_period_s:
                return
        elif not active and now - self._goal_s < p.regoal_period_s and self._goal is not None:
            if math.hypot(x - self._goal[0], y - self._goal[1]) < p.regoal_m:
                return  # the last goal ended (reached or failed) and the spot has not moved
        self._goal, self._goal_s = (x, y), now
        self._nav = self.track(
            self.parts.base.navigate_to(Pose2D(x, y, th), GOAL_TOLERANCE_M, math.pi)
        )

    def _stop_driving(self) -> None:
        nav = self._nav
        if nav is not None and nav.status is GoalStatus.ACTIVE:
            nav.cancel()
            self.parts.base.stop()
        self._nav = None

    def _face(self, pose: Pose2D, px: float, py: float) -> None:
        err = math.remainder(math.atan2(py - pose.y_m, px - pose.x_m) - pose.theta_rad, math.tau)
        base = self.parts.base
        if abs(err) > FACE_WITHIN_RAD or (self._turning and abs(err) > 0.1):
            self._turning = True
            w = max(-MAX_TURN_RADPS, min(MAX_TURN_RADPS, TURN_GAIN * err))
            base.set_velocity(Twist2D(0.0, w))
        elif self._turning:
            self._turning = False
            base.stop()

    def _look_at(self, point: Point3D) -> None:
        """Keep the head on ``point``: a new head goal when the point, as seen from the base,
        has moved :data:`RELOOK_RAD` since the last one (the base turns and drives)."""
        pose = self.parts.base.pose()
        dx, dy = point.x_m - pose.x_m, point.y_m - pose.y_m
        aim = (math.atan2(dy, dx) - pose.theta_rad, math.atan2(point.z_m, math.hypot(dx, dy)))
        last = self._aim
        if last is not None:
            moved = max(abs(math.remainder(aim[0] - last[0], math.tau)), abs(aim[1] - last[1]))
            if moved < RELOOK_RAD:
                return
        self._aim = aim
        if self._head is not None and self._head.status is GoalStatus.ACTIVE:
            self._head.cancel()
        self._head = self.parts.head.look_at(point)
