# The paper's experiment in 3D: SCR780 at 8.5 mm/s (Q = 1.669e-9 m^3/s) through a PTFE catheter
# (ID 0.5 mm, OD 1.0 mm) into water, pre-filled with the volume of 1.03 s of injection as the paper starts;
# three drops. The water is reduced gravity with the SCR780-water tension as a Young-Laplace surface pressure on
# the drop and the unbalanced Young force on its contact line, the tension model of the drops measured in
# docs/catheter.md. Experiment: drops of about 1.80e-8 m^3 every 10.48 s (PHYSICS 5). At l0 = 1.25e-4 m this is
# hours of wall time on 2 cores; docs/catheter.md gives the resolutions measured (l0 = 1/6 mm: the liquid first
# climbs the tube as a collar; no drop by t = 6.5 s).
kind: catheter_injection
description: The paper's catheter case in 3D, three drops.
liquid: scr780
ambient: water
solid: ptfe_catheter
tension_model: surface_pressure
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 6.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 1.72e-9
stop_after_drops: 3
domain_width: 1.0e-2
depth_below_tip: 1.2e-2
numerics:
  dimension: 3
  l0: 1.25e-4
  end_time: 35.0
  output_interval: 0.1
  time_step: {viscous_capillary: 0.1}
