"""Proxemic costs around people (seed 001, after Hall): a 2D Gaussian per person reaching
1.2 m, optionally stretched toward where the person faces or walks.

Hall's zones, as the seed uses them: intimate below 0.46 m (always avoided), personal and
social 0.46-1.2 m (where a conversation happens), public beyond. The cost of a cell at
distance ``d`` from a person is ``peak * exp(-d_s^2 / (2 sigma^2))`` where ``d_s`` is ``d``
with its component along the person's heading (or walking direction) divided by the stretch
factor in front of them; it is 0 where ``d_s`` exceeds :data:`PERSONAL_M`, so the layer
reaches exactly 1.2 m behind and beside a person and ``1.2 * stretch`` in front.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from skills.navigation.grid import GridSpec

INTIMATE_M = 0.45
"""Intimate space: closer than this [m] (Hall: 0-46 cm)."""
PERSONAL_M = 1.2
"""Personal and social space end here [m] (Hall: 46-120 cm)."""


@dataclass(frozen=True, slots=True)
class PersonState:
    """A person as the navigation algorithms see one: position [m], heading [rad] or ``None``
    when unknown, velocity [m/s], and the people model's track id."""

    id: int
    x_m: float
    y_m: float
    heading_rad: float | None = None
    vx_mps: float = 0.0
    vy_mps: float = 0.0


@dataclass(frozen=True, slots=True)
class ProxemicParams:
    """Shape of the proxemic Gaussian.

    ``peak`` is the cost at the person's centre (0..252, below the inscribed cost, so a path
    may cross personal space when nothing else is possible); ``sigma_m`` its spread;
    ``front_stretch`` >= 1 stretches it ahead of a person whose heading is known (1: the
    symmetric Gaussian of the seed); ``speed_stretch_per_mps`` adds stretch along the walking
    direction per m/s of speed.
    """

    peak: int = 200
    sigma_m: float = 0.6
    front_stretch: float = 1.0
    speed_stretch_per_mps: float = 1.0

    def __post_init__(self) -> None:
        if not 0 < self.peak <= 252:
            raise ValueError(f"peak must be in 1..252, got {self.peak}")
        if not self.sigma_m > 0 or not self.front_stretch >= 1.0:
            raise ValueError("sigma_m must be > 0 and front_stretch >= 1")


def _axis_and_stretch(person: PersonState, params: ProxemicParams) -> tuple[float, float, float]:
    """Unit direction the Gaussian is stretched toward, and the stretch factor (>= 1)."""
    speed = math.hypot(person.vx_mps, person.vy_mps)
    if speed > 0.05:
        stretch = max(params.front_stretch, 1.0 + params.speed_stretch_per_mps * speed)
        return person.vx_mps / speed, person.vy_mps / speed, stretch
    if person.heading_rad is not None and params.front_stretch > 1.0:
        return math.cos(person.heading_rad), math.sin(person.heading_rad), params.front_stretch
    return 1.0, 0.0, 1.0


def scaled_distance_m(
    person: PersonState, params: ProxemicParams, x_m: np.ndarray, y_m: np.ndarray
) -> np.ndarray:
    """Distance [m] from the person with the part ahead of them shrunk by the stretch."""
    ux, uy, stretch = _axis_and_stretch(person, params)
    dx, dy = x_m - person.x_m, y_m - person.y_m
    along = dx * ux + dy * uy
    across = -dx * uy + dy * ux
    along = np.where(along > 0.0, along / stretch, along)
    return np.hypot(along, across)


def proxemic_layer(
    spec: GridSpec, people: Sequence[PersonState], params: ProxemicParams
) -> np.ndarray:
    """The cell-wise maximum of every person's Gaussian, as uint8 costs."""
    out = np.zeros(spec.shape, dtype=np.uint8)
    two_s2 = 2.0 * params.sigma_m**2
    for person in people:
        _, _, stretch = _axis_and_stretch(person, params)
        win = spec.window(
            np.array([person.x_m]), np.array([person.y_m]), PERSONAL_M * stretch + spec.resolution_m
        )
        if win is None:
            continue
        xs = spec.centres_x_m()[win[1]]
        ys = spec.centres_y_m()[win[0]]
        X, Y = np.meshgrid(xs, ys)
        d = scaled_distance_m(person, params, X, Y)
        cost = np.where(d <= PERSONAL_M, np.round(params.peak * np.exp(-(d * d) / two_s2)), 0.0)
        np.maximum(out[win], cost.astype(np.uint8), out=out[win])
    return out
