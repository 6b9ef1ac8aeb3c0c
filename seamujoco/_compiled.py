"""numba's ``njit`` with its on-disk cache wherever one can be kept.

numba keeps compiled kernels beside the package (its ``__pycache__``) and, where that folder
is not writable (a system install), in the user's cache folder (~/.cache/numba or
NUMBA_CACHE_DIR). Where neither can be written (a read-only install run with no writable
home), numba refuses ``cache=True`` at import; the kernels are then compiled in each process
instead, which costs seconds, not the run.

numba checks a cached kernel against its own source file only, while a kernel that calls
another module's kernel holds that one's code compiled in: edit the callee, and the caller's
cache would go on running the old code. So every kernel's cache is also keyed to the sources
of all the package's kernel modules (``kernel_sources_digest``): any change to one of them
compiles every kernel again, once.
"""

from __future__ import annotations

import hashlib
import math
from functools import lru_cache
from pathlib import Path

from numba import njit


@lru_cache(maxsize=1)
def kernel_sources_digest() -> str:
    """A digest of the sources of every module of the package that defines kernels."""
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).parent.rglob("*.py")):
        text = path.read_bytes()
        if b"cached_njit(" in text:
            digest.update(path.name.encode() + b"\0" + text)
    return digest.hexdigest()[:16]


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
        # numba names the cache files after the qualified name: with the digest in it, a
        # change to any kernel module leaves every earlier cache file unread
        function.__qualname__ = f"{function.__qualname__}_{kernel_sources_digest()}"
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


def named_record(dtype, values: dict):
    """A record of ``dtype`` (a numpy structured type: a kernel's parameters, read as
    ``p.name`` in the kernel) holding ``values``, as an array of one: every field given and
    none unknown, so that a field added or renamed is never silently left at zero."""
    import numpy as np

    missing, unknown = set(dtype.names) - set(values), set(values) - set(dtype.names)
    if missing or unknown:
        raise ValueError(f"record fields: missing {sorted(missing)}, unknown {sorted(unknown)}")
    record = np.zeros(1, dtype)
    for name, value in values.items():
        record[name] = value
    return record
