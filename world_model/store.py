"""What must outlive a run — known people (names, drinks, faces) and learned places — in SQLite.

A store file is recognised by ``PRAGMA application_id`` == :data:`APPLICATION_ID` and its schema
by ``PRAGMA user_version`` == :data:`SCHEMA_VERSION` and the columns of its tables. Opening never
modifies a file that is not accepted (docs/store.md):

- Only a missing path or a regular 0-byte file becomes a new store. Anything else at the path
  that is not a regular file (a symbolic link to anything, a FIFO, a device, a socket, a
  directory) is refused and never replaced. A new store is built in a temporary file beside
  the path and linked (or renamed, for a 0-byte file) into place, so a crash during creation
  never leaves a half-made store.
- An existing file is inspected before any read-write connection exists: first its raw
  SQLite header (magic, application_id, user_version) with a plain read, then through an
  ``immutable`` read-only connection (no locks, no ``-wal``/``-shm`` files created), which
  checks the tables' columns and runs ``PRAGMA quick_check``. Only a file that passes all of
  that is opened read-write (and then switched to WAL). A store of ours left with a non-empty
  ``-wal`` by a crash is inspected through a plain read-only connection on a copy of the two
  files in a temporary directory (reading a WAL needs a ``-shm`` file, which must not appear
  beside a file that is then refused), so the committed pages in its WAL are checked too.

Writes use WAL with ``synchronous=FULL``; every save is one ``BEGIN IMMEDIATE`` transaction, so
a crash mid-save loses only that save (never a committed one) and never leaves a half-saved
person. Person names are unique ignoring ASCII case (``"Anna"`` and ``"anna"`` are one person)
and stored stripped of surrounding whitespace. A store is meant for one process at a time.
"""

from __future__ import annotations

import functools
import math
import os
import shutil
import sqlite3
import stat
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


