"""Scanner profiles: the two real 2D laser scanners of ``shared/data/leg_tracker``.

``robot.laser.profile`` in a scenario picks one; it sets every ``robot.laser`` field the
scenario does not give (:data:`PROFILE_FIELDS`) and the artefacts a driver of that scanner
shows (:data:`ARTEFACTS`, not overridable). Figures measured on the recordings with the
shared estimator (:mod:`sim_adapters.sim.realism`); see ``docs/simulator.md``.

- ``hokuyo_768`` (default): the labelled scanner. 768 beams of 2 pi / 1024 rad from
  -3 pi / 4 (angle_min -2.356 rad, angle_max 2.350 rad), 7.5 Hz, 0.03-11 m, millimetre ranges;
  no return is reported as ``0``, errors as codes of 6-15 mm (below ``range_min``); bad
  readings come in runs of 2-3 beams; about a quarter of neighbouring ranges are identical;
  the robot's body hides beams near both ends of the fan. Wall noise 3-4 mm at 1-5 m.
- ``generic_772``: no real scanner; the simulator's former default (270 deg at 0.35 deg,
  10 Hz, 0.05-11 m, pessimistic 1 cm + 0.5 % noise, REP 117, no driver artefacts), kept for
  tests of the ideal geometry.
- ``hokuyo_512``: the demo bag's scanner. 512 beams of 2 pi / 1024 rad from -pi / 2,
  10 Hz, 0.02-5.6 m, REP 117 encoding (``+inf`` no return, ``nan`` errors).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

DEFAULT_PROFILE = "hokuyo_768"
FAR_NOISE_FROM_M = 5.0
_STEP_DEG = 360.0 / 1024.0


@dataclass(frozen=True, slots=True)
class ScannerArtefacts:
    """How one scanner's driver reports what it could not measure, and its quirks.

    ``no_return_m``: the value of a beam with no echo (``0.0`` or ``inf``); ``error_codes_m``:
    the values an error reading takes (drawn uniformly; ``nan`` for a REP 117 driver);
    ``error_share``: the share of bad-reading runs that are errors rather than no returns.
    ``run_beams``: probabilities of a bad-reading run being 1, 2, ... beams long (a bad
    reading spreads to its neighbours). ``surface_bad_prob``: per beam on a surface, the
    probability of starting a bad run; ``edge_bad_prob``: the same for a beam whose
    footprint straddles a depth edge (the rest of those may mix). ``grazing_cos``: beams
    meeting a person's surface at an incidence cosine below this return nothing.
    ``duplicate_prob``: a beam reports its predecessor's range exactly. ``self_mask_deg``:
    sectors ``(from, to)`` of the fan [deg, sensor frame] hidden by the robot's own body
    (they read ``no_return_m``). ``angle_offset_beams``: the first beam's offset from the
    centred fan [beams]; ``far_sigma_per_m``: extra range noise far away.
    """

    no_return_m: float = math.inf
    error_codes_m: tuple[float, ...] = (math.nan,)
    error_share: float = 0.0
    run_beams: tuple[float, ...] = (1.0,)
    surface_bad_prob: float = 0.0
    edge_bad_prob: float = 0.0
    grazing_cos: float = 0.0
    duplicate_prob: float = 0.0
    self_mask_deg: tuple[tuple[float, float], ...] = ()
    angle_offset_beams: float = 0.0
    capture_fraction: float = 1.0
    """A footprint with at least this share on a nearer object reports that object's range."""
    far_sigma_per_m: float = 0.0
    """Range noise grows by this much per metre beyond :data:`FAR_NOISE_FROM_M` [m per m]."""


PROFILE_FIELDS: dict[str, dict[str, Any]] = {
    "hokuyo_768": {
        "fov_deg": 767 * _STEP_DEG,
        "resolution_deg": _STEP_DEG,
        "rate_hz": 7.5,
        "range_min_m": 0.03,
        "range_max_m": 11.0,
        "range_sigma_m": 0.003,
        "range_sigma_fraction": 0.0003,
        "dropout_prob": 0.0,
        "mixed_pixel_prob": 0.03,
        "beam_divergence_deg": 0.6,
        "beam_exit_diameter_m": 0.008,
        "range_resolution_m": 0.001,
    },
    "generic_772": {
        "fov_deg": 270.0,
        "resolution_deg": 0.35,
        "rate_hz": 10.0,
        "range_min_m": 0.05,
        "range_max_m": 11.0,
        "range_sigma_m": 0.01,
        "range_sigma_fraction": 0.005,
        "dropout_prob": 0.002,
        "mixed_pixel_prob": 0.03,
        "beam_divergence_deg": 0.6,
        "beam_exit_diameter_m": 0.008,
        "range_resolution_m": 0.001,
    },
    "hokuyo_512": {
        "fov_deg": 511 * _STEP_DEG,
        "resolution_deg": _STEP_DEG,
        "rate_hz": 10.0,
        "range_min_m": 0.02,
        "range_max_m": 5.6,
        "range_sigma_m": 0.0045,
        "range_sigma_fraction": 0.0003,
        "dropout_prob": 0.0,
        "mixed_pixel_prob": 0.08,
        "beam_divergence_deg": 0.6,
        "beam_exit_diameter_m": 0.008,
        "range_resolution_m": 0.001,
    },
}
"""``robot.laser`` fields each profile sets (a scenario's own values win)."""

ARTEFACTS: dict[str, ScannerArtefacts] = {
    "hokuyo_768": ScannerArtefacts(
        no_return_m=0.0,
        error_codes_m=(0.006, 0.007, 0.008, 0.009, 0.012, 0.015),
        error_share=0.85,
        run_beams=(0.06, 0.42, 0.32, 0.12, 0.08),
        surface_bad_prob=0.012,
        edge_bad_prob=0.9,
        grazing_cos=0.2,
        duplicate_prob=0.24,
        far_sigma_per_m=0.0015,
        capture_fraction=0.15,
        # The labelled scanner on its robot: the body hides both ends of the fan.
        self_mask_deg=((-135.0, -134.3), (109.7, 115.7), (122.0, 135.0)),
        angle_offset_beams=-0.5,
    ),
    "generic_772": ScannerArtefacts(),
    "hokuyo_512": ScannerArtefacts(
        no_return_m=math.inf,
        error_codes_m=(math.nan,),
        error_share=0.9,
        run_beams=(0.2, 0.5, 0.3),
        surface_bad_prob=0.003,
        edge_bad_prob=0.6,
        grazing_cos=0.2,
        duplicate_prob=0.29,
        angle_offset_beams=-0.5,
    ),
}

PROFILES = tuple(PROFILE_FIELDS)


def with_profile(data: Any) -> Any:
    """A ``robot.laser`` mapping with its profile's fields filled in where not given
    (anything else is passed through for the schema to reject)."""
    if not isinstance(data, dict):
        return data
    name = data.get("profile", DEFAULT_PROFILE)
    fields = PROFILE_FIELDS.get(name) if isinstance(name, str) else None
    if fields is None:
        return data  # the schema names the valid profiles
    return {**fields, **data}
