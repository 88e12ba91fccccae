"""The browser viewer (viser): follow a running job, replay a finished one, compare, submit. See docs/viewer.md.

Every browser that connects gets its own :class:`ClientView`: its own chosen run, colouring, replay position
and camera, and its own update thread. The thread shows only the newest frame at each tick (20 per second),
and viser replaces a not-yet-sent update of a scene node by the newer one, so a slow browser gets the latest
frame rather than a backlog. Runs come from the job store (``droplab serve``) or from one file
(``droplab view RESULT.h5``); submissions go through the REST API, so the form's refusals are the API's.
"""
import json
import os
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import viser

from web import export
from web.colours import MODES, WALL_COLOUR, colours, liquid_mask, points3
from web.follow import FollowedFile

TICK_S = 0.05
PRESETS = {   # resolution presets of the submit form: the shipped catheter case each one starts from
    "quick": "catheter_preview_3d",
    "standard": "catheter_coarse_3d",
    "fine": "catheter_paper_3d",
}
# measured on the 2-core development machine at l0 = 1/6 mm (docs/catheter.md, Cost), per tension model: the mean
# step (s) and the particle-steps per second. surface_pressure: catheter_preview_3d, 4,748 particles at the end (the
# spec's estimate: 5,169) x 3,146 steps in 166 s over 1.5557 s; potential: the falling pre-fill of the benchmark's
# 3d-falling-prefill-l0-1.67e-4-c2-0.05 row, 8,548 particles x 201 steps in 27.1 s over 0.03 s
MEASURED_STEP = {"surface_pressure": (1.5557 / 3146, 9.0e4), "potential": (0.03 / 201, 6.3e4)}
MEASURED_L0_M = 1.6667e-4       # the capillary limit on the step scales as l0^1.5


class Runs:
    """What a viewer can show: the jobs of a store, or one file."""

    def __init__(self, store=None, single_file=None):
        self.store, self.single_file = store, single_file and Path(single_file)

    def list(self):
        """[(run id, label, result path)] newest first."""
        if self.single_file is not None:
            return [("file", self.single_file.name, self.single_file)]
        jobs, _ = self.store.query(limit=200)      # labels never change: the state is shown beside
        return [(j["id"], f"{j['id']} {j['case_name']}", self.store.result_path(j["id"])) for j in jobs]

    def job(self, run_id):
        return None if self.store is None or run_id == "file" else self.store.get(run_id)

    def comparisons(self):
        if self.store is None:
            return []
        jobs, _ = self.store.query(limit=500)
        return sorted({j["comparison_id"] for j in jobs if j["comparison_id"]})


class Viewer:
    """A viser server on ``port`` that gives every browser its own view."""

    def __init__(self, runs: Runs, host="127.0.0.1", port=8080, api_url=None, library=None):
        self.runs, self.api_url, self.library = runs, api_url, library
        self.server = viser.ViserServer(host=host, port=port, label="droplab", verbose=False)
        self.server.gui.configure_theme(control_width="large", dark_mode=False)
        self.views = {}
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)

    def _connect(self, client):
        self.views[client.client_id] = ClientView(self, client)

    def _disconnect(self, client):
        view = self.views.pop(client.client_id, None)
        if view is not None:
            view.close()

    def close(self):
        for view in list(self.views.values()):
            view.close()
        self.server.stop()


