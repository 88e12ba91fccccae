"""The catheter experiment end to end (issue 4): drops are detected once, reported everywhere, and mass is kept;
the quick preview detaches a drop."""
import json

import h5py
import numpy as np
import pytest

from engine.io.results import ResultWriter
from engine.observe.detachment import DetachmentProbe
from engine.scene import build_scene
from engine.simulate import Observer, Simulation
from engine.spec import load_case
from tests.conftest import CASES


class Events(Observer):
    def __init__(self):
        self.seen = []

    def on_event(self, sim, event):
        self.seen.append(event)


@pytest.mark.parametrize("least", [20, 100000])
def test_a_drop_clear_of_the_tube_is_reported_once_in_the_file_and_the_metrics(tmp_path, least):
    """The detector's contract, on a drop placed 3 l0 below the pre-filled liquid: one event, to every observer
    and to the file, with the drop's particle volume; the run stops after it (stop_after_drops = 1)."""
    case = load_case(CASES / "catheter_planar_2d.yaml", ["numerics.end_time=0.01", "numerics.output_interval=0.005",
                                                          f"drop_min_particles={least}"])
    scene = build_scene(case)
    p, l0 = scene.particles, case.numerics.l0
    cap = (p.kind == 0) & (p.position[:, -1] < -0.5 * case.tube.outer_diameter)
    p.position[cap, -1] -= 3 * l0
    sim = Simulation(case, scene)
    probe, events, out = DetachmentProbe(case), Events(), tmp_path / "clear.h5"
    writer = ResultWriter(out, case, "test", lambda sim, status, reason: {"metrics": probe.metrics(sim)})
    status = sim.run([probe, writer, events])
    assert status == "completed"
    if least > cap.sum():       # fewer particles than drop_min_particles: a satellite, not a drop
        assert [e["kind"] for e in events.seen] == ["satellite"] and probe.metrics(sim)["drops"] == []
        assert probe.metrics(sim)["satellites"] == 1 and not sim.stop_reason
        return
    assert "after 1 detached drop" in sim.stop_reason
    assert len(events.seen) == 1 and events.seen[0]["kind"] == "detachment"
    assert events.seen[0]["particles"] == int(cap.sum())
    assert events.seen[0]["volume_m3"] == pytest.approx(cap.sum() * l0 ** 2)
    with h5py.File(out, "r") as f:
        stored = f["events"][:]
    assert len(stored) == 1 and stored["volume_m3"][0] == pytest.approx(events.seen[0]["volume_m3"])
    metrics = probe.metrics(sim)
    assert metrics["drops"][0]["volume_m3"] == events.seen[0]["volume_m3"]
    assert abs(metrics["mass_balance_error_rel"]) < 0.01


@pytest.fixture(scope="module")
def preview(tmp_path_factory):
    """One run of the shipped quick preview (3D, about 2,700 steps to its drop, the slowest run of the suite),
    shared by the tests below."""
    from tests.conftest import droplab, summary_of
    out = tmp_path_factory.mktemp("catheter") / "preview.h5"
    process = droplab("run", CASES / "catheter_preview_3d.yaml", "-o", out, "--json")
    return process, summary_of(process), out


def test_the_preview_runs_and_keeps_the_injected_mass(preview):
    """Injected (initial liquid + Q t, from the boundary condition) against the liquid present plus the drops
    removed after detaching (counted from particles)."""
    process, summary, out = preview
    assert process.returncode == 0, process.stderr
    assert summary["status"] == "completed"
    assert abs(summary["metrics"]["mass_balance_error_rel"]) < 0.01
    with h5py.File(out, "r") as f:
        counts = f["VTKHDF/NumberOfPoints"][:]
    assert counts[-1] > counts[0]       # the inflow added particles (the run stops before the drop is removed)


def test_the_preview_detaches_a_drop_reported_in_the_file_the_json_and_the_terminal(preview):
    process, summary, out = preview
    drops = summary["metrics"]["drops"]
    assert len(drops) >= 1 and all(d["volume_m3"] > 0 for d in drops)
    assert summary["reason"] == "stopped after 1 detached drop (stop_after_drops)"
    assert "drop 1 detached at t = " in process.stderr
    def refuse(constant):
        raise ValueError(f"{constant} is not JSON")
    json.loads(process.stdout.splitlines()[-1], parse_constant=refuse)     # strict JSON: an unmeasured angle is null
    # the paper's drop in water is outside Harkins & Brown's fit: no corrected Tate volume rather than a guess
    assert summary["metrics"]["harkins_brown_volume_m3"] is None
    with h5py.File(out, "r") as f:
        stored = f["events"][:]
    detached = stored[stored["kind"] == b"detachment"]
    assert len(detached) == len(drops)
    assert detached["volume_m3"][0] == pytest.approx(drops[0]["volume_m3"])
    assert detached["time_s"][0] == pytest.approx(drops[0]["time_s"])


