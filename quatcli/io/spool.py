"""Rows of floats kept on disk between two passes over a stream, so that
memory stays flat whatever its length."""

from __future__ import annotations

import numpy as np


class Spool:
    """Rows of floats kept in a temporary file, not in memory, to be read
    again after a first pass (the mean, then the angles to it)."""

    BLOCK = 65536

    def __init__(self, width: int):
        import tempfile

        self.width = width
        self.file = tempfile.TemporaryFile()
        self.rows = 0

    def write(self, values: np.ndarray) -> None:
        self.file.write(np.ascontiguousarray(values, dtype=np.float64).tobytes())
        self.rows += len(values)

    def read(self):
        self.file.seek(0)
        while True:
            data = self.file.read(self.BLOCK * self.width * 8)
            if not data:
                return
            yield np.frombuffer(data, dtype=np.float64).reshape(-1, self.width)
