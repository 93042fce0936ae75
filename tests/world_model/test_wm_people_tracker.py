"""Known-answer tests of the people tracker (association, gating, birth, forgetting, re-id)."""

from __future__ import annotations

import numpy as np
import pytest

from world_model import PeopleModel, PersonObservation, Pose2D
from world_model.appearance import RunningLab, colour_distance, delta_e76, face_share
from world_model.people_tracker import PeopleTracker, TrackerConfig

RED = (45.0, 60.0, 40.0)
BLUE = (35.0, 20.0, -60.0)
GREY = (55.0, 0.0, 0.0)


def obs(x: float, y: float, upper=None, lower=None, face=None) -> PersonObservation:  # type: ignore[no-untyped-def]
    return PersonObservation(
        pose=Pose2D(x, y), upper_lab=upper, lower_lab=lower, face_embedding=face, source="test"
    )


def test_delta_e_and_running_average() -> None:
    assert delta_e76((50, 0, 0), (50, 3, 4)) == pytest.approx(5.0)
    avg = RunningLab(window=4)
    for lab in [(10, 0, 0), (20, 0, 0), (30, 0, 0)]:
        avg.add(lab)
    assert avg.mean == pytest.approx((20.0, 0.0, 0.0))
    up, low = RunningLab(), RunningLab()
    up.add((50, 0, 0))
    assert colour_distance((50, 0, 10), (0, 0, 0), up, low) == pytest.approx(10.0)  # lower unseen
    assert colour_distance(None, (0, 0, 0), up, low) is None


def test_face_share_is_the_share_of_matching_faces_and_optional() -> None:
    gallery = [np.zeros(4), np.full(4, 0.1), np.ones(4)]
    assert face_share(np.zeros(4), gallery) == pytest.approx(2 / 3)
    assert face_share(None, gallery) is None
    assert face_share(np.zeros(4), []) is None


def test_crossing_people_in_different_clothes_keep_their_ids() -> None:
    rng = np.random.default_rng(3)
    tracker = PeopleTracker(PeopleModel())
    ids_a, ids_b = set(), set()
    for k in range(60):  # 6 s at 10 Hz, 1 m/s towards each other, crossing at t = 3 s
        t = 0.1 * k
        xa, xb = -3.0 + t, 3.0 - t
        na, nb = rng.normal(0, 0.1, 2), rng.normal(0, 0.1, 2)
        got = tracker.step(
            [
                obs(xb + nb[0], 0.1 + nb[1], upper=BLUE, lower=GREY),
                obs(xa + na[0], -0.1 + na[1], upper=RED, lower=GREY),
            ],
            t,
        )
        ids_b.add(got[0])
        ids_a.add(got[1])
    assert len(ids_a) == 1 and len(ids_b) == 1 and ids_a != ids_b
    assert len(tracker.model) == 2


def test_a_person_who_left_for_30_s_gets_the_old_track_and_name_back() -> None:
    rng = np.random.default_rng(5)
    model = PeopleModel()
    tracker = PeopleTracker(model)
    face_anna = rng.normal(0, 0.1, 128)
    face_bob = rng.normal(0, 0.1, 128)
    (anna,) = tracker.step([obs(1.0, 0.0, RED, GREY, face_anna + rng.normal(0, 0.02, 128))], 0.0)
    assert anna is not None
    model.identify(anna, name="Anna", t_s=0.0)
    for k in range(1, 20):
        tracker.step([obs(1.0, 0.0, RED, GREY, face_anna + rng.normal(0, 0.02, 128))], 0.1 * k)
    # Anna leaves; Bob (blue shirt) is seen elsewhere meanwhile
    for k in range(300):
        tracker.step([obs(-2.0, 1.0, BLUE, GREY, face_bob + rng.normal(0, 0.02, 128))], 2 + 0.1 * k)
    # Anna comes back through another door, 30 s later, first without a face in view
    back = tracker.step([obs(4.0, 3.0, upper=(47.0, 57.0, 42.0)), obs(-2.0, 1.0, BLUE, GREY)], 32.0)
    assert back[0] == anna and back[1] != anna
    assert model.get(anna).name == "Anna"
    assert model.get(anna).first_seen_s == 0.0
    assert model.get(anna).pose.distance_to(Pose2D(4.0, 3.0)) < 0.3


def test_gating_rejects_far_observations() -> None:
    model = PeopleModel()
    tracker = PeopleTracker(model)
    for k in range(3):
        (a,) = tracker.step([obs(0.0, 0.0, RED)], 0.1 * k)
    (b,) = tracker.step([obs(5.0, 0.0, RED)], 0.3)  # same clothes, but 5 m away in 0.1 s
    assert b != a
    (c,) = tracker.step([obs(0.1, 0.0, RED)], 0.4)
    assert c == a
    assert b not in model  # seen once, then missed: a spurious detection does not linger


