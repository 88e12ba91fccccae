# Quick preview of the paper's experiment (Mukai et al., GRAPP 2023): SCR780 pushed at 8.5 mm/s out of a PTFE
# catheter (ID 0.5 mm, OD 1.0 mm) into water, in 3D at l0 = 1/6 mm, the water as reduced gravity with the
# SCR780-water tension on the drop's surface. It starts with a drop of 3.5e-8 m^3 hanging from the tip, above
# the critical volume of this resolution (a 2.5e-8 m^3 drop hangs on, docs/catheter.md), so that the drop's
# detachment is seen within a couple of minutes on 2 cores; it stops after the first drop. The pre-fill is
# 1.9 times the experiment's drop (1.80e-8 m^3): the preview shows the mechanism, not the drop size.
kind: catheter_injection
description: Quick 3D preview of the catheter experiment (l0 = 1/6 mm), a drop above its critical size detaching.
liquid: scr780
ambient: water
solid: ptfe_catheter
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 5.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 3.5e-8
stop_after_drops: 1
domain_width: 8.0e-3
depth_below_tip: 1.2e-2
numerics:
  dimension: 3
  l0: 1.6667e-4
  end_time: 0.3
  output_interval: 0.01
  time_step: {viscous_capillary: 0.1}
