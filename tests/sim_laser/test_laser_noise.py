"""The laser's faults: range noise, dropouts, mixed pixels, quantisation, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError
from sim_laser_helpers import NO_PEOPLE, body, laser_for, room, scene

from sim_adapters.sim.scenario.schema import LaserSpec
from sim_adapters.sim.sensors.laser_noise import LaserNoise, mixed_range_m

ROBOT = (1.0, 4.0, 0.0)
SCANNER_X = 1.15
WALL_T = 0.12


def wall_residuals(width_m: float, scans: int, **spec: float) -> tuple[np.ndarray, np.ndarray]:
    """Measured minus true range of the beams within 20 deg of the wall ahead, and the truth."""
    las, _ = laser_for(room(width_m, 8.0), seed=3, **spec)
    face_m = width_m - WALL_T / 2 - SCANNER_X
    res, truth = [], []
    for k in range(scans):
        scan = las.scan(ROBOT, NO_PEOPLE, 0.1 * (k + 1))
        a = scan.angles_rad()
        ahead = np.abs(a) < math.radians(20)
        true = face_m / np.cos(a[ahead])
        r = scan.ranges_m[ahead].astype(np.float64)
        ok = np.isfinite(r)
        res.append(r[ok] - true[ok])
        truth.append(true[ok])
    return np.concatenate(res), np.concatenate(truth)


@pytest.mark.parametrize("width_m", [6.0, 11.0])
def test_wall_within_noise_and_std_matches_sigma(width_m: float) -> None:
    """Defaults: sigma = 1 cm + 0.5 % of range (a wall 4.8 m and 9.8 m away)."""
    res, truth = wall_residuals(width_m, scans=50)
    assert res.shape[0] > 5000
    assert abs(res.mean()) < 0.003  # unbiased (the bound is 1 cm)
    sigma = 0.01 + 0.005 * truth
    assert np.std(res / sigma) == pytest.approx(1.0, abs=0.05)
    # Reported in millimetre steps, like a real driver.
    assert np.allclose(np.round(res + truth, 3), res + truth, atol=2e-6)


def test_noise_sigma_is_configurable() -> None:
    res, truth = wall_residuals(6.0, scans=30, range_sigma_m=0.004, range_sigma_fraction=0.0,
                                range_resolution_m=0.0)  # fmt: skip
    assert np.std(res) == pytest.approx(0.004, rel=0.05)


def test_dropout_rate_matches_the_probability() -> None:
    las, _ = laser_for(room(), seed=5, dropout_prob=0.1)
    inf = [np.isposinf(las.scan(ROBOT, NO_PEOPLE, 0.1 * k).ranges_m) for k in range(1, 101)]
    frac = float(np.mean(inf))  # every beam hits a wall in the closed room
    assert frac == pytest.approx(0.1, abs=0.006)
    quiet, _ = laser_for(room(), seed=5, dropout_prob=0.0)
    assert np.all(np.isfinite(quiet.scan(ROBOT, NO_PEOPLE, 0.1).ranges_m))


# --------------------------------------------------------------------------- mixed pixels

CLEAN = {"range_sigma_m": 0.0, "range_sigma_fraction": 0.0, "dropout_prob": 0.0,
         "range_resolution_m": 0.0}  # fmt: skip
BOX_FRONT_X = SCANNER_X + 2.0
BOX = {"name": "box", "kind": "cabinet", "room": "room", "height_m": 1.0,
       "footprint": {"centre": [BOX_FRONT_X + 0.2, 4.0], "size": [0.4, 1.0]}}  # fmt: skip


def straddling_beams(angles: np.ndarray, divergence_rad: float, exit_m: float) -> np.ndarray:
    """Beams whose footprint covers one of the box's two silhouette edges (its front corners,
    2 m ahead and 0.5 m to either side), from the footprint's definition."""
    fg_m = math.hypot(2.0, 0.5)
    half = math.atan((exit_m / 2 + fg_m * math.tan(divergence_rad / 2)) / fg_m)
    edges = np.array([math.atan2(0.5, 2.0), -math.atan2(0.5, 2.0)])
    return np.flatnonzero(np.min(np.abs(angles[:, None] - edges[None, :]), axis=1) < half)


