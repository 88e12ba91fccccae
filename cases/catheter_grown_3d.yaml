# A drop of the paper's experiment grown by injection until it detaches (Mukai et al., GRAPP 2023): SCR780 pushed
# at 8.5 mm/s out of a PTFE catheter (ID 0.5 mm, OD 1.0 mm) into water, in 3D at l0 = 1/6 mm, the water as
# reduced gravity with the SCR780-water tension as a Young-Laplace surface pressure on the drop and the
# unbalanced Young force on its contact line. It starts from a drop of 1.0e-8 m^3 (0.52 times Tate's ideal
# volume, the volume of 6.0 s of injection) hanging from the tip, so that only the last part of the growth is
# simulated (PHYSICS 7); it stops after the first drop. Measured: the drop detaches at t = 6.06 s with
# 1.97e-8 m^3, 12.06 s after the start of injection (the experiment: 1.80e-8 m^3, 10.48 s); about 17 minutes
# on 2 cores (docs/catheter.md).
kind: catheter_injection
description: One drop of the catheter experiment grown by injection to detachment (3D, l0 = 1/6 mm, surface pressure).
liquid: scr780
ambient: water
solid: ptfe_catheter
tension_model: surface_pressure
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 5.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 1.0e-8
stop_after_drops: 1
domain_width: 8.0e-3
depth_below_tip: 1.2e-2
numerics:
  dimension: 3
  l0: 1.6667e-4
  end_time: 8.0
  output_interval: 0.05
  time_step: {viscous_capillary: 0.1}
