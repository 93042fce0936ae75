"""The faults of a real 2D laser scanner, applied to ideal (noise-free) beam ranges.

In order: mixed pixels (a beam whose footprint straddles a depth edge may return a range
between the foreground and the background), Gaussian range noise whose standard deviation
grows with range, quantisation to the driver's range resolution, the range limits (REP 117:
``-inf`` closer than ``range_min``, ``+inf`` beyond ``range_max``) and random dropouts
(``+inf``, a real driver's "no return"). Every scan draws the same amount of randomness,
one normal and two uniform numbers per beam, so a beam's noise does not depend on what the
other beams see.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_adapters.sim.scenario.schema import LaserSpec


@dataclass(frozen=True, slots=True)
class LaserNoise:
    """Noise parameters (SI units); see :class:`LaserSpec` for their meaning."""

    range_sigma_m: float = 0.01
    range_sigma_fraction: float = 0.005
    dropout_prob: float = 0.002
    mixed_pixel_prob: float = 0.03
    beam_divergence_rad: float = math.radians(0.6)
    beam_exit_diameter_m: float = 0.008
    range_resolution_m: float = 0.001

    def __post_init__(self) -> None:
        for name in ("range_sigma_m", "range_sigma_fraction", "beam_divergence_rad",
                     "beam_exit_diameter_m", "range_resolution_m"):  # fmt: skip
            value = getattr(self, name)
            if not (value >= 0 and math.isfinite(value)):
                raise ValueError(f"LaserNoise.{name} must be finite and >= 0, got {value}")
        for name in ("dropout_prob", "mixed_pixel_prob"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"LaserNoise.{name} must be in [0, 1], got {value}")

    @staticmethod
    def from_spec(spec: LaserSpec) -> LaserNoise:
        return LaserNoise(
            range_sigma_m=spec.range_sigma_m,
            range_sigma_fraction=spec.range_sigma_fraction,
            dropout_prob=spec.dropout_prob,
            mixed_pixel_prob=spec.mixed_pixel_prob,
            beam_divergence_rad=math.radians(spec.beam_divergence_deg),
            beam_exit_diameter_m=spec.beam_exit_diameter_m,
            range_resolution_m=spec.range_resolution_m,
        )

    def sigma_m(self, range_m: np.ndarray) -> np.ndarray:
        """Standard deviation of the range noise at these ranges [m]."""
        return self.range_sigma_m + self.range_sigma_fraction * np.asarray(range_m)

    def footprint_half_angle_rad(self, range_m: np.ndarray) -> np.ndarray:
        """Half the angle the beam's footprint subtends from the scanner at ``range_m`` [rad].

        The footprint's diameter is ``exit_diameter + 2 range tan(divergence / 2)``.
        """
        r = np.maximum(np.asarray(range_m, dtype=np.float64), 1e-6)
        radius = 0.5 * self.beam_exit_diameter_m + r * math.tan(0.5 * self.beam_divergence_rad)
        return np.arctan(radius / r)


def mixed_range_m(fg_m: np.ndarray, bg_m: np.ndarray, fg_fraction: np.ndarray) -> np.ndarray:
    """Range a footprint split between a foreground and a background reports [m].

    Each part returns power in proportion to its share of the footprint and to
    ``1 / range^2``; the reading is the power-weighted mean range, so it lies strictly between
    the two when both shares are non-zero.
    """
    w_fg = fg_fraction / (fg_m * fg_m)
    w_bg = (1.0 - fg_fraction) / (bg_m * bg_m)
    return (w_fg * fg_m + w_bg * bg_m) / (w_fg + w_bg)


@dataclass(frozen=True, slots=True)
class Straddles:
    """Beams whose footprint covers a foreground edge and the background behind it.

    ``beam`` (M,) indices; ``fg_m``/``bg_m`` the foreground and background ranges [m];
    ``fg_fraction`` the share of the footprint on the foreground, in (0, 1).
    """

    beam: np.ndarray
    fg_m: np.ndarray
    bg_m: np.ndarray
    fg_fraction: np.ndarray

    @staticmethod
    def none() -> Straddles:
        empty = np.zeros(0)
        return Straddles(np.zeros(0, dtype=np.int64), empty, empty, empty)


@dataclass(frozen=True, slots=True)
class FaultDraws:
    """One scan's random numbers: ``normal`` (N,) and ``dropout``, ``mixed`` (N,) in [0, 1)."""

    normal: np.ndarray
    dropout: np.ndarray
    mixed: np.ndarray

    @staticmethod
    def draw(rng: np.random.Generator, beams: int) -> FaultDraws:
        normal = rng.standard_normal(beams)
        uniform = rng.random((2, beams))
        return FaultDraws(normal, uniform[0], uniform[1])


def apply_faults(
    noise: LaserNoise,
    ideal_m: np.ndarray,
    straddles: Straddles,
    draws: FaultDraws,
    range_min_m: float,
    range_max_m: float,
) -> np.ndarray:
    """The ranges a driver reports, float32 (N,), from the ideal ranges (N,) [m] (inf: no hit)."""
    r = np.array(ideal_m, dtype=np.float64)
    if straddles.beam.shape[0] and noise.mixed_pixel_prob > 0.0:
        mixed = draws.mixed[straddles.beam] < noise.mixed_pixel_prob
        if np.any(mixed):
            r[straddles.beam[mixed]] = mixed_range_m(
                straddles.fg_m[mixed], straddles.bg_m[mixed], straddles.fg_fraction[mixed]
            )
    hit = np.isfinite(r)
    base = np.where(hit, r, 0.0)
    noisy = base + noise.sigma_m(base) * draws.normal
    q = noise.range_resolution_m
    if q > 0.0:
        noisy = np.round(noisy / q) * q
    out = np.where(noisy < range_min_m, -np.inf, noisy)
    out[(noisy > range_max_m) | ~hit | (draws.dropout < noise.dropout_prob)] = np.inf
    return out.astype(np.float32)
