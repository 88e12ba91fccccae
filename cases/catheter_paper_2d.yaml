# The paper's experiment in 2D: SCR780 at 8.5 mm/s through a PTFE catheter (ID 0.5 mm, OD 1.0 mm) into water,
# pre-filled with the volume of 1.03 s of injection as the paper starts; three drops. The water is reduced
# gravity with the SCR780-water tension as a Young-Laplace surface pressure on the drop, as in the 3D paper case.
# 2D volumes are per metre of depth (m^2). Measured: stable over its first 0.5 s (--set numerics.end_time=0.5: 3,392 steps, 19 s on 2 cores);
# not run to a drop (a planar drop is not a physical pendant drop: docs/catheter.md).
kind: catheter_injection
description: The paper's catheter case in 2D (planar), three drops.
liquid: scr780
ambient: water
solid: ptfe_catheter
tension_model: surface_pressure
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 6.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 4.38e-6
stop_after_drops: 3
domain_width: 1.0e-2
depth_below_tip: 1.2e-2
numerics:
  dimension: 2
  l0: 1.0e-4
  end_time: 15.0
  output_interval: 0.1
  time_step: {viscous_capillary: 0.1}
