"""Simulated datasets for the perception benchmarks, generated from a seed.

Each sample is one camera frame of one (or a few) still person(s) in a generated room: room
size, light (the shipped apartment's five rooms' lighting and random ones), camera noise,
people's height, clothing (the basic colour set), posture, arm pose, heading and distance
are all drawn from the seed. The robot looks at the person as a skill would: the head pans
to them and, when they are closer than :data:`TILT_BELOW_M`, tilts to their upper body.
Ground truth stays on the benchmark side; the perception code only sees the frame.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from executive.port import CameraFrame
from sim_adapters.sim.body import ArmPose, Body, Posture
from sim_adapters.sim.perception_scenes import camera_in, room_scenario, shoot, still_body
from sim_adapters.sim.scenario.loader import SCENARIO_DIR, load_scenario
from sim_adapters.sim.scenario.schema import DisplaySpec
from sim_adapters.sim.sensors.camera import CameraSensor

BASIC = (
    "black",
    "white",
    "grey",
    "red",
    "orange",
    "yellow",
    "green",
    "blue",
    "purple",
    "pink",
    "brown",
)
"""The basic colour set, with the simulator's (CSS) definitions of those names."""
SLEEVES = ("long", "short")
BOTTOMS = ("trousers", "shorts", "skirt")
BOTTOM_ODDS = (0.5, 0.25, 0.25)
"""How often each bottom is drawn when samples have garment kinds (as the trial randomiser)."""
GARMENT_STREAM = 7
"""Garment kinds are drawn from ``default_rng([seed, GARMENT_STREAM])``, so a dataset with
them has exactly the people, rooms and poses of the same seed without them."""
TILT_BELOW_M = 2.5
ROBOT_AT = (0.6, 0.0)  # x, and y relative to the room's middle


def apartment_lights() -> list[tuple[str, float, float]]:
    """(room, brightness, colour temperature [K]) of the shipped apartment's rooms."""
    sc = load_scenario(SCENARIO_DIR / "apartment.yaml")
    return [
        (r.name, r.lighting.brightness, r.lighting.colour_temperature_k) for r in sc.arena.rooms
    ]


@dataclass(frozen=True)
class Room:
    name: str
    brightness: float
    temperature_k: float
    width_m: float
    depth_m: float
    sensor: CameraSensor
    displays: tuple[DisplaySpec, ...] = ()

    @property
    def robot_xy(self) -> tuple[float, float]:
        return ROBOT_AT[0], self.depth_m / 2 + ROBOT_AT[1]


def rooms(rng: np.random.Generator, n_random: int, displays: bool = False) -> Iterator[Room]:
    """The apartment's five lights, then ``n_random`` random ones, each in a new room."""
    lights = [(f"apartment {n}", b, k) for n, b, k in apartment_lights()]
    for i in range(n_random):
        lights.append((f"random {i}", float(rng.uniform(0.6, 1.6)), float(rng.uniform(2700, 6500))))
    for name, b, k in lights:
        w, d = float(rng.uniform(7.5, 10.0)), float(rng.uniform(6.0, 8.0))
        shown = []
        if displays:
            shown = _displays(rng, w, d)
        sc = room_scenario(w, d, brightness=b, colour_temperature_k=k, displays=shown)
        yield Room(name, b, k, w, d, camera_in(sc, int(rng.integers(1 << 30))), sc.arena.displays)


def _displays(rng: np.random.Generator, w: float, d: float) -> list[dict[str, object]]:
    """A picture and a TV on the far wall, at random places and sizes."""
    out: list[dict[str, object]] = []
    for kind, (lo, hi) in (("picture", (0.6, 1.2)), ("tv", (0.8, 1.4))):
        height = float(rng.uniform(lo, hi))
        out.append(
            {
                "name": f"{kind}_1",
                "kind": kind,
                "at": [w - 0.06, float(rng.uniform(1.0, d - 1.0))],
                "facing_rad": math.pi,
                "width_m": float(rng.uniform(0.6, 1.4)),
                "height_m": height,
                "bottom_m": float(rng.uniform(0.3, 2.4 - height)),
                "people_shown": int(rng.integers(1, 3)),
            }
        )
    return out