class ClientView:
    """One browser's view: its GUI, its scene and the thread that keeps them current."""

    def __init__(self, viewer, client):
        self.viewer, self.client = viewer, client
        self.runs = viewer.runs
        self.stop = threading.Event()
        # the update thread and viser's callback threads share the view's state; re-entrant, because setting a
        # GUI value from the update thread calls that control's callbacks at once, in the same thread
        self.lock = threading.RLock()
        self.file = None
        self.run_id = None
        self.shown = None           # (run id, frame index, colour mode) on screen
        self.frame_index = 0
        self.play_position = 0.0    # frames, fractional: 0.5x advances a frame every other tick
        self.playing = False
        self.events_seen = 0
        self.events = []            # the chosen run's events read so far
        self.markers = []
        self.second = None          # the run shown beside, for comparison
        self.second_shown = None
        self.walls_drawn = None     # (run id, wall count) of the walls on screen: they are drawn once
        self.framed = False         # whether the camera has been aimed at the current run
        self.camera_ready = threading.Event()     # the browser has sent its camera (aiming earlier is undone)
        client.camera.on_update(lambda _: self.camera_ready.set())
        # viser connects a client once its first camera message is in, before this view exists, so that message
        # never reaches the callback above; without this a view waited for a second one, which a browser that is
        # left alone may never send, and kept viser's default camera, far from the run
        if getattr(getattr(client.camera, "_state", None), "update_timestamp", 0.0):
            self.camera_ready.set()
        self._build_gui()
        threading.Thread(target=self._loop, daemon=True, name=f"view-{client.client_id}").start()

    def close(self):
        self.stop.set()
        with self.lock:
            for followed in (self.file, self.second):
                if followed is not None:
                    followed.close()

    # ---- GUI ----------------------------------------------------------------------------------------
    def _build_gui(self):
        gui = self.client.gui
        tabs = gui.add_tab_group()
        with tabs.add_tab("Runs"):
            options = self._run_options()
            self.run_menu = gui.add_dropdown("run", options, initial_value=options[0])
            self.status = gui.add_markdown("no run chosen")
            self.colour_menu = gui.add_dropdown("colour by", MODES, initial_value="phase")
            self.legend = gui.add_markdown("")
            self.follow = gui.add_checkbox("follow live", True)
            self.slider = gui.add_slider("frame", min=0, max=1, step=1, initial_value=0)
            self.play = gui.add_button("play / pause")
            self.speed = gui.add_dropdown("speed", ("0.5x", "1x", "2x", "4x"), initial_value="1x")
            self.export_button = gui.add_button("export HTML replay")
        with tabs.add_tab("Drops"):
            self.drop_list = gui.add_markdown("no drops yet")
            self.drop_plot = gui.add_plotly(_drop_figure([]), aspect=1.2)
        with tabs.add_tab("Compare"):
            comparisons = ["(none)", *self.runs.comparisons()]
            self.compare_menu = gui.add_dropdown("comparison", comparisons, initial_value=comparisons[0])
            self.compare_table = gui.add_markdown("")
            self.compare_plot = gui.add_plotly(_bar_figure([]), aspect=1.2)
            beside = ["(none)", *options]
            self.beside_menu = gui.add_dropdown("run beside", beside, initial_value=beside[0])
        if self.viewer.api_url:
            with tabs.add_tab("Submit"):
                self._build_form(gui)
        self.run_menu.on_update(lambda _: self._choose(self.run_menu.value))
        self.colour_menu.on_update(lambda _: self._redraw())
        self.slider.on_update(self._slid)
        self.play.on_click(lambda _: self._toggle_play())
        self.export_button.on_click(lambda _: self._export())
        self.compare_menu.on_update(lambda _: self._show_comparison())
        self.beside_menu.on_update(lambda _: self._choose_beside())
        if options[0] != "(no runs yet)":
            self._choose(options[0])

    def _build_form(self, gui):
        library = self.viewer.library() if self.viewer.library else {"liquids": [], "solids": []}
        liquids, solids = library["liquids"] or ["scr780"], library["solids"] or ["ptfe_catheter"]
        self.form = {
            "liquid": gui.add_dropdown("injected liquid", liquids, initial_value="scr780" if "scr780" in liquids
                                       else liquids[0]),
            "ambient": gui.add_dropdown("ambient liquid", liquids, initial_value="water" if "water" in liquids
                                        else liquids[0]),
            "solid": gui.add_dropdown("tube material", solids, initial_value=solids[0]),
            "inner_diameter": gui.add_number("tube inner diameter (m)", 0.5e-3, step=1e-5),
            "outer_diameter": gui.add_number("tube outer diameter (m)", 1.0e-3, step=1e-5),
            "mean_speed": gui.add_number("injection mean speed (m/s)", 8.5e-3, step=1e-4),
            "preset": gui.add_dropdown("resolution", tuple(PRESETS), initial_value="quick"),
        }
        self.estimate = gui.add_markdown(_estimate_text("quick"))
        self.form["preset"].on_update(lambda _: setattr(self.estimate, "content",
                                                        _estimate_text(self.form["preset"].value)))
        self.submit_button = gui.add_button("submit")
        self.submit_message = gui.add_markdown("")
        self.submit_button.on_click(lambda _: self._submit())

    def _run_options(self):
        options = [label for _, label, _ in self.runs.list()]
        return tuple(options) or ("(no runs yet)",)

    # ---- choices --------------------------------------------------------------------------------------
    def _choose(self, label):
        for run_id, run_label, path in self.runs.list():
            if run_label == label:
                with self.lock:
                    if self.file is not None:
                        self.file.close()
                    self.run_id, self.file = run_id, FollowedFile(path)
                    self.shown, self.frame_index, self.events_seen, self.playing = None, 0, 0, False
                    self.events = []
                    for marker in self.markers:
                        marker.remove()
                    self.markers = []
                    self.framed = False
                return

    def _choose_beside(self):
        label = self.beside_menu.value
        with self.lock:
            if self.second is not None:
                self.second.close()
            self.second = None
            for run_id, run_label, path in self.runs.list():
                if run_label == label:
                    self.second = FollowedFile(path)
            self.second_shown = None
        if self.second is None:
            self.client.scene.add_point_cloud("/beside", np.zeros((0, 3), np.float32), (0, 0, 0), visible=False)

    def _slid(self, _):
        with self.lock:     # not between the update thread's reading of follow and its drawing of the frame
            if self.slider.value != self.frame_index:
                self.follow.value = False
                self.frame_index = int(self.slider.value)
                self.play_position = float(self.frame_index)      # playback goes on from where the slider is

    def _toggle_play(self):
        with self.lock:
            self.playing = not self.playing
            if self.playing:
                self.follow.value = False
                self.play_position = float(self.frame_index)

    def _select_run(self, label):
        """Show the run ``label`` in the menu and the scene (the menu's callback chooses it when the value changes)."""
        if self.run_menu.value == label:
            self._choose(label)
        else:
            self.run_menu.value = label

    def _redraw(self):
        self.shown = None

    # ---- the update thread ------------------------------------------------------------------------------
    def _loop(self):
        last_list = 0.0
        while not self.stop.wait(TICK_S):
            try:
                now = time.monotonic()
                if now - last_list > 2.0:
                    last_list = now
                    self._refresh_menus()
                with self.lock:
                    self._tick()
            except Exception as error:      # one bad read must not end this browser's view
                self.status.content = f"viewer: {type(error).__name__}: {error}"

    def _refresh_menus(self):
        options = self._run_options()
        if tuple(self.run_menu.options) != options:
            current = self.run_menu.value
            self.run_menu.options = options
            beside = ("(none)", *options)
            self.beside_menu.options = beside
            if current in options:
                self.run_menu.value = current
            elif self.run_id is None and options[0] != "(no runs yet)":
                self._select_run(options[0])
        comparisons = ("(none)", *self.runs.comparisons())
        if tuple(self.compare_menu.options) != comparisons:
            self.compare_menu.options = comparisons

    def _tick(self):
        if self.file is None:
            return
        count = self.file.poll()
        job = self.runs.job(self.run_id)
        state = job["state"] if job else self.file.status
        progress = f", {100 * job['progress']:.0f} %" if job else ""
        if count == 0:
            self.status.content = f"**{state}**{progress}: no frame yet"
            return
        if self.slider.max != count - 1:
            self.slider.max = max(1, count - 1)
        if self.follow.value:
            self.frame_index = count - 1
        elif self.playing:      # 1x: five frames a second (a tick is 0.05 s)
            step = {"0.5x": 0.125, "1x": 0.25, "2x": 0.5, "4x": 1.0}[self.speed.value]
            self.play_position = min(count - 1.0, self.play_position + step)
            self.frame_index = int(self.play_position)
            if self.frame_index == count - 1:
                self.playing = False
        self.frame_index = min(self.frame_index, count - 1)
        # the last entry turns true when the camera can be aimed, so a frame drawn before that is drawn again
        key = (self.run_id, self.frame_index, self.colour_menu.value, count if self.follow.value else 0,
               self.framed or self.camera_ready.is_set())
        if key != self.shown:
            frame = self.file.frame(self.frame_index)
            self._show(frame)
            self.shown = key
            if self.slider.value != self.frame_index:
                self.slider.value = self.frame_index
            self.status.content = (f"**{state}**{progress} · frame {self.frame_index + 1}/{count} · "
                                   f"t = {frame['time']:.4g} s · {len(frame['kind'])} particles")
        self._events(job)
        if self.second is not None:
            self._show_beside()

    def _show(self, frame):
        scene, l0 = self.client.scene, self.file.l0
        liquid = liquid_mask(frame["kind"])
        colour, legend = colours(frame, self.colour_menu.value)
        points = points3(frame["position"])
        scene.add_point_cloud("/run/liquid", points[liquid], colour, point_size=l0, point_shape="circle",
                              precision="float32")
        walls = points[~liquid]
        if self.walls_drawn != (self.run_id, len(walls)):
            scene.add_point_cloud("/run/walls", walls, WALL_COLOUR, point_size=0.6 * l0, point_shape="circle",
                                  point_shading="flat", precision="float32")
            self.walls_drawn = (self.run_id, len(walls))
        self.legend.content = legend
        if not self.framed and self.camera_ready.is_set() and len(points):
            self._frame_camera(points)
            self.framed = True

    def _frame_camera(self, points):
        low, high = points.min(axis=0), points.max(axis=0)
        centre = (low + high) / 2
        size = float(max(high - low)) or 1e-2
        flat = abs(high[2] - low[2]) < 1e-12        # a 2D run: look at its plane from +z, y up
        camera = self.client.camera
        camera.up_direction = (0.0, 1.0, 0.0) if flat else (0.0, 0.0, 1.0)
        offset = np.array([0.0, 0.0, 1.6 * size]) if flat else np.array([1.4 * size, -1.4 * size, 0.6 * size])
        camera.position = tuple(centre + offset)
        camera.look_at = tuple(centre)

    def _show_beside(self):
        count = self.second.poll()
        if count == 0:
            return
        index = min(self.frame_index, count - 1)
        if self.second_shown == (index, self.colour_menu.value):
            return
        frame = self.second.frame(index)
        liquid = liquid_mask(frame["kind"])
        points = points3(frame["position"])
        shift = np.zeros(3, np.float32)
        shift[0] = 1.2 * float(np.ptp(points[:, 0])) if len(points) else 0.0
        colour, _ = colours(frame, self.colour_menu.value)
        self.client.scene.add_point_cloud("/beside", points[liquid] + shift, colour, point_size=self.second.l0,
                                          point_shape="circle", precision="float32")
        self.second_shown = (index, self.colour_menu.value)

    def _events(self, job):
        if job is not None:     # only the events not seen yet: this runs at every tick
            events = self.events + self.runs.store.events(self.run_id, after=self.events[-1]["seq"] if self.events
                                                          else -1)
        else:
            events = [_event_dict(row) for row in self.file.events()]
        self.events = events
        if len(events) == self.events_seen:
            return
        for event in events[self.events_seen:]:
            if event["kind"] == "detachment":
                self.client.add_notification("drop detached", f"t = {event['time_s']:.4g} s, volume "
                                             f"{event['volume_m3']:.3g} m^3", auto_close_seconds=8.0,
                                             color="blue")
                self.markers.append(self.client.scene.add_icosphere(
                    f"/drops/{len(self.markers)}", radius=0.5 * (event.get("equivalent_diameter_m") or 1e-3),
                    color=(250, 60, 60), position=tuple(event["position_m"]), opacity=0.35))
        self.events_seen = len(events)
        drops = [e for e in events if e["kind"] == "detachment"]
        rows = "\n".join(f"| {i + 1} | {e['time_s']:.4g} | {e['volume_m3']:.4g} | {e['particles']} |"
                         for i, e in enumerate(drops))
        self.drop_list.content = ("| drop | time (s) | volume (m^3) | particles |\n|---|---|---|---|\n" + rows
                                  if drops else "no drops yet")
        self.drop_plot.figure = _drop_figure(drops)

    # ---- compare, export, submit ------------------------------------------------------------------------
    def _show_comparison(self):
        choice = self.compare_menu.value
        if choice == "(none)" or not self.viewer.api_url:
            self.compare_table.content = ""
            return
        status, table = _call(self.viewer.api_url, "GET", f"/comparisons/{choice}")
        if status != 200:
            self.compare_table.content = f"cannot read comparison {choice}: {table}"
            return
        rows = table["rows"]

        def cell(value, fmt):
            return "-" if value is None else format(value, fmt)
        self.compare_table.content = (
            f"**{table['case']}**, varying `{table['field']}`\n\n"
            "| variant | state | drops | volume (m^3) | interval (s) | angle (deg) | Young (deg) |\n"
            "|---|---|---|---|---|---|---|\n" +
            "\n".join(f"| {r['variant']} | {r['state']} | {r['drops']} | {cell(r['drop_volume_m3'], '.3g')} | "
                      f"{cell(r['drop_interval_s'], '.3g')} | {cell(r['contact_angle_deg'], '.1f')} | "
                      f"{cell(r['young_angle_deg'], '.1f')} |" for r in rows))
        self.compare_plot.figure = _bar_figure(rows)

    def _export(self):
        if self.file is None or self.file.reader is None:
            return
        html = export.replay_html(self.file.path)
        self.client.send_file_download(f"droplab-{self.run_id}.html", html.encode())

    def _submit(self):
        f = {name: handle.value for name, handle in self.form.items()}
        case = PRESETS[f.pop("preset")]
        overrides = {"liquid": f["liquid"], "ambient": f["ambient"], "solid": f["solid"],
                     "tube.inner_diameter": f["inner_diameter"], "tube.outer_diameter": f["outer_diameter"],
                     "injection": {"mean_speed": f["mean_speed"]}}
        status, answer = _call(self.viewer.api_url, "POST", "/jobs", {"case": case, "overrides": overrides})
        if status == 201:
            self.submit_message.content = f"queued as job **{answer['id']}**"
            self._refresh_menus()
            for run_id, label, _ in self.runs.list():
                if run_id == answer["id"]:
                    self._select_run(label)
        else:
            error = answer.get("error", {}) if isinstance(answer, dict) else {}
            lines = [f"- `{p['field']}`: {p['message']}" if p.get("field") else f"- {p['message']}"
                     for p in error.get("problems", [])]
            self.submit_message.content = f"**refused**: {error.get('detail', answer)}\n" + "\n".join(lines)


