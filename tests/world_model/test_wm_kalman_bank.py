"""The batched constant-velocity filter (world_model/kalman_bank.py) against filterpy's
KalmanFilter in PersonKalman: same states and covariances on random tracks."""

from __future__ import annotations

import numpy as np
import pytest

from world_model.kalman_bank import KalmanBank
from world_model.person_kalman import MAX_SPEED_MPS, PersonKalman


def test_bank_matches_filterpy_on_random_sequences() -> None:
    rng = np.random.default_rng(3)
    n = 6
    bank = KalmanBank(accel_sigma_mps2=1.2)
    ref: dict[int, PersonKalman] = {}
    for k in range(n):
        xy = tuple(rng.uniform(-3, 3, 2))
        cov = np.diag(rng.uniform(0.01, 0.09, 2))
        cov[0, 1] = cov[1, 0] = 0.004
        bank.add(10 + k, xy, cov, 0.0)  # type: ignore[arg-type]
        ref[10 + k] = PersonKalman(xy, cov, 0.0, accel_sigma_mps2=1.2)  # type: ignore[arg-type]
    t = 0.0
    for step in range(40):
        t += float(rng.choice([0.1, 0.1, 0.2, 0.05]))
        bank.predict_to(t)
        for f in ref.values():
            f.predict_to(t)
        seen = [tid for tid in ref if rng.random() < 0.7]
        z = rng.normal(0, 0.3, (len(seen), 2)) + bank.xy_m(seen) if seen else np.zeros((0, 2))
        if step == 20 and seen:
            z[0] += 3.0  # a jump: the speed is clipped
        r = np.array([np.diag(rng.uniform(0.01, 0.05, 2)) for _ in seen]).reshape(-1, 2, 2)
        bank.update(seen, z, r)
        for j, tid in enumerate(seen):
            ref[tid].update((float(z[j, 0]), float(z[j, 1])), r[j])
        if step % 10 == 9:
            unseen = [tid for tid in ref if tid not in seen]
            if unseen:
                bank.damp_velocity(unseen, 0.8)
                for tid in unseen:
                    ref[tid].damp_velocity(0.8)
    ids = list(ref)
    assert bank.xy_m(ids) == pytest.approx(np.array([ref[i].xy_m for i in ids]), abs=1e-9)
    assert bank.velocity_mps(ids) == pytest.approx(
        np.array([ref[i].velocity_mps for i in ids]), abs=1e-9
    )
    got = bank.position_cov_m2(ids)
    want = np.array([ref[i].position_cov_m2 for i in ids])
    assert got == pytest.approx(want, rel=1e-7, abs=1e-12)
    assert np.all(np.hypot(*bank.velocity_mps(ids).T) <= MAX_SPEED_MPS + 1e-12)


def test_rows_are_reused_and_states_copied() -> None:
    bank = KalmanBank()
    cov = np.eye(2) * 0.01
    for k in range(12):  # grows past the first block of rows
        bank.add(k, (float(k), 0.0), cov, 0.0)
    bank.remove(3)
    assert 3 not in bank and 4 in bank
    bank.add(99, (5.0, 5.0), cov, 1.0)  # takes the freed row
    assert bank.x.shape[0] == 16
    bank.copy(99, 0)
    assert bank.xy_m([0]).tolist() == [[5.0, 5.0]]
    bank.predict_to(2.0)
    assert bank.t_s[[bank.rows([0, 99])]].tolist() == [[2.0, 2.0]]


def test_tracker_gives_the_same_answers_with_either_filter() -> None:
    from world_model import PeopleModel, PersonObservation, Pose2D
    from world_model.people_tracker import PeopleTracker
    from world_model.person_kalman import PersonKalmanBank

    rng = np.random.default_rng(5)
    fast = PeopleTracker(PeopleModel())
    ref = PeopleTracker(PeopleModel(), kalman=PersonKalmanBank())
    for k in range(60):
        obs = [
            PersonObservation(
                pose=Pose2D(1.0 + 0.04 * k * (p - 1) + rng.normal(0, 0.05), 1.0 * p),
                upper_lab=(50.0, 20.0 * p, 0.0),
            )
            for p in range(3)
            if rng.random() > 0.1
        ]
        t = 0.1 * k
        assert fast.step(obs, t) == ref.step(obs, t)
    for a, b in zip(fast.model.all(), ref.model.all(), strict=True):
        assert a.id == b.id
        assert (a.pose.x_m, a.pose.y_m) == pytest.approx((b.pose.x_m, b.pose.y_m), abs=1e-9)
