"""A simulated full disk for tests: ``os.write`` into files under one directory fails with
ENOSPC once a byte budget is used up (first a short write, as a real disk does).

The trace writer and the report writer write through ``os.write``, so this reaches both.
"""

from __future__ import annotations

import errno
import os
from pathlib import Path

_real_write = os.write


class FullDisk:
    def __init__(self, directory: Path, free_bytes: int) -> None:
        self.directory = str(Path(directory).resolve()) + os.sep
        self.free_bytes = free_bytes
        self.used = 0
        self.refused = 0  # writes that failed with ENOSPC

    def write(self, fd: int, data: bytes | memoryview) -> int:
        try:
            target = os.readlink(f"/proc/self/fd/{fd}")
        except OSError:
            target = ""
        if not target.startswith(self.directory):
            return _real_write(fd, data)
        room = self.free_bytes - self.used
        if room <= 0:
            self.refused += 1
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        n = _real_write(fd, bytes(data[:room]))
        self.used += n
        return n

    def install(self) -> FullDisk:
        """Replace ``os.write`` for the rest of the process (a child process)."""
        os.write = self.write  # type: ignore[assignment]
        return self
