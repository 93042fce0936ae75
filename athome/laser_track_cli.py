"""``athome laser-track`` and ``athome laser-eval``: the laser people tracker on a bag, and
issue 11's figures of the shipped detectors on the real test files.

``athome laser-track BAG --topic TOPIC [--out FILE.csv]`` reads every ``sensor_msgs/LaserScan``
of ``TOPIC`` from a ROS 1 or ROS 2 bag (:mod:`executive.bags`), scores its segments with the
shipped leg model (:data:`TRACK_KIND`), pairs legs into people
(:func:`skills.perception.laser.laser_people.pair_legs`), tracks them
(:class:`skills.perception.laser.laser_tracker.LaserTracker`) and writes one CSV row
``stamp_ns,track_id,x_m,y_m`` per reported track and scan, in the scan's frame (to ``--out``,
written whole only once every scan is done, else to stdout). A missing or corrupt bag, a
missing topic or a missing model gives one line and exit 2.

``athome laser-eval [--data DIR] [--json] [--plot FILE.png]`` prints the benchmark object
(:func:`sim_adapters.sim.realism.laser_eval.evaluate`: laser_f1_leg_gdif, laser_f1_leg_arras,
laser_f1_leg_cnn, laser_f1_person_tracked, laser_gdif_ms_per_scan,
laser_walking_aid_accuracy), as one JSON object last (``--json``: only
that).
"""

from __future__ import annotations

import argparse
import io
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

TRACK_KIND = "arras_ctx"


def register(subparsers: Any) -> None:
    p = subparsers.add_parser("laser-track", help="track people in a bag's laser scans (CSV)")
    p.add_argument("bag", type=Path, help="a ROS 1 .bag file or a ROS 2 bag directory")
    p.add_argument("--topic", required=True, help="the sensor_msgs/LaserScan topic")
    p.add_argument("--out", type=Path, default=None, help="CSV file (default: stdout)")
    p.set_defaults(handler=_handle_track)


def register_eval(subparsers: Any) -> None:
    p = subparsers.add_parser("laser-eval", help="issue 11's laser figures on the real test files")
    p.add_argument("--data", type=Path, default=None, help="the leg_tracker recordings directory")
    p.add_argument("--json", action="store_true", help="print only the JSON object")
    p.add_argument("--plot", type=Path, default=None, help="write the precision-recall PNG")
    p.set_defaults(handler=_handle_eval)


def track_rows(scans: list, kind: str = TRACK_KIND) -> list[tuple[int, int, float, float]]:
    """``(stamp_ns, track_id, x_m, y_m)`` of every reported track of every scan, in order.

    A stamp going backwards (a bag out of order) starts a new tracker; its ids are shifted
    past every id reported so far, so one CSV never gives two people the same id."""
    from skills.perception.laser.laser_legs import detect_legs, load_leg_model
    from skills.perception.laser.laser_people import pair_legs
    from skills.perception.laser.laser_tracker import LaserTracker

    model = load_leg_model(kind)
    tracker = LaserTracker()
    rows: list[tuple[int, int, float, float]] = []
    last = None
    offset = top = 0  # ids of the current tracker are shifted by offset; top: largest so far
    for sc in scans:
        if last is not None and sc.stamp_s < last:  # a bag out of order: start over
            tracker = LaserTracker()
            offset = top
        last = sc.stamp_s
        xy, score = detect_legs(sc.ranges_m, sc.angles_rad(), sc.range_min_m, sc.range_max_m,
                                model, kind)  # fmt: skip
        legs = score >= model.threshold_score
        people = pair_legs(xy[legs], score[legs])
        rep = tracker.step(sc.stamp_s, people.xy_m, people.scores)
        stamp_ns = round(sc.stamp_s * 1e9)
        rows += [(stamp_ns, offset + int(i), float(p[0]), float(p[1]))
                 for i, p in zip(rep.ids, rep.xy_m, strict=True)]  # fmt: skip
        top = max(top, offset + max((int(i) for i in rep.ids), default=0))
    return rows


def _handle_track(args: argparse.Namespace) -> int:
    from executive.bags import BagError, read_laser_scans
    from executive.cli import EXIT_USAGE, CliError
    from skills.perception.laser.laser_boost import ModelError

    try:
        scans = read_laser_scans(args.bag, args.topic)
        rows = track_rows(scans)
    except (BagError, ModelError) as e:
        raise CliError(f"laser-track: {e}", EXIT_USAGE) from e
    buf = io.StringIO()
    buf.write("stamp_ns,track_id,x_m,y_m\n")
    for stamp, tid, x, y in rows:
        buf.write(f"{stamp},{tid},{x:.4f},{y:.4f}\n")
    if args.out is None:
        sys.stdout.write(buf.getvalue())
        return 0
    out = Path(args.out)
    if not out.parent.is_dir():
        raise CliError(f"laser-track: no directory {out.parent} for {out}", EXIT_USAGE)
    fd, tmp = tempfile.mkstemp(dir=out.parent, prefix=f".{out.name}.", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(buf.getvalue())
    os.replace(tmp, out)
    print(f"laser-track: {len(scans)} scans, {len({r[1] for r in rows})} tracks, "
          f"{len(rows)} rows -> {out}")  # fmt: skip
    return 0


def _handle_eval(args: argparse.Namespace) -> int:
    from executive.bags import BagError
    from executive.cli import EXIT_USAGE, CliError
    from sim_adapters.sim.realism.laser_eval import evaluate, plot_pr, pr_curves
    from sim_adapters.sim.realism.leg_samples import TEST_FILES, cluster_samples, read_files
    from sim_adapters.sim.realism.real_set import find_data_dir
    from skills.perception.laser.laser_boost import ModelError

    data = args.data or find_data_dir(Path(__file__).resolve().parents[1])
    if data is None or not Path(data).is_dir():
        raise CliError(f"laser-eval: no recordings directory {data or 'shared/data/leg_tracker'}",
                       EXIT_USAGE)  # fmt: skip
    try:
        scans = read_files(Path(data), TEST_FILES)
        te = cluster_samples(scans)
        figs: dict[str, Any] = evaluate(scans, te)
        if args.plot is not None:
            plot_pr(pr_curves(scans, te), str(args.plot))
    except (BagError, ModelError) as e:
        raise CliError(f"laser-eval: {e}", EXIT_USAGE) from e
    if not args.json:
        for name, f in figs.items():
            value = "n/a" if f["value"] is None else f"{f['value']:g}"
            print(f"{name}: {value} (goal {f.get('goal', '-')}, {'ok' if f['ok'] else 'missed'})")
    print(json.dumps(figs, sort_keys=True))
    return 0