@dataclass(frozen=True)
class Sample:
    frame: CameraFrame
    body: Body
    room: Room
    distance_m: float


def upper_body_z(body: Body) -> float:
    """Height a robot looks at to see a person's upper body [m]."""
    h, p = body.params.height_m, body.state.posture
    if p is Posture.STANDING:
        return 0.8 * h
    if p is Posture.SITTING:
        return 0.45 + 0.25 * h
    return (body.state.support_m or 0.0) + 0.2


def look_and_shoot(
    room: Room, bodies: list[Body], target: Body, t_s: float, level: bool = False
) -> CameraFrame:
    rx, ry = room.robot_xy
    dx, dy = target.state.x_m - rx, target.state.y_m - ry
    d = math.hypot(dx, dy)
    pan = math.atan2(dy, dx)
    tilt = 0.0 if level or d >= TILT_BELOW_M else math.atan2(upper_body_z(target) - 1.25, d)
    return shoot(room.sensor, bodies, (rx, ry, 0.0), pan_rad=pan, tilt_rad=tilt, t_s=t_s)


def random_person(
    rng: np.random.Generator,
    room: Room,
    distance_m: float,
    *,
    posture: Posture = Posture.STANDING,
    arm: ArmPose = ArmPose.DOWN,
    t_s: float = 0.0,
    colours: tuple[str, str] | None = None,
    facing_rad: float | None = None,
    name: str | None = None,
    garments: tuple[str, str] = ("long", "trousers"),
) -> Body:
    """A person ``distance_m`` from the robot, within 20 deg of the room's axis. Each gets a
    new identity unless ``name`` is given: the camera blurs a subject that moved since its
    last frame, and these people are placed, not walked. ``garments``: (sleeves, cut)."""
    rx, ry = room.robot_xy
    bearing = float(rng.uniform(-0.35, 0.35))
    x, y = rx + distance_m * math.cos(bearing), ry + distance_m * math.sin(bearing)
    up, lo = colours if colours is not None else tuple(rng.choice(BASIC, 2))
    support = float(rng.choice([0.0, 0.45])) if posture is Posture.LYING else None
    facing = float(rng.uniform(-math.pi, math.pi)) if facing_rad is None else facing_rad
    return still_body(
        x,
        y,
        facing,
        height_m=float(rng.uniform(1.5, 1.95)),
        upper=str(up),
        lower=str(lo),
        posture=posture,
        arm=arm,
        t_s=t_s,
        support_m=support,
        skin=str(rng.choice(["light", "medium", "olive", "brown", "dark"])),
        hair=str(rng.choice(["black", "brown", "blond", "grey"])),
        name=name or f"p{rng.integers(1 << 40)}",
        sleeves=garments[0],
        cut=garments[1],
    )


def person_samples(
    seed: int,
    per_room: int,
    n_random_rooms: int,
    *,
    min_m: float,
    max_m: float,
    postures: tuple[Posture, ...] = (Posture.STANDING,),
    level: bool = False,
    garments: bool = False,
) -> list[Sample]:
    """``per_room`` one-person frames in each room (the apartment's five lights and
    ``n_random_rooms`` random ones), distances uniform in ``[min_m, max_m]``. With
    ``garments`` each person's sleeves (even odds) and bottom (:data:`BOTTOM_ODDS`) are drawn
    on their own stream (:data:`GARMENT_STREAM`); without, long sleeves and trousers."""
    rng = np.random.default_rng(seed)
    kinds = np.random.default_rng([seed, GARMENT_STREAM])
    out = []
    for room in rooms(rng, n_random_rooms):
        for i in range(per_room):
            d = float(rng.uniform(min_m, max_m))
            worn = ("long", "trousers")
            if garments:
                worn = (str(kinds.choice(SLEEVES)), str(kinds.choice(BOTTOMS, p=BOTTOM_ODDS)))
            body = random_person(rng, room, d, posture=postures[i % len(postures)],
                                 garments=worn)  # fmt: skip
            frame = look_and_shoot(room, [body], body, 0.1 * (i + 1), level)
            out.append(Sample(frame, body, room, d))
    return out
