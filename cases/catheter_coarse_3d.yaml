# Coarse 3D version of the paper's experiment (Mukai et al., GRAPP 2023): SCR780 pushed at 8.5 mm/s out of a
# PTFE catheter (ID 0.5 mm, OD 1.0 mm) into water, with l0 = 1/6 mm (6 spacings across the tube), the water as
# reduced gravity and the SCR780-water tension on the drop's surface. It starts with a drop of 2.5e-8 m^3
# (1.4 times the experiment's detaching volume) hanging from the tip and stops after the first drop. Measured
# so far: the drop climbs the tube and hangs (docs/catheter.md). About 40 ms per step on 2 cores.
kind: catheter_injection
description: Coarse 3D catheter case (l0 = 1/6 mm), a drop near the experiment's size at the start.
liquid: scr780
ambient: water
solid: ptfe_catheter
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 5.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 2.5e-8
stop_after_drops: 1
domain_width: 8.0e-3
depth_below_tip: 1.2e-2
numerics:
  dimension: 3
  l0: 1.6667e-4
  end_time: 1.0
  output_interval: 0.02
  time_step: {viscous_capillary: 0.1}