def test_unnamed_tracks_are_forgotten_after_their_ttl_which_grows_with_hits() -> None:
    cfg = TrackerConfig(base_ttl_s=8.0)
    model = PeopleModel()
    tracker = PeopleTracker(model, cfg)
    (once,) = tracker.step([obs(0.0, 0.0)], 0.0)
    assert model.get(once).ttl_s == pytest.approx(8.0)
    for k in range(20):
        (often,) = tracker.step([obs(3.0, 0.0)], 0.1 * k)
    assert model.get(often).ttl_s == pytest.approx(8.0 * (1 + np.log(20)))
    tracker.step([], 8.05)
    assert once not in model and often in model
    tracker.step([], 1.9 + model.get(often).ttl_s + 0.01)
    assert often not in model


def test_faces_tell_apart_two_people_in_the_same_clothes() -> None:
    rng = np.random.default_rng(1)
    fa, fb = rng.normal(0, 0.1, 128), rng.normal(0, 0.1, 128)
    model = PeopleModel()
    tracker = PeopleTracker(model)
    a, b = tracker.step([obs(0, 0, RED, GREY, fa), obs(5, 0, RED, GREY, fb)], 0.0)
    for k in range(1, 10):
        tracker.step([obs(0, 0, RED, GREY, fa), obs(5, 0, RED, GREY, fb)], 0.1 * k)
    got = tracker.step([obs(9, 9, RED, GREY, fb + 0.01), obs(-9, 9, RED, GREY, fa + 0.01)], 20.0)
    assert got == [b, a]


def test_pose_only_baseline_does_not_reidentify() -> None:
    tracker = PeopleTracker(PeopleModel(), TrackerConfig(appearance=False))
    (a,) = tracker.step([obs(0, 0, RED)], 0.0)
    (b,) = tracker.step([obs(4, 4, RED)], 10.0)
    assert b != a


def test_observation_rejects_bad_lab() -> None:
    with pytest.raises(ValueError, match="upper_lab"):
        PersonObservation(pose=Pose2D(0, 0), upper_lab=(1.0, float("nan"), 0.0))


def test_a_track_born_on_a_poor_first_view_is_folded_back_into_the_lost_one() -> None:
    model = PeopleModel()
    tracker = PeopleTracker(model)
    for k in range(20):
        (anna,) = tracker.step([obs(1.0, 0.0, RED, GREY)], 0.1 * k)
    assert anna is not None
    model.identify(anna, name="Anna", t_s=2.0)
    first_view = obs(4.0, 3.0, (45.0, 60.0, 56.0), (55.0, 0.0, 16.0))  # both ΔE 16: too far
    (young,) = tracker.step([first_view], 30.0)
    assert young != anna
    ids = [tracker.step([obs(4.0, 3.0, RED, GREY)], 30.0 + 0.1 * k)[0] for k in range(1, 6)]
    assert ids[-1] == anna and young not in model
    assert model.get(anna).name == "Anna" and model.get(anna).first_seen_s == 0.0


def test_cost_terms_are_what_costs_weighs() -> None:
    """The terms apart (for fitting the weights) recombine into :meth:`costs`: the weighted
    mean over the terms present, the gate where the pose is too far."""
    cfg = TrackerConfig()
    tracker = PeopleTracker(PeopleModel(), cfg)
    face = np.full(8, 0.1)
    for k in range(5):  # two tracks: one with colours and a face, one with colours only
        tracker.step([obs(0.0, 0.0, RED, GREY, face), obs(1.5, 0.0, BLUE)], 0.1 * k)
    tids = [t.id for t in tracker.model.all()]
    probes = [obs(0.1, 0.0, RED, GREY, face + 0.01), obs(1.4, 0.1, upper=RED), obs(9.0, 9.0)]
    tracker.predict_to(0.5)
    pose, colour, face_c, gated = tracker.cost_terms(probes, tids)
    assert gated[2].all() and not gated[:2].all()
    assert np.isnan(colour[2]).all() and np.isnan(face_c[1:]).all()  # no colour / face seen
    w = np.array([cfg.pose_weight, cfg.colour_weight, cfg.face_weight])
    terms = np.stack([pose, colour, face_c])
    have = ~np.isnan(terms)
    want = (np.where(have, terms, 0.0) * w[:, None, None]).sum(0) / (have * w[:, None, None]).sum(0)
    got = tracker.costs(probes, tids)
    assert np.allclose(got[~gated], want[~gated]) and (got[gated] >= 1e6).all()
    assert tracker.config is cfg  # the weights it swapped in are put back
