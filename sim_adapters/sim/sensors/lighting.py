"""Room lighting as a camera sees it: colour temperature and brightness -> an RGB gain.

A light source is modelled as a black body of the room's colour temperature, sampled at three
wavelengths standing for the camera's red, green and blue filters (Planck's law). The camera's
auto white balance and auto exposure correct part of it (a real camera never corrects fully,
so a 2700 K bedroom still looks orange and a dim one still looks dark).
"""

from __future__ import annotations

import math

import numpy as np

RGB_WAVELENGTHS_M = (600e-9, 545e-9, 460e-9)
"""Wavelengths standing for the red, green and blue colour filters [m]."""
NEUTRAL_TEMPERATURE_K = 5500.0
"""Colour temperature rendered without a colour cast (daylight) [K]."""
_C2_M_K = 1.4388e-2
"""Second radiation constant h*c/k [m K]."""


def black_body_rgb(temperature_k: float) -> np.ndarray:
    """Relative black-body radiance at the three filter wavelengths, green = 1, shape (3,)."""
    if not (math.isfinite(temperature_k) and temperature_k > 0):
        raise ValueError(f"colour temperature must be positive, got {temperature_k}")
    lam = np.asarray(RGB_WAVELENGTHS_M)
    radiance = 1.0 / (lam**5 * np.expm1(_C2_M_K / (lam * temperature_k)))
    return radiance / radiance[1]


def light_gain(
    brightness: float,
    colour_temperature_k: float,
    *,
    white_balance: float = 0.6,
    auto_exposure: float = 0.5,
) -> np.ndarray:
    """RGB gain (3,) a camera applies to an albedo lit by this light.

    ``brightness`` is the scenario's relative brightness (1 normal); ``white_balance`` and
    ``auto_exposure`` in [0, 1] are the fractions the camera corrects (0 none, 1 fully).
    Neutral light (brightness 1, :data:`NEUTRAL_TEMPERATURE_K`) gives (1, 1, 1).
    """
    if not (0.0 <= white_balance <= 1.0 and 0.0 <= auto_exposure <= 1.0):
        raise ValueError("white_balance and auto_exposure must be in [0, 1]")
    if not brightness >= 0.0:
        raise ValueError(f"brightness must be >= 0, got {brightness}")
    cast = black_body_rgb(colour_temperature_k) / black_body_rgb(NEUTRAL_TEMPERATURE_K)
    cast = cast ** (1.0 - white_balance)
    cast = cast / float(np.mean(cast))  # white balance keeps the overall level
    level = brightness ** (1.0 - auto_exposure)
    return (cast * level).astype(np.float32)


def keypoint_light_factor(brightness: float) -> float:
    """How much a pose detector's confidence keeps in this light: 1 from 0.5 up, 0.3 in the dark."""
    return min(1.0, max(0.3, brightness / 0.5))


def rgb_noise_scale(brightness: float) -> float:
    """Sensor noise relative to normal light: the camera's gain rises as the light falls."""
    return 1.0 / math.sqrt(max(brightness, 0.15))
