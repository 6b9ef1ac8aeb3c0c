"""Errors that reach the user as one line and exit code 2 (bad input)."""

from __future__ import annotations


class InputError(Exception):
    """Bad input: a scenario key, a file or a command-line value breaks a rule.

    The message is one line naming the key, its value and the rule.
    """

    exit_code = 2


MEMORY_SHARE = 0.8
"""The most of the machine's free memory a command plans to hold."""


def check_memory(need_bytes: float, what: str, remedy: str) -> None:
    """Refuse, before allocating it, work that would hold more than MEMORY_SHARE of the
    memory free now: ``what`` names the key or flag and what needs the memory."""
    free = free_memory_bytes()
    if need_bytes > MEMORY_SHARE * free:
        raise InputError(f"{what} need about {_size(need_bytes)}, {_size(free)} are free; "
                         f"{remedy}")


def _size(n_bytes: float) -> str:
    """A memory size as people say it: GiB, MiB or kB."""
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20)):
        if n_bytes >= scale:
            return f"{n_bytes / scale:.1f} {unit}"
    return f"{n_bytes / 1e3:.0f} kB"


def free_memory_bytes() -> int:
    """The machine's free physical memory now, bytes."""
    import os

    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_AVPHYS_PAGES")
