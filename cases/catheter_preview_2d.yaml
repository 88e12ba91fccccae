# Quick preview of the paper's experiment (Mukai et al., GRAPP 2023): SCR780 pushed out of a PTFE catheter
# into water, 2D, with the water as reduced gravity and the SCR780-water tension on the drop's surface.
# The run starts with a drop already grown near its critical size, so the first detachment comes within a
# couple of minutes; then it stops. A planar "drop" is not a physical pendant drop (docs/catheter.md).
kind: catheter_injection
description: Quick 2D preview of the catheter experiment; one drop grows and detaches.
liquid: scr780
ambient: water
solid: ptfe_catheter
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 6.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 1.0e-5
stop_after_drops: 1
domain_width: 1.0e-2
depth_below_tip: 1.2e-2
numerics:
  dimension: 2
  l0: 1.0e-4
  end_time: 3.0
  output_interval: 0.05
  time_step: {viscous_capillary: 0.1}
