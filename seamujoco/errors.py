"""Errors that reach the user as one line and exit code 2 (bad input)."""

from __future__ import annotations


class InputError(Exception):
    """Bad input: a scenario key, a file or a command-line value breaks a rule.

    The message is one line naming the key, its value and the rule.
    """

    exit_code = 2
