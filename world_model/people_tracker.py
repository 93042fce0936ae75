"""Associating observations with people tracks: seed 000's tracker with re-identification.

Each step takes one perception update (the observations of one camera frame, or of a laser
scan) at time ``t_s`` and writes it into the shared :class:`~world_model.people.PeopleModel`:

1. every track's constant-velocity Kalman filter (:mod:`.person_kalman`) is predicted to
   ``t_s``;
2. **active** tracks (seen within ``coast_s``) are scored against every observation with seed
   000's weighted similarity ``Σ w_i · cost_i / Σ w_i`` over the terms both sides have: pose
   (distance to the prediction over ``pose_scale_m``; plain distance, since a Mahalanobis cost
   would favour the track whose uncertainty grew while unseen), colour (CIELAB ΔE to the track's
   running average, over ``colour_scale_de``) and face (one minus the share of the track's
   face set the observation's face matches; left out when either has no face). Pairs outside
   the pose gate (``gate_sigma`` standard deviations or ``gate_m``) are impossible; the
   optimal assignment (scipy's ``linear_sum_assignment``) keeps pairs with cost <=
   ``max_cost``;
3. **lost** tracks (unseen longer than ``coast_s``, not yet forgotten; named people are never
   forgotten) are re-identified from the observations left over by appearance alone (colour
   and face, the person may be anywhere by now), with the stricter ``reid_max_cost``; a
   re-identified track keeps its id, name and history and restarts its filter where seen;
4. every observation still unmatched starts a track (birth);
5. the forgetting curve: each update refreshes the track's time to live, which grows with
   the number of times it was seen, ``ttl = base_ttl_s · (1 + ln hits)`` up to
   ``max_ttl_s`` (a person seen once is forgotten after ``base_ttl_s``), and
   :meth:`PeopleModel.forget_expired` drops the unnamed tracks past it.

With ``TrackerConfig(appearance=False)`` the same code is a pose-only (SORT-like) tracker,
the baseline of ``benchmarks/people_tracking.py``.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from world_model.appearance import FACE_MATCH_DISTANCE, Lab, RunningLab
from world_model.geometry import Pose2D
from world_model.people import PeopleModel, PersonObservation
from world_model.person_kalman import PersonKalman

_INFEASIBLE = 1e6


@dataclass(frozen=True, slots=True)
class TrackerConfig:
    """Weights, gates and times of the association (units in the names)."""

    pose_weight: float = 0.4
    colour_weight: float = 0.35
    face_weight: float = 0.25
    gate_sigma: float = 4.0
    """Pose gate: Mahalanobis distance to the prediction (standard deviations)."""
    gate_m: float = 2.0
    """Pose gate: plain distance to the prediction [m]."""
    pose_scale_m: float = 1.0
    """Distance to the prediction at which the pose cost reaches 1 [m]."""
    colour_scale_de: float = 30.0
    """ΔE*ab at which the colour cost reaches 1 (clothes under other lighting: ~5-15)."""
    face_match_distance: float = FACE_MATCH_DISTANCE
    max_cost: float = 0.8
    """Highest weighted cost accepted when appearance is scored (pose alone: the gate)."""
    young_hits: int = 30
    """Tracks seen fewer times than this are still compared with the lost tracks each step
    (late re-identification, see :meth:`PeopleTracker._merge_young`)."""
    min_hits: int = 3
    unseen_penalty: float = 0.15
    """Added to the cost of a track unseen for ``coast_s`` (pro rata): between two candidate
    tracks the one seen last frame wins (a matching cascade in one assignment)."""
    velocity_decay_s: float = 1.0
    """Time constant of the decay of an unseen track's velocity [s]."""
    """A track seen fewer times than this is dropped the first frame it is missed (unless
    named): a spurious detection or a duplicate does not linger as a rival track."""
    coast_s: float = 3.0
    """Unseen for longer than this, a track is lost: only re-identification can take it."""
    reid_max_cost: float = 0.45
    """Highest appearance cost that re-identifies a lost track (colour alone: ΔE* 13.5)."""
    obs_sigma_m: float = 0.15
    """Position noise assumed for observations without a covariance [m]."""
    accel_sigma_mps2: float = 1.0
    base_ttl_s: float = 8.0
    max_ttl_s: float = 120.0
    appearance: bool = True
    """False: pose-only association and no re-identification (the SORT-like baseline)."""


