"""Tests of the persistent store: round trips, crash safety, refusing files that are not ours."""

from __future__ import annotations

import hashlib
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from world_model.geometry import Pose2D
from world_model.places import LearnedPlace
from world_model.store import APPLICATION_ID, KnownPerson, Store, StoreError

REPO = Path(__file__).resolve().parents[2]


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def person(name: str, n_faces: int = 2, seed: int = 0, dim: int = 128) -> KnownPerson:
    rng = np.random.default_rng(seed)
    faces = tuple(rng.standard_normal(dim).astype(np.float32) for _ in range(n_faces))
    return KnownPerson(name, "tea", "robots", faces, updated_s=float(seed))


def assert_same_person(got: KnownPerson | None, want: KnownPerson) -> None:
    assert got is not None
    assert (got.name, got.favourite_drink, got.interest, got.updated_s) == (
        want.name,
        want.favourite_drink,
        want.interest,
        want.updated_s,
    )
    assert len(got.face_embeddings) == len(want.face_embeddings)
    for g, w in zip(got.face_embeddings, want.face_embeddings, strict=True):
        assert g.dtype == np.float32 and g.ndim == 1
        np.testing.assert_array_equal(g, w)


# round trips -------------------------------------------------------------------------------
def test_people_round_trip_across_reopen(tmp_path: Path) -> None:
    path = tmp_path / "store.db"
    anna, bob = person("Anna", 3, seed=1), person("Bob", 0, seed=2)
    with Store(path) as store:
        store.save_person(anna)
        store.save_person(bob)
    with Store(path) as store:
        people = store.known_people()
        assert [p.name for p in people] == ["Anna", "Bob"]
        assert_same_person(people[0], anna)
        assert_same_person(store.person("  anna "), anna)
        assert_same_person(store.person("Bob"), bob)
        assert store.person("Carol") is None
    con = sqlite3.connect(path)
    assert con.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID
    assert con.execute("PRAGMA user_version").fetchone()[0] == 1
    con.close()


def test_save_person_upserts_by_name_and_replaces_embeddings(tmp_path: Path) -> None:
    with Store(tmp_path / "s.db") as store:
        store.save_person(person("Anna", 5, seed=1))
        newer = KnownPerson("ANNA", "coffee", None, person("x", 2, seed=9).face_embeddings, 7.0)
        store.save_person(newer)
        assert len(store.known_people()) == 1
        assert_same_person(store.person("anna"), newer)
        raw = store._db().execute("SELECT COUNT(*) FROM face_embeddings").fetchone()[0]
        assert raw == 2  # the five old embeddings are gone


def test_save_people_and_delete(tmp_path: Path) -> None:
    with Store(tmp_path / "s.db") as store:
        group = [person(f"p{i}", i, seed=i) for i in range(4)]
        store.save_people(group)
        assert [p.name for p in store.known_people()] == ["p0", "p1", "p2", "p3"]
        assert store.delete_person("P2") is True
        assert store.delete_person("P2") is False
        assert store.person("p2") is None and len(store.known_people()) == 3
        raw = store._db().execute("SELECT COUNT(*) FROM face_embeddings").fetchone()[0]
        assert raw == 0 + 1 + 3  # p2's two embeddings were deleted with it
        with pytest.raises(ValueError, match="'Q' given twice"):
            store.save_people([person("q"), person("Q")])
        assert store.person("q") is None