def _event_dict(row):
    return {"time_s": float(row["time_s"]), "kind": row["kind"].decode(), "volume_m3": float(row["volume_m3"]),
            "particles": int(row["particles"]), "position_m": row["position_m"].tolist(),
            "equivalent_diameter_m": float(row["equivalent_diameter_m"])}


def _drop_figure(drops):
    import plotly.graph_objects as go
    fig = go.Figure()
    times = [d["time_s"] for d in drops]
    volumes = [d["volume_m3"] for d in drops]
    intervals = [b - a for a, b in zip([0.0, *times], times)]
    fig.add_trace(go.Scatter(x=times, y=volumes, mode="lines+markers", name="volume (m^3)"))
    fig.add_trace(go.Scatter(x=times, y=intervals, mode="lines+markers", name="interval (s)", yaxis="y2"))
    # from zero to above the largest value: plotly's own range for a single point is +-1 around it
    fig.update_layout(margin=dict(l=40, r=40, t=30, b=30), title="drops",
                      xaxis=dict(title="t (s)", range=[0, 1.15 * max(times)] if drops else None),
                      yaxis=dict(title="volume (m^3)", range=[0, 1.15 * max(volumes)] if drops else None),
                      yaxis2=dict(title="interval (s)", overlaying="y", side="right",
                                  range=[0, 1.15 * max(intervals)] if drops else None),
                      legend=dict(orientation="h"))
    return fig


