"""Progress for the slow steps (loading robot meshes, writing an export): on a terminal only.

A pipe or a file gets nothing, so ``bt-vla run --json > record.json`` and CI logs stay clean; the final
one-line result (``playback written to ...``) is printed by the caller either way.
"""

from __future__ import annotations

import sys
from typing import TextIO


class Progress:
    """Call with (done, total, what): redraws one status line on stderr when stderr is a terminal."""

    def __init__(self, stream: TextIO | None = None, enabled: bool | None = None):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = _is_terminal(self.stream) if enabled is None else enabled
        self._open = False

    def __call__(self, done: int, total: int, what: str) -> None:
        if not self.enabled:
            return
        width = 24
        filled = width * done // max(total, 1)
        bar = "█" * filled + "·" * (width - filled)
        self.stream.write(f"\r{what:<16} {bar} {done}/{total}")
        self._open = done < total
        if not self._open:
            self.stream.write("\n")
        self.stream.flush()

    def note(self, message: str) -> None:
        """A status line (``exporting plan.html ...``) shown on a terminal only."""
        if not self.enabled:
            return
        if self._open:
            self.stream.write("\n")
            self._open = False
        self.stream.write(message + "\n")
        self.stream.flush()


def _is_terminal(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # closed or not a real stream
        return False
