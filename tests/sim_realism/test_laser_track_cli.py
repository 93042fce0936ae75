"""``athome laser-track`` on a real recording (and a corrupted copy), ``athome laser-eval``
without recordings, and the tracked person figures on a small real sequence."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from executive.cli import main


def test_laser_track_writes_tracks_of_the_walking_person(
    data_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from sim_adapters.sim.realism.real_set import labelled_bag

    bag = data_dir / "positive_2_extracted.bag"
    out = tmp_path / "tracks.csv"
    assert main(["laser-track", str(bag), "--topic", "/training_scan", "--out", str(out)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert rows and list(rows[0]) == ["stamp_ns", "track_id", "x_m", "y_m"]
    stamps = np.array([int(r["stamp_ns"]) for r in rows])
    assert np.all(np.diff(stamps) >= 0)
    # most labelled people have a track within 0.5 m at their scan's stamp
    by_stamp: dict[int, list[tuple[float, float]]] = {}
    for r in rows:
        by_stamp.setdefault(int(r["stamp_ns"]), []).append((float(r["x_m"]), float(r["y_m"])))
    near = []
    for ls in labelled_bag(bag):
        if not ls.people:
            continue
        person = ls.people[0].mean(axis=0)
        tracks = np.array(by_stamp.get(round(ls.scan.stamp_s * 1e9), np.zeros((0, 2))))
        near.append(bool(tracks.size) and np.hypot(*(tracks - person).T).min() < 0.5)
    assert np.mean(near) > 0.6


def test_laser_track_bad_bags_are_one_line_exit_2(
    data_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = data_dir / "positive_2_extracted.bag"
    broken = tmp_path / "broken.bag"
    broken.write_bytes(bag.read_bytes()[:100_000])
    out = tmp_path / "keep.csv"
    out.write_text("saved\n")
    for args, words in (
        ([str(tmp_path / "none.bag"), "--topic", "/scan"], "no such bag"),
        ([str(broken), "--topic", "/training_scan"], "not a readable"),
        ([str(bag), "--topic", "/nope"], "no topic /nope"),
    ):
        assert main(["laser-track", *args, "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert words in err and "\n" not in err
    assert out.read_text() == "saved\n"  # never damaged


def test_laser_eval_without_recordings_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["laser-eval", "--data", str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err.strip()
    assert "no recordings directory" in err and "\n" not in err


def test_tracking_raises_person_recall_on_a_real_sequence(data_dir: Path) -> None:
    from sim_adapters.sim.realism.laser_eval import person_figures
    from sim_adapters.sim.realism.leg_samples import cluster_samples
    from sim_adapters.sim.realism.real_set import labelled_bag
    from skills.perception.laser.laser_legs import load_leg_model

    scans = labelled_bag(data_dir / "positive_6_extracted.bag")[:80]
    te = cluster_samples(scans)
    model = load_leg_model("arras_ctx")
    figs = person_figures(scans, te, model.score(te.features("arras_ctx")), model.threshold_score)
    single, tracked = figs["single"]["0.5"], figs["tracked"]["0.5"]
    assert tracked["recall"] > single["recall"]
    assert tracked["max_f1"] > 0.5


def test_laser_track_reads_ros1_and_ros2_bags_alike(data_dir: Path, tmp_path: Path) -> None:
    from bag_writers import write_bag

    from sim_adapters.sim.realism.real_set import labelled_bag

    scans = labelled_bag(data_dir / "positive_2_extracted.bag")[:30]
    ranges = [ls.scan.ranges_m for ls in scans]
    legs = [np.zeros((0, 2)) for _ in scans]
    out = {}
    for ros2 in (False, True):
        bag = write_bag(tmp_path / ("b2" if ros2 else "b1.bag"), ranges, legs, ros2=ros2)
        csv_path = tmp_path / f"t{int(ros2)}.csv"
        assert main(["laser-track", str(bag), "--topic", "/scan", "--out", str(csv_path)]) == 0
        out[ros2] = csv_path.read_text()
    assert out[False] == out[True]
    assert len(out[False].splitlines()) > 10  # the walking person is tracked