def test_save_people_is_one_transaction(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A failure while writing the second person leaves the first unsaved too."""
    path = tmp_path / "s.db"
    with Store(path) as store:
        store.save_person(person("Old", 1, seed=5))
        calls: list[str] = []
        original = Store._write_person

        def failing(con: sqlite3.Connection, row: object) -> None:
            calls.append("x")
            if len(calls) == 2:
                raise OSError("disk unplugged")
            original(con, row)  # type: ignore[arg-type]

        monkeypatch.setattr(Store, "_write_person", staticmethod(failing))
        with pytest.raises(OSError, match="disk unplugged"):
            store.save_people([person("New1"), person("New2")])
        monkeypatch.undo()
        assert [p.name for p in store.known_people()] == ["Old"]
        store.save_person(person("After"))  # the store is still usable
        assert [p.name for p in store.known_people()] == ["After", "Old"]


def test_learned_places_round_trip_and_upsert(tmp_path: Path) -> None:
    path = tmp_path / "s.db"
    orb = np.random.default_rng(3).integers(0, 255, size=(32, 8), dtype=np.uint8)
    with Store(path) as store:
        store.save_place(LearnedPlace(1, Pose2D(1.0, 2.0, 0.5), "fridge", orb, 3.0))
        store.save_place(LearnedPlace(2, Pose2D(-1.0, 0.0), None, None, 4.0))
        store.save_place(LearnedPlace(1, Pose2D(1.5, 2.0, 0.5), "fridge", orb, 5.0))  # upsert
    with Store(path) as store:
        places = store.learned_places()
    assert [p.id for p in places] == [1, 2]
    fridge, other = places
    assert fridge.pose == Pose2D(1.5, 2.0, 0.5) and fridge.name == "fridge"
    assert fridge.learned_at_s == 5.0
    assert fridge.descriptor is not None and fridge.descriptor.dtype == np.uint8
    np.testing.assert_array_equal(fridge.descriptor, orb)
    assert other.name is None and other.descriptor is None and other.pose == Pose2D(-1.0, 0.0)


def test_bad_place_is_rejected(tmp_path: Path) -> None:
    with Store(tmp_path / "s.db") as store:
        with pytest.raises(ValueError, match=r"LearnedPlace\(id=3\)\.pose must be finite"):
            store.save_place(LearnedPlace(3, Pose2D(float("nan"), 0.0)))
        with pytest.raises(ValueError, match="descriptor contains NaN"):
            store.save_place(LearnedPlace(3, Pose2D(0, 0), descriptor=np.array([np.nan])))
        assert store.learned_places() == []


def test_closed_store_is_a_clear_error(tmp_path: Path) -> None:
    store = Store(tmp_path / "s.db")
    store.close()
    store.close()
    with pytest.raises(StoreError, match="s.db: store is closed"):
        store.known_people()


# invalid data ------------------------------------------------------------------------------
def test_nan_embedding_is_rejected_without_changing_the_file(tmp_path: Path) -> None:
    path = tmp_path / "s.db"
    with Store(path) as store:
        store.save_person(person("Anna", 2, seed=1))
    before = sha256(path)
    bad_faces = (np.ones(128, np.float32), np.full(128, np.nan, np.float32))
    with Store(path) as store:
        with pytest.raises(ValueError, match=r"KnownPerson\('Eve'\)\.face_embeddings\[1\].*NaN"):
            store.save_person(KnownPerson("Eve", None, None, bad_faces, 1.0))
        with pytest.raises(ValueError, match="NaN"):
            store.save_people([person("Fred"), KnownPerson("Gus", None, None, bad_faces, 1.0)])
        assert [p.name for p in store.known_people()] == ["Anna"]
    assert sha256(path) == before


@pytest.mark.parametrize(
    ("bad", "message"),
    [
        (KnownPerson(" "), "name must be a non-empty string"),
        (KnownPerson("A", face_embeddings=(np.zeros((2, 2)),)), "non-empty 1-D vector"),
        (KnownPerson("A", face_embeddings=(np.zeros(4), np.zeros(5))), "dimension 5, the first"),
        (KnownPerson("A", face_embeddings=(np.array(["x"]),)), "must be numeric"),
        (KnownPerson("A", face_embeddings=(np.array([1e39]),)), "NaN or inf"),
        (KnownPerson("A", updated_s=float("inf")), "updated_s must be finite"),
    ],
)
def test_invalid_people_are_rejected(tmp_path: Path, bad: KnownPerson, message: str) -> None:
    with Store(tmp_path / "s.db") as store:
        with pytest.raises(ValueError, match=message):
            store.save_person(bad)
        assert store.known_people() == []


# opening -----------------------------------------------------------------------------------
def test_zero_byte_file_is_initialised(tmp_path: Path) -> None:
    path = tmp_path / "empty.db"
    path.touch()
    with Store(path) as store:
        store.save_person(person("Anna"))
    with Store(path) as store:
        assert [p.name for p in store.known_people()] == ["Anna"]
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".init")] == []


def test_missing_directory_is_a_store_error(tmp_path: Path) -> None:
    with pytest.raises(StoreError, match="does not exist"):
        Store(tmp_path / "no" / "such" / "dir.db")
    with pytest.raises(StoreError, match="is a directory"):
        Store(tmp_path)


def _write_random(path: Path) -> None:
    path.write_bytes(np.random.default_rng(0).integers(0, 256, 8192, dtype=np.uint8).tobytes())


def _write_text(path: Path) -> None:
    path.write_text("name,drink\nAnna,tea\n" * 50)


def _write_truncated_header(path: Path) -> None:
    with Store(path.with_suffix(".full")) as store:
        store.save_person(person("Anna"))
    path.write_bytes(path.with_suffix(".full").read_bytes()[:60])


@pytest.mark.parametrize("make", [_write_random, _write_text, _write_truncated_header])
def test_non_sqlite_file_is_refused_untouched(tmp_path: Path, make) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "not_a_store.db"
    make(path)
    before = sha256(path)
    with pytest.raises(StoreError) as err:
        Store(path)
    assert str(err.value) == f"{path}: not an athome store (not an SQLite database)"
    assert sha256(path) == before


def _foreign_without_id(path: Path) -> None:
    con = sqlite3.connect(path)
    con.execute("CREATE TABLE people (name TEXT)")
    con.execute("INSERT INTO people VALUES ('Zed')")
    con.commit()
    con.close()


def _foreign_with_other_id(path: Path) -> None:
    con = sqlite3.connect(path)
    con.execute("PRAGMA application_id = 1234567")
    con.execute("CREATE TABLE t (x)")
    con.commit()
    con.close()


def _foreign_wal(path: Path) -> None:
    con = sqlite3.connect(path)
    con.execute("PRAGMA journal_mode = WAL")
    con.execute("CREATE TABLE t (x)")
    con.commit()
    con.close()


@pytest.mark.parametrize("make", [_foreign_without_id, _foreign_with_other_id, _foreign_wal])
def test_foreign_sqlite_database_is_refused_untouched(tmp_path: Path, make) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "other_app.db"
    make(path)
    before = sha256(path)
    with pytest.raises(StoreError, match=r"other_app\.db: not an athome store \(foreign database"):
        Store(path)
    assert sha256(path) == before
    con = sqlite3.connect(path)  # still perfectly usable by its owner
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    con.close()


def _ours_newer_in_wal_mode(path: Path) -> None:
    with Store(path) as store:
        store.save_person(person("Anna"))
    con = sqlite3.connect(path)
    con.execute("PRAGMA user_version = 2")
    con.commit()
    con.close()


def test_newer_schema_version_is_refused_untouched(tmp_path: Path) -> None:
    path = tmp_path / "future.db"
    _ours_newer_in_wal_mode(path)
    before = sha256(path)
    with pytest.raises(StoreError, match=r"future\.db: store schema version 2 is newer"):
        Store(path)
    assert sha256(path) == before


# crash safety ------------------------------------------------------------------------------
CHILD = textwrap.dedent(
    """
    import sys
    import numpy as np
    from world_model.store import KnownPerson, Store

    store = Store(sys.argv[1])
    for i in range(int(sys.argv[2])):
        rng = np.random.default_rng(i)
        faces = tuple(rng.standard_normal(128).astype(np.float32) for _ in range(1 + i % 4))
        store.save_person(KnownPerson(f"p{i:02d}", "water", None, faces, float(i)))
        print(i, flush=True)
    print("done", flush=True)
    """
)


def expected_person(i: int) -> KnownPerson:
    rng = np.random.default_rng(i)
    faces = tuple(rng.standard_normal(128).astype(np.float32) for _ in range(1 + i % 4))
    return KnownPerson(f"p{i:02d}", "water", None, faces, float(i))


@pytest.mark.parametrize("kill_after", [3, 17])
def test_interrupted_save_loses_nothing_committed(tmp_path: Path, kill_after: int) -> None:
    """SIGKILL a child mid-way through 50 separate saves: every person it reported as
    committed survives intact, and no person is half-saved."""
    path = tmp_path / "crash.db"
    Store(path).close()  # the child then opens an existing store, like a second run
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(path), "50"],
        stdout=subprocess.PIPE,
        env=env,
        text=True,
    )
    assert child.stdout is not None
    committed: list[int] = []
    for line in child.stdout:
        if line.strip() == "done":
            break
        committed.append(int(line))
        if len(committed) == kill_after:
            child.send_signal(signal.SIGKILL)  # the child keeps saving until the signal lands
            break
    child.wait(timeout=30)
    assert child.returncode == -signal.SIGKILL, "the child finished before it was killed"
    assert committed == list(range(kill_after))

    assert path.with_name(path.name + "-wal").exists()  # the crash left the WAL behind
    with Store(path) as store:  # inspection and recovery of the crashed file
        stored = {p.name: p for p in store.known_people()}
    con = sqlite3.connect(path)
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    con.close()
    for i in committed:
        assert_same_person(stored.get(f"p{i:02d}"), expected_person(i))
    # people saved after the last report (committed but not printed) are complete too
    for name, p in stored.items():
        assert_same_person(p, expected_person(int(name[1:])))
    assert len(stored) < 50


MID_SAVE_CHILD = textwrap.dedent(
    """
    import sys
    import time
    import numpy as np
    from world_model.store import KnownPerson, Store

    store = Store(sys.argv[1])
    store._db().execute("PRAGMA cache_size = 1")  # spill the open transaction to the WAL
    store.save_person(KnownPerson("kept", "tea", None, (np.ones(16, np.float32),), 1.0))
    original = Store._write_person

    def write_then_hang(con, row):
        original(con, row)  # the whole person is written, but not committed
        print("inside", flush=True)
        time.sleep(60)

    Store._write_person = staticmethod(write_then_hang)
    faces = tuple(np.full(512, float(k), np.float32) for k in range(60))
    store.save_person(KnownPerson("half", "tea", None, faces, 2.0))
    """
)


def test_kill_inside_a_save_leaves_no_half_saved_person(tmp_path: Path) -> None:
    path = tmp_path / "crash.db"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    child = subprocess.Popen(
        [sys.executable, "-c", MID_SAVE_CHILD, str(path)],
        stdout=subprocess.PIPE,
        env=env,
        text=True,
    )
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "inside"
    wal = path.with_name(path.name + "-wal")
    assert wal.exists() and wal.stat().st_size > 60 * 512 * 4  # uncommitted pages on disk
    child.send_signal(signal.SIGKILL)
    child.wait(timeout=30)
    assert child.returncode == -signal.SIGKILL

    with Store(path) as store:
        assert [p.name for p in store.known_people()] == ["kept"]
        assert store._db().execute("SELECT COUNT(*) FROM face_embeddings").fetchone()[0] == 1
        store.save_person(KnownPerson("after", None, None, (), 3.0))  # and it is writable
    con = sqlite3.connect(path)
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    assert con.execute("SELECT COUNT(*) FROM people").fetchone()[0] == 2
    con.close()


# what may become a store -------------------------------------------------------------------
def listing(directory: Path) -> dict[str, tuple[int, int, int]]:
    """Every entry of ``directory`` (not following links): name -> (mode, inode, size)."""
    return {
        p.name: (p.lstat().st_mode, p.lstat().st_ino, p.lstat().st_size)
        for p in directory.iterdir()
    }


def _fifo(path: Path) -> None:
    os.mkfifo(path)


def _dangling_link(path: Path) -> None:
    path.symlink_to(path.parent / "nowhere.db")


def _link_to_empty(path: Path) -> None:
    (path.parent / "empty_target.db").touch()
    path.symlink_to(path.parent / "empty_target.db")


def _link_to_store(path: Path) -> None:
    Store(path.parent / "real.db").close()
    path.symlink_to(path.parent / "real.db")


def _socket(path: Path) -> None:
    import socket

    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    sock.bind(str(path))
    sock.close()


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (_fifo, "is a named pipe (FIFO), not a regular file; refusing to open or replace it"),
        (_dangling_link, "is a symbolic link; refusing to open or replace it"),
        (_link_to_empty, "is a symbolic link; refusing to open or replace it"),
        (_link_to_store, "is a symbolic link; refusing to open or replace it"),
        (_socket, "is a socket, not a regular file; refusing to open or replace it"),
    ],
)
def test_only_missing_or_regular_files_become_stores(tmp_path: Path, make, message: str) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "s.db"
    make(path)
    before = listing(tmp_path)
    targets = {p.name: sha256(p) for p in tmp_path.iterdir() if p.is_file()}
    with pytest.raises(StoreError) as err:
        Store(path)
    assert str(err.value).startswith(f"{path}: {message}")
    assert listing(tmp_path) == before  # nothing replaced, no temporary or -wal/-shm files
    assert {p.name: sha256(p) for p in tmp_path.iterdir() if p.is_file()} == targets


def test_a_character_device_is_refused_and_kept() -> None:
    dev = Path("/dev/null")
    before = dev.lstat()
    with pytest.raises(StoreError, match=r"^/dev/null: is a character device, not a regular"):
        Store(dev)
    after = dev.lstat()
    assert (after.st_mode, after.st_ino, after.st_rdev) == (
        before.st_mode,
        before.st_ino,
        before.st_rdev,
    )


def test_a_file_appearing_during_creation_is_not_replaced(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A missing path is linked into place, which fails rather than replace what appeared."""
    path = tmp_path / "s.db"
    real_fsync = os.fsync

    def fsync_then_someone_writes(fd: int) -> None:
        real_fsync(fd)
        if not path.exists():
            path.write_text("someone else's data")

    monkeypatch.setattr(os, "fsync", fsync_then_someone_writes)
    with pytest.raises(StoreError, match="appeared while the store was being created"):
        Store(path)
    assert path.read_text() == "someone else's data"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.db"]


# refused files stay untouched --------------------------------------------------------------
def _ours_wrong_columns(path: Path, wal: bool) -> None:
    con = sqlite3.connect(path)
    if wal:
        con.execute("PRAGMA journal_mode = WAL")
    con.execute(f"PRAGMA application_id = {APPLICATION_ID}")
    con.execute("PRAGMA user_version = 1")
    con.execute("CREATE TABLE people (id INTEGER PRIMARY KEY, nickname TEXT)")
    con.execute("CREATE TABLE face_embeddings (person_id INTEGER, data BLOB)")
    con.execute("CREATE TABLE places (id INTEGER PRIMARY KEY)")
    con.execute("INSERT INTO people VALUES (1, 'Zed')")
    con.commit()
    con.close()


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: _ours_wrong_columns(p, wal=False), "unexpected columns in: people, face_emb"),
        (lambda p: _ours_wrong_columns(p, wal=True), "unexpected columns in: people, face_emb"),
        (_ours_newer_in_wal_mode, "store schema version 2 is newer"),
        (_foreign_wal, "not an athome store"),
    ],
    ids=["wrong-columns", "wrong-columns-wal", "newer-wal", "foreign-wal"],
)
def test_refused_files_are_never_touched(tmp_path: Path, make, message: str) -> None:  # type: ignore[no-untyped-def]
    """Neither converted to WAL nor given -wal/-shm files: same bytes, same directory."""
    path = tmp_path / "s.db"
    make(path)
    before, names = sha256(path), sorted(p.name for p in tmp_path.iterdir())
    assert names == ["s.db"]
    with pytest.raises(StoreError, match=message):
        Store(path)
    assert sha256(path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == names


def _page_of(path: Path, table: str) -> tuple[int, int]:
    """(offset, size) in bytes of ``table``'s root page."""
    con = sqlite3.connect(path)
    page_size = con.execute("PRAGMA page_size").fetchone()[0]
    root = con.execute("SELECT rootpage FROM sqlite_master WHERE name = ?", (table,)).fetchone()
    con.close()
    return (root[0] - 1) * page_size, page_size


def test_a_damaged_page_is_refused_untouched(tmp_path: Path) -> None:
    """Random bytes over the embeddings' page: without quick_check the store opened and the
    people silently had no embeddings."""
    path = tmp_path / "s.db"
    with Store(path) as store:
        store.save_people([person(f"p{i}", 2, seed=i) for i in range(20)])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.db"]  # checkpointed on close
    offset, size = _page_of(path, "face_embeddings")
    data = bytearray(path.read_bytes())
    data[offset : offset + size] = np.random.default_rng(7).bytes(size)
    path.write_bytes(bytes(data))
    before = sha256(path)
    with pytest.raises(StoreError) as err:
        Store(path)
    msg = str(err.value)
    assert msg.startswith(f"{path}: damaged athome store (quick_check: ")
    assert msg.endswith("); restore it from a backup or move it away") and "\n" not in msg
    assert sha256(path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.db"]


def test_a_foreign_file_with_a_damaged_schema_is_still_named_foreign(tmp_path: Path) -> None:
    path = tmp_path / "other.db"
    _foreign_with_other_id(path)
    con = sqlite3.connect(path)
    page_size = con.execute("PRAGMA page_size").fetchone()[0]
    con.close()
    data = bytearray(path.read_bytes())
    data[100:page_size] = b"\xff" * (page_size - 100)  # the schema page, after the header
    path.write_bytes(bytes(data))
    with pytest.raises(StoreError, match=r"not an athome store \(foreign database: .*tables: "):
        Store(path)


def _crashed_with_wal(path: Path, wrong_columns: bool) -> None:
    """``path`` and a non-empty ``-wal`` as a crash leaves them (copied while a connection
    holds the last commit in the WAL), no ``-shm``."""
    work = path.parent / "work"
    work.mkdir()
    live = work / path.name
    if wrong_columns:
        con = sqlite3.connect(live)
        con.execute(f"PRAGMA application_id = {APPLICATION_ID}")
        con.execute("PRAGMA user_version = 1")
        con.execute("CREATE TABLE people (id INTEGER PRIMARY KEY, nickname TEXT)")
        con.commit()
        con.execute("PRAGMA journal_mode = WAL")
        con.execute("INSERT INTO people VALUES (1, 'Zed')")
        con.commit()
        closer = con.close
    else:
        store = Store(live)
        store.save_people([person("Ann"), person("Bob", seed=1)])
        closer = store.close
    for name in (path.name, path.name + "-wal"):
        (path.parent / name).write_bytes((work / name).read_bytes())
    closer()
    for p in work.iterdir():
        p.unlink()
    work.rmdir()
    assert (path.parent / (path.name + "-wal")).stat().st_size > 0


def test_a_refused_store_left_with_a_wal_gets_no_side_files(tmp_path: Path) -> None:
    """Ours by its header, a WAL from a crash, wrong tables: the check read it through a
    read-only connection, which created a -shm beside the refused file."""
    path = tmp_path / "s.db"
    _crashed_with_wal(path, wrong_columns=True)
    before = {p.name: sha256(p) for p in tmp_path.iterdir()}
    assert sorted(before) == ["s.db", "s.db-wal"]
    with pytest.raises(StoreError, match="damaged athome store"):
        Store(path)
    assert {p.name: sha256(p) for p in tmp_path.iterdir()} == before


def test_a_store_left_with_a_wal_by_a_crash_opens_with_its_last_commit(tmp_path: Path) -> None:
    path = tmp_path / "s.db"
    _crashed_with_wal(path, wrong_columns=False)
    with Store(path) as store:
        assert [p.name for p in store.known_people()] == ["Ann", "Bob"]
