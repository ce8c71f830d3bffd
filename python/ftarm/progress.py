"""A progress bar on stderr for the command line: drawn only on a terminal, and only once the
work has taken longer than a second (shorter work finishes without one)."""

from __future__ import annotations

import sys
import time


class ProgressBar:
    """`update(done, total)` redraws the bar; `close()` ends its line if one was drawn."""

    def __init__(self, label: str, delay: float = 1.0, stream=None) -> None:
        self.label = label
        self.delay = delay
        self.stream = stream if stream is not None else sys.stderr
        self.started = time.monotonic()
        self.drawn = False

    def update(self, done: float, total: float, unit: str = "") -> None:
        if not self.stream.isatty() or time.monotonic() - self.started < self.delay:
            return
        width = 30
        share = min(max(done / total, 0.0), 1.0) if total > 0 else 1.0
        filled = int(width * share)
        count = f"{done:.1f}/{total:.1f} {unit}".rstrip() if unit else f"{done:.0f}/{total:.0f}"
        self.stream.write(f"\r{self.label:>8s} [{'#' * filled}{'.' * (width - filled)}] {count}")
        self.stream.flush()
        self.drawn = True

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False
