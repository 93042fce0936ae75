"""sim_localisation: how far the simulated robot's believed pose is from the truth.

The robot drives a tour of the apartment's rooms through the port (``base.navigate_to``),
and ``base.pose()`` is compared with the true pose at 10 Hz. Figures: RMS, 95th percentile and
largest position error [m], the same for the heading [deg], and the time over which the
position error decorrelates to 1/e while driving [s]. The goal is AMCL on a good map: a few
centimetres and a degree or two, correlated over seconds.
"""

from __future__ import annotations

import math

import numpy as np

from benchmarks.common import Figure
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.scenario.loader import SCENARIO_DIR, load_scenario
from sim_adapters.sim.world import SimWorld, WorldConfig
from world_model.geometry import Pose2D

TOUR = ("living_room", "kitchen", "bedroom", "beverage_table", "hallway", "living_room")


def tour_errors(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Errors ``(N, 3)`` (x, y [m], heading [rad]) at 10 Hz, and whether the robot was
    driving at each sample ``(N,)``."""
    sc = load_scenario(SCENARIO_DIR / "apartment.yaml").model_copy(update={"people": []})
    world = SimWorld(sc, seed, config=WorldConfig(lazy_sensor_idle_s=1.0))
    robot = SimRobot(world)
    base = robot.base
    assert base is not None
    rows = []
    for name in TOUR:
        handle = base.navigate_to(Pose2D(*world.place_xyth(name)))
        end = world.t_s + 90.0
        while not handle.status.done and world.t_s < end:
            world.run_for(0.1)
            x, y, th = world.robot_xyth()
            b = base.pose()
            v, _ = world.robot_speed()
            rows.append((b.x_m - x, b.y_m - y, math.remainder(b.theta_rad - th, math.tau), v))
    a = np.asarray(rows)
    return a[:, :3], np.abs(a[:, 3]) > 0.05


def decorrelation_s(e: np.ndarray, dt_s: float = 0.1) -> float:
    """First lag [s] at which the autocorrelation of ``e`` falls below 1/e."""
    e = e - e.mean()
    denom = float(np.dot(e, e))
    for lag in range(1, len(e) // 2):
        if float(np.dot(e[:-lag], e[lag:])) / denom < 1.0 / math.e:
            return lag * dt_s
    return math.inf


def run(repeats: int = 3) -> list[Figure]:
    pos, head, corr = [], [], []
    for seed in range(1, 1 + max(1, repeats)):
        err, driving = tour_errors(seed)
        pos.append(np.hypot(err[:, 0], err[:, 1]))
        head.append(np.degrees(np.abs(err[:, 2])))
        drv = err[driving]
        corr.append(decorrelation_s(drv[:, 0]))
    p, h = np.concatenate(pos), np.concatenate(head)
    rms_m = math.sqrt(float(np.mean(p**2)))
    rms_deg = math.sqrt(float(np.mean(h**2)))
    detail = {"samples": int(p.size), "seeds": len(pos)}
    return [
        Figure("sim_localisation_position_rms", rms_m, "0.02-0.06 m", 0.02 <= rms_m <= 0.06, "m",
               {**detail, "p95_m": round(float(np.percentile(p, 95)), 4),
                "max_m": round(float(p.max()), 4)}),
        Figure("sim_localisation_heading_rms", rms_deg, "0.5-2 deg", 0.5 <= rms_deg <= 2.0, "deg",
               {**detail, "p95_deg": round(float(np.percentile(h, 95)), 3),
                "max_deg": round(float(h.max()), 3)}),
        Figure("sim_localisation_correlation", float(np.median(corr)), "1-10 s while driving",
               all(1.0 <= c <= 10.0 for c in corr), "s",
               {"per_seed_s": [round(c, 1) for c in corr]}),
    ]  # fmt: skip


BENCHMARKS = {"sim_localisation": run}
