"""The one injectable clock every timed node reads (py_trees' own Timeout reads time.monotonic)."""

from __future__ import annotations

import time
from typing import Protocol


class Clock(Protocol):
    def now(self) -> float: ...

    def advance(self) -> None: ...


class SimClock:
    """Simulated time: advances by ``tick_s`` per tick, so the same input gives the same record."""

    def __init__(self, tick_s: float = 0.1, start: float = 0.0):
        self.tick_s = tick_s
        self._ticks = 0
        self._start = start

    def now(self) -> float:
        return self._start + self._ticks * self.tick_s

    def advance(self) -> None:
        self._ticks += 1

    @property
    def ticks(self) -> int:
        return self._ticks


class WallClock:
    """Real time, for running against hardware; ``advance`` is a no-op."""

    tick_s = 0.0

    def __init__(self) -> None:
        self._origin = time.monotonic()

    def now(self) -> float:
        return time.monotonic() - self._origin

    def advance(self) -> None:
        return None
