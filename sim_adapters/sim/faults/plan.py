"""What each fault does in one trial, drawn from the trial's seed.

:func:`draw_plan` turns fault names (:data:`executive.adapter.FAULT_NAMES`) and a seed into a
:class:`FaultPlan`: which guest, when, how long, how often. Each fault draws from its own
stream (``SeedSequence(seed, spawn_key=(FAULT_KEY, k))``), so turning one fault on or off never
changes another's draws, and the world's own streams are untouched. Times are simulated
seconds [s] since the trial start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from executive.adapter import FAULT_NAMES

FAULT_KEY = 0xFA17
"""First spawn key of the fault streams (the world's own streams use ``SeedSequence(seed)``)."""
HORIZON_S = 1800.0
"""Sensor fault windows are drawn up to this trial time [s] (longer than any task)."""

SPEECH_ERROR_RATE = (0.30, 0.40)
"""``speech_errors``: the recogniser's error rate is drawn from this range (up to 40 %)."""
SILENT_QUESTIONS = (2, 5)
"""``silent_guest``: the guest ignores this many of the robot's first questions (inclusive)."""
WALK_AWAY_S = (8.0, 20.0)
"""``guest_walks_away``: how long the guest stays away before coming back [s]."""
WALK_AWAY_M = 5.0
"""... and how far from where they stood they walk (beyond the default earshot) [m]."""
BLOCK_S = (15.0, 35.0)
"""``blocked_doorway``: how long the doorway stays blocked [s]."""
NAV_FAIL_P = 0.3
"""``nav_failures``: probability that a navigation goal is aborted ..."""
NAV_FAIL_AFTER_S = (0.5, 4.0)
"""... this long after it was sent [s] ..."""
NAV_FAIL_MAX_IN_A_ROW = 3
"""... but never more than this many goals in a row (a robot that retries gets through)."""
CAMERA_DROPOUT_S = 5.0
"""``camera_dropout``: frames stop for this long [s] ..."""
CAMERA_GAP_S = (20.0, 50.0)
"""... starting this long after the previous dropout ended (the first one too) [s]."""
LASER_BURST_S = (0.3, 1.5)
"""``laser_bursts``: a burst of bad ranges lasts this long [s] ..."""
LASER_GAP_S = (6.0, 20.0)
"""... starting this long after the previous burst [s] ..."""
LASER_BAD_FRACTION = (0.2, 0.8)
"""... and spoils this fraction of each scan's beams (one contiguous arc)."""
SWAP_DELAY_S = (5.0, 30.0)
"""``swapped_seats``: the swap happens this long after the last guest's arrival time [s]."""


@dataclass(frozen=True, slots=True)
class LaserBurst:
    start_s: float
    end_s: float
    fraction: float
    """Share of the beams spoilt (a contiguous arc)."""
    value: str
    """``nan``, ``zero`` or ``mixed`` (each spoilt beam NaN or 0)."""
    entropy: int
    """Seeds the arc of each scan in the burst (with the scan's stamp)."""


@dataclass(frozen=True, slots=True)
class FaultPlan:
    """The faults of one trial with their drawn parameters (``None``: that fault is off)."""

    names: tuple[str, ...] = ()
    speech_error_rate: float | None = None
    silent_guest: int | None = None
    """Index (in arrival order among the scenario's guests) of the guest who stays silent."""
    silent_questions: int = 0
    walk_away_guest: int | None = None
    walk_away_s: float = 0.0
    walk_away_bearing_rad: float = 0.0
    """Direction tried first for the walk away; others follow around the circle."""
    blocked_doorway: bool = False
    block_on_approach: int = 1
    """The doorway is blocked when the robot nears it for this (1st, 2nd) time."""
    block_s: float = 0.0
    nav_fail_p: float = 0.0
    nav_entropy: int = 0
    camera_dropouts: tuple[tuple[float, float], ...] = ()
    laser_bursts: tuple[LaserBurst, ...] = ()
    seat_taken_guest: int | None = None
    """The seat the robot points at for this guest (arrival order) is taken at once."""
    swap_delay_s: float | None = None
    """This long after the last guest's arrival time the first guest (once seated) swaps
    seats with the host [s]."""

    def describe(self) -> dict[str, object]:
        """JSON-serialisable summary for the trace (never shown to the robot)."""
        out: dict[str, object] = {"faults": list(self.names)}
        for key in (
            "speech_error_rate", "silent_guest", "silent_questions", "walk_away_guest",
            "walk_away_s", "block_on_approach", "block_s", "nav_fail_p", "seat_taken_guest",
            "swap_delay_s",
        ):  # fmt: skip
            out[key] = getattr(self, key)
        out["camera_dropouts"] = len(self.camera_dropouts)
        out["laser_bursts"] = len(self.laser_bursts)
        return out


def _rng(seed: int, name: str) -> np.random.Generator:
    k = FAULT_NAMES.index(name)
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(FAULT_KEY, k)))


