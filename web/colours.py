"""Particle colours for the viewer and the HTML replay: by phase, pressure or speed, with a legend."""
import numpy as np

from engine.particles import FLUID, INFLOW

MODES = ("phase", "pressure", "speed")
PHASE_COLOURS = np.array([[230, 120, 30], [40, 110, 220], [60, 170, 90], [170, 60, 170]], dtype=np.uint8)
WALL_COLOUR = (200, 200, 205)       # walls and the catheter, faded against the liquids
# a short viridis-like ramp (dark blue -> green -> yellow), interpolated
_RAMP = np.array([[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]], dtype=float)


def ramp(values, low, high):
    """(N, 3) uint8 colours of ``values`` between ``low`` and ``high`` on the ramp."""
    span = high - low if high > low else 1.0
    x = np.clip((np.asarray(values, dtype=float) - low) / span, 0.0, 1.0) * (len(_RAMP) - 1)
    i = np.minimum(x.astype(int), len(_RAMP) - 2)
    f = (x - i)[:, None]
    return ((1 - f) * _RAMP[i] + f * _RAMP[i + 1]).astype(np.uint8)


def liquid_mask(kind):
    return (kind == FLUID) | (kind == INFLOW)


def colours(frame, mode):
    """Colours of a frame's liquid particles and the legend (markdown) that explains them."""
    liquid = liquid_mask(frame["kind"])
    if mode == "phase":
        phase = frame["phase"][liquid].astype(int) % len(PHASE_COLOURS)
        present = sorted(set(phase.tolist()))
        legend = " ".join(f"<span style='color:rgb{tuple(PHASE_COLOURS[p].tolist())}'>&#9679;</span> phase {p}"
                          for p in present)
        return PHASE_COLOURS[phase], legend or "no liquid"
    if mode == "pressure":
        values, unit = frame["pressure"][liquid], "Pa"
    else:
        values, unit = np.linalg.norm(frame["velocity"][liquid], axis=1), "m/s"
    low, high = (float(np.percentile(values, 2)), float(np.percentile(values, 98))) if len(values) else (0.0, 1.0)
    legend = (f"{mode}: <span style='color:rgb(68,1,84)'>&#9632;</span> {low:.3g} {unit} &rarr; "
              f"<span style='color:rgb(253,231,37)'>&#9632;</span> {high:.3g} {unit} (2nd-98th percentile)")
    return ramp(values, low, high), legend


def points3(position):
    """(N, d) positions as (N, 3) float32: a 2D run is drawn in the plane z = 0."""
    out = np.zeros((len(position), 3), dtype=np.float32)
    out[:, :position.shape[1]] = position
    return out
