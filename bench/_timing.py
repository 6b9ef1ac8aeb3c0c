"""Timing helper of the benchmarks: the best of several repeats (the machine is shared)."""

from __future__ import annotations

import math
import time


def best_us(fn, number: int = 2000, repeats: int = 7) -> float:
    """Microseconds per call of ``fn``: the fastest of ``repeats`` runs of ``number`` calls."""
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best * 1e6