@dataclass(slots=True)
class _TrackState:
    kalman: PersonKalman
    upper: RunningLab
    lower: RunningLab
    hits: int = 1


class PeopleTracker:
    """Feeds observations into a :class:`PeopleModel`, deciding which track each belongs to."""

    def __init__(self, model: PeopleModel, config: TrackerConfig | None = None) -> None:
        self.model = model
        self.config = config or TrackerConfig()
        self._state: dict[int, _TrackState] = {}
        self._last_t_s: float | None = None
        self._dt_s = 0.0
        c = self.config
        self._obs_cov = np.diag([c.obs_sigma_m**2, c.obs_sigma_m**2])

    # one perception update ----------------------------------------------------------------
    def step(self, observations: Sequence[PersonObservation], t_s: float) -> list[int | None]:
        """Associate one update's observations; the track id of each (``None`` for an
        observation without a pose, which cannot be placed)."""
        c = self.config
        self.model.forget_expired(t_s)
        tracks = self.model.all()
        live = {t.id for t in tracks}
        for tid in [tid for tid in self._state if tid not in live]:
            del self._state[tid]
        for t in tracks:
            st = self._state.get(t.id)
            if st is None:  # a track added to the model directly
                st = self._state[t.id] = self._new_state(t.pose, None, t.last_seen_s)
            st.kalman.predict_to(t_s)
        self._dt_s = max(0.0, t_s - self._last_t_s) if self._last_t_s is not None else 0.0
        self._last_t_s = t_s
        obs_idx = [i for i, o in enumerate(observations) if o.pose is not None]
        result: list[int | None] = [None] * len(observations)
        active = [t for t in tracks if t_s - t.last_seen_s <= c.coast_s]
        lost = [t for t in tracks if t_s - t.last_seen_s > c.coast_s] if c.appearance else []
        left = obs_idx
        if active and left:
            cost = self.costs([observations[i] for i in left], [t.id for t in active])
            unseen = np.array([t_s - t.last_seen_s - self._dt_s for t in active])
            cost += c.unseen_penalty * np.clip(unseen / c.coast_s, 0.0, 1.0)[None, :]
            limit = c.max_cost if c.appearance else _INFEASIBLE / 2
            left = self._assign(cost, left, active, observations, t_s, limit, result)
        if lost and left:
            cost = self.reid_costs([observations[i] for i in left], [t.id for t in lost])
            left = self._assign(cost, left, lost, observations, t_s, c.reid_max_cost, result)
        updated = set(result)
        for t in active:
            if t.id in updated:
                continue
            if t.name is None and self._state[t.id].hits < c.min_hits:
                self.model.remove(t.id, t_s)
                del self._state[t.id]
            else:  # unseen people are more likely to have stopped than to walk on
                self._state[t.id].kalman.damp_velocity(math.exp(-self._dt_s / c.velocity_decay_s))
        for i in left:
            result[i] = self._birth(observations[i], t_s)
        if c.appearance:
            self._merge_young(result, t_s)
        return result

    def _merge_young(self, result: list[int | None], t_s: float) -> None:
        """Late re-identification: a track born less than ``young_hits`` updates ago whose
        averaged appearance now matches a lost track (more frames average the colour noise,
        a face comes into view) is folded into the lost one, which keeps its id and name."""
        c = self.config
        tracks = self.model.all()
        lost = [t.id for t in tracks if t_s - t.last_seen_s > c.coast_s]
        if not lost:
            return
        for tid in {r for r in result if r is not None}:
            st = self._state.get(tid)
            track = self.model.get(tid)
            if st is None or track.name is not None or not c.min_hits <= st.hits < c.young_hits:
                continue
            face = track.face_embeddings[-1] if track.face_embeddings else None
            probe = PersonObservation(
                pose=track.pose, upper_lab=st.upper.mean, lower_lab=st.lower.mean,
                face_embedding=face,
            )  # fmt: skip
            cost = self.reid_costs([probe], lost)[0]
            k = int(np.argmin(cost))
            if cost[k] > c.reid_max_cost:
                continue
            old = lost.pop(k)
            old_st = self._state[old]
            old_st.kalman = st.kalman
            old_st.hits += st.hits
            if st.upper.mean is not None:
                old_st.upper.add(st.upper.mean)
            if st.lower.mean is not None:
                old_st.lower.add(st.lower.mean)
            merged = copy.copy(probe)
            object.__setattr__(merged, "pose_cov", track.pose_cov)
            object.__setattr__(merged, "velocity_mps", track.velocity_mps)
            object.__setattr__(merged, "posture", None)
            self.model.remove(tid, t_s)
            del self._state[tid]
            self.model.update(old, merged, t_s, ttl_s=self._ttl(old_st.hits))
            for i, r in enumerate(result):
                if r == tid:
                    result[i] = old
            if not lost:
                return

    def _assign(self, cost, idx, tracks, observations, t_s, max_cost, result) -> list[int]:  # type: ignore[no-untyped-def]
        rows, cols = linear_sum_assignment(cost)
        taken = set()
        for r, k in zip(rows, cols, strict=True):
            if cost[r, k] <= max_cost:
                i = idx[r]
                result[i] = self._update(tracks[k].id, observations[i], t_s)
                taken.add(r)
        return [i for r, i in enumerate(idx) if r not in taken]

    # scores ---------------------------------------------------------------------------------
    def costs(
        self, observations: Sequence[PersonObservation], track_ids: Sequence[int]
    ) -> np.ndarray:
        """(observations x tracks) weighted cost in [0, 1] of seed 000's similarity terms,
        ``1e6`` outside the pose gate (observations must have poses; filters as predicted)."""
        c = self.config
        states = [self._state[t] for t in track_ids]
        pred = np.array([s.kalman.xy_m for s in states])  # (T, 2)
        cov = np.array([s.kalman.position_cov_m2 for s in states])  # (T, 2, 2)
        xy = np.array([(o.pose.x_m, o.pose.y_m) for o in observations])  # type: ignore[union-attr]
        r = np.array([self._cov2(o) for o in observations])  # (O, 2, 2)
        diff = xy[:, None, :] - pred[None, :, :]  # (O, T, 2)
        s_inv = np.linalg.inv(cov[None, :, :, :] + r[:, None, :, :])
        maha = np.sqrt(np.einsum("oti,otij,otj->ot", diff, s_inv, diff))
        dist = np.hypot(diff[..., 0], diff[..., 1])
        pose_cost = np.minimum(dist / c.pose_scale_m, 1.0)
        total = c.pose_weight * pose_cost
        weight = np.full_like(total, c.pose_weight)
        if c.appearance:
            self._add_appearance(observations, track_ids, states, total, weight)
        out = total / weight
        out[(maha > c.gate_sigma) | (dist > c.gate_m)] = _INFEASIBLE
        return out

    def reid_costs(
        self, observations: Sequence[PersonObservation], track_ids: Sequence[int]
    ) -> np.ndarray:
        """(observations x tracks) appearance-only cost (colour and face) in [0, 1]; ``1e6``
        where neither term is available. Ranks the gallery for re-identification."""
        states = [self._state[t] for t in track_ids]
        total = np.zeros((len(observations), len(track_ids)))
        weight = np.zeros_like(total)
        self._add_appearance(observations, track_ids, states, total, weight)
        out = np.full_like(total, _INFEASIBLE)
        np.divide(total, weight, out=out, where=weight > 0)
        return out

    def _add_appearance(self, observations, track_ids, states, total, weight) -> None:  # type: ignore[no-untyped-def]
        c = self.config
        de_sum = np.zeros_like(total)
        de_n = np.zeros_like(total)
        for garment in ("upper", "lower"):
            obs_lab = [getattr(o, f"{garment}_lab") for o in observations]
            trk_lab = [getattr(s, garment).mean for s in states]
            oi = [i for i, v in enumerate(obs_lab) if v is not None]
            ti = [k for k, v in enumerate(trk_lab) if v is not None]
            if not oi or not ti:
                continue
            a = np.array([obs_lab[i] for i in oi])
            b = np.array([trk_lab[k] for k in ti])
            de = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
            de_sum[np.ix_(oi, ti)] += de
            de_n[np.ix_(oi, ti)] += 1
        has = de_n > 0
        colour_cost = np.minimum(
            np.divide(de_sum, de_n, out=np.zeros_like(de_sum), where=has) / c.colour_scale_de, 1.0
        )
        total += np.where(has, c.colour_weight * colour_cost, 0.0)
        weight += np.where(has, c.colour_weight, 0.0)
        faces, owner = [], []
        for k, tid in enumerate(track_ids):
            for f in self.model.get(tid).face_embeddings:
                faces.append(f)
                owner.append(k)
        if not faces:
            return
        gallery = np.asarray(faces)  # (F, D)
        onehot = np.zeros((len(faces), len(track_ids)))
        onehot[np.arange(len(faces)), owner] = 1.0
        counts = onehot.sum(axis=0)
        rows = [
            i
            for i, o in enumerate(observations)
            if o.face_embedding is not None and o.face_embedding.shape[0] == gallery.shape[1]
        ]
        if not rows:
            return
        q = np.asarray([observations[i].face_embedding for i in rows])  # (Q, D)
        d2 = (q * q).sum(1)[:, None] + (gallery * gallery).sum(1)[None, :] - 2.0 * q @ gallery.T
        match = (d2 < c.face_match_distance**2).astype(np.float64)  # (Q, F)
        with_faces = counts > 0
        share = np.divide(match @ onehot, counts, out=np.zeros((len(rows), len(track_ids))),
                          where=with_faces)  # fmt: skip
        total[rows] += np.where(with_faces, c.face_weight * (1.0 - share), 0.0)
        weight[rows] += np.where(with_faces, c.face_weight, 0.0)

    # track changes --------------------------------------------------------------------------
    def _cov2(self, obs: PersonObservation) -> np.ndarray:
        return self._obs_cov if obs.pose_cov is None else obs.pose_cov[:2, :2]

    def _new_state(self, pose: Pose2D, obs: PersonObservation | None, t_s: float) -> _TrackState:
        cov = self._obs_cov if obs is None else self._cov2(obs)
        st = _TrackState(
            PersonKalman((pose.x_m, pose.y_m), cov, t_s, self.config.accel_sigma_mps2),
            RunningLab(),
            RunningLab(),
        )
        if obs is not None:
            self._add_colours(st, obs)
        return st

    @staticmethod
    def _add_colours(st: _TrackState, obs: PersonObservation) -> None:
        if obs.upper_lab is not None:
            st.upper.add(obs.upper_lab)
        if obs.lower_lab is not None:
            st.lower.add(obs.lower_lab)

    def _ttl(self, hits: int) -> float:
        c = self.config
        return min(c.max_ttl_s, c.base_ttl_s * (1.0 + math.log(hits)))

    def _birth(self, obs: PersonObservation, t_s: float) -> int:
        assert obs.pose is not None
        track = self.model.add(obs, t_s, ttl_s=self._ttl(1))
        self._state[track.id] = self._new_state(obs.pose, obs, t_s)
        return track.id

    def _update(self, track_id: int, obs: PersonObservation, t_s: float) -> int:
        assert obs.pose is not None
        st = self._state[track_id]
        if t_s - self.model.get(track_id).last_seen_s > self.config.coast_s:
            st.kalman = PersonKalman(
                (obs.pose.x_m, obs.pose.y_m), self._cov2(obs), t_s, self.config.accel_sigma_mps2
            )  # re-identified: the old motion says nothing about where the person is now
        else:
            st.kalman.update((obs.pose.x_m, obs.pose.y_m), self._cov2(obs))
        st.hits += 1
        self._add_colours(st, obs)
        x, y = st.kalman.xy_m
        pose_cov = np.zeros((3, 3))
        pose_cov[:2, :2] = st.kalman.position_cov_m2
        pose_cov[2, 2] = math.pi**2 if obs.pose_cov is None else obs.pose_cov[2, 2]
        pose_cov.setflags(write=False)
        # a copy of the (validated) observation with the filtered state; built field by field
        # rather than by dataclasses.replace, which would validate and copy the arrays again
        filtered = copy.copy(obs)
        object.__setattr__(filtered, "pose", Pose2D(x, y, obs.pose.theta_rad))
        object.__setattr__(filtered, "pose_cov", pose_cov)
        object.__setattr__(filtered, "velocity_mps", st.kalman.velocity_mps)
        self.model.update(track_id, filtered, t_s, ttl_s=self._ttl(st.hits))
        return track_id

    def colour_of(self, track_id: int) -> tuple[Lab | None, Lab | None]:
        """The running average shirt and trouser colours of a track (CIELAB)."""
        st = self._state[track_id]
        return st.upper.mean, st.lower.mean
