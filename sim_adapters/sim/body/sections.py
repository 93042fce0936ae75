"""What a horizontal plane cuts of the simulated people: circles, thin segments and shaped leg
outlines (what the laser scanner sees)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from sim_adapters.sim.body.aids import _aid_parts, _AidParts
from sim_adapters.sim.body.capsules import (
    _LEG_CUT_JOINTS,
    _LEG_ONLY_SHOE_ROWS,
    _NO_CIRCLES,
    _NOT_LEG_ROWS,
    _segment_arrays,
)
from sim_adapters.sim.body.model import Body, BodyState, LaserScene, Posture, _to_map
from sim_adapters.sim.body.proportions import LONG_SKIRT_EXTRA_M, SHOE_RADIUS, SWING_LIFT_M
from sim_adapters.sim.body.skeleton import (
    _build,
    _build_leg_rows,
    _Local,
    _upper_body_low_m,
    body_leg_shape,
)
from sim_adapters.sim.leg_shape import LONG_SKIRT_FLATNESS, OUTLINE_VERTICES, ellipse_edges

# --------------------------------------------------------------------------- plane sections


def _capsule_circles(a: np.ndarray, b: np.ndarray, r: np.ndarray, z: float) -> np.ndarray:
    """Circles ``(K, 3)`` [x, y, r] where capsules cut the plane at height ``z``.

    A steep capsule gives one circle of its radius where its axis crosses the plane; a
    nearly horizontal one (rise below its radius) gives a row of overlapping circles along
    its axis with the chord radius; a sphere (``a == b``) its circular cut.
    """
    out: list[tuple[float, float, float]] = []
    for (ax, ay, az), (bx, by, bz), ri in zip(a.tolist(), b.tolist(), r.tolist(), strict=True):
        dz = bz - az
        if abs(dz) >= ri:
            t = (z - az) / dz
            if 0.0 <= t <= 1.0:
                out.append((ax + t * (bx - ax), ay + t * (by - ay), ri))
            continue
        dzp = z - 0.5 * (az + bz)
        if abs(dzp) >= ri:
            continue
        rc = math.sqrt(ri * ri - dzp * dzp)
        length = math.hypot(bx - ax, by - ay)
        if length < 1e-9:
            out.append((ax, ay, rc))
            continue
        n = math.ceil(length / max(rc, 1e-3)) + 1
        for i in range(n):
            t = i / (n - 1)
            out.append((ax + t * (bx - ax), ay + t * (by - ay), rc))
    if not out:
        return np.zeros((0, 3))
    return np.array(out)


def leg_sections(body: Body, height_m: float) -> np.ndarray:
    """Where the legs (thighs, shins, shoes) cut the plane at ``height_m``: ``(K, 3)``
    [x, y, r] in the map frame [m]. Usually one circle per leg; none above the hips."""
    sk, j = _build(body, legs_only=True)
    return _capsule_circles(*_segment_arrays(sk, j, legs_only=True), height_m)


def body_sections(body: Body, height_m: float) -> np.ndarray:
    """Like :func:`leg_sections` for the whole body (torso, arms, head at their heights)."""
    return _body_sections(body, height_m)[1]


def _body_sections(
    body: Body, height_m: float, shaped_legs: bool = False
) -> tuple[_Local, np.ndarray]:
    """:func:`body_sections` and the skeleton it was cut from (its map-frame joints in
    ``sk.j_map``); with ``shaped_legs`` a standing body's thighs and shins are left out (the
    laser cuts them as shaped outlines)."""
    built = _build_leg_rows(body)
    if built is None:  # lying: the legs need the whole body's transform
        sk, j = _build(body, legs_only=True)
    else:
        sk, rows = built
        if (
            shaped_legs
            and sk.posture is Posture.STANDING
            and SWING_LIFT_M + 2.0 * SHOE_RADIUS * sk.h < height_m < _upper_body_low_m(sk)
        ):  # only the shaped legs are cut: no array of the joints needed
            sk.j_rows = rows
            return sk, _NO_CIRCLES
        j = np.array(rows)
    if height_m >= _upper_body_low_m(sk):
        sk, j = _build(body)
        a, b, r = _segment_arrays(sk, j)
        rows_ = _NOT_LEG_ROWS if shaped_legs and sk.posture is Posture.STANDING else slice(None)
        sk.j_map = j
        return sk, _capsule_circles(a[rows_], b[rows_], r[rows_], height_m)
    sk.j_map = j
    if shaped_legs and sk.posture is Posture.STANDING:
        if height_m > SWING_LIFT_M + 2.0 * SHOE_RADIUS * sk.h:  # above the shoes
            return sk, _NO_CIRCLES
        a, b, r = _segment_arrays(sk, j, legs_only=True)
        shoes = _LEG_ONLY_SHOE_ROWS
        return sk, _capsule_circles(a[shoes], b[shoes], r[shoes], height_m)
    return sk, _capsule_circles(*_segment_arrays(sk, j, legs_only=True), height_m)


def _aid_cut(parts: _AidParts, state: BodyState, z: float) -> tuple[np.ndarray, np.ndarray]:
    tubes = parts.tubes
    a = _to_map(state, tubes[:, 0:3])
    b = _to_map(state, tubes[:, 3:6])
    r = tubes[:, 6]
    dz = b[:, 2] - a[:, 2]
    flat = np.abs(dz) < r
    circles = _capsule_circles(a[~flat], b[~flat], r[~flat], z)
    segs: list[tuple[float, float, float, float]] = []
    for i in np.flatnonzero(flat):
        if abs(z - 0.5 * (a[i, 2] + b[i, 2])) < r[i]:
            segs.append((a[i, 0], a[i, 1], b[i, 0], b[i, 1]))
    c, s = math.cos(state.theta_rad), math.sin(state.theta_rad)
    for w in parts.wheels:
        cf, cl, cz, rad = (float(v) for v in w[:4])
        dzw = z - cz
        if abs(dzw) >= rad:
            continue
        half = math.sqrt(rad * rad - dzw * dzw)
        x0 = state.x_m + c * cf - s * cl
        y0 = state.y_m + s * cf + c * cl
        segs.append((x0 - half * c, y0 - half * s, x0 + half * c, y0 + half * s))
    seg = np.array(segs, dtype=float).reshape(-1, 4)
    return circles, seg


def aid_sections(body: Body, height_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The walking aid cut at ``height_m``: circles ``(K, 3)`` [x, y, r] (crutch tubes, walker
    legs, wheelchair posts) and thin segments ``(S, 4)`` [x1, y1, x2, y2] (wheels as chords,
    horizontal bars at that height), map frame [m]. Empty without an aid."""
    parts = _aid_parts(_Local(body))
    if parts is None:
        return np.zeros((0, 3)), np.zeros((0, 4))
    return _aid_cut(parts, body.state, height_m)


