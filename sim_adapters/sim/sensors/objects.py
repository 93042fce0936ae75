"""The camera's object-detector node: drinks standing on furniture, as a trained detector
(a YOLO-style network fine-tuned on the competition's objects) would report them.

Like the keypoints standing in for a pose network, the detections are drawn from the truth
with the failure modes of a real detector, never handed over as truth:

- **Size**: an object under :data:`MIN_HEIGHT_PX` tall in the image is never found; the
  chance rises to :data:`P_DETECT` at :data:`FULL_HEIGHT_PX`.
- **Occlusion**: the object's front is sampled on a 3 x 5 grid against the rendered depth
  (people, furniture and walls in front of it); the chance falls with the visible share
  (``share ** 1.5``) and nothing under :data:`MIN_VISIBLE` is found.
- **Confusion**: the label is right with a chance rising from :data:`P_RIGHT_SMALL` (small in
  the image) to :data:`P_RIGHT_LARGE`; otherwise another class the detector knows
  (:data:`DETECTOR_CLASSES` and the arena's drinks); wrong labels score lower on average,
  but the score ranges overlap.
- **False positives**: with :data:`P_FALSE_POSITIVE` per frame a box of a random class
  somewhere on a piece of furniture in view.
- **Box noise**: every edge moves by :data:`BOX_NOISE_PX` (sd).

The detector sees drinks only: the arena's ``drinks`` (name, the furniture they stand on and
where). They are :data:`DRINK_SIZE_M` boxes on the furniture's top; the renderer does not draw
them (at this camera's resolution a drink is a few pixels of the half-resolution arena
render), so the detector's boxes are the robot's only view of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from executive.port import CameraIntrinsics, ObjectDetection
from sim_adapters.sim.scenario.schema import ArenaSpec
from sim_adapters.sim.sensors.render import View

DRINK_SIZE_M = (0.07, 0.07, 0.20)
"""Width, depth and height of a drink (a bottle, can or carton) [m]."""
MIN_HEIGHT_PX = 8.0
FULL_HEIGHT_PX = 24.0
P_DETECT = 0.95
MIN_VISIBLE = 0.3
P_RIGHT_SMALL = 0.70
P_RIGHT_LARGE = 0.95
RIGHT_LABEL_HEIGHT_PX = 40.0
"""At this box height [px] a label is right with :data:`P_RIGHT_LARGE`."""
P_FALSE_POSITIVE = 0.02
BOX_NOISE_PX = 1.5
OCCLUDED_BY_M = 0.04
"""A sample point is hidden when the rendered depth is this much nearer than it [m]."""
DETECTOR_CLASSES = (
    "water", "cola", "milk", "orange juice", "apple juice", "iced tea", "lemonade", "beer",
    "soda", "wine",
)  # fmt: skip
"""Classes the simulated detector knows besides the arena's drinks (its confusions)."""


@dataclass(frozen=True, slots=True)
class _Object:
    label: str
    corners_m: np.ndarray  # (8, 3) map frame
    front_m: np.ndarray  # (15, 3) sample points through the box's middle


def _drinks(arena: ArenaSpec) -> list[_Object]:
    tops = {f.name: f.height_m for f in arena.furniture}
    w, d, h = DRINK_SIZE_M
    out = []
    for drink in arena.drinks:
        z0 = tops.get(drink.on, 0.0)
        x, y = float(drink.at[0]), float(drink.at[1])
        xs, ys, zs = np.meshgrid([x - w / 2, x + w / 2], [y - d / 2, y + d / 2], [z0, z0 + h])
        corners = np.column_stack([xs.ravel(), ys.ravel(), zs.ravel()])
        gz, gs = np.meshgrid(np.linspace(z0 + 0.1 * h, z0 + 0.9 * h, 5), [-0.3, 0.0, 0.3])
        out.append(_Object(drink.name, corners, np.column_stack(
            [np.full(gz.size, x), np.full(gz.size, y), gz.ravel()]
        ) + np.column_stack([gs.ravel() * w, np.zeros(gz.size), np.zeros(gz.size)])))  # fmt: skip
    return out


