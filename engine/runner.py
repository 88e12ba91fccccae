"""Run a validated case end to end: scene, time loop, probe, result file, summary."""
import time
from importlib.metadata import PackageNotFoundError, version

from engine.io import checkpoint
from engine.io.results import ResultWriter
from engine.observe import probe_for
from engine.scene import build_scene
from engine.simulate import Observer, Simulation, SimulationFailed


def code_version() -> str:
    try:
        return version("droplab")
    except PackageNotFoundError:
        return "unknown"


class RunOutcome:
    """What a run produced: its status, the reason when it did not complete, and the summary."""

    def __init__(self, status, reason, summary):
        self.status, self.reason, self.summary = status, reason, summary


class _RestoreState(Observer):
    """Gives the probe and the inflow zone their checkpointed state once the probe has started."""

    def __init__(self, keep, saved):
        self.keep, self.saved = keep, saved

    def on_start(self, sim):
        checkpoint.restore_objects(self.keep, self.saved)


def run_case(case, output_path, observers=(), stop_requested=lambda: False, resume=False) -> RunOutcome:
    """Simulate ``case`` into ``output_path``; never raises for a numerical failure, reports it.

    With ``resume``, a run whose file holds a checkpoint goes on from it (a file without one starts over);
    ``resume`` may also be the :class:`engine.io.checkpoint.Checkpoint` of that file, already read.
    """
    saved = checkpoint.read(output_path) if resume is True else (resume or None)
    scene = build_scene(case)
    sim = Simulation(case, scene)
    probe = probe_for(case)
    keep = [probe] + ([scene.inflow] if scene.inflow is not None else [])
    if saved is not None:
        checkpoint.restore_simulation(sim, saved)
    started = time.perf_counter()
    result = {}

    def summarise(sim, status, reason):
        result["summary"] = {
            "case": case.name, "kind": case.kind, "dim": sim.dimension, "particles": int(sim.particles.count),
            "steps": int(sim.steps), "sim_time_s": float(sim.t), "wall_time_s": time.perf_counter() - started,
            "status": status, "reason": reason, "metrics": probe.metrics(sim),
            "timing_s": dict(sim.timers.total), "neighbour_builds": sim.neighbours.builds,
        }
        return result["summary"]

    writer = ResultWriter(output_path, case, code_version(), summarise, keep, saved)
    restorer = [_RestoreState(keep, saved)] if saved is not None else []
    try:
        status = sim.run([probe, *restorer, writer, *observers], stop_requested)
        reason = result["summary"]["reason"]
    except SimulationFailed as failure:
        status, reason = "failed", failure.reason
    return RunOutcome(status, reason, result["summary"])