def _bar_figure(rows):
    import plotly.graph_objects as go
    fig = go.Figure()
    variants = [r["variant"] for r in rows]
    fig.add_trace(go.Bar(x=variants, y=[r["drop_volume_m3"] or 0 for r in rows], name="drop volume (m^3)"))
    fig.add_trace(go.Bar(x=variants, y=[r["contact_angle_deg"] or 0 for r in rows], name="contact angle (deg)",
                         yaxis="y2"))
    fig.update_layout(barmode="group", margin=dict(l=40, r=40, t=30, b=30), title="per variant",
                      yaxis2=dict(overlaying="y", side="right"), legend=dict(orientation="h"))
    return fig


def _estimate_text(preset):
    """An estimated run time: particles x steps / the measured rate, the steps from the mean step measured with the
    case's tension model, scaled by the capillary limit's l0^1.5 (see MEASURED_STEP)."""
    from engine.spec import load_case
    from engine.spec.loading import shipped_cases
    case = load_case(shipped_cases()[PRESETS[preset]])
    numerics = case.numerics
    particles = case.estimate_particles()
    step, rate = MEASURED_STEP[case.tension_method()]
    dt = step * (numerics.l0 / MEASURED_L0_M) ** 1.5
    seconds = particles * numerics.end_time / dt / rate
    return (f"`{PRESETS[preset]}`: {numerics.dimension}D, l0 = {numerics.l0 * 1e3:.3g} mm, "
            f"{numerics.end_time:g} s simulated, about {particles:,} particles: estimated run time "
            f"**{_duration(seconds)}** on 2 cores, less if it stops early after its drops")


def _duration(seconds):
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def _call(base, method, path, body=None):
    """A call to the service's REST API, with its token when one is set (DROPLAB_TOKEN)."""
    headers = {"Content-Type": "application/json"}
    if os.environ.get("DROPLAB_TOKEN"):
        headers["Authorization"] = f"Bearer {os.environ['DROPLAB_TOKEN']}"
    request = urllib.request.Request(base + path, method=method,
                                     data=None if body is None else json.dumps(body).encode(), headers=headers)
    try:
        with urllib.request.urlopen(request, timeout=30) as response:
            return response.status, json.loads(response.read() or b"null")
    except urllib.error.HTTPError as error:
        return error.code, json.loads(error.read() or b"null")
    except OSError as error:
        return 0, str(error)
