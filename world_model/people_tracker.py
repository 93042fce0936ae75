"""Associating observations with people tracks: seed 000's tracker with re-identification.

Each step takes one perception update (the observations of one camera frame, or of a laser
scan) at time ``t_s`` and writes it into the shared :class:`~world_model.people.PeopleModel`:

1. every track's constant-velocity Kalman filter is predicted to ``t_s`` (all tracks at once:
   :mod:`.kalman_bank`, the equations of :mod:`.person_kalman`'s filterpy filter on arrays);
2. **active** tracks (seen within ``coast_s``) are scored against every observation with seed
   000's weighted similarity ``Σ w_i · cost_i / Σ w_i`` over the terms both sides have: pose
   (distance to the prediction over ``pose_scale_m``; plain distance, since a Mahalanobis cost
   would favour the track whose uncertainty grew while unseen), colour (CIELAB ΔE to the track's
   running average, over ``colour_scale_de``) and face (one minus the share of the track's
   face set the observation's face matches; left out when either has no face). Pairs outside
   the pose gate (``gate_sigma`` standard deviations or ``gate_m``) are impossible, and so
   are pairs above ``max_cost``: both gates hold before the optimal assignment
   (:func:`world_model.assignment.gated_assignment`);
3. **lost** tracks (unseen longer than ``coast_s``, not yet forgotten; named people are never
   forgotten) are re-identified from the observations left over by appearance alone (colour
   and face, the person may be anywhere by now), with the stricter ``reid_max_cost``; a
   re-identified track keeps its id, name and history and restarts its filter where seen;
4. every observation still unmatched starts a track (birth);
5. the forgetting curve: each update refreshes the track's time to live, which grows with
   the number of times it was seen, ``ttl = base_ttl_s · (1 + ln hits)`` up to
   ``max_ttl_s`` (a person seen once is forgotten after ``base_ttl_s``), and
   :meth:`PeopleModel.forget_expired` drops the unnamed tracks past it.

Laser scans are the second modality (:meth:`PeopleTracker.step_laser`): positions only,
associated by the pose term alone (:mod:`.laser_association`), correcting and refreshing
active tracks, never starting one.

With ``TrackerConfig(appearance=False)`` the same code is a pose-only (SORT-like) tracker,
the baseline of ``benchmarks/people_tracking.py``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from world_model.appearance import FACE_MATCH_DISTANCE, Lab, RunningLab
from world_model.assignment import gated_assignment
from world_model.geometry import Pose2D
from world_model.kalman_bank import KalmanBank
from world_model.laser_association import gated_distances
from world_model.people import PeopleModel, PersonObservation
from world_model.person_kalman import PersonKalmanBank

_INFEASIBLE = 1e6


@dataclass(frozen=True, slots=True)
class TrackerConfig:
    """Weights, gates and times of the association (units in the names)."""

    pose_weight: float = 0.275
    colour_weight: float = 0.603
    face_weight: float = 0.122
    """The weights (only their ratios matter): a logistic model of "same person" on the three
    terms, fitted on labelled pairs of the development sequences
    (``python -m benchmarks --only people_association_fit``; it beat gradient boosting on the
    held-out pairs' log loss; was 0.4 / 0.35 / 0.4 set by hand)."""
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
    coast_s: float = 2.0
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
    laser_gate_chi2: float = 9.21
    """Laser gate: squared Mahalanobis distance to the prediction (chi-square 2 dof, p 0.99)."""
    laser_gate_m: float = 1.0
    """Laser gate: plain distance to the prediction [m]."""
    laser_hold_s: float = 60.0
    """The laser keeps a track alive at most this long after the camera last saw it [s]:
    beyond, the track is left to coast and be re-identified by appearance (a laser track
    that slid onto another person, or onto a chair's legs, does not carry the name for ever)."""


@dataclass(slots=True)
class _TrackState:
    upper: RunningLab
    lower: RunningLab
    hits: int = 1
    faces: np.ndarray | None = None
    face_key: tuple[int, int, int] | None = None
    camera_seen_s: float = -math.inf
    laser_seen_s: float = -math.inf


_NAN_LAB = (math.nan, math.nan, math.nan)


def _lab_or_nan(lab: Lab | None) -> Lab:
    return _NAN_LAB if lab is None else lab


_OBS_SLOTS = PersonObservation.__slots__


def _clone(obs: PersonObservation, **changes: object) -> PersonObservation:
    """A copy of a (validated) observation with some fields replaced, without validating
    or copying its arrays again (``copy.copy`` of a slotted dataclass and
    ``dataclasses.replace`` were most of an update's cost)."""
    new = object.__new__(PersonObservation)
    for name in _OBS_SLOTS:
        object.__setattr__(new, name, changes[name] if name in changes else getattr(obs, name))
    return new


class PeopleTracker:
    """Feeds observations into a :class:`PeopleModel`, deciding which track each belongs to."""

    def __init__(
        self,
        model: PeopleModel,
        config: TrackerConfig | None = None,
        kalman: KalmanBank | PersonKalmanBank | None = None,
    ) -> None:
        """``kalman``: the filters (default the batched :class:`KalmanBank`; the per-track
        filterpy :class:`PersonKalmanBank` is the reference, same equations)."""
        self.model = model
        self.config = config or TrackerConfig()
        self._state: dict[int, _TrackState] = {}
        self._kf = kalman if kalman is not None else KalmanBank(self.config.accel_sigma_mps2)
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
            self._drop(tid)
        for t in tracks:
            if t.id not in self._state:  # a track added to the model directly
                self._state[t.id] = self._new_state(t.id, t.pose, None, t.last_seen_s)
        self._kf.predict_to(t_s)
        prev_t_s = self._last_t_s if self._last_t_s is not None else -math.inf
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
        unseen_ids = []
        for t in active:
            if t.id in updated:
                continue
            if t.name is None and self._state[t.id].hits < c.min_hits:
                self.model.remove(t.id, t_s)
                self._drop(t.id)
            elif self._state[t.id].laser_seen_s <= prev_t_s:
                # unseen people are more likely to have stopped than to walk on (unless the
                # laser measured their motion since the last frame)
                unseen_ids.append(t.id)
        if unseen_ids:
            self._kf.damp_velocity(unseen_ids, math.exp(-self._dt_s / c.velocity_decay_s))
        for i in left:
            result[i] = self._birth(observations[i], t_s)
        if c.appearance:
            self._merge_young(result, t_s)
        return result

    # the second modality: laser person positions ---------------------------------------------
    def step_laser(self, xy_m: np.ndarray, cov_m2: np.ndarray, t_s: float) -> list[int | None]:
        """Associate one laser scan's person positions ``xy_m`` (k, 2) in the map frame with
        covariances ``cov_m2`` (k, 2, 2) [m, m^2]; the track id of each (``None``: not
        associated). See :mod:`.laser_association` for the gate and the assignment.

        Only the pose term is scored (a laser sees no face, colour or posture), against the
        *active* tracks (seen within ``coast_s``) that the camera saw within
        ``laser_hold_s``; an associated track's filter is corrected, its ``last_seen_s``
        refreshed (so it stays active and keeps its id and name while out of the camera's
        view) and its time to live re-applied (hits, which lengthen it, count camera frames
        only). A laser position left over starts no track: laser hypotheses include chair
        and table legs, and a track the camera has not confirmed would be counted, greeted
        or described by skills that trust the people model. Nothing is removed or damped.
        With no positions this is a no-op (the camera-only tracker is unchanged)."""
        c = self.config
        z = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
        result: list[int | None] = [None] * z.shape[0]
        if not result:
            return result
        r = np.asarray(cov_m2, dtype=np.float64).reshape(-1, 2, 2)
        if r.shape[0] != z.shape[0]:
            raise ValueError(f"step_laser: {z.shape[0]} positions but {r.shape[0]} covariances")
        if not (np.all(np.isfinite(z)) and np.all(np.isfinite(r))):
            raise ValueError("step_laser: positions and covariances must be finite")
        ids = [
            t.id
            for t in self.model.all()
            if t.id in self._state
            and t_s - t.last_seen_s <= c.coast_s
            and t_s - self._state[t.id].camera_seen_s <= c.laser_hold_s
        ]
        if not ids:
            return result
        self._kf.predict_to(t_s)
        dist = gated_distances(
            z, r, self._kf.xy_m(ids), self._kf.position_cov_m2(ids),
            c.laser_gate_chi2, c.laser_gate_m,
        )  # fmt: skip
        pairs = gated_assignment(dist / c.pose_scale_m)
        if not pairs:
            return result
        kept = [ids[k] for _, k in pairs]
        rows = [i for i, _ in pairs]
        self._kf.update(kept, z[rows], r[rows])
        x, p = self._kf.state(kept)
        for j, (i, tid) in enumerate(zip(rows, kept, strict=True)):
            track = self.model.get(tid)
            st = self._state[tid]
            st.laser_seen_s = t_s
            pose_cov = np.zeros((3, 3))
            pose_cov[:2, :2] = p[j, ::2, ::2]
            pose_cov[2, 2] = track.pose_cov[2, 2]
            obs = PersonObservation(
                pose=Pose2D(float(x[j, 0]), float(x[j, 2]), track.pose.theta_rad),
                pose_cov=pose_cov,
                velocity_mps=(float(x[j, 1]), float(x[j, 3])),
                source="laser",
            )
            self.model.update(tid, obs, t_s, ttl_s=self._ttl(st.hits))
            result[i] = tid
        return result

    def predict_to(self, t_s: float) -> None:
        """Predict every track's filter to ``t_s`` (what :meth:`step` does first): to score
        candidates with :meth:`costs` or :meth:`cost_terms` before the step."""
        self._kf.predict_to(t_s)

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
            self._kf.copy(tid, old)
            old_st.hits += st.hits
            old_st.camera_seen_s = max(old_st.camera_seen_s, st.camera_seen_s)
            if st.upper.mean is not None:
                old_st.upper.add(st.upper.mean)
            if st.lower.mean is not None:
                old_st.lower.add(st.lower.mean)
            merged = _clone(
                probe, pose_cov=track.pose_cov, velocity_mps=track.velocity_mps, posture=None
            )
            self.model.remove(tid, t_s)
            self._drop(tid)
            self.model.update(old, merged, t_s, ttl_s=self._ttl(old_st.hits))
            for i, r in enumerate(result):
                if r == tid:
                    result[i] = old
            if not lost:
                return

    def _assign(self, cost, idx, tracks, observations, t_s, max_cost, result) -> list[int]:  # type: ignore[no-untyped-def]
        taken = set()
        pairs = []
        for r, k in gated_assignment(cost, max_cost):
            i = idx[r]
            pairs.append((tracks[k].id, observations[i]))
            result[i] = tracks[k].id
            taken.add(r)
        self._update(pairs, t_s)
        return [i for r, i in enumerate(idx) if r not in taken]

    # scores ---------------------------------------------------------------------------------
    def costs(
        self, observations: Sequence[PersonObservation], track_ids: Sequence[int]
    ) -> np.ndarray:
        """(observations x tracks) weighted cost in [0, 1] of seed 000's similarity terms,
        ``1e6`` outside the pose gate (observations must have poses; filters as predicted)."""
        c = self.config
        pose_cost, gated = self._pose_cost(observations, track_ids)
        total = c.pose_weight * pose_cost
        weight = np.full_like(total, c.pose_weight)
        if c.appearance:
            states = [self._state[t] for t in track_ids]
            self._add_appearance(observations, track_ids, states, total, weight)
        out = total / weight
        out[gated] = _INFEASIBLE
        return out

    def cost_terms(
        self, observations: Sequence[PersonObservation], track_ids: Sequence[int]
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The similarity terms apart, (observations x tracks) each: pose cost, colour cost
        and face cost in [0, 1] (``nan`` where that term is missing), and the pose gate
        (True: outside it). What :meth:`costs` weighs; for fitting the weights."""
        pose_cost, gated = self._pose_cost(observations, track_ids)
        states = [self._state[t] for t in track_ids]
        terms = []
        saved = self.config
        try:
            for colour_w, face_w in ((1.0, 0.0), (0.0, 1.0)):
                self.config = replace(saved, colour_weight=colour_w, face_weight=face_w)
                total = np.zeros_like(pose_cost)
                weight = np.zeros_like(pose_cost)
                self._add_appearance(observations, track_ids, states, total, weight)
                term = np.full_like(total, np.nan)
                np.divide(total, weight, out=term, where=weight > 0)
                terms.append(term)
        finally:
            self.config = saved
        return pose_cost, terms[0], terms[1], gated

    def _pose_cost(
        self, observations: Sequence[PersonObservation], track_ids: Sequence[int]
    ) -> tuple[np.ndarray, np.ndarray]:
        """(observations x tracks) pose cost in [0, 1] and the gate (True: outside it)."""
        c = self.config
        ids = list(track_ids)
        pred = self._kf.xy_m(ids)  # (T, 2)
        cov = self._kf.position_cov_m2(ids)  # (T, 2, 2)
        xy = np.array([(o.pose.x_m, o.pose.y_m) for o in observations])  # type: ignore[union-attr]
        r = np.array([self._cov2(o) for o in observations])  # (O, 2, 2)
        diff = xy[:, None, :] - pred[None, :, :]  # (O, T, 2)
        s = cov[None, :, :, :] + r[:, None, :, :]  # (O, T, 2, 2): closed-form 2x2 inverse
        a, b, cc, d = s[..., 0, 0], s[..., 0, 1], s[..., 1, 0], s[..., 1, 1]
        dx, dy = diff[..., 0], diff[..., 1]
        quad = (d * dx * dx - (b + cc) * dx * dy + a * dy * dy) / (a * d - b * cc)
        maha = np.sqrt(np.maximum(quad, 0.0))
        dist = np.hypot(diff[..., 0], diff[..., 1])
        pose_cost = np.minimum(dist / c.pose_scale_m, 1.0)
        return pose_cost, (maha > c.gate_sigma) | (dist > c.gate_m)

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
        obs_lab = np.array(
            [[_lab_or_nan(o.upper_lab), _lab_or_nan(o.lower_lab)] for o in observations]
        )  # (O, 2, 3)
        trk_lab = np.array(
            [[_lab_or_nan(st.upper.mean), _lab_or_nan(st.lower.mean)] for st in states]
        )  # (T, 2, 3)
        de = np.sqrt(((obs_lab[:, None] - trk_lab[None]) ** 2).sum(axis=3))  # (O, T, 2)
        seen = ~np.isnan(de)
        de_n = seen.sum(axis=2)
        has = de_n > 0
        de_mean = np.where(seen, de, 0.0).sum(axis=2) / np.maximum(de_n, 1)
        colour_cost = np.minimum(de_mean / c.colour_scale_de, 1.0)
        total += np.where(has, c.colour_weight * colour_cost, 0.0)
        weight += np.where(has, c.colour_weight, 0.0)
        rows = [i for i, o in enumerate(observations) if o.face_embedding is not None]
        if not rows:
            return
        sets = [self._face_set(tid) for tid in track_ids]
        counts = np.array([0 if f is None else f.shape[0] for f in sets])
        if not counts.any():
            return
        dim = next(f for f in sets if f is not None).shape[1]
        rows = [i for i in rows if observations[i].face_embedding.shape[0] == dim]
        if not rows:
            return
        gallery = np.concatenate([f for f in sets if f is not None])  # (F, D)
        onehot = np.zeros((gallery.shape[0], len(track_ids)))
        onehot[np.arange(gallery.shape[0]), np.repeat(np.arange(len(track_ids)), counts)] = 1.0
        q = np.asarray([observations[i].face_embedding for i in rows])  # (Q, D)
        d2 = (q * q).sum(1)[:, None] + (gallery * gallery).sum(1)[None, :] - 2.0 * q @ gallery.T
        hits = (d2 < c.face_match_distance**2).astype(np.float64) @ onehot  # (Q, T)
        with_faces = counts > 0
        share = hits / np.maximum(counts, 1)[None, :]
        total[rows] += np.where(with_faces, c.face_weight * (1.0 - share), 0.0)
        weight[rows] += np.where(with_faces, c.face_weight, 0.0)

    def _face_set(self, track_id: int) -> np.ndarray | None:
        """The track's face encodings stacked (F, D) float64, cached while they stay the same
        (the model's list may also be changed by others: a skill enrolling a face)."""
        faces = self.model.get(track_id).face_embeddings
        if not faces:
            return None
        st = self._state[track_id]
        key = (len(faces), id(faces[0]), id(faces[-1]))
        if st.face_key != key:
            st.face_key = key
            st.faces = np.asarray(faces, dtype=np.float64)
        return st.faces

    # track changes --------------------------------------------------------------------------
    def _cov2(self, obs: PersonObservation) -> np.ndarray:
        return self._obs_cov if obs.pose_cov is None else obs.pose_cov[:2, :2]

    def _new_state(
        self, track_id: int, pose: Pose2D, obs: PersonObservation | None, t_s: float
    ) -> _TrackState:
        cov = self._obs_cov if obs is None else self._cov2(obs)
        self._kf.add(track_id, (pose.x_m, pose.y_m), cov, t_s)
        st = _TrackState(RunningLab(), RunningLab(), camera_seen_s=t_s)
        if obs is not None:
            self._add_colours(st, obs)
        return st

    def _drop(self, track_id: int) -> None:
        del self._state[track_id]
        self._kf.remove(track_id)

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
        self._state[track.id] = self._new_state(track.id, obs.pose, obs, t_s)
        return track.id

    def _update(self, pairs: list[tuple[int, PersonObservation]], t_s: float) -> None:
        """Update the tracks of ``pairs`` (track id, observation with a pose) at ``t_s``: one
        batched Kalman correction, then the model."""
        if not pairs:
            return
        c = self.config
        kept, z, r = [], [], []
        for tid, obs in pairs:
            assert obs.pose is not None
            xy = (obs.pose.x_m, obs.pose.y_m)
            if t_s - self.model.get(tid).last_seen_s > c.coast_s:
                # re-identified: the old motion says nothing about where the person is now
                self._kf.add(tid, xy, self._cov2(obs), t_s)
            else:
                kept.append(tid)
                z.append(xy)
                r.append(self._cov2(obs))
        if kept:
            self._kf.update(kept, np.array(z), np.array(r))
        x, p = self._kf.state([tid for tid, _ in pairs])  # (M, 4), (M, 4, 4)
        covs = np.zeros((len(pairs), 3, 3))
        covs[:, :2, :2] = p[:, ::2, ::2]
        xs, vs = x[:, ::2].tolist(), x[:, 1::2].tolist()
        for j, (tid, obs) in enumerate(pairs):
            assert obs.pose is not None
            st = self._state[tid]
            st.hits += 1
            st.camera_seen_s = t_s
            self._add_colours(st, obs)
            pose_cov = covs[j]
            pose_cov[2, 2] = math.pi**2 if obs.pose_cov is None else obs.pose_cov[2, 2]
            pose_cov.setflags(write=False)
            filtered = _clone(
                obs,
                pose=Pose2D(xs[j][0], xs[j][1], obs.pose.theta_rad),
                pose_cov=pose_cov,
                velocity_mps=(vs[j][0], vs[j][1]),
            )
            self.model.update(tid, filtered, t_s, ttl_s=self._ttl(st.hits))

    def colour_of(self, track_id: int) -> tuple[Lab | None, Lab | None]:
        """The running average shirt and trouser colours of a track (CIELAB)."""
        st = self._state[track_id]
        return st.upper.mean, st.lower.mean
