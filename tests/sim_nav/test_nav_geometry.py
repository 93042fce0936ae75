"""Geometry primitives and ray casting of the simulator's navigation stack."""

import math

import numpy as np
import pytest

from sim_adapters.sim.nav.geometry import (
    circle_hits_segments,
    circle_polygon_distance,
    point_in_polygon,
    point_segment_distance,
    polygon_edges,
    ray_cast_circles,
    ray_cast_segments,
    signed_distance_to_polygon,
)

SQUARE = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])


def _reference_ray_cast(origin, angles, segs, max_range):
    """Independent per-beam, per-segment intersection (slow, obvious)."""
    out = np.full(len(angles), np.inf)
    for i, a in enumerate(angles):
        d = np.array([math.cos(a), math.sin(a)])
        for x1, y1, x2, y2 in segs:
            e = np.array([x2 - x1, y2 - y1])
            m = np.array([[d[0], -e[0]], [d[1], -e[1]]])
            if abs(np.linalg.det(m)) < 1e-12:
                continue
            u, t = np.linalg.solve(m, np.array([x1, y1]) - origin)
            if u >= 0 and 0 <= t <= 1 and u <= max_range:
                out[i] = min(out[i], u)
    return out


def test_polygon_edges_close_the_loop():
    edges = polygon_edges(SQUARE)
    assert edges.shape == (4, 4)
    np.testing.assert_allclose(edges[-1], [0.0, 2.0, 0.0, 0.0])


def test_point_segment_distance_known_values():
    segs = np.array([[0.0, 0.0, 2.0, 0.0], [5.0, 5.0, 5.0, 5.0]])  # second is degenerate
    pts = np.array([[1.0, 1.0], [3.0, 0.0], [-3.0, 4.0]])
    d = point_segment_distance(pts, segs)
    assert d.shape == (3, 2)
    np.testing.assert_allclose(d[:, 0], [1.0, 1.0, 5.0])
    np.testing.assert_allclose(d[0, 1], math.hypot(4.0, 4.0))


def test_circle_hits_segments():
    segs = np.array([[0.0, 0.0, 2.0, 0.0]])
    assert circle_hits_segments(np.array([1.0, 0.4]), 0.5, segs)
    assert not circle_hits_segments(np.array([1.0, 0.6]), 0.5, segs)
    assert not circle_hits_segments(np.array([1.0, 0.0]), 0.5, np.zeros((0, 4)))


def test_point_in_polygon_and_signed_distance():
    pts = np.array([[1.0, 1.0], [3.0, 1.0], [1.0, -0.5], [0.5, 1.9]])
    np.testing.assert_array_equal(point_in_polygon(pts, SQUARE), [True, False, False, True])
    np.testing.assert_allclose(signed_distance_to_polygon(pts, SQUARE), [-1.0, 1.0, 0.5, -0.1])


def test_point_in_concave_polygon():
    l_shape = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
    pts = np.array([[0.5, 1.5], [1.5, 1.5], [1.5, 0.5]])
    np.testing.assert_array_equal(point_in_polygon(pts, l_shape), [True, False, True])


def test_circle_polygon_distance():
    assert circle_polygon_distance(np.array([3.0, 1.0]), 0.25, SQUARE) == pytest.approx(0.75)
    assert circle_polygon_distance(np.array([1.0, 1.0]), 0.25, SQUARE) == pytest.approx(-1.25)


def test_bad_shapes_raise_clear_errors():
    with pytest.raises(ValueError, match=r"\(N, 4\)"):
        point_segment_distance(np.zeros((1, 2)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="K >= 3"):
        point_in_polygon(np.zeros((1, 2)), np.zeros((2, 2)))


def test_ray_hits_wall_at_exact_range_and_misses_beyond_range():
    wall = np.array([[2.0, -1.0, 2.0, 1.0]])
    angles = np.array([0.0, math.atan2(1.0, 2.0), math.pi, math.pi / 2])
    r = ray_cast_segments(np.array([0.0, 0.0]), angles, wall, max_range_m=10.0)
    assert r[0] == pytest.approx(2.0, abs=1e-12)
    assert r[1] == pytest.approx(math.sqrt(5.0), abs=1e-12)  # the wall's end point
    assert np.isinf(r[2]) and np.isinf(r[3])
    short = ray_cast_segments(np.array([0.0, 0.0]), angles, wall, max_range_m=1.5)
    assert np.all(np.isinf(short))


def test_ray_cast_returns_nearest_of_several_walls_and_handles_wraparound():
    segs = np.array([[3.0, -1.0, 3.0, 1.0], [1.5, -1.0, 1.5, 1.0], [-1.0, -2.0, 1.0, -2.0]])
    # Beams on both sides of the +-pi / 0 seam and straight down.
    angles = np.array([-1e-3, 1e-3, 2 * math.pi, -math.pi / 2, 3 * math.pi / 2])
    r = ray_cast_segments(np.array([0.0, 0.0]), angles, segs, max_range_m=20.0)
    np.testing.assert_allclose(r[:3], 1.5 / np.cos(angles[:3]), rtol=1e-12)
    np.testing.assert_allclose(r[3:], [2.0, 2.0], rtol=1e-12)


def test_ray_cast_matches_reference_on_random_scene():
    rng = np.random.default_rng(7)
    starts = rng.uniform(-5, 5, (40, 2))
    segs = np.hstack([starts, starts + rng.uniform(-2, 2, (40, 2))])
    angles = np.linspace(-math.pi, math.pi, 361)
    origin = np.array([0.3, -0.2])
    fast = ray_cast_segments(origin, angles, segs, max_range_m=6.0)
    slow = _reference_ray_cast(origin, angles, segs, 6.0)
    np.testing.assert_array_equal(np.isinf(fast), np.isinf(slow))
    finite = np.isfinite(slow)
    assert finite.sum() > 100
    np.testing.assert_allclose(fast[finite], slow[finite], rtol=1e-9, atol=1e-9)


def test_ray_cast_circles():
    centres = np.array([[3.0, 0.0], [0.0, 2.0], [1.0, 0.0]])
    radii = np.array([0.5, 0.5, 0.1])
    angles = np.array([0.0, math.pi / 2, math.pi, math.atan2(0.45, 3.0)])
    r = ray_cast_circles(np.array([0.0, 0.0]), angles, centres, radii)
    assert r[0] == pytest.approx(0.9)  # the nearer, smaller circle
    assert r[1] == pytest.approx(1.5)
    assert np.isinf(r[2])
    # Off-centre beam through the first circle (missing the small one): analytic entry.
    d = np.array([math.cos(angles[3]), math.sin(angles[3])])
    along = d @ centres[0]
    expected = along - math.sqrt(0.25 - (centres[0] @ centres[0] - along**2))
    assert r[3] == pytest.approx(expected)
    limited = ray_cast_circles(np.array([0.0, 0.0]), angles, centres, radii, max_range_m=1.0)
    assert limited[0] == pytest.approx(0.9) and np.isinf(limited[1])
    inside = ray_cast_circles(np.array([3.0, 0.1]), angles, centres, radii)
    np.testing.assert_array_equal(inside, np.zeros(4))