def test_mixed_pixels_only_at_edges_at_the_configured_rate() -> None:
    sc = room(furniture=[BOX])
    ideal_laser, _ = laser_for(sc, mixed_pixel_prob=0.0, **CLEAN)
    ideal = ideal_laser.scan(ROBOT, NO_PEOPLE, 0.1).ranges_m
    las, _ = laser_for(sc, seed=11, mixed_pixel_prob=0.3, **CLEAN)
    spec = las.spec
    s = straddling_beams(
        ideal_laser.scan(ROBOT, NO_PEOPLE, 0.1).angles_rad(),
        math.radians(spec.beam_divergence_deg),
        spec.beam_exit_diameter_m,
    )
    assert 4 <= s.shape[0] <= 8  # 2-3 beams at each edge with the default footprint
    mixed_count = 0
    scans = 300
    for k in range(scans):
        r = las.scan(ROBOT, NO_PEOPLE, 0.1 * k).ranges_m
        mixed = np.flatnonzero(np.abs(r - ideal) > 1e-5)
        assert set(mixed.tolist()) <= set(s.tolist())
        # In between the box face (~2.0-2.07 m) and the wall behind (~4.8-5.0 m).
        assert np.all((r[mixed] > 2.0) & (r[mixed] < 4.79))
        assert np.all((r[mixed] > 2.07) | (r[mixed] < 4.7))
        mixed_count += mixed.shape[0]
    rate = mixed_count / (s.shape[0] * scans)
    assert rate == pytest.approx(0.3, abs=0.04)


def test_wider_beams_straddle_more() -> None:
    sc = room(furniture=[BOX])
    narrow, _ = laser_for(sc, mixed_pixel_prob=1.0, beam_divergence_deg=0.3, **CLEAN)
    wide, _ = laser_for(sc, mixed_pixel_prob=1.0, beam_divergence_deg=2.0, **CLEAN)
    ideal, _ = laser_for(sc, mixed_pixel_prob=0.0, **CLEAN)
    r0 = ideal.scan(ROBOT, NO_PEOPLE, 0.1).ranges_m
    n_narrow = np.sum(np.abs(narrow.scan(ROBOT, NO_PEOPLE, 0.1).ranges_m - r0) > 1e-5)
    n_wide = np.sum(np.abs(wide.scan(ROBOT, NO_PEOPLE, 0.1).ranges_m - r0) > 1e-5)
    angles = ideal.scan(ROBOT, NO_PEOPLE, 0.1).angles_rad()
    assert n_narrow == straddling_beams(angles, math.radians(0.3), 0.008).shape[0]
    assert n_wide == straddling_beams(angles, math.radians(2.0), 0.008).shape[0]
    assert n_wide > n_narrow


def test_mixed_range_is_power_weighted_between_the_two() -> None:
    fg, bg = np.array([2.0, 2.0, 2.0]), np.array([5.0, 5.0, 5.0])
    r = mixed_range_m(fg, bg, np.array([1.0, 0.5, 0.0]))
    assert r[0] == pytest.approx(2.0) and r[2] == pytest.approx(5.0)
    # Half the footprint each: the nearer part returns (5/2)^2 times more power.
    assert r[1] == pytest.approx((2.0 / 4 + 5.0 / 25) / (1 / 4 + 1 / 25))


# --------------------------------------------------------------------------- determinism


def scans_of(seed: int, n: int = 5) -> list[np.ndarray]:
    las, _ = laser_for(room(8.0, 8.0, furniture=[BOX]), seed=seed)
    out = []
    for k in range(n):
        walker = body(4.0, 2.0 + 0.1 * k, math.pi / 2, gait_phase_rad=0.9 * k, stride_m=0.3)
        out.append(las.scan((1.0, 4.0, 0.05 * k), scene(walker), 0.1 * (k + 1)).ranges_m)
    return out


def test_same_seed_same_scans_other_seed_other_noise() -> None:
    a, b, c = scans_of(7), scans_of(7), scans_of(8)
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x, y)
    differ = [np.sum(np.isfinite(x) & np.isfinite(z) & (x != z)) for x, z in zip(a, c, strict=True)]
    assert min(differ) > 600  # noise differs on nearly every beam ...
    both = np.isfinite(a[0]) & np.isfinite(c[0])
    assert np.median(np.abs(a[0][both] - c[0][both])) < 0.06  # ... the geometry does not


# --------------------------------------------------------------------------- configuration


def test_noise_parameters_validated() -> None:
    with pytest.raises(ValidationError, match="range_min_m"):
        LaserSpec(range_min_m=2.0, range_max_m=1.0)
    with pytest.raises(ValidationError, match="dropout_prob"):
        LaserSpec(dropout_prob=1.5)
    with pytest.raises(ValueError, match="mixed_pixel_prob"):
        LaserNoise(mixed_pixel_prob=-0.1)
    with pytest.raises(ValueError, match="range_sigma_m"):
        LaserNoise(range_sigma_m=math.nan)


def test_noise_model_from_spec() -> None:
    noise = LaserNoise.from_spec(
        LaserSpec(profile="generic_772", range_sigma_m=0.02, beam_divergence_deg=1.0)
    )
    assert noise.sigma_m(np.array([0.0, 10.0])) == pytest.approx([0.02, 0.07])
    # Footprint: exit diameter plus the divergence cone, seen from the scanner.
    half = noise.footprint_half_angle_rad(np.array([1.0, 100.0]))
    assert half[1] == pytest.approx(math.radians(0.5), rel=0.01)
    assert half[0] == pytest.approx(math.atan(0.004 + math.tan(math.radians(0.5))))
