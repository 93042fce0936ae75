"""dlib's face encoder (the ``faces`` extra: ``dlib-bin`` and ``face-recognition-models``).

- **Detection**: dlib's HOG frontal face detector (``get_frontal_face_detector``, a HOG
  pyramid with a linear SVM, no model file), the image upsampled ``upsample`` times (1:
  faces down to ~40 px); detections with an SVM score below ``min_score`` (0.3) are dropped
  (on scikit-image's astronaut photo the helmet on her lap scores 0.12, her face 1.16).
  Callers may pass face boxes instead (OpenCV's Haar cascade in ``athome describe``, or the
  head box of a pose detection).
- **Alignment**: the 5-point shape predictor ``shape_predictor_5_face_landmarks.dat``
  (eye corners and nose) inside the box, which ``compute_face_descriptor`` uses to crop
  and align the 150 × 150 chip.
- **Encoding**: the ResNet ``dlib_face_recognition_resnet_model_v1.dat`` (a 29-layer ResNet
  trained with a metric loss on about 3 million faces), a 128-D vector; two faces of the same
  person are within 0.6 of each other, the threshold at which dlib reports 99.38 % on the
  LFW pairs benchmark (:data:`world_model.appearance.FACE_MATCH_DISTANCE`).

The model files ship inside the ``face_recognition_models`` package directory; its
``__init__`` imports the removed ``pkg_resources``, so the directory is found with
``importlib.util.find_spec`` without importing it. Nothing downloads at run time.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from skills.perception.faces.encoder import Box, Face
from world_model.appearance import FACE_MATCH_DISTANCE

SHAPE_MODEL = "shape_predictor_5_face_landmarks.dat"
RESNET_MODEL = "dlib_face_recognition_resnet_model_v1.dat"


class FaceModelMissing(RuntimeError):
    """dlib or a model file is not installed; the message says which and how to install."""


def models_dir() -> Path:
    """The ``models`` directory inside the installed ``face_recognition_models`` package."""
    spec = importlib.util.find_spec("face_recognition_models")
    if spec is None or not spec.submodule_search_locations:
        raise FaceModelMissing(
            "face-recognition-models is not installed (pip install -e '.[faces]')"
        )
    return Path(next(iter(spec.submodule_search_locations))) / "models"


class DlibFaceEncoder:
    """Faces and their 128-D encodings in RGB images (a :class:`~.encoder.FaceEncoder`)."""

    dimension = 128
    match_distance = FACE_MATCH_DISTANCE

    def __init__(
        self,
        model_dir: Path | None = None,
        upsample: int = 1,
        min_score: float = 0.3,
        jitters: int = 1,
    ) -> None:
        try:
            import dlib
        except ImportError as exc:
            raise FaceModelMissing("dlib is not installed (pip install -e '.[faces]')") from exc
        folder = models_dir() if model_dir is None else Path(model_dir)
        paths = {name: folder / name for name in (SHAPE_MODEL, RESNET_MODEL)}
        for path in paths.values():
            if not path.is_file():
                raise FaceModelMissing(f"face model file missing: {path}")
        try:
            self._shape = dlib.shape_predictor(str(paths[SHAPE_MODEL]))
            self._net = dlib.face_recognition_model_v1(str(paths[RESNET_MODEL]))
        except RuntimeError as exc:  # a truncated or corrupt file
            raise FaceModelMissing(f"face model file unreadable: {folder} ({exc})") from exc
        self._dlib: Any = dlib
        self._detector: Any = None
        self.upsample = upsample
        self.min_score = min_score
        self.jitters = jitters

    def detect(self, rgb: np.ndarray) -> list[tuple[Box, float]]:
        """Face boxes (x, y, w, h) [px] and SVM scores by dlib's HOG detector, best first."""
        if self._detector is None:
            self._detector = self._dlib.get_frontal_face_detector()
        img = np.ascontiguousarray(rgb)
        rects, scores, _ = self._detector.run(img, self.upsample, self.min_score)
        out = []
        h, w = img.shape[:2]
        for r, s in zip(rects, scores, strict=True):
            x0, y0 = max(0, r.left()), max(0, r.top())
            x1, y1 = min(w, r.right() + 1), min(h, r.bottom() + 1)
            if x1 > x0 and y1 > y0:
                out.append(((x0, y0, x1 - x0, y1 - y0), float(s)))
        return sorted(out, key=lambda bs: -bs[1])

    def encode(self, rgb: np.ndarray, box: Box) -> np.ndarray:
        """The 128-D encoding of the face in ``box`` (x, y, w, h) [px]."""
        img = np.ascontiguousarray(rgb, dtype=np.uint8)
        x, y, w, h = (int(round(v)) for v in box)
        rect = self._dlib.rectangle(x, y, x + w - 1, y + h - 1)
        shape = self._shape(img, rect)
        return np.array(self._net.compute_face_descriptor(img, shape, self.jitters))

    def faces(self, rgb: np.ndarray, boxes: Sequence[Box] | None = None) -> list[Face]:
        if boxes is None:
            return [Face(b, self.encode(rgb, b), s) for b, s in self.detect(rgb)]
        return [Face(tuple(int(v) for v in b), self.encode(rgb, b)) for b in boxes]  # type: ignore[arg-type]
