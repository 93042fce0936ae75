"""What must outlive a run — known people (names, drinks, faces) and learned places — in SQLite.

A store file is recognised by ``PRAGMA application_id`` == :data:`APPLICATION_ID` and its schema
by ``PRAGMA user_version`` == :data:`SCHEMA_VERSION`. Opening never modifies a file that is not
ours: it is inspected read-only first, and anything unexpected raises :class:`StoreError` with
the file's bytes untouched. A new (or 0-byte) file is built in a temporary file beside it and
renamed into place, so a crash during creation never leaves a half-made store.

Writes use WAL with ``synchronous=FULL``; every save is one ``BEGIN IMMEDIATE`` transaction, so
a crash mid-save loses only that save (never a committed one) and never leaves a half-saved
person. Person names are unique ignoring ASCII case (``"Anna"`` and ``"anna"`` are one person)
and stored stripped of surrounding whitespace. A store is meant for one process at a time.
"""

from __future__ import annotations

import math
import os
import sqlite3
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType

import numpy as np

from world_model.geometry import Pose2D
from world_model.places import LearnedPlace

APPLICATION_ID = int.from_bytes(b"athm", "big")  # 0x6174686D
SCHEMA_VERSION = 1
_SQLITE_MAGIC = b"SQLite format 3\x00"
_SQLITE_HEADER_BYTES = 100
_TABLES = ("people", "face_embeddings", "places")

_SCHEMA = """
CREATE TABLE people (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL UNIQUE COLLATE NOCASE,
    favourite_drink TEXT,
    interest TEXT,
    updated_s REAL NOT NULL
);
CREATE TABLE face_embeddings (
    person_id INTEGER NOT NULL REFERENCES people(id) ON DELETE CASCADE,
    idx INTEGER NOT NULL,
    dim INTEGER NOT NULL,
    data BLOB NOT NULL,  -- dim little-endian float32 values
    PRIMARY KEY (person_id, idx)
);
CREATE TABLE places (
    id INTEGER PRIMARY KEY,
    x_m REAL NOT NULL,
    y_m REAL NOT NULL,
    theta_rad REAL NOT NULL,
    name TEXT,
    descriptor BLOB,
    descriptor_dtype TEXT,  -- numpy dtype string, e.g. '<f4'
    descriptor_shape TEXT,  -- comma-separated dimensions, e.g. '32,8'
    learned_at_s REAL NOT NULL
);
"""


class StoreError(RuntimeError):
    """A store file that cannot be used; the message names the path and the problem."""


@dataclass(frozen=True, slots=True, eq=False)
class KnownPerson:
    """A person remembered across runs. ``face_embeddings`` are 1-D float32 vectors of one
    dimension; ``updated_s`` is when the record was last changed [s, wall clock or trial
    clock]. Compared by identity (arrays make value equality ambiguous)."""

    name: str
    favourite_drink: str | None = None
    interest: str | None = None
    face_embeddings: tuple[np.ndarray, ...] = ()
    updated_s: float = 0.0


@dataclass(frozen=True, slots=True)
class _PersonRow:
    name: str
    favourite_drink: str | None
    interest: str | None
    updated_s: float
    embeddings: tuple[tuple[int, bytes], ...]  # (dim, float32 little-endian bytes)


def _checked_person(p: KnownPerson) -> _PersonRow:
    """Validate a person and convert it to rows; raises ValueError naming the field."""
    if not isinstance(p.name, str) or not p.name.strip():
        raise ValueError(f"KnownPerson.name must be a non-empty string, got {p.name!r}")
    name = p.name.strip()
    for attr in ("favourite_drink", "interest"):
        value = getattr(p, attr)
        if value is not None and not isinstance(value, str):
            raise ValueError(f"KnownPerson({name!r}).{attr} must be a string or None")
    updated_s = float(p.updated_s)
    if not math.isfinite(updated_s):
        raise ValueError(f"KnownPerson({name!r}).updated_s must be finite, got {p.updated_s!r}")
    rows: list[tuple[int, bytes]] = []
    for i, emb in enumerate(p.face_embeddings):
        arr = np.asarray(emb)
        what = f"KnownPerson({name!r}).face_embeddings[{i}]"
        if arr.dtype.kind not in "iuf":
            raise ValueError(f"{what} must be numeric, got dtype {arr.dtype}")
        with np.errstate(over="ignore"):  # overflow to inf is caught just below
            arr = arr.astype("<f4")
        if arr.ndim != 1 or arr.size == 0:
            raise ValueError(f"{what} must be a non-empty 1-D vector, got shape {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{what} contains NaN or inf (as float32)")
        if rows and rows[0][0] != arr.size:
            raise ValueError(f"{what} has dimension {arr.size}, the first has {rows[0][0]}")
        rows.append((arr.size, arr.tobytes()))
    return _PersonRow(name, p.favourite_drink, p.interest, updated_s, tuple(rows))


