# A fast planar scene of the paper's experiment (Mukai et al., GRAPP 2023): SCR780 pushed out of a PTFE catheter
# (ID 0.5 mm, OD 1.0 mm, both exact at l0 = 0.125 mm) into water, 2D, with the water as reduced gravity and
# the SCR780-water tension on the drop's surface. It starts with a drop near the planar critical size
# (2 sigma/(drho g) = 1.22e-5 m^2) hanging from the tip and stops after the first drop, or at 1.5 s.
# Measured: the drop wets the tube, climbs it and hangs on past its critical size; it does not detach within
# the run, because a planar sheet of this viscous liquid thins only by slow viscous extension (docs/catheter.md).
# A planar "drop" is not a physical pendant drop. The quick preview that detaches a drop is catheter_preview_3d.
kind: catheter_injection
description: Planar (2D) catheter scene, a drop growing from near its critical size; it hangs on.
liquid: scr780
ambient: water
solid: ptfe_catheter
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 6.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 1.1e-5
stop_after_drops: 1
domain_width: 1.0e-2
depth_below_tip: 1.5e-2
numerics:
  dimension: 2
  l0: 1.25e-4
  end_time: 1.5
  output_interval: 0.05
  time_step: {viscous_capillary: 0.1}
