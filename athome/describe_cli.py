"""``athome describe IMAGE [--json]``: the people in a real photograph.

Registered under the ``athome.commands`` entry point group; the work is in
:mod:`skills.perception.photo.describe_image` (HOG bodies, Haar faces, clothing colours from the
box and face geometry; no pose model, so no keypoints). Exit 0 with the description (also
when nobody is found); 2 with one error line for a missing, unreadable, empty or non-image
file.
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


def _summary(path: Path, shape: tuple[int, ...], people: list[dict[str, Any]]) -> str:
    n = len(people)
    who = f"{n} {'person' if n == 1 else 'people'}"
    lines = [f"{path}: {shape[1]}x{shape[0]} px, {who} (no pose model: no keypoints)"]
    for i, p in enumerate(people, 1):
        x, y, w, h = p["box_xywh_px"]
        face = "face found" if p["face_found"] else "no face"
        shirt = p["shirt"]["name"] if p["shirt"] else "not visible"
        trousers = p["trousers"]["name"] if p["trousers"] else "not visible"
        lines.append(
            f"  person {i}: box ({x}, {y}, {w}, {h}) from {p['source']}, {face}, "
            f"shirt {shirt}, trousers {trousers}"
        )
    return "\n".join(lines)


def _handle(args: argparse.Namespace) -> int:
    import json

    from skills.perception.photo.describe_image import describe_image

    rgb = load_rgb(args.image)
    people = [d.to_dict() for d in describe_image(rgb)]
    if args.json:
        out = {
            "image": str(args.image),
            "width_px": int(rgb.shape[1]),
            "height_px": int(rgb.shape[0]),
            "detector": "opencv-hog+haar-frontalface",
            "pose_model": None,
            "people": people,
        }
        print(json.dumps(out))
    else:
        print(_summary(args.image, rgb.shape, people))
    return 0
