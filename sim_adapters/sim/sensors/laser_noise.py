"""The faults of a real 2D laser scanner, applied to ideal (noise-free) beam ranges.

In order: bad readings at depth edges (a beam whose footprint straddles an edge usually
gives no reading on a Hokuyo, :attr:`ScannerArtefacts.edge_bad_prob`), mixed pixels (the
other straddling beams may return a range between the foreground and the background),
Gaussian range noise whose standard deviation grows with range, quantisation to the
driver's range resolution, repeated neighbours (a beam reporting its predecessor's range),
bad-reading runs (from edges, grazing incidence on people and at random on surfaces, each
spreading over a few beams and reported as "no return" or an error code), the range limits
and random dropouts, and the beams the robot's body hides. The profile's driver encoding
decides the values: REP 117 (``+inf`` no return, ``-inf`` too close, ``nan`` errors) or an
old driver's (``0`` no return, error codes below ``range_min``). Every scan draws the same
amount of randomness, one normal and eight uniform numbers per beam, so a beam's noise does
not depend on what the other beams see.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from sim_adapters.sim.scenario.laser_profiles import ARTEFACTS, FAR_NOISE_FROM_M, ScannerArtefacts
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
    far_sigma_per_m: float = 0.0
    """Extra noise per metre beyond :data:`FAR_NOISE_FROM_M` (the scanner profile's)."""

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
            far_sigma_per_m=ARTEFACTS[spec.profile].far_sigma_per_m,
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
        r = np.asarray(range_m)
        sigma = self.range_sigma_m + self.range_sigma_fraction * r
        if self.far_sigma_per_m > 0.0:
            sigma = sigma + self.far_sigma_per_m * np.maximum(r - FAR_NOISE_FROM_M, 0.0)
        return sigma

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
    ``fg_fraction`` the share of the footprint on the foreground, in (0, 1); ``outward``
    (M,) +1 or -1, the beam-index direction away from the foreground; ``on_bg`` (M,): the
    beam's centre is on the background.
    """

    beam: np.ndarray
    fg_m: np.ndarray
    bg_m: np.ndarray
    fg_fraction: np.ndarray
    outward: np.ndarray | None = None
    on_bg: np.ndarray | None = None

    @staticmethod
    def none() -> Straddles:
        empty = np.zeros(0)
        return Straddles(np.zeros(0, dtype=np.int64), empty, empty, empty)


@dataclass(frozen=True, slots=True)
class FaultDraws:
    """One scan's random numbers: ``normal`` (N,) and the uniforms in [0, 1) (N,) each:
    ``dropout``, ``mixed``, ``edge`` (edge beam goes bad), ``duplicate``, ``bad`` (surface
    beam starts a bad run), ``run`` (its length), ``kind`` (error or no return), ``code``."""

    normal: np.ndarray
    dropout: np.ndarray
    mixed: np.ndarray
    edge: np.ndarray
    duplicate: np.ndarray
    bad: np.ndarray
    run: np.ndarray
    kind: np.ndarray
    code: np.ndarray

    @staticmethod
    def draw(rng: np.random.Generator, beams: int) -> FaultDraws:
        normal = rng.standard_normal(beams)
        u = rng.random((8, beams))
        return FaultDraws(normal, *u)


@lru_cache(maxsize=16)
def _run_cdf(run_beams: tuple[float, ...]) -> np.ndarray:
    """Cumulative share of bad-reading runs up to each length."""
    cum = np.cumsum(run_beams)
    cdf = cum / cum[-1]
    cdf.flags.writeable = False
    return cdf


def _bad_runs(
    art: ScannerArtefacts, seeds: np.ndarray, way: np.ndarray, draws: FaultDraws, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """Beams ``(M,)`` of the bad-reading runs started at ``seeds`` and whether each reads as
    an error (else no return); a beam in several runs takes the last one's kind. ``way``
    (per seed): 0 a run centred on its seed, +-1 a run from the seed that way, 2 the seed
    alone."""
    if seeds.shape[0] == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=bool)
    length = np.searchsorted(_run_cdf(art.run_beams), draws.run[seeds], side="right") + 1
    length = np.where(way == 2, 1, length)
    start = np.where(way == 0, seeds - (length - 1) // 2, seeds)
    start = np.where(way == -1, seeds - length + 1, start)
    beams = np.repeat(start - np.cumsum(length) + length, length) + np.arange(int(length.sum()))
    is_err = np.repeat(draws.kind[seeds] < art.error_share, length)
    keep = (beams >= 0) & (beams < n)
    return beams[keep], is_err[keep]


def apply_faults(
    noise: LaserNoise,
    ideal_m: np.ndarray,
    straddles: Straddles,
    draws: FaultDraws,
    range_min_m: float,
    range_max_m: float,
    artefacts: ScannerArtefacts | None = None,
    grazing: np.ndarray | None = None,
    masked: np.ndarray | None = None,
) -> np.ndarray:
    """The ranges a driver reports, float32 (N,), from the ideal ranges (N,) [m] (inf: no hit).

    ``grazing`` (N,) bool: beams meeting a person's surface too obliquely to return (each
    starts a bad run); ``masked`` (N,) bool: beams the robot's body hides.
    """
    art = artefacts if artefacts is not None else ScannerArtefacts()
    r = np.array(ideal_m, dtype=np.float64)
    n = r.shape[0]
    hit = np.isfinite(r)
    seeds = [np.flatnonzero(hit & (draws.bad < art.surface_bad_prob))]
    ways = [np.zeros(seeds[0].shape[0], dtype=np.int64)]
    if grazing is not None:
        seeds.append(np.flatnonzero(grazing & hit))
        ways.append(np.full(seeds[-1].shape[0], 2))
    if straddles.beam.shape[0]:
        edge_bad = draws.edge[straddles.beam] < art.edge_bad_prob
        if straddles.on_bg is not None and straddles.outward is not None:
            # A footprint mostly on the near object reports it (the stronger echo) ...
            captured = straddles.on_bg & (straddles.fg_fraction >= art.capture_fraction)
            r[straddles.beam[captured]] = straddles.fg_m[captured]
            # ... and a run of bad readings starts beyond it, into the background.
            edge_bad &= straddles.on_bg
            start = straddles.beam + np.where(captured, straddles.outward, 0)
            keep = edge_bad & (start >= 0) & (start < n)
            seeds.append(start[keep])
            ways.append(straddles.outward[keep])
            edge_bad |= captured
        else:
            seeds.append(straddles.beam[edge_bad])
            ways.append(np.zeros(seeds[-1].shape[0], dtype=np.int64))
        mixed = ~edge_bad & (draws.mixed[straddles.beam] < noise.mixed_pixel_prob)
        if np.any(mixed):
            r[straddles.beam[mixed]] = mixed_range_m(
                straddles.fg_m[mixed], straddles.bg_m[mixed], straddles.fg_fraction[mixed]
            )
    base = np.where(hit, r, 0.0)
    noisy = base + noise.sigma_m(base) * draws.normal
    q = noise.range_resolution_m
    if q > 0.0:
        noisy = np.round(noisy / q) * q
    if art.duplicate_prob > 0.0:
        dup = np.zeros(n, dtype=bool)
        dup[1:] = (draws.duplicate[1:] < art.duplicate_prob) & hit[1:] & hit[:-1]
        # A run of repeats all report the range of the beam before the run.
        src = np.maximum.accumulate(np.where(dup, 0, np.arange(n)))
        noisy = noisy[src]
    too_close = -np.inf if math.isinf(art.no_return_m) else art.error_codes_m[0]
    out = np.where(noisy < range_min_m, too_close, noisy)
    out[(noisy > range_max_m) | ~hit | (draws.dropout < noise.dropout_prob)] = art.no_return_m
    bad, is_err = _bad_runs(art, np.concatenate(seeds), np.concatenate(ways), draws, n)
    if bad.shape[0]:
        codes = np.asarray(art.error_codes_m)
        pick = np.minimum((draws.code[bad] * codes.shape[0]).astype(np.int64), codes.shape[0] - 1)
        out[bad] = np.where(is_err, codes[pick], art.no_return_m)
    if masked is not None:
        out[masked] = art.no_return_m
    return out.astype(np.float32)