def _windows(rng: np.random.Generator, gap_s: tuple[float, float], length_s: float) -> list[float]:
    starts, t = [], 0.0
    while True:
        t += float(rng.uniform(*gap_s))
        if t > HORIZON_S:
            return starts
        starts.append(t)
        t += length_s


def draw_plan(names: tuple[str, ...], seed: int, guests: int) -> FaultPlan:
    """The plan for ``names`` in the trial with ``seed``; ``guests`` is how many guests the
    scenario has (faults about a guest need one)."""
    unknown = [n for n in names if n not in FAULT_NAMES]
    if unknown:
        raise ValueError(f"unknown fault(s): {', '.join(unknown)}")
    kw: dict[str, object] = {"names": tuple(n for n in FAULT_NAMES if n in names)}
    on = set(names)
    if "speech_errors" in on:
        kw["speech_error_rate"] = round(
            float(_rng(seed, "speech_errors").uniform(*SPEECH_ERROR_RATE)), 3
        )
    if "silent_guest" in on and guests:
        r = _rng(seed, "silent_guest")
        kw["silent_guest"] = int(r.integers(guests))
        kw["silent_questions"] = int(r.integers(SILENT_QUESTIONS[0], SILENT_QUESTIONS[1] + 1))
    if "guest_walks_away" in on and guests:
        r = _rng(seed, "guest_walks_away")
        kw["walk_away_guest"] = int(r.integers(guests))
        kw["walk_away_s"] = round(float(r.uniform(*WALK_AWAY_S)), 2)
        kw["walk_away_bearing_rad"] = float(r.uniform(-np.pi, np.pi))
    if "blocked_doorway" in on:
        r = _rng(seed, "blocked_doorway")
        kw["blocked_doorway"] = True
        kw["block_on_approach"] = int(r.integers(1, 3))
        kw["block_s"] = round(float(r.uniform(*BLOCK_S)), 2)
    if "nav_failures" in on:
        kw["nav_fail_p"] = NAV_FAIL_P
        kw["nav_entropy"] = int(_rng(seed, "nav_failures").integers(2**62))
    if "camera_dropout" in on:
        starts = _windows(_rng(seed, "camera_dropout"), CAMERA_GAP_S, CAMERA_DROPOUT_S)
        kw["camera_dropouts"] = tuple((round(s, 2), round(s + CAMERA_DROPOUT_S, 2)) for s in starts)
    if "laser_bursts" in on:
        r = _rng(seed, "laser_bursts")
        bursts, t = [], 0.0
        while True:
            t += float(r.uniform(*LASER_GAP_S))
            if t > HORIZON_S:
                break
            length = float(r.uniform(*LASER_BURST_S))
            bursts.append(
                LaserBurst(
                    round(t, 2),
                    round(t + length, 2),
                    float(r.uniform(*LASER_BAD_FRACTION)),
                    str(r.choice(["nan", "zero", "mixed"])),
                    int(r.integers(2**62)),
                )  # fmt: skip
            )
            t += length
        kw["laser_bursts"] = tuple(bursts)
    if "seat_taken" in on and guests:
        kw["seat_taken_guest"] = int(_rng(seed, "seat_taken").integers(guests))
    if "swapped_seats" in on and guests:
        kw["swap_delay_s"] = round(float(_rng(seed, "swapped_seats").uniform(*SWAP_DELAY_S)), 2)
    return FaultPlan(**kw)  # type: ignore[arg-type]
