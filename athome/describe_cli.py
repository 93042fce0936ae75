"""``athome describe IMAGE [--json]``: the people in a real photograph.

Registered under the ``athome.commands`` entry point group; the work is in
:mod:`skills.perception.photo.describe_image` (HOG bodies, Haar faces, clothing colours from the
box and face geometry); with mediapipe installed (``make pose``) BlazePose's keypoints
mapped to COCO-18 (:mod:`skills.perception.photo.blazepose`) and the keypoint clothing
regions, unless ``--no-pose``. With ``--known DIR`` (the ``faces``
extra) each face is named from DIR's person sub-folders by
:mod:`skills.perception.photo.known_faces`. Exit 0 with the description (also when nobody is
found); 2 with one error line for a missing, unreadable, empty or non-image file, a known
folder without faces, or dlib or a face model file missing.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "describe", help="find people in a photograph: boxes, faces, shirt and trouser colours"
    )
    p.add_argument("image", type=Path, metavar="IMAGE", help="a photograph (JPEG, PNG, ...)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--no-pose",
        action="store_true",
        help="do not use mediapipe's BlazePose even when installed (HOG and faces only)",
    )
    p.add_argument(
        "--known",
        type=Path,
        metavar="DIR",
        help="name faces: DIR has one sub-folder of photos per person (the folder name is the "
        "name); needs the faces extra",
    )
    p.set_defaults(handler=_handle)


def load_rgb(path: Path) -> Any:
    """The image at ``path`` as (H, W, 3) uint8 RGB; CliError (exit 2) naming the problem."""
    import cv2
    import numpy as np

    from executive.cli import EXIT_USAGE, CliError

    if not path.exists():
        raise CliError(f"{path}: no such file", EXIT_USAGE)
    if path.is_dir():
        raise CliError(f"{path}: is a directory, not an image", EXIT_USAGE)
    if not path.is_file():  # reading a FIFO would wait for a writer, a device may never end
        what = "a named pipe (FIFO)" if path.is_fifo() else "not a regular file"
        raise CliError(f"{path}: is {what}, not an image", EXIT_USAGE)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise CliError(f"{path}: cannot read ({exc.strerror or exc})", EXIT_USAGE) from exc
    if not data:
        raise CliError(f"{path}: empty file, not an image", EXIT_USAGE)
    bgr = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_COLOR)
    if bgr is None or bgr.size == 0:
        raise CliError(f"{path}: not an image OpenCV can decode", EXIT_USAGE)
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def _summary(
    path: Path, shape: tuple[int, ...], people: list[dict[str, Any]], pose: str | None
) -> str:
    n = len(people)
    who = f"{n} {'person' if n == 1 else 'people'}"
    model = "no pose model: no keypoints" if pose is None else "keypoints from BlazePose"
    lines = [f"{path}: {shape[1]}x{shape[0]} px, {who} ({model})"]
    for i, p in enumerate(people, 1):
        x, y, w, h = p["box_xywh_px"]
        face = "face found" if p["face_found"] else "no face"

        shirt = p["shirt"]["name"] if p["shirt"] else "not visible"
        trousers = p["trousers"]["name"] if p["trousers"] else "not visible"
        if p.get("face_name") is not None:
            face += f" ({p['face_name']}, distance {p['face_distance']:.2f})"
        if p["keypoints"] is not None:
            face += f", {sum(1 for k in p['keypoints'] if k[2] > 0)} keypoints"
        lines.append(
            f"  person {i}: box ({x}, {y}, {w}, {h}) from {p['source']}, {face}, "
            f"shirt {shirt}, trousers {trousers}"
        )
    return "\n".join(lines)


def _handle(args: argparse.Namespace) -> int:
    import json

    from skills.perception.photo.blazepose import load_blazepose
    from skills.perception.photo.describe_image import describe_image

    rgb = load_rgb(args.image)
    pose = None if args.no_pose else load_blazepose()
    described = describe_image(rgb, pose=pose)
    people = [d.to_dict() for d in described]
    for p in people:
        p["face_name"] = p["face_distance"] = None
    if args.known is not None:
        _name_faces(args.known, rgb, described, people)
    if args.json:
        out = {
            "image": str(args.image),
            "width_px": int(rgb.shape[1]),
            "height_px": int(rgb.shape[0]),
            "detector": "opencv-hog+haar-frontalface",
            "pose_model": None if pose is None else pose.name,
            "face_encoder": None if args.known is None else "dlib-resnet-v1 (match < 0.6)",
            "people": people,
        }
        print(json.dumps(out))
    else:
        print(_summary(args.image, rgb.shape, people, None if pose is None else pose.name))
    return 0


def _name_faces(known_dir: Path, rgb: Any, described: list[Any], people: list[dict]) -> None:  # type: ignore[type-arg]
    """Fill ``face_name`` / ``face_distance`` from the people in ``known_dir``."""
    import sys

    from executive.cli import EXIT_USAGE, CliError
    from skills.perception.faces.dlib_encoder import DlibFaceEncoder, FaceModelMissing
    from skills.perception.photo.known_faces import KnownFacesError, load_known, name_faces

    try:
        encoder = DlibFaceEncoder()
        known = load_known(known_dir, encoder, load_rgb)
    except (FaceModelMissing, KnownFacesError) as exc:
        raise CliError(str(exc), EXIT_USAGE) from exc
    for line in known.skipped:
        print(f"warning: {line}", file=sys.stderr)
    matches = name_faces(rgb, [d.face for d in described], encoder, known.gallery)
    for p, m in zip(people, matches, strict=True):
        if m is not None:
            p["face_name"] = m.name
            p["face_distance"] = round(m.distance, 3) if m.distance != float("inf") else None