def _checked_place(place: LearnedPlace) -> tuple[object, ...]:
    """Validate a learned place and convert it to a ``places`` row."""
    what = f"LearnedPlace(id={place.id!r})"
    if isinstance(place.id, bool) or not isinstance(place.id, int | np.integer):
        raise ValueError(f"{what}.id must be an integer")
    pose = (float(place.pose.x_m), float(place.pose.y_m), float(place.pose.theta_rad))
    if not all(math.isfinite(v) for v in pose):
        raise ValueError(f"{what}.pose must be finite, got {place.pose!r}")
    learned_at_s = float(place.learned_at_s)
    if not math.isfinite(learned_at_s):
        raise ValueError(f"{what}.learned_at_s must be finite, got {place.learned_at_s!r}")
    if place.name is not None and not isinstance(place.name, str):
        raise ValueError(f"{what}.name must be a string or None")
    blob = dtype = shape = None
    if place.descriptor is not None:
        arr = np.ascontiguousarray(place.descriptor)
        if arr.dtype.kind not in "biuf":
            raise ValueError(f"{what}.descriptor must be numeric, got dtype {arr.dtype}")
        if arr.dtype.kind == "f" and not np.all(np.isfinite(arr)):
            raise ValueError(f"{what}.descriptor contains NaN or inf")
        blob, dtype, shape = arr.tobytes(), arr.dtype.str, ",".join(map(str, arr.shape))
    return (int(place.id), *pose, place.name, blob, dtype, shape, learned_at_s)


def _inspect(path: Path) -> None:
    """Raise StoreError unless ``path`` (existing, non-empty) is one of our stores, reading
    only: first the raw SQLite header, then a read-only connection."""
    with path.open("rb") as f:
        header = f.read(_SQLITE_HEADER_BYTES)
    if len(header) < _SQLITE_HEADER_BYTES or not header.startswith(_SQLITE_MAGIC):
        raise StoreError(f"{path}: not an athome store (not an SQLite database)")
    try:
        con = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True)
    except sqlite3.Error as e:
        raise StoreError(f"{path}: cannot open read-only for inspection ({e})") from e
    try:
        app_id = con.execute("PRAGMA application_id").fetchone()[0]
        version = con.execute("PRAGMA user_version").fetchone()[0]
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    except sqlite3.DatabaseError as e:
        raise StoreError(f"{path}: not an athome store (not an SQLite database: {e})") from e
    finally:
        con.close()
    if app_id != APPLICATION_ID:
        raise StoreError(
            f"{path}: not an athome store (foreign database: application_id {app_id:#010x}, "
            f"expected {APPLICATION_ID:#010x}; tables: {', '.join(sorted(tables)) or 'none'})"
        )
    if version > SCHEMA_VERSION:
        raise StoreError(
            f"{path}: store schema version {version} is newer than this program supports "
            f"({SCHEMA_VERSION}); upgrade athome"
        )
    if version < SCHEMA_VERSION:
        raise StoreError(f"{path}: unsupported store schema version {version}")
    missing = [t for t in _TABLES if t not in tables]
    if missing:
        raise StoreError(f"{path}: damaged athome store (missing tables: {', '.join(missing)})")


