"""store_quick_check: what ``PRAGMA quick_check`` on open costs on a large store.

A store of 5,000 people with ten 128-d face embeddings each (about 30 MB) is built once in a
temporary directory. The figure is the time of the quick_check that :class:`Store` runs on
open, as a ratio to reading every person back (``known_people()``) from the same store in the
same run; the detail has the absolute times (median of ``repeats``, page cache warm) and the
whole open (inspection, quick_check, read-write connection).
"""

from __future__ import annotations

import sqlite3
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.common import Figure, median_of
from world_model.store import KnownPerson, Store, _quick_check

PEOPLE = 5_000
FACES = 10
DIM = 128
GOAL = 0.25


def _build(path: Path) -> None:
    rng = np.random.default_rng(0)
    people = [
        KnownPerson(
            f"person {i}", "tea", None, tuple(rng.standard_normal((FACES, DIM), np.float32))
        )
        for i in range(PEOPLE)
    ]
    with Store(path) as store:
        store.save_people(people)


def _timed(fn: object) -> float:
    t = time.perf_counter()
    fn()  # type: ignore[operator]
    return time.perf_counter() - t


def run(repeats: int) -> Figure:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "large.db"
        _build(path)
        size_mb = path.stat().st_size / 1e6

        def check(_: int) -> float:
            con = sqlite3.connect(f"{path.resolve().as_uri()}?immutable=1", uri=True)
            try:
                return _timed(lambda: _quick_check(con, path))
            finally:
                con.close()

        def read_all(_: int) -> float:
            with Store(path) as store:
                return _timed(store.known_people)

        check_s, _ = median_of(repeats, check)
        open_s, _ = median_of(repeats, lambda _: _timed(lambda: Store(path).close()))
        read_s, _ = median_of(repeats, read_all)
    ratio = check_s / read_s
    return Figure(
        "store_quick_check", ratio, f"<= {GOAL} x reading every person", ratio <= GOAL,
        "ratio",
        {"quick_check_ms": round(check_s * 1e3, 1), "open_ms": round(open_s * 1e3, 1),
         "read_all_ms": round(read_s * 1e3, 1), "file_mb": round(size_mb, 1),
         "people": PEOPLE, "embeddings": PEOPLE * FACES},
    )  # fmt: skip


BENCHMARKS = {"store_quick_check": run}