def test_the_cli_prints_each_drop_beside_the_progress_bar():
    import io

    from jobs.progress import ProgressBar
    stream = io.StringIO()
    bar = ProgressBar(stream)

    class Run:
        dimension = 3
    event = {"kind": "detachment", "time_s": 1.25, "volume_m3": 1.8e-8, "particles": 3888,
             "equivalent_diameter_m": 3.25e-3}
    bar.on_event(Run(), event)
    bar.on_event(Run(), {**event, "kind": "satellite", "particles": 2})
    bar.on_event(Run(), event)
    lines = stream.getvalue().splitlines()
    assert lines[0] == ("drop 1 detached at t = 1.25 s: volume 1.8e-08 m^3 (3888 particles), equivalent "
                        "diameter 3.25 mm")
    assert lines[1].startswith("satellite detached") and lines[2].startswith("drop 2 detached")


def test_a_catheter_summary_carries_both_tate_volumes(run_case):
    """The Tate case's summary: Tate's ideal volume and the Harkins-Brown one for its 0.5 mm rim (PHYSICS 6)."""
    process, summary, _ = run_case(CASES / "tate_check_3d.yaml", "numerics.end_time=3e-4",
                                   "numerics.output_interval=3e-4")
    assert process.returncode == 0, process.stderr
    m = summary["metrics"]
    assert m["tate_volume_m3"] == pytest.approx(2.934e-9, rel=1e-3)
    assert m["harkins_brown_volume_m3"] == pytest.approx(2.01e-9, rel=5e-3)


def test_with_the_surface_pressure_the_tube_meets_the_liquid_at_a_contact_line_on_the_rim():
    """The contact line on a thin wall (engine/terms/surface_forces.py ``contact_faces``): a face of the tube is dry
    where no liquid lies in front of it (the outer wall above the pre-fill), wet where it does (the bore), whatever
    lies on its other face; the lowest row also has the tip face. The only sites of the hanging pre-fill are where
    its surface leaves the outer rim, none under the tip face or the bore."""
    case = load_case(CASES / "catheter_planar_2d.yaml", ["tension_model=surface_pressure"])
    sim = Simulation(case, build_scene(case))
    for _ in range(3):
        sim.begin_step()
        sim.step(sim.dt_towards(1.0))
    p, l0, tube = sim.particles, case.numerics.l0, sim.scene.tube
    faces, _, dry, _ = sim.surface_forces.contact_faces(sim, sim.neighbours)
    x, z = p.position[:, 0], p.position[:, 1]
    above = sim.thin_wall & (z > 3 * l0) & (z < tube.top - 2 * case.inflow_depth())
    outer_layer = above & (np.abs(x) > tube.outer - l0)
    bore_layer = above & (np.abs(x) < tube.inner + l0)
    assert outer_layer.sum() >= 20 and bore_layer.sum() >= 20
    assert dry[outer_layer, 0].all() and not dry[bore_layer, 0].any()
    tip_row = sim.thin_wall & (z < l0)
    assert (faces[tip_row, 1, 1] == -1.0).all() and not dry[tip_row, 1].any()     # the pre-fill covers the tip
    sites = np.isfinite(sim.surface_forces.contact_cosine)
    assert sites.any()
    assert (np.abs(x[sites]) > tube.outer).all() and (np.abs(z[sites]) < l0).all()


def test_liquid_flung_above_the_tips_plane_away_from_the_tube_is_detached(tmp_path):
    """Liquid is attached only where it touches the tube: a cluster above the tip's plane beside the tube is not."""
    case = load_case(CASES / "catheter_planar_2d.yaml", ["numerics.end_time=0.01", "numerics.output_interval=0.005"])
    scene = build_scene(case)
    p, l0 = scene.particles, case.numerics.l0
    cap = (p.kind == 0) & (p.position[:, -1] < -0.5 * case.tube.outer_diameter)
    p.position[cap, 0] += 3.0e-3
    p.position[cap, -1] += 3.0e-3 - p.position[cap, -1].min()      # beside the tube, above the tip's plane
    sim = Simulation(case, scene)
    probe, events = DetachmentProbe(case), Events()
    assert sim.run([probe, events]) == "completed"
    assert [e["kind"] for e in events.seen] == ["detachment"] and events.seen[0]["particles"] == int(cap.sum())


def test_a_detached_drop_at_the_regions_side_is_removed_and_stays_in_the_mass_balance():
    """With reduced gravity a detached drop that reaches a side of the region is taken out (it can act on nothing),
    instead of stopping the run when it leaves; its particles stay counted."""
    case = load_case(CASES / "catheter_planar_2d.yaml", ["numerics.end_time=0.01", "numerics.output_interval=0.005",
                                                          "drop_min_particles=100000"])
    scene = build_scene(case)
    p = scene.particles
    cap = (p.kind == 0) & (p.position[:, -1] < -0.5 * case.tube.outer_diameter)
    p.position[cap, 0] += scene.upper[0] - p.position[cap, 0].max() - 0.5 * case.numerics.l0    # against the side
    sim = Simulation(case, scene)
    probe = DetachmentProbe(case)
    before = int(((p.kind == 0) & (p.phase == 0)).sum())
    assert sim.run([probe]) == "completed"
    assert probe.removed_particles == int(cap.sum())
    assert int(((sim.particles.kind == 0) & (sim.particles.phase == 0)).sum()) < before
    assert abs(probe.metrics(sim)["mass_balance_error_rel"]) < 0.01