def _leg_ellipses(sk: _Local, j: np.ndarray, height_m: float) -> list[tuple[float, ...]]:
    """A standing body's thighs and shins cut at ``height_m`` as ellipses
    ``(x, y, facing, half_width, half_depth, lean_x, lean_y)`` (see :mod:`.leg_shape`)."""
    shape = sk.leg_shape if sk.leg_shape is not None else body_leg_shape(sk.body)
    facing = sk.body.state.theta_rad
    out: list[tuple[float, ...]] = []
    for ia, ib in _LEG_CUT_JOINTS:
        ax, ay, az = j[ia]
        bx, by, bz = j[ib]
        dz = bz - az
        if abs(dz) < 1e-6:
            continue
        t = (height_m - az) / dz
        if 0.0 <= t <= 1.0:
            dx, dy = bx - ax, by - ay
            n = math.sqrt(dx * dx + dy * dy + dz * dz)
            out.append((ax + t * dx, ay + t * dy, facing, shape.half_width_m,
                        shape.half_depth_m, dx / n, dy / n))  # fmt: skip
    if shape.kind == "long_skirt" and out:
        cx = sum(e[0] for e in out) / len(out)
        cy = sum(e[1] for e in out) / len(out)
        ux, uy = -math.sin(facing), math.cos(facing)
        half = max(abs((e[0] - cx) * ux + (e[1] - cy) * uy) for e in out)
        half += shape.half_width_m + LONG_SKIRT_EXTRA_M
        return [(cx, cy, facing, half, half * LONG_SKIRT_FLATNESS, 0.0, 0.0)]
    return out


def _ellipse_outlines(ellipses: list[tuple[float, ...]]) -> np.ndarray:
    if not ellipses:
        return np.zeros((0, 4))
    e = np.array(ellipses)
    return ellipse_edges(e[:, :2], e[:, 2], e[:, 3], e[:, 4], e[:, 5:7])


def laser_scene(bodies: Sequence[Body], height_m: float) -> LaserScene:
    """Everything of all ``bodies`` the plane at ``height_m`` cuts, with owners. Standing
    people's legs are shaped outlines (:mod:`.leg_shape`), everything else circles."""
    circles: list[np.ndarray] = []
    segments: list[np.ndarray] = []
    ellipses: list[tuple[float, ...]] = []
    reflect: list[float] = []
    c_owner: list[str] = []
    s_owner: list[str] = []
    o_owner: list[str] = []
    for body in bodies:
        sk, cb = _body_sections(body, height_m, shaped_legs=True)
        if sk.posture is Posture.STANDING:
            rows = sk.j_rows
            if rows is None:
                assert sk.j_map is not None
                rows = sk.j_map.tolist()
            ells = _leg_ellipses(sk, rows, height_m)
            ellipses += ells
            o_owner += [body.id] * (len(ells) * OUTLINE_VERTICES)
            shape = sk.leg_shape if sk.leg_shape is not None else body_leg_shape(body)
            reflect += [shape.reflectivity] * (len(ells) * OUTLINE_VERTICES)
        parts = _aid_parts(sk)
        if parts is not None:
            ca, sa = _aid_cut(parts, body.state, height_m)
            cb = np.concatenate([cb, ca], axis=0)
            if sa.shape[0]:
                segments.append(sa)
                s_owner += [body.id] * sa.shape[0]
        if cb.shape[0]:
            circles.append(cb)
            c_owner += [body.id] * cb.shape[0]
    return LaserScene(
        circles=np.concatenate(circles, axis=0) if circles else np.zeros((0, 3)),
        segments=np.concatenate(segments, axis=0) if segments else np.zeros((0, 4)),
        circle_owner=tuple(c_owner),
        segment_owner=tuple(s_owner),
        outlines=_ellipse_outlines(ellipses),
        outline_owner=tuple(o_owner),
        outline_reflectivity=np.array(reflect, dtype=np.float64),
    )
