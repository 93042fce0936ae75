"""Looking at the simulator: camera images with keypoints drawn, depth, and a top view with the
laser scan, written as PNG files so a person can check the sensor models by eye."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
from matplotlib.figure import Figure

from executive.port import CameraFrame, LaserScan
from executive.report import draw_arena
from executive.topview import plain_label
from sim_adapters.sim.scenario import load_scenario, resolve_scenario
from sim_adapters.sim.world import SimWorld

#: OpenPose COCO-18 limbs (pairs of keypoint indices) for drawing.
COCO18_LIMBS: tuple[tuple[int, int], ...] = (
    (1, 2), (2, 3), (3, 4), (1, 5), (5, 6), (6, 7), (1, 8), (8, 9), (9, 10), (1, 11), (11, 12),
    (12, 13), (1, 0), (0, 14), (14, 16), (0, 15), (15, 17),
)  # fmt: skip
MIN_CONFIDENCE = 0.1
SCALE = 2  # images are small (320x240): draw them twice as large


def laser_points_map(scan: LaserScan) -> np.ndarray:
    """Measured returns of a scan (``valid_mask``: no zeros, error codes or infinities) as
    (N, 2) map-frame points [m]."""
    ok = scan.valid_mask()
    r = scan.ranges_m[ok].astype(np.float64)
    a = scan.angles_rad()[ok]
    pts = np.stack([r * np.cos(a), r * np.sin(a), np.zeros_like(r), np.ones_like(r)])
    return (scan.sensor_pose.matrix() @ pts)[:2].T


def rgb_with_keypoints(frame: CameraFrame) -> np.ndarray:
    """BGR image (for cv2.imwrite), enlarged, with each detection's skeleton drawn."""
    img = cv2.resize(frame.rgb, None, fx=SCALE, fy=SCALE, interpolation=cv2.INTER_NEAREST)
    img = cv2.cvtColor(img, cv2.COLOR_RGB2BGR)
    for person in frame.keypoints:
        ok = person[:, 2] >= MIN_CONFIDENCE
        pts = np.round(person[:, :2] * SCALE).astype(int)
        for a, b in COCO18_LIMBS:
            if ok[a] and ok[b]:
                cv2.line(img, tuple(pts[a]), tuple(pts[b]), (0, 255, 255), 1, cv2.LINE_AA)
        for i in np.flatnonzero(ok):
            c = float(person[i, 2])
            colour = (0, int(255 * c), int(255 * (1 - c)))
            cv2.circle(img, tuple(pts[i]), 3, colour, -1, cv2.LINE_AA)
    return img


def depth_colour(frame: CameraFrame, max_m: float | None = None) -> np.ndarray:
    """BGR false-colour depth (near = warm), holes black, enlarged."""
    d = frame.depth_m
    finite = np.isfinite(d)
    top = max_m if max_m is not None else (float(d[finite].max()) if finite.any() else 1.0)
    scaled = np.zeros(d.shape, dtype=np.uint8)
    scaled[finite] = np.clip(255.0 * (1.0 - d[finite] / max(top, 1e-6)), 1, 255).astype(np.uint8)
    img = cv2.applyColorMap(scaled, cv2.COLORMAP_TURBO)
    img[~finite] = 0
    return cv2.resize(img, None, fx=SCALE, fy=SCALE, interpolation=cv2.INTER_NEAREST)


def topview(world: SimWorld, scan: LaserScan | None, frame: CameraFrame | None) -> Figure:
    """The arena, people (with headings), the robot, laser returns and the camera's view."""
    fig = Figure(figsize=(8, 6), dpi=110)
    ax = fig.add_subplot(1, 1, 1)
    arena = world.describe()
    draw_arena(ax, arena, {name: d.is_open for name, d in world.doors.items()})
    for p in world.present_people():
        ax.add_patch(_circle(p.x_m, p.y_m, 0.22, "#d95f02"))
        ax.arrow(p.x_m, p.y_m, 0.35 * math.cos(p.theta_rad), 0.35 * math.sin(p.theta_rad),
                 width=0.02, color="#d95f02", zorder=9)  # fmt: skip
        ax.annotate(plain_label(p.spec.name), (p.x_m, p.y_m), xytext=(5, 5),
                    textcoords="offset points", fontsize=7, color="#d95f02", zorder=9)  # fmt: skip
    x, y, th = world.robot_xyth()
    ax.add_patch(_circle(x, y, world.robot_radius_m, "#1b9e77"))
    ax.arrow(x, y, 0.4 * math.cos(th), 0.4 * math.sin(th), width=0.03, color="#1b9e77", zorder=9)
    if scan is not None:
        pts = laser_points_map(scan)
        ax.plot(pts[:, 0], pts[:, 1], ".", markersize=1.5, color="#e7298a", zorder=10,
                label=f"laser ({len(pts)} returns)")  # fmt: skip
    if frame is not None:
        _draw_frustum(ax, frame)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    name = plain_label(arena.get("name", "scenario"))
    ax.set_title(f"{name} at t = {world.t_s:.1f} s (seed {world.seed})")
    if scan is not None or frame is not None:
        ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    return fig


def _circle(x: float, y: float, r: float, colour: str):  # type: ignore[no-untyped-def]
    from matplotlib.patches import Circle

    return Circle((x, y), r, facecolor=colour, edgecolor="black", linewidth=0.5, alpha=0.8,
                  zorder=9)  # fmt: skip


def _draw_frustum(ax, frame: CameraFrame, reach_m: float = 4.0) -> None:  # type: ignore[no-untyped-def]
    k = frame.intrinsics
    m = frame.camera_pose.matrix()
    corners = []
    for u in (0.0, k.width_px - 1.0):
        ray = np.array([(u - k.cx_px) / k.fx_px, 0.0, 1.0])
        ray = m[:3, :3] @ (ray / np.linalg.norm(ray))
        corners.append(m[:3, 3] + reach_m * ray)
    o = m[:3, 3]
    for c in corners:
        ax.plot([o[0], c[0]], [o[1], c[1]], "--", color="#7570b3", linewidth=0.8, zorder=10)
    ax.plot([], [], "--", color="#7570b3", linewidth=0.8, label="camera field of view")


def write_views(scenario: str | Path, *, seed: int, at_s: float, out_dir: Path) -> list[Path]:
    """Run the scenario (the robot standing at its start) to ``at_s`` and write the views."""
    spec = load_scenario(resolve_scenario(scenario))
    world = SimWorld(spec, seed)
    world.advance_to(at_s)
    laser = getattr(world, "laser", None)
    camera = getattr(world, "camera", None)
    scan = laser.sensor.capture(world, world.t_s) if laser is not None else None
    frame = camera.sensor.capture(world, world.t_s) if camera is not None else None
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    if frame is not None:
        rgb = cv2.resize(frame.rgb, None, fx=SCALE, fy=SCALE, interpolation=cv2.INTER_NEAREST)
        for name, img in (("rgb_keypoints.png", rgb_with_keypoints(frame)),
                          ("rgb.png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)),
                          ("depth.png", depth_colour(frame))):  # fmt: skip
            path = out_dir / name
            if not cv2.imwrite(str(path), img):
                raise ValueError(f"{path}: could not write the image")
            written.append(path)
    path = out_dir / "topview.png"
    topview(world, scan, frame).savefig(path)
    written.append(path)
    return written
