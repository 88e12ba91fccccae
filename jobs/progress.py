"""The progress lines of a run: simulated time, steps/s, ETA and each detached drop. The CLI draws them on the
terminal; a service job writes them to its log."""
import math
import sys
import time

from engine.simulate import Observer


class ProgressBar(Observer):
    """Simulated time, steps/s and ETA on stderr: redrawn in place on a terminal, a line per 10% otherwise."""

    def __init__(self, stream=sys.stderr, width=28):
        self.stream = stream
        self.width = width
        self.interactive = stream.isatty()
        self.last_draw = 0.0
        self.last_decile = -1
        self.drops = 0

    def on_start(self, sim):
        self.started = time.perf_counter()
        self.end = sim.numerics.end_time

    def on_step(self, sim, health):
        now = time.perf_counter()
        fraction = min(1.0, sim.t / self.end)
        decile = int(fraction * 10)
        if self.interactive and now - self.last_draw < 0.2:
            return
        if not self.interactive and decile == self.last_decile:
            return
        self.last_draw, self.last_decile = now, decile
        elapsed = now - self.started
        rate = sim.steps / elapsed if elapsed > 0 else 0.0
        eta = elapsed * (1 - fraction) / fraction if fraction > 0 else math.inf
        filled = int(fraction * self.width)
        line = (f"[{'#' * filled}{'.' * (self.width - filled)}] t = {sim.t:.4g}/{self.end:g} s  "
                f"{sim.steps} steps  {rate:.1f} steps/s  dt = {health.dt:.2e} s  ETA {_duration(eta)}")
        self.stream.write(("\r" + line + "\033[K") if self.interactive else line + "\n")
        self.stream.flush()

    def on_event(self, sim, event):
        """A line per detached drop, above the bar."""
        self.drops += event["kind"] == "detachment"
        what = f"drop {self.drops}" if event["kind"] == "detachment" else "satellite"
        unit = "m^2 per m of depth" if sim.dimension == 2 else "m^3"
        line = (f"{what} detached at t = {event['time_s']:.4g} s: volume {event['volume_m3']:.4g} {unit} "
                f"({event['particles']} particles), equivalent diameter {event['equivalent_diameter_m'] * 1e3:.3g} mm")
        self.stream.write(("\r\033[K" + line + "\n") if self.interactive else line + "\n")
        self.stream.flush()
        self.last_draw = 0.0

    def on_finish(self, sim, status, reason):
        if self.interactive:
            self.stream.write("\n")
            self.stream.flush()


def _duration(seconds):
    if not math.isfinite(seconds):
        return "--"
    seconds = int(seconds)
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"
