"""Covariance intersection and hypothesis fusion, and the walking-aid classifier tree trained
tiny on a few simulated walking-aid scans."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from skills.perception.laser.laser_hypotheses import (
    baseline_covariances,
    covariance_intersection,
    fuse,
)  # fmt: skip


def test_covariance_intersection_is_between_and_never_overconfident() -> None:
    a, b = np.array([1.0, 0.0]), np.array([1.2, 0.1])
    pa = np.diag([0.01, 0.09])
    pb = np.diag([0.09, 0.01])
    m, p = covariance_intersection(a, pa, b, pb)
    assert a[0] <= m[0] <= b[0] and a[1] <= m[1] <= b[1]
    assert np.trace(p) < min(np.trace(pa), np.trace(pb))
    # the same estimate twice: CI does not shrink it (it may be fully correlated with itself)
    m2, p2 = covariance_intersection(a, pa, a, pa)
    np.testing.assert_allclose(m2, a)
    np.testing.assert_allclose(p2, pa)


def test_baseline_covariance_is_long_across_the_line_of_sight() -> None:
    c = baseline_covariances(np.array([[3.0, 0.0]]))[0]
    assert c[1, 1] > c[0, 0] and abs(c[0, 1]) < 1e-12


def test_fuse_merges_overlapping_hypotheses_by_majority() -> None:
    xy = np.array([[2.0, 0.0], [2.0, 0.1], [2.0, -0.1], [5.0, 3.0]])
    cov = baseline_covariances(xy)
    h = fuse(xy, cov, np.array([1, 0, 1, 2]), np.array([0.5, 0.9, 0.2, 0.4]), 3)
    assert h.xy_m.shape == (2, 2)
    near = int(np.argmin(np.hypot(*(h.xy_m - [2.0, 0.0]).T)))
    assert h.label[near] == 1 and h.members[near] == 3 and h.score[near] == pytest.approx(0.9)
    assert h.label[1 - near] == 2
    assert fuse(np.zeros((0, 2)), np.zeros((0, 2, 2)), np.zeros(0), np.zeros(0), 3).xy_m.shape == (
        0,
        2,
    )


def test_tiny_walking_aid_tree_trains_saves_and_detects(tmp_path: Path) -> None:
    from sim_adapters.sim.realism.aid_eval import aid_samples, walking_aid_figure
    from sim_adapters.sim.realism.aid_set import CLASSES, aid_set
    from skills.perception.laser.laser_aids import AidTree, detect_people, fit_aid_tree

    sim = aid_set(12, 3, seed=5)
    assert {s.label for s in sim} <= set(CLASSES[:3]) and len(sim) == 36
    r = np.array([np.hypot(*s.centre_m) for s in sim])
    assert np.all((r > 0.3) & (r < 8.6))
    x, y = aid_samples(sim, [])
    assert x.shape == (y.shape[0], 45) and set(np.unique(y)) >= {0, 3}
    tree = fit_aid_tree(x, y, n_estimators=5, max_depth=2, seed=0)
    tree.save(tmp_path, {"command": "test"})
    back = AidTree.load(tmp_path)
    lab, sc = back.classify(x)
    assert np.array_equal(lab, tree.classify(x)[0]) and sc.shape == lab.shape
    # on its own training scans the tiny tree finds the person (within 0.5 m of the true
    # centre) in most of them (22 of 36 when written), and nothing in an empty scan
    found = 0
    for one in sim:
        s = one.scan
        h = detect_people(s.ranges_m, s.angles_rad(), s.range_min_m, s.range_max_m, back)
        assert h.xy_m.ndim == 2 and h.xy_m.shape[1] == 2
        found += bool(np.any(np.hypot(*(h.xy_m - np.asarray(one.centre_m)).T) < 0.5))
    assert found >= 18, found
    s = sim[0].scan
    empty = np.full_like(s.ranges_m, np.inf)
    assert len(detect_people(empty, s.angles_rad(), s.range_min_m, s.range_max_m, back).xy_m) == 0
    fig = walking_aid_figure(back, sim)
    assert 0.0 <= fig["value"] <= 1.0 and fig["test_scans"] == 36
    rows = fig["confusion_rows_true_cols_predicted"]
    assert sum(sum(v.values()) for k, v in rows.items() if k != "no person") == 36
    bins = fig["per_range_m"]
    assert list(bins) == ["0.5-2", "2-4", "4-8"]
    assert sum(b["test_scans"] for b in bins.values()) == 36


def test_walking_aid_footprints_hold_every_cut_part() -> None:
    """The boxes that keep simulated people clear of the robot hold their legs and aids."""
    from sim_adapters.sim.body import (
        ArmPose,
        Body,
        BodyState,
        Posture,
        aid_sections,
        leg_sections,
    )  # fmt: skip
    from sim_adapters.sim.gait import Gait, advance
    from sim_adapters.sim.realism.aid_set import AIDS, FOOTPRINT_M
    from sim_adapters.sim.realism.sim_set import _person

    rng = np.random.default_rng(3)
    for aid in AIDS:
        rear, front, half = FOOTPRINT_M[aid]
        for _ in range(40):
            p = _person(rng)
            p = type(p)(**{**{f: getattr(p, f) for f in p.__dataclass_fields__}, "aid": aid})
            g = Gait(phase_rad=float(rng.uniform(0, 2 * np.pi)))
            steps = int(rng.integers(1, 60))
            for i in range(steps):  # walking along +x
                advance(g, 0.03 * i, 0.0, 0.0, 0.033, p.height_m, aid)
            x0 = 0.03 * (steps - 1)
            st = BodyState(x0, 0.0, 0.0, Posture.STANDING, ArmPose.DOWN, g.phase_rad,
                           g.stride_m, (0.0, 0.0), 0.0, g.dir_rad)  # fmt: skip
            body = Body("s", p, st)
            circles, segs = aid_sections(body, 0.3)
            legs = leg_sections(body, 0.3)
            c = np.concatenate([legs, circles])
            lo = np.concatenate([c[:, :2] - c[:, 2:3], segs[:, :2], segs[:, 2:]])
            hi = np.concatenate([c[:, :2] + c[:, 2:3], segs[:, :2], segs[:, 2:]])
            assert lo.shape[0] > 0
            assert lo[:, 0].min() - x0 >= rear and hi[:, 0].max() - x0 <= front, aid
            assert lo[:, 1].min() >= -half and hi[:, 1].max() <= half, aid


def test_simulated_walking_aid_users_keep_clear_of_the_robot() -> None:
    from sim_adapters.sim.realism.aid_set import CLEARANCE_M, ROBOT_RADIUS_M, aid_set
    from sim_adapters.sim.scenario.schema import LaserSpec
    from skills.perception.laser.laser_segments import valid_beams

    sim = aid_set(80, 2, seed=21)  # before the clearance, 2 of these scans saw into the robot
    assert {s.label for s in sim} == {"legs", "walker", "wheelchair"}
    for s in sim:
        sc = s.scan
        ok = valid_beams(sc.ranges_m, sc.range_min_m, sc.range_max_m)
        a = sc.angles_rad()[ok]
        xy = sc.ranges_m[ok, None] * np.column_stack([np.cos(a), np.sin(a)])
        robot = np.array([-LaserSpec().mount_x_m, 0.0])  # the robot centre, scanner frame
        gap = np.hypot(*(xy - robot).T).min() - ROBOT_RADIUS_M
        assert gap >= CLEARANCE_M - 0.03, (s.label, gap)  # range noise of a few cm
