# The paper's Table 2 materials on a flat PTFE plate, in zero gravity: the contact angle must emerge from
# the three surface energies (Young's angle 26.1 deg is derived from them, never an input).
# SCR780 (0.742 Pa s) spreads slowly from the half disc: its contact line creeps on until about 10 s, so the run
# lasts 16 s and the spurious speed is read over the settled last quarter (R = 2 mm = 10 l0, as in the Young sweep
# of docs/wettability.md; about 4-6 minutes on 2 cores). At l0 = 1e-4 m the drop spreads more slowly: with the
# edge particles it was still spreading after 8 s (docs/wettability.md, "Table 2, run to rest").
# Try other wettabilities with --set liquid.surface_energy=..., --set solid.surface_energy=... and
# --set solid_liquid_energy=... (N/m).
kind: sessile_drop
description: SCR780 drop on the PTFE catheter material, 2D, zero gravity (paper Table 2)
liquid: scr780
solid: ptfe_catheter
drop_radius: 2.0e-3
plate_width: 1.2e-2
numerics:
  dimension: 2
  l0: 2.0e-4
  end_time: 16.0
  output_interval: 0.25
