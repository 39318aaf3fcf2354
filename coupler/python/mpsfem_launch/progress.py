"""Progress display: a live line on a terminal, a plain line now and then otherwise."""

from __future__ import annotations

import sys
import time


def _clock(seconds: float) -> str:
    seconds = max(0, int(seconds))
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class Progress:
    def __init__(self, name: str, stream=sys.stderr, plain_every_s: float = 10.0):
        self.name = name
        self.stream = stream
        self.live = stream.isatty()
        self.plain_every_s = plain_every_s
        self.started = time.monotonic()
        self._last_plain = -1e9
        self._first: tuple[float, float, int] | None = None  # (wall, simulated, steps) at the first report
        self.reached = 0.0

    def update(self, line: str) -> None:
        fields = dict(part.split("=", 1) for part in line.split()[1:] if "=" in part)
        try:
            reached, end, steps = float(fields["time"]), float(fields["end"]), int(fields["steps"])
        except (KeyError, ValueError):
            return
        now = time.monotonic()
        self.reached = reached
        if self._first is None:
            self._first = (now, reached, steps)
        wall0, sim0, steps0 = self._first
        rate = (steps - steps0) / (now - wall0) if now > wall0 else 0.0
        sim_rate = (reached - sim0) / (now - wall0) if now > wall0 else 0.0
        eta = (end - reached) / sim_rate if sim_rate > 0 else float("nan")
        text = (
            f"{self.name}: t = {reached:.4f} / {end:.4f} s ({100 * reached / end:5.1f}%), "
            f"{rate:,.0f} steps/s, elapsed {_clock(now - self.started)}, "
            f"left {_clock(eta) if eta == eta else '?'}"
        )
        if self.live:
            self.stream.write("\r\033[K" + text)
            self.stream.flush()
        elif now - self._last_plain >= self.plain_every_s or reached >= end:
            self._last_plain = now
            self.stream.write(text + "\n")
            self.stream.flush()

    def close(self) -> None:
        if self.live:
            self.stream.write("\n")
            self.stream.flush()
