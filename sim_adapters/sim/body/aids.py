"""Walking aids of the simulated people (crutches, walkers, wheelchairs) as tubes and wheels
in the body frame, and where they put the hands."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sim_adapters.sim.body.model import Aid, Posture
from sim_adapters.sim.body.proportions import (
    AID_RGB,
    CASTER_R_M,
    CRUTCH_RADIUS_M,
    ELBOW_Z,
    FRAME_TUBE_M,
    REAR_WHEEL_R_M,
    RGB,
    TYRE_HALF_M,
    WALKER_BRACE_Z_M,
    WALKER_DEPTH_M,
    WALKER_TUBE_M,
    WALKER_WIDTH_M,
    WHEELCHAIR_LENGTH_M,
    WHEELCHAIR_SEAT_M,
    WHEELCHAIR_WIDTH_M,
    WRIST_Z,
)

if TYPE_CHECKING:
    from sim_adapters.sim.body.skeleton import _Local


# --------------------------------------------------------------------------- walking aids


@dataclass(slots=True)
class _AidParts:
    """Aid primitives in the body frame: tubes ``(N, 7)`` [a xyz, b xyz, r] and vertical
    wheels ``(M, 5)`` [centre xyz, radius, half-thickness] rolling along ``f``."""

    tubes: np.ndarray
    wheels: np.ndarray
    tube_rgb: RGB


_NO_WHEELS = np.zeros((0, 5))


def _aid_parts(sk: _Local) -> _AidParts | None:
    aid = sk.body.params.aid
    if aid is Aid.NONE or sk.posture is Posture.LYING:
        return None
    h, st = sk.h, sk.body.state
    hh = sk.hip_half
    if aid is Aid.CRUTCH:
        if sk.posture is not Posture.STANDING:
            return None
        s = math.sin(st.gait_phase_rad)
        tubes = []
        for side, leg_sign in ((-1.0, -1.0), (1.0, 1.0)):
            # Each crutch moves with the opposite leg (four-point gait).
            opp = leg_sign * st.stride_m * s  # the opposite leg's fore-aft: -(own leg sign)
            tip = (0.3 + 0.8 * opp, side * (hh + 0.22), 0.0)
            grip = (0.12 + 0.3 * opp, side * (hh + 0.15), WRIST_Z * h)
            cuff = (0.06 + 0.3 * opp, side * (hh + 0.13), (WRIST_Z + 0.6 * (ELBOW_Z - WRIST_Z)) * h)
            tubes.append((*tip, *grip, CRUTCH_RADIUS_M))
            tubes.append((*grip, *cuff, CRUTCH_RADIUS_M))
            tubes.append(
                (grip[0] - 0.04, grip[1], grip[2], grip[0] + 0.08, grip[1], grip[2], 0.015)
            )
        return _AidParts(np.array(tubes), _NO_WHEELS, AID_RGB["crutch"])
    if aid is Aid.WALKER:
        if sk.posture is not Posture.STANDING:
            return None
        rear, front = 0.05, 0.05 + WALKER_DEPTH_M
        w = 0.5 * WALKER_WIDTH_M
        grip = WRIST_Z * h
        r = WALKER_TUBE_M
        tubes = []
        for side in (-1.0, 1.0):
            tubes.append((rear, side * w, 0.0, rear, side * w, grip, r))  # rear leg
            tubes.append((front, side * w, 0.13, front, side * w, grip, r))  # front leg (wheel)
            tubes.append((rear, side * w, grip, front, side * w, grip, 0.02))  # hand grip
            tubes.append((rear, side * w, WALKER_BRACE_Z_M, front, side * w, WALKER_BRACE_Z_M, r))
        tubes.append((front, -w, 0.8 * grip, front, w, 0.8 * grip, r))  # front cross bar
        wheels = [(front, side * w, 0.065, 0.065, 0.012) for side in (-1.0, 1.0)]
        return _AidParts(np.array(tubes), np.array(wheels), AID_RGB["walker"])
    # Wheelchair: the person's pelvis over the seat, 0.05 m ahead of the rear axle; the rear
    # of the wheels is 0.35 m behind the pelvis, the front of the footplates 0.65 m ahead.
    seat = WHEELCHAIR_SEAT_M - 0.02
    wr = 0.5 * WHEELCHAIR_WIDTH_M - TYRE_HALF_M
    axle = -0.05
    plate_r = 0.02
    foot_front = WHEELCHAIR_LENGTH_M - (REAR_WHEEL_R_M - axle) - plate_r
    plate_z = 0.05
    r = FRAME_TUBE_M
    tubes = []
    for side in (-1.0, 1.0):
        y = side * 0.23
        tubes.append((-0.22, y, seat, 0.28, y, seat, r))  # seat rail
        tubes.append((0.28, y, CASTER_R_M, 0.28, y, seat, r))  # front post to the caster
        tubes.append((-0.22, y, seat, -0.26, y, 0.95, r))  # back cane / push handle
        tubes.append((-0.26, y, 0.95, -0.36, y, 0.95, 0.018))  # handle grip
        tubes.append((0.28, side * 0.19, seat, 0.47, side * 0.17, plate_z, r))  # hanger
        tubes.append((-0.05, side * 0.25, seat + 0.2, 0.2, side * 0.25, seat + 0.2, 0.02))  # arm
        tubes.append((0.47, side * 0.1, plate_z, foot_front, side * 0.1, plate_z, plate_r))  # plate
    tubes.append((0.28, -0.23, seat, 0.28, 0.23, seat, r))  # front seat bar
    for z in (0.60, 0.72, 0.84):  # backrest sling
        tubes.append((-0.24, -0.22, z, -0.24, 0.22, z, 0.03))
    tubes.append((0.47, -0.17, plate_z, 0.47, 0.17, plate_z, plate_r))  # footrest cross bar
    wheels = [(axle, side * wr, REAR_WHEEL_R_M, REAR_WHEEL_R_M, TYRE_HALF_M) for side in (-1, 1)]
    wheels += [(0.30, side * 0.23, CASTER_R_M, CASTER_R_M, 0.015) for side in (-1, 1)]
    return _AidParts(np.array(tubes), np.array(wheels, dtype=float), AID_RGB["wheelchair"])


def _aid_hands(sk: _Local) -> None:
    aid = sk.body.params.aid
    h, hh = sk.h, sk.hip_half
    if aid is Aid.CRUTCH and sk.posture is Posture.STANDING:
        st = sk.body.state
        s = math.sin(st.gait_phase_rad)
        for k, (side, leg_sign) in enumerate(((-1.0, -1.0), (1.0, 1.0))):
            opp = leg_sign * st.stride_m * s
            sk.hand_target[k] = (0.12 + 0.3 * opp, side * (hh + 0.15), WRIST_Z * h)
    elif aid is Aid.WALKER and sk.posture is Posture.STANDING:
        w = 0.5 * WALKER_WIDTH_M
        for k, side in enumerate((-1.0, 1.0)):
            sk.hand_target[k] = (0.2, side * w, WRIST_Z * h)
    elif aid is Aid.WHEELCHAIR and sk.posture is Posture.SITTING:
        for k, side in enumerate((-1.0, 1.0)):
            sk.hand_target[k] = (0.1, side * 0.25, WHEELCHAIR_SEAT_M + 0.22)


_RING_N = 10


def _wheel_ring(w: np.ndarray) -> np.ndarray:
    """A vertical wheel as ``_RING_N`` chords ``(N, 6)`` [a xyz, b xyz] in the body frame."""
    cf, cl, cz, rad = float(w[0]), float(w[1]), float(w[2]), float(w[3])
    ang = np.linspace(0.0, 2.0 * math.pi, _RING_N + 1)
    pf = cf + (rad - w[4]) * np.cos(ang)
    pz = cz + (rad - w[4]) * np.sin(ang)
    out = np.empty((_RING_N, 6))
    out[:, 0], out[:, 1], out[:, 2] = pf[:-1], cl, pz[:-1]
    out[:, 3], out[:, 4], out[:, 5] = pf[1:], cl, pz[1:]
    return out
