"""A self-contained HTML replay of a result file: the frames inline, drawn on a canvas by a few lines of script.

No network, no viser: the file opens in any browser. 2D runs are drawn as they are; 3D runs as a side view
(x against z). At most ``max_frames`` frames (evenly chosen) and positions as 16-bit steps of the run's
bounding box, so a replay of a typical run stays a few MB.
"""
import base64
import html
import json

import numpy as np

from engine.io.results import ResultFile
from web.colours import PHASE_COLOURS, liquid_mask

_PAGE = """<!doctype html><html><head><meta charset="utf-8"><title>droplab replay: %(title)s</title>
<style>body{font-family:sans-serif;margin:1em}canvas{border:1px solid #ccc;background:#fff}</style></head><body>
<h3>droplab replay: %(title)s</h3><canvas id="c" width="640" height="640"></canvas><br>
<button id="play">play / pause</button> <input id="slider" type="range" min="0" max="%(last)d" value="0"
style="width:480px"> <span id="label"></span>
<script>
const meta = %(meta)s;
function decode(b64, type) { const bin = atob(b64); const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i); return new type(bytes.buffer); }
const frames = meta.frames.map(f => ({t: f.t, xy: decode(f.xy, Uint16Array), phase: decode(f.phase, Uint8Array),
  liquid: decode(f.liquid, Uint8Array)}));
const c = document.getElementById("c"), g = c.getContext("2d"), slider = document.getElementById("slider");
const [x0, y0, x1, y1] = meta.box, scale = 600 / Math.max(x1 - x0, y1 - y0);
function draw(k) { const f = frames[k]; g.clearRect(0, 0, c.width, c.height);
  const r = Math.max(1, 0.5 * meta.l0 * scale);
  for (let i = 0; i < f.phase.length; i++) {
    const x = x0 + (x1 - x0) * f.xy[2 * i] / 65535, y = y0 + (y1 - y0) * f.xy[2 * i + 1] / 65535;
    g.fillStyle = f.liquid[i] ? meta.colours[f.phase[i] %% meta.colours.length] : "rgb(200,200,205)";
    g.fillRect(20 + (x - x0) * scale - r, 620 - (y - y0) * scale - r, 2 * r, 2 * r); }
  document.getElementById("label").textContent = "t = " + f.t.toPrecision(4) + " s (frame " + (k + 1) + "/" +
    frames.length + ")"; }
let playing = false; slider.oninput = () => draw(+slider.value);
document.getElementById("play").onclick = () => { playing = !playing; };
setInterval(() => { if (playing) { slider.value = (+slider.value + 1) %% frames.length; draw(+slider.value); } }, 100);
draw(0);
</script></body></html>
"""


def replay_html(path, max_frames=200) -> str:
    with ResultFile(path) as result:
        count = result.frame_count
        picks = sorted(set(np.linspace(0, count - 1, min(count, max_frames)).round().astype(int).tolist()))
        dimension = int(result.attrs["dimension"])
        l0 = float(result.attrs["l0_m"])
        title = str(result.attrs.get("case_name") or path)
        read = []
        for index in picks:
            frame = result.frame(index)
            xy = frame["position"][:, [0, dimension - 1]] if dimension == 3 else frame["position"][:, :2]
            read.append((frame, xy.astype(float)))
    low = np.min([xy.min(axis=0) for _, xy in read], axis=0)
    high = np.max([xy.max(axis=0) for _, xy in read], axis=0)
    span = np.where(high > low, high - low, 1.0)
    frames = []
    for frame, xy in read:
        steps = np.round((xy - low) / span * 65535).astype(np.uint16)
        frames.append({"t": frame["time"], "xy": base64.b64encode(steps.tobytes()).decode(),
                       "phase": base64.b64encode(frame["phase"].astype(np.uint8).tobytes()).decode(),
                       "liquid": base64.b64encode(liquid_mask(frame["kind"]).astype(np.uint8).tobytes()).decode()})
    meta = {"frames": frames, "box": [*low.tolist(), *(low + span).tolist()], "l0": l0,
            "colours": [f"rgb({r},{g},{b})" for r, g, b in PHASE_COLOURS.tolist()]}
    return _PAGE % {"title": html.escape(title), "last": len(frames) - 1, "meta": json.dumps(meta)}
