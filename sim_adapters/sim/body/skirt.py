"""A skirt as the camera sees it: a flared cone of cloth from the waist to the hem.

The renderer draws capsules only, so the skirt is :data:`PANELS` slanted capsules
(:data:`PANEL_RADIUS` x height thick) from a small ellipse around the hip joints to a wider
one around the knees (a ``skirt``) or above the ankles (a ``long_skirt``): across the body
the hem reaches :data:`FLARE` x height beyond the outer side of each thigh, front to back as
far beyond the thigh's own radius. The thighs inside are drawn in the skirt's colour too.
The panels follow the joints (walking, sitting, lying: a seated person's skirt lies over the
lap to the knees). The laser does not see these panels (its leg shapes come from the
garment's name, :mod:`sim_adapters.sim.leg_shape`).
"""

from __future__ import annotations

import math

import numpy as np

from sim_adapters.sim.body.skeleton import L_ANK, L_HIP, L_KNEE, R_ANK, R_HIP, R_KNEE

PANELS = 8
PANEL_RADIUS = 0.024
"""Panel capsule radius / body height (4 cm at 1.72 m)."""
FLARE = 0.03
"""How far the hem reaches beyond a thigh's outline / body height (5 cm at 1.72 m)."""
LONG_HEM = 0.8
"""A long skirt's hem is this far from the knees to the ankles."""
_ANGLES = np.linspace(0.0, 2.0 * math.pi, PANELS, endpoint=False)
_COS, _SIN = np.cos(_ANGLES)[:, None], np.sin(_ANGLES)[:, None]


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else v


def skirt_panels(
    j: np.ndarray, height_m: float, hip_half_m: float, thigh_radius_m: float, long: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The panels' ends ``a``, ``b`` ``(PANELS, 3)`` [m] and radii ``(PANELS,)`` of a skirt on a
    skeleton ``j`` (map frame, :mod:`.skeleton` rows)."""
    waist = 0.5 * (j[R_HIP] + j[L_HIP])
    knees = 0.5 * (j[R_KNEE] + j[L_KNEE])
    hem = knees + LONG_HEM * (0.5 * (j[R_ANK] + j[L_ANK]) - knees) if long else knees
    down = _unit(hem - waist)
    across = j[L_HIP] - j[R_HIP]
    across = _unit(across - float(across @ down) * down)
    front = np.cross(down, across)
    flare = FLARE * height_m
    spread = abs(float((j[L_KNEE] - j[R_KNEE]) @ across)) / 2.0
    hem_across = max(spread, hip_half_m) + thigh_radius_m + flare
    hem_front = thigh_radius_m + flare
    a = waist + _COS * (hip_half_m * across) + _SIN * (0.5 * hip_half_m * front)
    b = hem + _COS * (hem_across * across) + _SIN * (hem_front * front)
    return a, b, np.full(PANELS, PANEL_RADIUS * height_m)