_QUICK_CHECK_ERRORS_SHOWN = 3
_NOT_REGULAR = (
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _kind_of(path: Path) -> str:
    """``"missing"``, ``"empty"`` (a regular 0-byte file) or ``"file"`` (a regular file with
    bytes); anything else at ``path`` raises StoreError. Never follows a final symlink."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        if not path.parent.is_dir():
            raise StoreError(f"{path}: directory {path.parent} does not exist") from None
        return "missing"
    except OSError as e:  # NotADirectoryError (a parent is a file), PermissionError, ...
        raise StoreError(f"{path}: cannot open ({e.strerror or e})") from e
    mode = st.st_mode
    if stat.S_ISLNK(mode):
        raise StoreError(
            f"{path}: is a symbolic link; refusing to open or replace it (give the store's "
            "real path)"
        )
    if stat.S_ISDIR(mode):
        raise StoreError(f"{path}: is a directory, not an athome store file")
    if not stat.S_ISREG(mode):
        what = next((name for test, name in _NOT_REGULAR if test(mode)), "not a regular file")
        raise StoreError(f"{path}: is {what}, not a regular file; refusing to open or replace it")
    return "empty" if st.st_size == 0 else "file"


def _read_header(path: Path) -> bytes:
    """The first 100 bytes, read without following a symlink or blocking on a FIFO (the
    path may have changed since :func:`_kind_of` looked)."""
    flags = os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC
    try:
        fd = os.open(path, flags)
    except OSError as e:
        raise StoreError(f"{path}: cannot open read-only for inspection ({e.strerror or e})") from e
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise StoreError(f"{path}: is not a regular file; refusing to open or replace it")
        return os.read(fd, _SQLITE_HEADER_BYTES)
    finally:
        os.close(fd)


@functools.cache
def _expected_columns() -> dict[str, list[tuple[object, ...]]]:
    """Each table's ``PRAGMA table_info`` (name, type, notnull, pk) as :data:`_SCHEMA` makes it."""
    con = sqlite3.connect(":memory:")
    try:
        con.executescript(_SCHEMA)
        return {t: _columns(con, t) for t in _TABLES}
    finally:
        con.close()


def _columns(con: sqlite3.Connection, table: str) -> list[tuple[object, ...]]:
    rows = con.execute(f"PRAGMA table_info({table})").fetchall()
    return [(name, ctype.upper(), notnull, pk) for _, name, ctype, notnull, _, pk in rows]


def _table_names(con: sqlite3.Connection) -> set[str]:
    return {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}


def _quick_check(con: sqlite3.Connection, path: Path) -> None:
    """``PRAGMA quick_check`` (every page and b-tree well formed; O(file size), no index
    cross-checks); StoreError with its first findings unless it says ok."""
    try:
        problems = [r[0] for r in con.execute("PRAGMA quick_check").fetchall()]
    except sqlite3.DatabaseError as e:  # some damage stops the check itself
        problems = [str(e)]
    if problems != ["ok"]:
        shown = "; ".join(problems[:_QUICK_CHECK_ERRORS_SHOWN])
        more = len(problems) - _QUICK_CHECK_ERRORS_SHOWN
        raise StoreError(
            f"{path}: damaged athome store (quick_check: {shown}"
            + (f"; and {more} more" if more > 0 else "")
            + "); restore it from a backup or move it away"
        )


def _inspect(path: Path) -> None:
    """Raise StoreError unless ``path`` (an existing, non-empty regular file) is one of our
    stores, changing nothing: the raw header first, then a read-only connection that creates
    no side files (see the module docstring)."""
    header = _read_header(path)
    if len(header) < _SQLITE_HEADER_BYTES or not header.startswith(_SQLITE_MAGIC):
        raise StoreError(f"{path}: not an athome store (not an SQLite database)")
    version = int.from_bytes(header[60:64], "big")
    app_id = int.from_bytes(header[68:72], "big")
    wal = path.with_name(path.name + "-wal")
    recovering = app_id == APPLICATION_ID and wal.is_file() and wal.stat().st_size > 0
    if not recovering:
        _check_contents(path, path, app_id, version, "immutable=1")
        return
    # Reading a WAL needs a -shm beside it, which a read-only connection would create next
    # to a file that may then be refused: check a copy of the two in a temporary directory.
    with tempfile.TemporaryDirectory(prefix="athome-store-check-") as tmp:
        copy = Path(tmp) / path.name
        try:
            shutil.copyfile(path, copy, follow_symlinks=False)
            shutil.copyfile(wal, copy.with_name(copy.name + "-wal"), follow_symlinks=False)
        except OSError as e:
            raise StoreError(f"{path}: cannot read for inspection ({e.strerror or e})") from e
        _check_contents(copy, path, app_id, version, "mode=ro")


def _check_contents(db: Path, path: Path, app_id: int, version: int, mode: str) -> None:
    """The checks of :func:`_inspect` that need SQLite, on ``db`` (``path`` or a copy of it)
    opened read-only with ``mode``; messages name ``path``."""
    try:
        con = sqlite3.connect(f"{db.resolve().as_uri()}?{mode}", uri=True)
    except sqlite3.Error as e:
        raise StoreError(f"{path}: cannot open read-only for inspection ({e})") from e
    try:
        if app_id != APPLICATION_ID:
            try:  # only to name it; another program may be writing it right now
                names = ", ".join(sorted(_table_names(con))) or "none"
            except sqlite3.DatabaseError:
                names = "unreadable"
            raise StoreError(
                f"{path}: not an athome store (foreign database: application_id "
                f"{app_id:#010x}, expected {APPLICATION_ID:#010x}; tables: {names})"
            )
        tables = _table_names(con)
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
        expected = _expected_columns()
        wrong = [t for t in _TABLES if _columns(con, t) != expected[t]]
        if wrong:
            raise StoreError(
                f"{path}: damaged athome store (unexpected columns in: {', '.join(wrong)})"
            )
        _quick_check(con, path)
    except sqlite3.DatabaseError as e:
        raise StoreError(f"{path}: damaged or not an athome store ({e})") from e
    finally:
        con.close()


def _create(path: Path, replace_empty: bool) -> None:
    """Build an empty store in a temporary file beside ``path`` and put it in place: linked
    (never replacing anything) when ``path`` is missing, renamed over it when it is a regular
    0-byte file (checked again just before the rename)."""
    empty = os.lstat(path) if replace_empty else None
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
        if empty is None:
            try:
                os.link(tmp, path)  # fails if anything appeared at path meanwhile
            except FileExistsError:
                raise StoreError(f"{path}: appeared while the store was being created") from None
            tmp.unlink()
        else:
            now = os.lstat(path)
            if (now.st_dev, now.st_ino, now.st_mode, now.st_size) != (
                empty.st_dev, empty.st_ino, empty.st_mode, 0,
            ):  # fmt: skip
                raise StoreError(f"{path}: changed while the store was being created")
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
    """The persistent store at ``path`` (created if missing or a regular 0-byte file; see the
    module docstring for what is refused). Use as a context manager or call :meth:`close`."""

    def __init__(self, path: Path | str) -> None:
        self.path = Path(path)
        try:
            kind = _kind_of(self.path)
            if kind == "file":
                _inspect(self.path)
            else:
                _create(self.path, replace_empty=kind == "empty")
            self._con: sqlite3.Connection | None = sqlite3.connect(self.path, isolation_level=None)
        except OSError as e:
            raise StoreError(f"{self.path}: cannot open ({e.strerror or e})") from e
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