def _create(path: Path) -> None:
    """Build an empty store in a temporary file beside ``path`` and rename it into place."""
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".init", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        con = sqlite3.connect(tmp, isolation_level=None)
        try:
            con.execute("PRAGMA synchronous = FULL")
            con.execute("BEGIN IMMEDIATE")
            con.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            con.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            for statement in _SCHEMA.split(";"):
                if statement.strip():
                    con.execute(statement)
            con.execute("COMMIT")
        finally:
            con.close()
        with tmp.open("rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


class Store:
    """The persistent store at ``path`` (created if missing or empty). Use as a context
    manager or call :meth:`close`."""

    def __init__(self, path: Path | str) -> None:
        self.path = Path(path)
        if self.path.is_dir():
            raise StoreError(f"{self.path}: is a directory, not an athome store file")
        try:
            fresh = not self.path.exists() or self.path.stat().st_size == 0
            if fresh:
                if not self.path.parent.is_dir():
                    raise StoreError(f"{self.path}: directory {self.path.parent} does not exist")
                _create(self.path)
            else:
                _inspect(self.path)
            self._con: sqlite3.Connection | None = sqlite3.connect(self.path, isolation_level=None)
        except OSError as e:
            raise StoreError(f"{self.path}: cannot open ({e})") from e
        except sqlite3.Error as e:
            raise StoreError(f"{self.path}: cannot open ({e})") from e
        try:
            self._con.execute("PRAGMA journal_mode = WAL")
            self._con.execute("PRAGMA synchronous = FULL")
            self._con.execute("PRAGMA foreign_keys = ON")
        except sqlite3.Error as e:
            self._con.close()
            raise StoreError(f"{self.path}: cannot configure the database ({e})") from e

    # plumbing ------------------------------------------------------------------------------
    def _db(self) -> sqlite3.Connection:
        if self._con is None:
            raise StoreError(f"{self.path}: store is closed")
        return self._con

    @contextmanager
    def _transaction(
        self, what: str, begin: str = "BEGIN IMMEDIATE"
    ) -> Iterator[sqlite3.Connection]:
        """One transaction: committed if the block succeeds, rolled back otherwise. SQLite
        errors become StoreError naming the path and ``what`` was being done."""
        con = self._db()
        try:
            con.execute(begin)
            try:
                yield con
                con.execute("COMMIT")
            except BaseException:
                if con.in_transaction:
                    con.execute("ROLLBACK")
                raise
        except sqlite3.Error as e:
            raise StoreError(f"{self.path}: {what} failed ({e})") from e

    def _write(self, rows: Sequence[_PersonRow]) -> None:
        with self._transaction("saving people") as con:
            for row in rows:
                self._write_person(con, row)

    @staticmethod
    def _write_person(con: sqlite3.Connection, row: _PersonRow) -> None:
        """Upsert one person and replace its embeddings (inside the caller's transaction)."""
        found = con.execute("SELECT id FROM people WHERE name = ?", (row.name,)).fetchone()
        if found is None:
            cur = con.execute(
                "INSERT INTO people (name, favourite_drink, interest, updated_s) "
                "VALUES (?, ?, ?, ?)",
                (row.name, row.favourite_drink, row.interest, row.updated_s),
            )
            person_id = cur.lastrowid
        else:
            person_id = found[0]
            con.execute(
                "UPDATE people SET name = ?, favourite_drink = ?, interest = ?, updated_s = ? "
                "WHERE id = ?",
                (row.name, row.favourite_drink, row.interest, row.updated_s, person_id),
            )
            con.execute("DELETE FROM face_embeddings WHERE person_id = ?", (person_id,))
        con.executemany(
            "INSERT INTO face_embeddings (person_id, idx, dim, data) VALUES (?, ?, ?, ?)",
            [(person_id, i, dim, data) for i, (dim, data) in enumerate(row.embeddings)],
        )

    def _load_people(self, where: str, args: tuple[object, ...]) -> list[KnownPerson]:
        with self._transaction("reading people", begin="BEGIN") as con:  # one snapshot
            people = con.execute(
                "SELECT id, name, favourite_drink, interest, updated_s FROM people "
                f"{where} ORDER BY name",
                args,
            ).fetchall()
            result = []
            for person_id, name, drink, interest, updated_s in people:
                embeddings = []
                for idx, dim, data in con.execute(
                    "SELECT idx, dim, data FROM face_embeddings WHERE person_id = ? ORDER BY idx",
                    (person_id,),
                ):
                    if len(data) != 4 * dim:
                        raise StoreError(
                            f"{self.path}: damaged embedding {idx} of {name!r} "
                            f"({len(data)} bytes for dimension {dim})"
                        )
                    emb = np.frombuffer(data, dtype="<f4").astype(np.float32)
                    emb.setflags(write=False)
                    embeddings.append(emb)
                result.append(KnownPerson(name, drink, interest, tuple(embeddings), updated_s))
        return result

    # people --------------------------------------------------------------------------------
    def save_person(self, p: KnownPerson) -> None:
        """Insert or replace (by name, ignoring case) one person and all its embeddings,
        atomically. Invalid data (e.g. NaN embeddings) raises ValueError before any write."""
        self._write([_checked_person(p)])

    def save_people(self, people: Sequence[KnownPerson]) -> None:
        """Like :meth:`save_person` for several people, all in one transaction."""
        rows = [_checked_person(p) for p in people]
        seen: dict[str, str] = {}
        for row in rows:
            key = row.name.lower()
            if key in seen:
                raise ValueError(f"save_people: {row.name!r} given twice (also as {seen[key]!r})")
            seen[key] = row.name
        self._write(rows)

    def known_people(self) -> list[KnownPerson]:
        """Every stored person, ordered by name."""
        return self._load_people("", ())

    def person(self, name: str) -> KnownPerson | None:
        """The person with this name (ignoring ASCII case and surrounding whitespace)."""
        found = self._load_people("WHERE name = ?", (name.strip(),))
        return found[0] if found else None

    def delete_person(self, name: str) -> bool:
        """Delete a person and their embeddings; returns whether they existed."""
        with self._transaction("deleting a person") as con:
            cur = con.execute("DELETE FROM people WHERE name = ?", (name.strip(),))
        return cur.rowcount > 0

    # places --------------------------------------------------------------------------------
    def save_place(self, place: LearnedPlace) -> None:
        """Insert or replace a learned place by id."""
        row = _checked_place(place)
        with self._transaction("saving a place") as con:
            con.execute(
                "INSERT INTO places (id, x_m, y_m, theta_rad, name, descriptor, "
                "descriptor_dtype, descriptor_shape, learned_at_s) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) "
                "ON CONFLICT (id) DO UPDATE SET x_m = excluded.x_m, y_m = excluded.y_m, "
                "theta_rad = excluded.theta_rad, name = excluded.name, "
                "descriptor = excluded.descriptor, descriptor_dtype = excluded.descriptor_dtype, "
                "descriptor_shape = excluded.descriptor_shape, "
                "learned_at_s = excluded.learned_at_s",
                row,
            )

    def learned_places(self) -> list[LearnedPlace]:
        """Every stored learned place, ordered by id."""
        places = []
        with self._transaction("reading places", begin="BEGIN") as con:
            rows = con.execute(
                "SELECT id, x_m, y_m, theta_rad, name, descriptor, descriptor_dtype, "
                "descriptor_shape, learned_at_s FROM places ORDER BY id"
            ).fetchall()
        for pid, x, y, th, name, blob, dtype, shape, t in rows:
            descriptor = None
            if blob is not None:
                dims = tuple(int(d) for d in shape.split(",")) if shape else ()
                try:
                    descriptor = np.frombuffer(blob, dtype=np.dtype(dtype)).reshape(dims).copy()
                except (TypeError, ValueError) as e:
                    raise StoreError(f"{self.path}: damaged descriptor of place {pid} ({e})") from e
            places.append(LearnedPlace(pid, Pose2D(x, y, th), name, descriptor, t))
        return places

    # lifetime ------------------------------------------------------------------------------
    def close(self) -> None:
        """Close the database (idempotent)."""
        if self._con is not None:
            self._con.close()
            self._con = None

    def __enter__(self) -> Store:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
