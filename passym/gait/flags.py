"""The warnings of one trial analysis: ``{"code", "message"}`` records in the order raised.

Codes are machine-readable (``"long_gap"``, ``"dead_plate"``, ...); messages are one line.
"""

from __future__ import annotations


class Flags:
    """Collects flags; call it as ``flags(code, message)``."""

    def __init__(self) -> None:
        self.records: list[dict[str, str]] = []

    def __call__(self, code: str, message: str) -> None:
        self.records.append({"code": code, "message": message})
