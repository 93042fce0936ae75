"""Scanner profiles: geometry and driver encoding of the two real scanners, overrides."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError
from sim_laser_helpers import NO_PEOPLE, laser_for, room

from sim_adapters.sim.scenario.laser_profiles import ARTEFACTS
from sim_adapters.sim.scenario.schema import LaserSpec
from sim_adapters.sim.sensors.laser_noise import FaultDraws, LaserNoise, Straddles, apply_faults

INC = 2.0 * math.pi / 1024


def test_default_is_the_labelled_scanner() -> None:
    assert LaserSpec().profile == "hokuyo_768"
    las, _ = laser_for(room(12.0, 8.0, laser={"profile": "hokuyo_768"}))
    s = las.scan((1.0, 4.0, 0.0), NO_PEOPLE, 0.1)
    assert s.ranges_m.shape == (768,)
    assert s.angle_increment_rad == pytest.approx(INC)
    assert s.angle_min_rad == pytest.approx(-2.356194, abs=1e-6)
    assert s.angle_max_rad == pytest.approx(2.350059, abs=1e-6)
    assert (s.range_min_m, s.range_max_m, s.scan_time_s) == pytest.approx((0.03, 11.0, 1 / 7.5))
    r = s.ranges_m
    assert np.all(np.isfinite(r)), "an old driver: 0 and error codes, never inf"
    codes = r[(r > 0) & (r < 0.03)]
    assert codes.shape[0] > 0 and set(np.round(codes * 1000).astype(int)) <= {6, 7, 8, 9, 12, 15}
    # The robot's body hides both ends of the fan: those beams read 0.
    assert np.all(r[:2] == 0.0) and np.all(r[-30:] == 0.0)
    valid = s.valid_mask()
    same = (r[1:] == r[:-1]) & valid[1:] & valid[:-1]
    assert same.sum() / (valid[1:] & valid[:-1]).sum() > 0.15, "repeated neighbours"


def test_demo_scanner_profile_and_overrides() -> None:
    las, _ = laser_for(room(12.0, 8.0, laser={"profile": "hokuyo_512", "rate_hz": 5.0}))
    s = las.scan((1.0, 4.0, 0.0), NO_PEOPLE, 0.1)
    assert s.ranges_m.shape == (512,)
    assert s.angle_min_rad == pytest.approx(-math.pi / 2, abs=1e-6)
    assert s.range_max_m == pytest.approx(5.6) and s.scan_time_s == pytest.approx(0.2)
    r = s.ranges_m
    assert np.isposinf(r).any() and not (r == 0.0).any(), "REP 117: beyond 5.6 m is +inf"


def test_unknown_profile_is_refused() -> None:
    with pytest.raises(ValidationError, match="profile"):
        LaserSpec.model_validate({"profile": "sick_s300"})


def test_bad_readings_come_in_runs_as_codes_or_zeros() -> None:
    art = ARTEFACTS["hokuyo_768"]
    n = 20000
    draws = FaultDraws.draw(np.random.default_rng(3), n)
    ideal = np.full(n, 3.0)
    out = apply_faults(LaserNoise(range_sigma_m=0.003, dropout_prob=0.0), ideal,
                       Straddles.none(), draws, 0.03, 11.0, art)  # fmt: skip
    bad = out < 0.03
    share = bad.mean()
    expected = art.surface_bad_prob * sum((k + 1) * p for k, p in enumerate(art.run_beams))
    assert share == pytest.approx(expected, rel=0.25)
    # Runs: a lone bad beam is the exception.
    edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(int), [0]])))
    lengths = edges[1::2] - edges[0::2]
    assert np.mean(lengths >= 2) > 0.8
    err = out[bad] > 0
    assert err.mean() == pytest.approx(art.error_share, abs=0.05)
    assert np.all(out[bad][~err] == 0.0)