class ObjectDetector:
    """Detections of the arena's drinks in a rendered frame (see the module docstring)."""

    def __init__(self, arena: ArenaSpec, k: CameraIntrinsics, rng: np.random.Generator) -> None:
        self.k = k
        self.rng = rng
        self.objects = _drinks(arena)
        names = [o.label for o in self.objects]
        self.classes = tuple(dict.fromkeys([*names, *DETECTOR_CLASSES]))
        self._tops = [
            (np.asarray(f.polygon(), dtype=np.float64), f.height_m)
            for f in arena.furniture
            if f.name in {d.on for d in arena.drinks}
        ]

    def _project(self, view: View, pts: np.ndarray) -> np.ndarray:
        """(N, 3) map points -> (N, 3) ``(u_px, v_px, z_m)``; z <= 0 behind the camera."""
        vc = (pts - view.position_m[None, :]) @ view.rotation
        z = vc[:, 2]
        zs = np.where(z > 1e-3, z, 1e-3)
        k = self.k
        return np.column_stack(
            [k.fx_px * vc[:, 0] / zs + k.cx_px, k.fy_px * vc[:, 1] / zs + k.cy_px, z]
        )

    def detect(self, view: View, depth_m: np.ndarray) -> tuple[ObjectDetection, ...]:
        """This frame's detections, given the rendered (noise-free) depth image."""
        if not self.objects:
            return ()
        rng = self.rng
        h_img, w_img = depth_m.shape
        out: list[ObjectDetection] = []
        for obj in self.objects:
            c = self._project(view, obj.corners_m)
            if (c[:, 2] <= 0.1).any():
                continue
            x0, y0 = float(c[:, 0].min()), float(c[:, 1].min())
            x1, y1 = float(c[:, 0].max()), float(c[:, 1].max())
            if x1 < 0 or y1 < 0 or x0 >= w_img or y0 >= h_img:
                continue
            f = self._project(view, obj.front_m)
            u, v = np.rint(f[:, 0]).astype(int), np.rint(f[:, 1]).astype(int)
            inside = (u >= 0) & (u < w_img) & (v >= 0) & (v < h_img)
            seen = np.zeros(len(u), dtype=bool)
            seen[inside] = depth_m[v[inside], u[inside]] >= f[inside, 2] - OCCLUDED_BY_M
            share = float(seen.mean())
            height = y1 - y0
            if share < MIN_VISIBLE or height < MIN_HEIGHT_PX:
                continue
            size = min(1.0, (height - MIN_HEIGHT_PX) / (FULL_HEIGHT_PX - MIN_HEIGHT_PX))
            if rng.random() >= P_DETECT * size * share**1.5:
                continue
            good = min(
                1.0, max(0.0, (height - MIN_HEIGHT_PX) / (RIGHT_LABEL_HEIGHT_PX - MIN_HEIGHT_PX))
            )
            p_right = P_RIGHT_SMALL + (P_RIGHT_LARGE - P_RIGHT_SMALL) * good
            if rng.random() < p_right:
                label, score = obj.label, 0.45 + 0.5 * float(rng.beta(4.0, 2.0))
            else:
                others = [c for c in self.classes if c != obj.label]
                label, score = str(rng.choice(others)), 0.3 + 0.45 * float(rng.beta(2.0, 3.0))
            out.append(
                ObjectDetection(label, round(score, 3), self._box(x0, y0, x1, y1, w_img, h_img))
            )
        if self._tops and rng.random() < P_FALSE_POSITIVE:
            fp = self._false_positive(view, w_img, h_img)
            if fp is not None:
                out.append(fp)
        return tuple(out)

    def _box(
        self, x0: float, y0: float, x1: float, y1: float, w: int, h: int
    ) -> tuple[float, float, float, float]:
        e = self.rng.normal(0.0, BOX_NOISE_PX, 4)
        x0, x1 = max(0.0, x0 + e[0]), min(float(w - 1), x1 + e[1])
        y0, y1 = max(0.0, y0 + e[2]), min(float(h - 1), y1 + e[3])
        return (
            round(x0, 1),
            round(y0, 1),
            round(max(1.0, x1 - x0), 1),
            round(max(1.0, y1 - y0), 1),
        )

    def _false_positive(self, view: View, w: int, h: int) -> ObjectDetection | None:
        """A box of a random class standing somewhere on a piece's top, if that is in view."""
        rng = self.rng
        poly, top = self._tops[int(rng.integers(len(self._tops)))]
        lo, hi = poly.min(axis=0), poly.max(axis=0)
        x, y = rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1])
        wd, _, ht = DRINK_SIZE_M
        c = self._project(view, np.array([[x - wd / 2, y, top], [x + wd / 2, y, top + ht]]))
        if (c[:, 2] <= 0.1).any():
            return None
        x0, x1 = sorted(c[:, 0].tolist())
        y0, y1 = sorted(c[:, 1].tolist())
        if x1 < 0 or y1 < 0 or x0 >= w or y0 >= h or y1 - y0 < MIN_HEIGHT_PX:
            return None
        label = str(rng.choice(self.classes))
        return ObjectDetection(
            label, round(0.3 + 0.25 * float(rng.random()), 3), self._box(x0, y0, x1, y1, w, h)
        )
