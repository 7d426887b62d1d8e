"""Freed memory kept for the next block of a long stream.

glibc hands an allocation of more than about 128 KB back to the kernel the
moment it is freed, so every 1 MB block's numpy temporaries are mapped and
faulted in afresh: a third of a long stream's time went on page faults.
Raising the two thresholds (glibc's ``mallopt``, the knobs that
``MALLOC_MMAP_THRESHOLD_`` and ``MALLOC_TRIM_THRESHOLD_`` set) lets the
same pages serve block after block. Peak memory is unchanged, since a block
needs as much either way; a one-liner never calls this.
"""

from __future__ import annotations

_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
#: Kept below glibc's ceiling for the mmap threshold (32 MB on 64-bit).
_MMAP_THRESHOLD = 16 << 20
_TRIM_THRESHOLD = 64 << 20

_done = False


def keep_freed_memory() -> None:
    """Keep freed blocks of up to 16 MB for reuse, once per process; where
    the C library is not glibc, nothing happens."""
    global _done
    if _done:
        return
    _done = True
    try:
        import ctypes

        libc = ctypes.CDLL(None)
        mallopt = libc.mallopt
    except (OSError, AttributeError, ImportError):
        return
    mallopt(_M_MMAP_THRESHOLD, _MMAP_THRESHOLD)
    mallopt(_M_TRIM_THRESHOLD, _TRIM_THRESHOLD)


def release_freed_memory() -> None:
    """Give the kernel back the freed memory kept so far (glibc's
    ``malloc_trim``), once: when a long stream's blocks move to a reader
    whose temporaries are others (the fast extra's), the numpy path's
    would otherwise stay in the peak beside them."""
    try:
        import ctypes

        ctypes.CDLL(None).malloc_trim(0)
    except (OSError, AttributeError, ImportError):
        pass
