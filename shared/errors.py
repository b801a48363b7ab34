"""The one error root: every error that Word2Wave raises on purpose is a `W2WError`, so that a
service, the bus or the command line can tell a refusal meant for a person (its message says
what and why) from a bug. Each area subclasses it (`shared.language.errors`, `BusError`, …)."""

from __future__ import annotations


class W2WError(Exception):
    """Root of every error Word2Wave raises on purpose; its message is for the person asking."""
