"""Run an elementwise kernel over cache-sized blocks of rows.

numpy evaluates an expression one whole-array temporary at a time; on a
million rows every temporary is a fresh 8 MB buffer that misses the caches
and page-faults on first touch. Feeding the same vectorised kernel a few
thousand rows at a time keeps its temporaries in L2 and made the core's
conversions 2–3× faster (see benchmarks/core_speed.py), for a Python loop of
only N/4096 iterations.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .quaternion import FloatArray

BLOCK_ROWS = 4096


def blockwise(
    kernel: Callable[..., None], inputs: tuple[FloatArray, ...], width: int, *, block: int = BLOCK_ROWS
) -> FloatArray:
    """Call ``kernel(*input_blocks, out_block)`` on consecutive row blocks of
    2-D ``inputs`` (each (N, k_i)), filling and returning an (N, width) array."""
    n = len(inputs[0])
    out = np.empty((n, width))
    for start in range(0, n, block):
        stop = start + block
        kernel(*(a[start:stop] for a in inputs), out[start:stop])
    return out
