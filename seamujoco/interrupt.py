"""Ctrl-C and SIGTERM for the command line, from its first instant to its last.

The command line installs :class:`Interrupt` for SIGINT and SIGTERM. It remembers the
signal and raises KeyboardInterrupt, except while a module is being imported: an exception
thrown into an import breaks it in ways that are not an interrupt (numpy's C extension
reports "PyCapsule_Import could not import module", an import lock's callback swallows it
and the command runs on). A run or a study asks :func:`pending` before it writes anything,
and the command line after the command returns.
"""

from __future__ import annotations

import signal


class Interrupt:
    """A SIGINT/SIGTERM handler that keeps the signal's name and raises KeyboardInterrupt
    (outside imports)."""

    def __init__(self) -> None:
        self.received: str | None = None

    def __call__(self, signum, frame) -> None:
        self.received = signal.Signals(signum).name
        if not _importing(frame):
            raise KeyboardInterrupt


def _importing(frame) -> bool:
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def pending(handler=None) -> str | None:
    """The signal an :class:`Interrupt` handler (by default the SIGINT handler installed
    now) has received, else None."""
    handler = signal.getsignal(signal.SIGINT) if handler is None else handler
    return handler.received if isinstance(handler, Interrupt) else None
