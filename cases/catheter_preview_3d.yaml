# Quick preview of the paper's experiment (Mukai et al., GRAPP 2023): SCR780 pushed at 8.5 mm/s out of a PTFE
# catheter (ID 0.5 mm, OD 1.0 mm) into water, in 3D at l0 = 1/6 mm, the water as reduced gravity with the
# SCR780-water tension as a Young-Laplace surface pressure on the drop and the unbalanced Young force on its
# contact line. It starts with a drop of 1.5e-8 m^3 hanging from the tip (0.78 times Tate's ideal volume, just
# below the critical volume of this resolution: without injection such a pre-fill hangs, one of 1.75e-8 m^3
# falls; docs/catheter.md), so that the last part of a drop cycle, growth by injection, necking and detachment,
# is seen within a few minutes on 2 cores; it stops after the first drop. Closer to the critical volume the
# start decides: a pre-fill of 1.6e-8 m^3 fell at once in one run and grew for 0.77 s in another (these
# brackets were measured before the contact line's particles held the surface's pressure, which moved this
# case's drop from 1.776e-8 m^3 at 1.913 s to 1.701e-8 m^3 at 1.420 s).
kind: catheter_injection
description: Quick 3D preview of the catheter experiment (l0 = 1/6 mm), a drop grown by injection from near its critical size to detachment.
liquid: scr780
ambient: water
solid: ptfe_catheter
tension_model: surface_pressure
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 5.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 1.5e-8
stop_after_drops: 1
domain_width: 8.0e-3
depth_below_tip: 1.2e-2
numerics:
  dimension: 3
  l0: 1.6667e-4
  end_time: 3.0
  output_interval: 0.02
  time_step: {viscous_capillary: 0.1}
