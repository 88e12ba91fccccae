# The planar catheter case (catheter_planar_2d) with the water as particles: an open tank around the tube, filled to 3 mm above the tip
# (the free surface takes up the injected volume), two-phase tension and wettability as in issue 3. About
# 6.4 times the particles of the reduced-gravity planar case. Measured: it fails at t = 0.035 s, when a water particle
# leaves the water's free surface at 0.59 m/s; docs/catheter.md.
kind: catheter_injection
description: 2D catheter case with the water as particles in an open tank (true two-phase flow).
liquid: scr780
ambient: water
ambient_model: particles
ambient_level: 3.0e-3
solid: ptfe_catheter
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 6.0e-3}
injection: {mean_speed: 8.5e-3}
prefill_volume: 1.1e-5
stop_after_drops: 1
domain_width: 1.0e-2
depth_below_tip: 1.0e-2
numerics:
  dimension: 2
  l0: 1.25e-4
  end_time: 1.5
  output_interval: 0.05
  time_step: {viscous_capillary: 0.1}
