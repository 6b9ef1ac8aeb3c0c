"""numba's ``njit`` with its on-disk cache wherever one can be kept.

numba keeps compiled kernels beside the package (its ``__pycache__``) and, where that folder
is not writable (a system install), in the user's cache folder (~/.cache/numba or
NUMBA_CACHE_DIR). Where neither can be written (a read-only install run with no writable
home), numba refuses ``cache=True`` at import; the kernels are then compiled in each process
instead, which costs seconds, not the run.
"""

from __future__ import annotations

import math

from numba import njit


def cached_njit(refcounts: bool = True, **options):
    """``numba.njit(cache=True, **options)``, or without the cache when there is nowhere
    to keep one.

    refcounts=False for a kernel that makes no arrays (it works in arrays it is given and
    calls only such kernels): numba's runtime then leaves out its reference counting of the
    arrays passed, an atomic increment and decrement of each at every call, which cost 8 %
    of the per-step kernels (they pass some hundred arrays a step)."""
    if not refcounts:
        options["_nrt"] = False

    def decorate(function):
        try:
            return njit(cache=True, **options)(function)
        except RuntimeError:  # "cannot cache function ...: no locator available"
            return njit(**options)(function)

    return decorate


@cached_njit(refcounts=False)
def wrap_pi(angle: float) -> float:
    """An angle (rad) wrapped to [-pi, pi) in compiled code: seamujoco.conventions.wrap_angle
    for the kernels."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi
